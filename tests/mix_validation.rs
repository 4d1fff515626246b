//! The mix-design model against the thesis data in data/ (copied from the thesis tables) (read, never retyped):
//! the six C mixes of Tables 5.1-5.2 and the worked examples of §4.4.1 and §4.5.1.

use std::collections::HashMap;
use std::path::PathBuf;

use scc::mix::design::{DesignRequest, SolidPhases, design};
use scc::mix::efnarc::EFNARC_COARSE_MASS;
use scc::mix::{Densities, Mix, mix_properties, paste_viscosity};

/// A thesis table from the repository's own copy in `data/` (tests/data_drift.rs checks it).
fn data(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data")).join(name)
}

type Row = HashMap<String, String>;

fn rows(name: &str) -> Vec<Row> {
    let mut reader = csv::Reader::from_path(data(name)).expect("data file");
    let headers = reader.headers().unwrap().clone();
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            headers.iter().zip(r.iter()).map(|(h, v)| (h.to_string(), v.to_string())).collect()
        })
        .collect()
}

fn num(row: &Row, key: &str) -> f64 {
    row[key].trim().parse().unwrap_or_else(|_| panic!("{key} = {:?} is not a number", row[key]))
}

fn opt(row: &Row, key: &str) -> Option<f64> {
    let v = row[key].trim();
    if v.is_empty() { None } else { Some(v.parse().unwrap()) }
}

fn c_mix(row: &Row) -> Mix {
    Mix {
        cement: num(row, "cement"),
        ggbs: num(row, "ggbs"),
        water: num(row, "water"),
        superplasticizer: num(row, "sp"),
        limestone_powder: num(row, "lp"),
        fine_limestone: num(row, "fa_lp_coarse"),
        sand: num(row, "fa_sand"),
        coarse_aggregate: num(row, "ca"),
    }
}

/// The Table 5.2 paste/solid ratio as fracture_c_mixes.csv carries it (three of the six mixes).
fn paste_to_solids_in_fracture_csv() -> HashMap<String, f64> {
    rows("fracture_c_mixes.csv").iter().map(|r| (r["mix"].clone(), num(r, "p_s"))).collect()
}

#[test]
fn c_mixes_yield_one_cubic_metre_and_the_table_5_2_viscosity() {
    let rho = Densities::default();
    let mut worst_viscosity: f64 = 0.0;
    for row in rows("lbox_c_mixes.csv") {
        let mix = c_mix(&row);
        let eta_paste = paste_viscosity(num(&row, "w_cm")).unwrap();
        let p = mix_properties(&mix, &rho, eta_paste, 0.02).unwrap();
        let thesis = num(&row, "plastic_viscosity_pa_s");
        let error = p.plastic_viscosity / thesis - 1.0;
        worst_viscosity = worst_viscosity.max(error.abs());
        assert!(error.abs() < 0.03, "{}: {} vs {thesis} Pa s", row["mix"], p.plastic_viscosity);
        assert!((p.volume - 1.0).abs() < 0.002, "{}: yields {} m^3", row["mix"], p.volume);
        assert!((p.w_cm - num(&row, "w_cm")).abs() < 0.005, "{}: w/cm {}", row["mix"], p.w_cm);
    }
    eprintln!("C mixes: worst viscosity error {:.2} %", 100.0 * worst_viscosity);
}

#[test]
fn c_mixes_paste_to_solids_matches_table_5_2() {
    // Table 5.2 prints paste and solid fractions to two decimals and p/s as their ratio
    // (0.43/0.57 = 0.75 for 50C, whose unrounded p/s is 0.765). Both are checked: the
    // unrounded p/s within 0.01 where the fracture CSV lists it, and the ratio of the
    // two-decimal fractions within 0.005 for the mixes that CSV lists.
    let rho = Densities::default();
    let listed = paste_to_solids_in_fracture_csv();
    assert!(!listed.is_empty());
    for row in rows("lbox_c_mixes.csv") {
        let mix = c_mix(&row);
        let p =
            mix_properties(&mix, &rho, paste_viscosity(num(&row, "w_cm")).unwrap(), 0.02).unwrap();
        let paste = (100.0 * p.paste_volume / p.volume).round() / 100.0;
        let solids = (100.0 * p.solids_volume / p.volume).round() / 100.0;
        assert!((paste + solids - 1.0).abs() < 1e-9, "{}", row["mix"]);
        assert!(
            (0.72..=0.80).contains(&p.paste_to_solids),
            "{}: p/s {}",
            row["mix"],
            p.paste_to_solids
        );
        if let Some(&thesis) = listed.get(&row["mix"]) {
            assert!(
                (p.paste_to_solids - thesis).abs() < 0.01,
                "{}: {}",
                row["mix"],
                p.paste_to_solids
            );
            assert!((paste / solids - thesis).abs() < 0.005, "{}", row["mix"]);
        }
    }
}

fn example_request(row: &Row) -> DesignRequest {
    let mut r = DesignRequest::new(num(row, "target_fcu_mpa") * 1e6, num(row, "target_eta_pa_s"));
    r.w_cm = Some(num(row, "w_cm"));
    r.paste_viscosity = Some(num(row, "eta_paste"));
    r.water = num(row, "water_in");
    r.sp_fraction = num(row, "sp_pct_cm") / 100.0;
    r.solids = match opt(row, "t1") {
        Some(t1) => SolidPhases::Split([t1, num(row, "t2"), num(row, "t3")]),
        None => SolidPhases::Amounts {
            cementitious: num(row, "cm_in"),
            limestone_powder: num(row, "lp_in"),
            fine: num(row, "fa_in"),
            coarse: num(row, "ca_in"),
        },
    };
    r
}

/// `value` printed as `printed` with the number of decimals `printed` shows.
fn matches_printed(value: f64, printed: &str) -> bool {
    let decimals = printed.split('.').nth(1).map_or(0, str::len);
    let scale = 10f64.powi(decimals as i32);
    ((value * scale).round() / scale - printed.parse::<f64>().unwrap()).abs() < 0.5 / scale
}

#[test]
fn section_4_4_1_tables_4_3_and_4_4_to_the_printed_digit() {
    for row in rows("mix_design_examples.csv").iter().filter(|r| r["t1"].trim() != "") {
        let d = design(&example_request(row)).unwrap();
        let m = &d.mix;
        let checks = [
            ("cm_out", m.cementitious()),
            ("water_out", m.water),
            ("sp_out", m.superplasticizer),
            ("lp_out", m.limestone_powder),
            ("fa_out", m.sand),
            ("ca_out", m.coarse_aggregate),
            ("eta_mix_out", d.properties.plastic_viscosity),
            ("diff_pct", 100.0 * d.viscosity_deviation),
        ];
        for (key, value) in checks {
            assert!(
                matches_printed(value, row[key].trim()),
                "{} {key}: {value} vs {}",
                row["example"],
                row[key]
            );
        }
        if let Some(v) = opt(row, "volume_before_m3") {
            assert!(
                matches_printed(d.volume_before_scaling, row["volume_before_m3"].trim()),
                "{v}"
            );
        }
        assert!(d.viscosity_accepted, "{}", row["example"]);
    }
}

#[test]
fn table_4_3_mix_is_rejected_for_its_coarse_aggregate_and_table_4_4_is_accepted() {
    let examples = rows("mix_design_examples.csv");
    let a = examples.iter().find(|r| r["source"].contains("Table 4.3")).unwrap();
    let b = examples.iter().find(|r| r["source"].contains("Table 4.4")).unwrap();
    let da = design(&example_request(a)).unwrap();
    assert_ne!(da.efnarc_violations & EFNARC_COARSE_MASS, 0);
    assert!(!da.accepted);
    let db = design(&example_request(b)).unwrap();
    assert!(db.accepted, "{:?}", db.efnarc);
}

#[test]
fn design_chart_examples_within_1_5_percent_with_the_thesis_verdict() {
    for row in rows("mix_design_examples.csv").iter().filter(|r| r["t1"].trim() == "") {
        let d = design(&example_request(row)).unwrap();
        let m = &d.mix;
        let name = &row["example"];
        let mut checks = vec![
            ("cm_out", m.cementitious()),
            ("water_out", m.water),
            ("lp_out", m.limestone_powder),
            ("fa_out", m.sand),
            ("ca_out", m.coarse_aggregate),
            ("eta_mix_out", d.properties.plastic_viscosity),
            ("volume_before_m3", d.volume_before_scaling),
        ];
        // The accepted retry 4.5.1-d reuses the SP mass of the rejected 4.5.1-c (0.65 % of
        // its 408 kg cm) instead of 0.65 % of its own 432 kg; every other row follows step 4.
        if !row["source"].contains("retry") {
            checks.push(("sp_out", m.superplasticizer));
        }
        for (key, value) in checks {
            let thesis = num(row, key);
            assert!((value / thesis - 1.0).abs() < 0.015, "{name} {key}: {value} vs {thesis}");
        }
        let thesis_diff = num(row, "diff_pct");
        let thesis_accepts = thesis_diff.abs() <= 5.0;
        assert_eq!(
            d.viscosity_accepted,
            thesis_accepts,
            "{name}: {:.2} % vs {thesis_diff} %",
            100.0 * d.viscosity_deviation
        );
        // The printed viscosities sit ~1 % below an exact Eq. 4.7 (data/README.md).
        assert!((100.0 * d.viscosity_deviation - thesis_diff).abs() < 1.5, "{name}");
    }
}

#[test]
fn retry_4_5_1_d_uses_the_sp_mass_of_4_5_1_c() {
    let examples = rows("mix_design_examples.csv");
    let c = examples.iter().find(|r| r["example"] == "4.5.1-c").unwrap();
    let d = examples.iter().find(|r| r["example"] == "4.5.1-d").unwrap();
    let sp_of_c = num(c, "sp_pct_cm") / 100.0 * num(c, "cm_in");
    let sp_of_d_before = num(d, "sp_out") * num(d, "volume_before_m3");
    assert!((sp_of_d_before / sp_of_c - 1.0).abs() < 0.01, "{sp_of_d_before} vs {sp_of_c}");
}

#[test]
fn chart_best_fit_lines_pass_through_the_section_4_5_1_best_fit_example() {
    // Example 4.5.1-a is read off the best-fit lines of Fig. 4.9; this library's chart for the
    // same grade (computed with Appendix A's settings) must give the same cumulative masses.
    use scc::mix::chart::{ChartConfig, design_chart};
    let examples = rows("mix_design_examples.csv");
    let row = examples.iter().find(|r| r["example"] == "4.5.1-a").unwrap();
    let chart =
        design_chart(&ChartConfig::for_grade(num(row, "target_fcu_mpa") * 1e6).unwrap()).unwrap();
    let read = chart.read(num(row, "target_eta_pa_s")).unwrap();
    let cm = num(row, "cm_in");
    let thesis = [
        cm,
        cm + num(row, "lp_in"),
        cm + num(row, "lp_in") + num(row, "fa_in"),
        cm + num(row, "lp_in") + num(row, "fa_in") + num(row, "ca_in"),
    ];
    for (line, (ours, theirs)) in read.iter().zip(thesis).enumerate() {
        assert!((ours / theirs - 1.0).abs() < 0.03, "curve {line}: {ours:.0} vs {theirs} kg");
    }
}

#[test]
fn designing_from_the_chart_meets_the_target_within_5_percent() {
    let examples = rows("mix_design_examples.csv");
    let row = examples.iter().find(|r| r["example"] == "4.5.1-a").unwrap();
    let mut request = example_request(row);
    request.solids = SolidPhases::Chart;
    let d = design(&request).unwrap();
    assert!(d.viscosity_accepted, "{:.2} %", 100.0 * d.viscosity_deviation);
}

#[test]
fn corrected_strength_law_gives_the_table_4_2_wcm() {
    // Grades 30, 40, 50, 70, 80 round to the table's w/cm; grade 60 gives 0.4645 against the
    // table's 0.47 (which Eq. 4.1 maps to 59.1 MPa), hence the 0.006 tolerance.
    use scc::mix::strength::{StrengthLaw, wcm_for_strength_with};
    for row in rows("paste_viscosity.csv") {
        let w =
            wcm_for_strength_with(num(&row, "grade_mpa") * 1e6, StrengthLaw::LowStrengthCorrected)
                .unwrap();
        assert!((w - num(&row, "w_cm")).abs() < 0.006, "grade {}: {w}", row["grade_mpa"]);
    }
}

#[test]
fn c_mix_spreads_give_a_yield_stress_of_tens_of_pascals() {
    use scc::mix::slump::yield_stress_from_spread;
    for row in rows("lbox_c_mixes.csv") {
        let e = yield_stress_from_spread(
            num(&row, "slump_spread_mm") / 1000.0,
            num(&row, "density_kg_m3"),
            0.0,
            0.020,
        )
        .unwrap();
        assert!((16.0..34.0).contains(&e.tau_y), "{}: {}", row["mix"], e.tau_y);
        assert!(!e.warnings.is_empty(), "20 mm aggregate in a ~16 mm layer must warn");
    }
}
