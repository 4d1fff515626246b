//! `scc sph dam-break`: SPlisHSPlasH's dam break from the command line, our side of the
//! side-by-side benchmark (tools/dfsph_side_by_side.py), at 50 mm for 0.2 s.

use std::process::Command;

fn scc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_scc")).args(args).output().expect("run scc")
}

#[test]
fn the_dam_break_reports_its_work_and_a_front_that_has_started_to_move() {
    let o = scc(&["sph", "dam-break", "--spacing", "50mm", "--end-time", "0.2s", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let n = v["fluid_particles"].as_u64().unwrap();
    // 1 m / 50 mm less one layer per edge: 19^3, as SPlisHSPlasH samples its cube.
    assert_eq!(n, 19u64.pow(3));
    let steps = v["steps"].as_u64().unwrap();
    assert!(steps >= 40, "{steps} steps: the step is at most 5 ms");
    assert_eq!(v["engine"]["particle_steps"].as_u64().unwrap(), steps * n);
    assert!((v["sim_time"].as_f64().unwrap() - 0.2).abs() < 1e-9);
    // The cube's face starts at x = 0.05 + 0.95 m, 5 cm above the floor, which it reaches
    // after 0.1 s of free fall; by 0.2 s its foot has run out, but by less than the shallow-
    // water bound 2 sqrt(g H) per second of collapse.
    let front = v["front"].as_f64().unwrap();
    assert!(front > 1.05 && front < 1.0 + 2.0 * (9.81f64).sqrt() * 0.2, "front {front}");
    let tail = v["front_tail"].as_f64().unwrap();
    assert!((tail - front).abs() < 0.1, "front {front}, 0.1 % tail {tail}");
    assert!(v["volume_error"].as_f64().unwrap().abs() < 5e-3);
    let shares = &v["shares"];
    let sum: f64 = ["neighbours", "time_step", "viscosity", "pressure", "other"]
        .iter()
        .map(|k| shares[k].as_f64().unwrap())
        .sum();
    assert!((sum - 100.0).abs() < 1.0, "shares sum to {sum} %");
    assert!(v["engine_bytes_per_particle"].as_f64().unwrap() > 0.0);
}

#[test]
fn the_dam_break_refuses_a_bad_spacing_and_thread_count() {
    for args in [
        &["sph", "dam-break", "--spacing", "0mm"][..],
        &["sph", "dam-break", "--spacing", "1mm"],
        &["sph", "dam-break", "--threads", "0"],
        &["sph", "dam-break", "--viscosity", "0"],
        &["sph", "dam-break", "--viscosity", "-1"],
        &["sph", "dam-break", "--viscosity", "nan"],
    ] {
        let o = scc(args);
        assert!(!o.status.success(), "{args:?} was accepted");
        assert!(!o.stderr.is_empty());
    }
}

#[test]
fn the_speed_samples_leave_the_run_unchanged_and_follow_the_free_fall() {
    let args = ["sph", "dam-break", "--spacing", "50mm", "--end-time", "0.2s", "--json"];
    let plain: serde_json::Value = serde_json::from_slice(&scc(&args).stdout).unwrap();
    let o = scc(&[&args[..], &["--speeds", "25ms"]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Sampled after whole steps, so the run is the unsampled one to the bit.
    assert_eq!(v["steps"], plain["steps"]);
    assert_eq!(v["front"].as_f64(), plain["front"].as_f64());
    assert!(plain.get("speeds").is_none());
    let samples = v["speeds"].as_array().unwrap();
    assert_eq!(samples.len(), 8, "one per 25 ms to 0.2 s");
    let mut last = (0.0, 0);
    for (k, s) in samples.iter().enumerate() {
        let t = s["time"].as_f64().unwrap();
        let steps = s["steps"].as_u64().unwrap();
        // At or past its time by less than one step of at most 5 ms.
        let nominal = 0.025 * (k + 1) as f64;
        assert!(t >= nominal - 1e-9 && t < nominal + 5e-3, "sample {k} at {t} s");
        assert!(t > last.0 && steps > last.1);
        last = (t, steps);
        let (max, p999, p99) =
            (s["max"].as_f64().unwrap(), s["p999"].as_f64().unwrap(), s["p99"].as_f64().unwrap());
        assert!(max >= p999 && p999 >= p99 && p99 >= 0.0, "{s}");
        // The cube starts 5 cm above the floor: until it lands (0.1 s) every particle falls
        // freely, at g t to the solver's tolerance.
        if t < 0.09 {
            for speed in [max, p99] {
                assert!((speed / (9.81 * t) - 1.0).abs() < 0.02, "{speed} m/s at {t} s");
            }
        }
    }
    assert!(samples.last().unwrap()["time"].as_f64().unwrap() >= 0.2 - 1e-9);
    assert!(!scc(&["sph", "dam-break", "--speeds", "0ms"]).status.success());
}

#[test]
fn the_scene_files_fluid_falls_freely_too_and_is_reported() {
    // 10 Pa s in a free-slip box: the falling cube is sheared nowhere, so until it lands it
    // falls at g t as water does.
    let o = scc(&[
        "sph",
        "dam-break",
        "--spacing",
        "50mm",
        "--end-time",
        "0.05s",
        "--json",
        "--speeds",
        "50ms",
        "--viscosity",
        "10",
        "--free-slip",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["viscosity"].as_f64(), Some(10.0));
    assert_eq!(v["free_slip"].as_bool(), Some(true));
    let s = &v["speeds"][0];
    let t = s["time"].as_f64().unwrap();
    for key in ["max", "p99"] {
        let speed = s[key].as_f64().unwrap();
        assert!((speed / (9.81 * t) - 1.0).abs() < 0.02, "{key} {speed} m/s at {t} s");
    }
}

#[test]
fn params_override_the_engine_and_a_misspelt_field_is_refused() {
    let run = |extra: &[&str]| -> serde_json::Value {
        let args = ["sph", "dam-break", "--spacing", "50mm", "--end-time", "0.15s", "--json"];
        let o = scc(&[&args[..], extra].concat());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let plain = run(&[]);
    // An empty object keeps the flags' values, not the engine's defaults (h/r0 1.3, CFL 0.25).
    let empty = run(&["--params", "{}"]);
    assert_eq!(empty["front"], plain["front"]);
    assert_eq!(empty["params"]["cfl"].as_f64(), Some(0.4));
    assert_eq!(empty["params"]["smoothing_ratio"].as_f64(), Some(1.0));
    let unshifted = run(&["--params", r#"{"shifting_coefficient": 0}"#]);
    assert_eq!(unshifted["params"]["shifting_coefficient"].as_f64(), Some(0.0));
    assert_ne!(unshifted["front"], plain["front"], "the override did not reach the engine");
    // A field over a flag wins.
    let cfl = run(&["--params", r#"{"cfl": 0.2}"#]);
    assert_eq!(cfl["cfl"].as_f64(), Some(0.2));
    assert!(cfl["steps"].as_u64() > plain["steps"].as_u64());
    // The reported parameters read back as they are (the uncapped viscosity is null there).
    let echoed = run(&["--params", &unshifted["params"].to_string()]);
    assert_eq!(echoed["params"], unshifted["params"]);
    assert_eq!(echoed["front"], unshifted["front"]);
    for bad in [r#"{"shifting": 0}"#, "[1]", "{", r#"{"cfl": 7}"#] {
        let o = scc(&["sph", "dam-break", "--params", bad]);
        assert!(!o.status.success(), "{bad} was accepted");
        assert!(String::from_utf8_lossy(&o.stderr).contains("--params"), "{bad}");
    }
}
