//! The `scc lbox` command line at a coarse 2D resolution (25 mm, seconds per run): results
//! next to the thesis's data, the CSV/SVG/VTK files it writes, and errors naming the bad
//! argument (exit 2).

use scc::apparatus::Apparatus;
use std::path::{Path, PathBuf};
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
fn data(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data")).join(name)
}

/// The row of `mix` in lbox_c_mixes.csv as (header, value) pairs.
fn mix_row(mix: &str) -> Vec<(String, String)> {
    let mut reader = csv::Reader::from_path(data("lbox_c_mixes.csv")).unwrap();
    let headers = reader.headers().unwrap().clone();
    let row = reader.records().map(|r| r.unwrap()).find(|r| &r[0] == mix).unwrap();
    headers.iter().map(str::to_string).zip(row.iter().map(str::to_string)).collect()
}

fn column(row: &[(String, String)], name: &str) -> f64 {
    row.iter().find(|(h, _)| h == name).unwrap().1.parse().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("scc-lbox-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const COARSE_2D: [&str; 6] = ["--dim", "2", "--spacing", "25mm", "--end-time", "1.5"];

#[test]
fn run_writes_a_parseable_time_series_profile_and_vtk_snapshots() {
    let dir = scratch("files");
    let (csv, svg, vtk) = (dir.join("series.csv"), dir.join("profile.svg"), dir.join("vtk"));
    let mut args = vec!["lbox", "run", "--mix", "60C"];
    args.extend(COARSE_2D);
    let (csv_s, svg_s, vtk_s) =
        (csv.to_str().unwrap(), svg.to_str().unwrap(), vtk.to_str().unwrap());
    args.extend(["--csv", csv_s, "--svg", svg_s, "--vtk", vtk_s, "--vtk-interval", "250ms"]);
    let o = scc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for needle in ["t200", "t400", "H2/H1", "measured", "thesis SPH", "particles", "wall time"] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }

    // CSV: one column per output of the L-box's table, named as the FMU names it, one row per
    // 5 ms sample from t = 0 to 1.5 s.
    let mut reader = csv::Reader::from_path(&csv).unwrap();
    let headers = reader.headers().unwrap().clone();
    let outputs = scc::lbox::LboxApparatus::outputs();
    let names: Vec<&str> = outputs.iter().map(|o| o.name).collect();
    assert_eq!(headers.iter().collect::<Vec<_>>(), names);
    for name in ["time", "flow_front", "H1", "H2", "H2_H1", "t200", "flow_stopped"] {
        assert!(names.contains(&name), "{name}: the FMU's names head the columns");
    }
    let time = headers.iter().position(|h| h == "time").unwrap();
    let front = headers.iter().position(|h| h == "flow_front").unwrap();
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 301, "samples at 0, 5 ms, ..., 1.5 s");
    assert!(rows.windows(2).all(|w| (w[1][time] - w[0][time] - 0.005).abs() < 1e-6));
    assert!(rows.last().unwrap()[front] > 0.2, "the 60C mix flows");

    // SVG: a chart with labelled axes and the measured passing ratio.
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.starts_with("<svg"), "{}", &svg_text[..50]);
    for needle in ["x from the gate (mm)", "mean depth across the width (mm)", "measured H2/H1"] {
        assert!(svg_text.contains(needle), "SVG lacks {needle:?}");
    }

    // VTK: a snapshot every 250 ms (t = 0 ... 1.5 s) listed in the .pvd, each self-consistent.
    let pvd = std::fs::read_to_string(vtk.join("lbox.pvd")).unwrap();
    let files: Vec<&str> =
        pvd.split("file=\"").skip(1).map(|s| s.split('"').next().unwrap()).collect();
    assert_eq!(files.len(), 7, "{pvd}");
    for f in &files {
        check_vtk(&vtk.join(f));
    }
    std::fs::remove_dir_all(dir).ok();
}

/// A legacy VTK polydata file: as many points as declared, and each point-data array complete.
fn check_vtk(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "# vtk DataFile Version 3.0");
    let n: usize = lines
        .iter()
        .find_map(|l| l.strip_prefix("POINTS "))
        .and_then(|l| l.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(n > 0);
    let block = |header: &str, skip: usize| -> Vec<Vec<f64>> {
        let at = lines.iter().position(|l| l.starts_with(header)).unwrap();
        lines[at + 1 + skip..at + 1 + skip + n]
            .iter()
            .map(|l| l.split_whitespace().map(|v| v.parse::<f64>().unwrap()).collect())
            .collect()
    };
    let points = block("POINTS", 0);
    assert!(points.iter().all(|p| p.len() == 3 && p[1] == 0.0), "2D slice: y = 0");
    assert!(block("VECTORS velocity", 0).iter().all(|v| v.len() == 3));
    assert!(block("SCALARS pressure", 1).iter().all(|v| v.len() == 1 && v[0].is_finite()));
    let mu = block("SCALARS effective_viscosity", 1);
    assert!(mu.iter().all(|v| v[0] > 0.0), "viscosities are positive");
}

#[test]
fn json_run_reports_the_mix_data_and_the_rheology_fitted_to_its_slump_test() {
    let mut args = vec!["--json", "lbox", "run", "--mix", "40C"];
    args.extend(COARSE_2D);
    let o = scc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let row = mix_row("40C");
    assert_eq!(v["measured"]["t400"].as_f64().unwrap(), column(&row, "t400_exp_s"));
    assert_eq!(v["thesis_sph"]["t200"].as_f64().unwrap(), column(&row, "t200_thesis_sph_s"));
    // The default rheology is the fit to the mix's own slump test (spread, t500, density).
    let fit = scc::slump::fit::rheology_from_slump_flow(
        1e-3 * column(&row, "slump_spread_mm"),
        column(&row, "t500_s"),
        column(&row, "density_kg_m3"),
    )
    .unwrap();
    assert_eq!(v["plastic_viscosity"].as_f64().unwrap(), fit.plastic_viscosity);
    // Its yield stress is Roussel & Coussot's from the 650 mm spread:
    // tau_y = 225 rho g V^2 / (128 pi^2 R^5).
    let (rho, r) = (column(&row, "density_kg_m3"), 0.5e-3 * column(&row, "slump_spread_mm"));
    let cone = std::f64::consts::PI * 0.3 / 3.0 * (0.05f64.powi(2) + 0.05 * 0.1 + 0.1f64.powi(2));
    let tau = 225.0 * rho * 9.81 * cone * cone / (128.0 * std::f64::consts::PI.powi(2) * r.powi(5));
    assert!(
        (v["yield_stress"].as_f64().unwrap() / tau - 1.0).abs() < 1e-9,
        "{}",
        v["yield_stress"]
    );
    assert_eq!(v["dimension"], 2);
    assert_eq!(v["half_width"], false);
    // The spread's yield stress with Table 7.1's viscosity on request.
    let mut args = vec!["--json", "lbox", "run", "--mix", "40C", "--yield-source", "slump"];
    args.extend(["--dim", "2", "--spacing", "25mm", "--end-time", "0.1"]);
    let o = scc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["plastic_viscosity"].as_f64().unwrap(), column(&row, "plastic_viscosity_pa_s"));
    // Table 7.1's value on request, and explicit values override the mix's.
    let mut args = vec!["--json", "lbox", "run", "--mix", "40C", "--yield-source", "table"];
    args.extend(["--viscosity", "12Pa.s", "--dim", "2", "--spacing", "25mm", "--end-time", "0.1"]);
    let o = scc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["yield_stress"].as_f64().unwrap(), column(&row, "yield_stress_pa"));
    assert_eq!(v["plastic_viscosity"].as_f64().unwrap(), 12.0);
}

/// A symmetric 3D run takes the half width with its mirror unless --full-width asks otherwise.
#[test]
fn the_step_rule_is_reported_and_bounds_the_steps() {
    let run = |extra: &[&str]| {
        let mut args = vec!["--json", "lbox", "run", "--dim", "2", "--spacing", "25mm"];
        args.extend(["--end-time", "0.5s", "--no-stop"]);
        args.extend(extra);
        let o = scc(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let steps = v["engine"]["steps"].as_u64().unwrap();
        (v["step"]["cfl"].as_f64().unwrap(), v["step"]["max_dt"].as_f64().unwrap(), steps)
    };
    let (cfl, max_dt, default_steps) = run(&[]);
    assert_eq!((cfl, max_dt), (0.25, 0.01), "the engine's rule is the default");
    let (cfl, max_dt, fine_steps) = run(&["--cfl", "0.125", "--max-dt", "2.5ms"]);
    assert_eq!((cfl, max_dt), (0.125, 0.0025));
    // 0.5 s in steps of at most 2.5 ms: at least 200 of them, and more than the default's.
    assert!(fine_steps >= 200, "{fine_steps} steps");
    assert!(fine_steps > default_steps, "{fine_steps} against {default_steps}");
}

#[test]
fn full_width_doubles_the_particles_of_the_mirrored_half() {
    let particles = |extra: &[&str]| {
        let mut args = vec!["--json", "lbox", "run", "--spacing", "25mm", "--end-time", "0.01"];
        args.extend(extra);
        let o = scc(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        (v["particles"].as_u64().unwrap(), v["half_width"].as_bool().unwrap())
    };
    let (half, mirrored) = particles(&[]);
    let (full, full_mirrored) = particles(&["--full-width", "--wall-yield-stress", "0"]);
    assert!(mirrored && !full_mirrored);
    assert_eq!(full, 2 * half);
}

#[test]
fn validate_prints_and_writes_the_table_for_a_subset_of_mixes() {
    let dir = scratch("validate");
    let (md, csv, svg) = (dir.join("v.md"), dir.join("v.csv"), dir.join("v.svg"));
    let o = scc(&[
        "lbox",
        "validate",
        "--mixes",
        "40C,60C",
        "--yield-source",
        "slump",
        "--dim",
        "2",
        "--spacing",
        "25mm",
        "--end-time",
        "2",
        "--markdown",
        md.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("| 40C | slump |") && text.contains("| 60C | slump |"), "{text}");
    assert!(text.contains("mean |error| t200"), "{text}");
    assert_eq!(
        std::fs::read_to_string(&md).unwrap().lines().filter(|l| l.starts_with("| ")).count(),
        3
    );
    let mut reader = csv::Reader::from_path(&csv).unwrap();
    let headers = reader.headers().unwrap().clone();
    let t400_exp = headers.iter().position(|h| h == "t400_exp_s").unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[1][t400_exp].parse::<f64>().unwrap(), column(&mix_row("60C"), "t400_exp_s"));
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.contains("measured time (s)") && svg_text.contains("±15 %"));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn bad_arguments_are_named_and_exit_2() {
    let cases: [(&[&str], &str); 16] = [
        (&["lbox", "run", "--mix", "99Z"], "--mix 99Z"),
        (&["lbox", "run", "--spacing", "1mm"], "max_particles"),
        (&["lbox", "run", "--gate-lift-time", "1ms"], "--gate-lift-time"),
        (&["lbox", "run", "--viscosity", "-1"], "--viscosity"),
        (&["lbox", "run", "--yield-stress", "abc"], "--yield-stress"),
        (&["lbox", "run", "--spacing", "50mm"], "--spacing"),
        (&["lbox", "run", "--spacing", "10furlongs"], "--spacing"),
        (&["lbox", "run", "--bars", "4"], "--bars"),
        (&["lbox", "run", "--dim", "2", "--bars", "3"], "--bars"),
        (&["lbox", "run", "--gate-lift-time", "nan"], "--gate-lift-time"),
        (&["lbox", "run", "--wall-yield-stress=-3Pa"], "--wall-yield-stress"),
        (&["lbox", "run", "--dim", "2", "--aggregates"], "--aggregates"),
        (&["lbox", "run", "--cfl", "2"], "--cfl"),
        (&["lbox", "run", "--dim", "2", "--max-dt", "1s"], "max_dt"),
        (&["lbox", "validate", "--mixes", "40C,99Z"], "--mixes 99Z"),
        (&["lbox", "aggregates", "--mix", "30C"], "--mix 30C"),
    ];
    for (args, needle) in cases {
        let o = scc(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn aggregates_prints_each_class_beside_tables_7_2_and_7_5() {
    let o = scc(&[
        "--json",
        "lbox",
        "aggregates",
        "--mix",
        "60C",
        "--spacing",
        "25mm",
        "--end-time",
        "0.3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let classes = v["classes"].as_array().unwrap();
    assert_eq!(classes.len(), 4);
    // Table 7.2 for 60C, largest class: the mean of sections A-A and B-B, read from the data.
    let mut reader = csv::Reader::from_path(data("aggregate_counts.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = reader
        .records()
        .map(|r| r.unwrap())
        .filter(|r| &r[0] == "60C" && &r[2] == "experiment")
        .collect();
    let mean: f64 = rows.iter().map(|r| r[3].parse::<f64>().unwrap()).sum::<f64>() / 2.0;
    assert_eq!(classes[0]["section_measured"].as_f64().unwrap(), mean);
    assert_eq!(classes[0]["ratio_measured"].as_f64().unwrap(), 1.0);
    for c in classes {
        assert!(c["count"].as_u64().unwrap() > 0, "{c}");
        assert!(c["mean_height_before"].as_f64().unwrap() > 0.0, "{c}");
    }
    assert!((v["result"]["time"].as_f64().unwrap() - 0.3).abs() < 1e-9);
}

/// The CSV columns renamed with the output table keep their old names for one release
/// (`--csv-names legacy`), and the JSON carries both keys.
#[test]
fn the_legacy_csv_names_and_json_keys_are_kept_for_one_release() {
    let dir = scratch("legacy");
    let (current, legacy) = (dir.join("current.csv"), dir.join("legacy.csv"));
    let run = |csv: &std::path::Path, names: &str| {
        let mut args = vec!["--json", "lbox", "run", "--mix", "60C"];
        args.extend(["--dim", "2", "--spacing", "25mm", "--end-time", "0.1"]);
        args.extend(["--csv", csv.to_str().unwrap(), "--csv-names", names]);
        let o = scc(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_str::<serde_json::Value>(&stdout(&o)).unwrap()
    };
    let v = run(&current, "current");
    run(&legacy, "legacy");
    let header = |p: &std::path::Path| {
        std::fs::read_to_string(p).unwrap().lines().next().unwrap().to_string()
    };
    // The outputs the old CSV had, under their old names, then those added since.
    assert!(
        header(&legacy).starts_with(
            "time_s,flow_front_m,h1_m,h2_m,h2_h1,t200_s,t400_s,stopped,agg_passed_ge_20,\
         agg_passed_16_20,agg_passed_12_16,agg_passed_8_12,agg_section_ge_20,agg_section_16_20,\
         agg_section_12_16,agg_section_8_12,kinetic_energy_j,volume_error,"
        ),
        "{}",
        header(&legacy)
    );
    let body = |p: &std::path::Path| {
        std::fs::read_to_string(p).unwrap().lines().skip(1).collect::<Vec<_>>().join("\n")
    };
    assert_eq!(body(&current), body(&legacy), "the same numbers under either header");
    let r = &v["result"];
    for (new, old) in [("H1", "h1"), ("H2_H1", "h2_h1"), ("flow_stopped", "stopped")] {
        assert_eq!(r[new], r[old], "{new} and its old name {old}");
        assert!(!r[new].is_null(), "{new}");
    }
    assert_eq!(r["agg_passed_ge20"], r["agg_passed"][0]);
    assert_eq!(r["agg_section_8_12"], r["agg_section"][3]);
    std::fs::remove_dir_all(dir).ok();
}

/// Runs side by side (one thread each) give the table of runs one after the other (every
/// core each), value for value: the engine's sums do not depend on the thread count.
#[test]
fn validate_side_by_side_equals_one_after_the_other() {
    let run = |jobs: &str| {
        let o = scc(&[
            "lbox",
            "validate",
            "--mixes",
            "30C,60C",
            "--dim",
            "2",
            "--spacing",
            "25mm",
            "--end-time",
            "1.5",
            "--jobs",
            jobs,
            "--json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let mut v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        for run in v["runs"].as_array_mut().unwrap() {
            run.as_object_mut().unwrap().remove("wall_time");
        }
        v
    };
    let (one, two) = (run("1"), run("2"));
    assert_eq!(one["runs"].as_array().unwrap().len(), 2);
    assert_eq!(one["runs"], two["runs"]);
    let o = scc(&["lbox", "validate", "--jobs", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}
