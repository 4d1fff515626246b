//! `scc fracture ...` end to end: tables, JSON, SVG plots and error messages with exit status.

mod fracture_data;

use std::path::PathBuf;
use std::process::{Command, Output};

use fracture_data::c_mixes;

fn scc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_scc")).args(args).output().unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A folder of input and output files for one test, removed when the test ends (pass or
/// fail), so the suite leaves nothing in the temporary directory.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("scc-fracture-cli-{}-{test}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn file(&self, name: &str, content: &str) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, content).unwrap();
        path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn sbe_reproduces_table_6_4_as_json() {
    for mix in c_mixes() {
        let o = scc(&[
            "--json",
            "fracture",
            "sbe",
            "--gf-shallow",
            &mix.get("gf_shallow_mean_n_per_m").to_string(),
            "--gf-deep",
            &mix.get("gf_deep_mean_n_per_m").to_string(),
            "--depth",
            "100mm",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let g = v["g_f_size_independent"].as_f64().unwrap();
        assert!((g / mix.get("GF_n_per_m") - 1.0).abs() < 0.015, "{}: {g}", mix.name);
    }
    let o = scc(&[
        "fracture", "sbe", "--point", "0.1=73.4", "--point", "0.3=64", "--point", "0.6=52.3",
    ]);
    assert!(o.status.success() && stdout(&o).contains("rms misfit"), "{}", stdout(&o));
}

#[test]
fn wof_table_and_statistics() {
    let scratch = Scratch::new("wof_table_and_statistics");
    let a = scratch.file("a.csv", "deflection_mm,load_kn\n0,0\n0.1,1\n1,0\n");
    let b = scratch.file("b.csv", "deflection_mm,load_kn\n0,0\n0.1,1.2\n1,0\n");
    let o = scc(&[
        "fracture",
        "wof",
        "--csv",
        a.to_str().unwrap(),
        "--csv",
        b.to_str().unwrap(),
        "--notch",
        "10mm",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    // 0.5 J / (0.09 m x 0.1 m) = 55.56 N/m and 0.6 J -> 66.67 N/m; mean 61.11.
    assert!(out.contains("55.56") && out.contains("66.67") && out.contains("mean 61.11"), "{out}");
}

#[test]
fn hinge_then_fit_round_trip_with_plots() {
    let scratch = Scratch::new("hinge_then_fit_round_trip_with_plots");
    let o = scc(&[
        "--json",
        "fracture",
        "hinge",
        "--notch",
        "60mm",
        "--f-t",
        "2.63MPa",
        "--w1",
        "0.053mm",
        "--wc",
        "0.198mm",
        "--sigma1",
        "0.185",
        "--e-modulus",
        "34.5GPa",
        "--cmod-max",
        "0.3mm",
        "--points",
        "80",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&o.stdout).unwrap();
    let mut csv = String::from("cmod_mm,load_kn\n");
    for r in &rows {
        csv += &format!(
            "{},{}\n",
            r["cmod"].as_f64().unwrap() * 1e3,
            r["load"].as_f64().unwrap() / 1e3
        );
    }
    let curve = scratch.file("curve.csv", &csv);
    let plot = curve.with_file_name("fit.svg");
    let softening = curve.with_file_name("softening.svg");
    let o = scc(&[
        "--json",
        "fracture",
        "fit",
        "--csv",
        curve.to_str().unwrap(),
        "--notch",
        "60mm",
        "--plot",
        plot.to_str().unwrap(),
        "--softening-plot",
        softening.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let fit: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let f_t = fit["law"]["f_t"].as_f64().unwrap();
    assert!((f_t / 2.63e6 - 1.0).abs() < 0.01, "{f_t}");
    for svg in [plot, softening] {
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.starts_with("<svg") && text.contains("<polyline"), "{}", svg.display());
    }
}

#[test]
fn scale_and_lch() {
    let o = scc(&["fracture", "lch", "--e-modulus", "32GPa", "--g-f", "90.4", "--f-t", "2.38MPa"]);
    assert!(stdout(&o).contains("l_ch = 510.7 mm"), "{}", stdout(&o));
    let o = scc(&[
        "--json", "fracture", "scale", "--f-t", "2.5MPa", "--a1", "18/mm", "--a2", "1.3/mm",
        "--b2", "0.25", "--g-f", "90.4", "--f-st", "3.3MPa",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["scaled"]["g_f"].as_f64().unwrap() - 90.4).abs() < 1e-9);
    assert!((v["f_t"].as_f64().unwrap() - 0.65 * 3.3e6).abs() < 1e-6);
}

#[test]
fn bad_input_exits_with_a_message() {
    let scratch = Scratch::new("bad_input_exits_with_a_message");
    let o = scc(&["fracture", "lch", "--e-modulus=-32GPa", "--g-f", "90.4", "--f-t", "2.38MPa"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("E must be positive"), "{}", stderr(&o));
    let o = scc(&[
        "fracture",
        "hinge",
        "--notch",
        "120mm",
        "--f-t",
        "2.4MPa",
        "--a1",
        "18/mm",
        "--a2",
        "1.2/mm",
        "--b2",
        "0.24",
        "--e-modulus",
        "32GPa",
        "--cmod",
        "0.01mm",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("smaller than the beam depth"), "{}", stderr(&o));
    let o = scc(&[
        "fracture",
        "hinge",
        "--notch",
        "10mm",
        "--f-t",
        "2.4MPa",
        "--a1",
        "18/mm",
        "--a2",
        "1.2/mm",
        "--b2",
        "0.24",
        "--e-modulus",
        "32GPa",
        "--cmod",
        "0.02mm,0.01mm",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("sorted"), "{}", stderr(&o));
    let short = scratch.file("short.csv", "deflection_mm,load_kn\n0,0\n1,0.5\n");
    let o = scc(&["fracture", "wof", "--csv", short.to_str().unwrap(), "--notch", "10mm"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("at least 3"), "{}", stderr(&o));
    let nan =
        scratch.file("nan.csv", "cmod_mm,load_kn\n0,0\n0.01,NaN\n0.02,1\n0.03,1\n0.04,1\n0.05,1\n");
    let o = scc(&["fracture", "fit", "--csv", nan.to_str().unwrap(), "--notch", "10mm"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("load[1] must be a finite number"), "{}", stderr(&o));
    let cols = scratch.file("cols.csv", "x,y\n0,0\n");
    let o = scc(&["fracture", "fit", "--csv", cols.to_str().unwrap(), "--notch", "10mm"]);
    assert!(stderr(&o).contains("no column cmod_mm or cmod_m"), "{}", stderr(&o));
}
