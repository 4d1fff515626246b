//! The `scc mix` command line: results, JSON, and errors naming the bad argument (exit 2).

use std::path::PathBuf;
use std::process::{Command, Output};

fn scc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_scc")).args(args).output().expect("run scc")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A thesis table from the repository's own copy in `data/` (tests/data_drift.rs checks it).
fn data(name: &str) -> String {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"))
        .join(name)
        .to_string_lossy()
        .into_owned()
}

#[test]
fn design_demo_prints_proportions_verdicts_and_the_thesis_tables() {
    let o = scc(&["mix", "design", "--strength", "70MPa", "--viscosity", "11"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for needle in
        ["thesis 4.4.1-a", "thesis 4.4.1-b", "-0.68 %", "coarse aggregate", "OUTSIDE", "Verdict"]
    {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}

#[test]
fn design_json_has_every_attempt() {
    let o = scc(&["--json", "mix", "design", "--strength", "70MPa", "--viscosity", "11"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let attempts = v["attempts"].as_array().unwrap();
    assert_eq!(attempts.len(), 2, "even split rejected by EFNARC, then the retry");
    assert_eq!(attempts[0]["design"]["viscosity_accepted"], true);
    assert_eq!(attempts[0]["design"]["accepted"], false);
    assert_eq!(attempts[1]["design"]["accepted"], true);
}

#[test]
fn design_rejects_the_section_4_5_1_lower_limit_mix() {
    let o = scc(&[
        "mix",
        "design",
        "--strength",
        "70MPa",
        "--viscosity",
        "12",
        "--amounts",
        "408,120,720,912",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("REJECTED"), "{}", stdout(&o));
}

#[test]
fn properties_from_a_csv_row_shows_the_thesis_viscosity() {
    let o = scc(&["mix", "properties", "--csv", &data("lbox_c_mixes.csv"), "--row", "60C"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("mix 60C") && text.contains("thesis"), "{text}");
    let o =
        scc(&["--json", "mix", "properties", "--csv", &data("lbox_c_mixes.csv"), "--row", "60C"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let eta = v["properties"]["plastic_viscosity"].as_f64().unwrap();
    assert!((eta / 9.0 - 1.0).abs() < 0.03, "{eta}");
}

#[test]
fn paste_and_slump_print_values() {
    let o = scc(&["--json", "mix", "paste", "--wcm", "0.40"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["eta_paste"].as_f64().unwrap() - 0.34).abs() < 1e-12);
    let o = scc(&["--json", "mix", "slump", "--spread", "655mm", "--density", "2310"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let tau = v["tau_y"].as_f64().unwrap();
    assert!((16.0..34.0).contains(&tau), "{tau}");
    assert!(stderr(&o).contains("warning"), "20 mm aggregate in a 16 mm layer warns");
}

#[test]
fn grade_80_chart_reports_its_relaxed_water_powder_bound() {
    let dir = std::env::temp_dir().join(format!("scc-chart80-{}", std::process::id()));
    let o =
        scc(&["mix", "chart", "--grade", "80", "--out", dir.to_str().unwrap(), "--step", "0.5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("lowered to"), "{}", stdout(&o));
    let o = scc(&[
        "mix",
        "chart",
        "--grade",
        "80",
        "--out",
        dir.to_str().unwrap(),
        "--min-water-powder",
        "0.85",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--min-water-powder"), "{}", stderr(&o));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn chart_writes_csv_and_svg() {
    let dir = std::env::temp_dir().join(format!("scc-chart-{}", std::process::id()));
    let o =
        scc(&["mix", "chart", "--grade", "70", "--out", dir.to_str().unwrap(), "--step", "0.5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("chart_C70.csv")).unwrap();
    assert!(csv.lines().count() > 100);
    let svg = std::fs::read_to_string(dir.join("chart_C70.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("cm+LP+FA+CA"));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn errors_name_the_argument_and_exit_2() {
    let cases: [(&[&str], &str); 8] = [
        (&["mix", "chart", "--grade", "25", "--out", "/tmp"], "grade"),
        (&["mix", "paste", "--wcm", "0.7"], "Table 4.2"),
        (&["mix", "paste", "--wcm", "nan"], "w/cm"),
        (&["mix", "properties", "--cement", "-3", "--water", "100"], "cement"),
        (&["mix", "design", "--strength", "70MPa", "--viscosity", "abc"], "--viscosity"),
        (
            &["mix", "design", "--strength", "70MPa", "--viscosity", "11", "--split", "1,1,2"],
            "t1 * t2 * t3",
        ),
        (
            &["mix", "design", "--strength", "70MPa", "--viscosity", "11", "--wcm", "0.9"],
            "Table 4.2",
        ),
        (&["mix", "slump", "--spread", "300mm", "--density", "2300"], "thin-layer"),
    ];
    for (args, needle) in cases {
        let o = scc(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
    let o = scc(&["mix", "properties", "--csv", &data("lbox_c_mixes.csv"), "--row", "99Z"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--row 99Z"));
}
