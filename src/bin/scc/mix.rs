//! `scc mix ...`: mix design (thesis Ch. 4, App. A) and the slump-flow yield stress.

use std::collections::HashMap;
use std::path::PathBuf;

use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;

use scc::mix::chart::{ChartConfig, LINE_NAMES, chart_csv, design_chart, max_water_to_powder};
use scc::mix::chart_svg::chart_svg;
use scc::mix::design::{Design, DesignRequest, SolidPhases, design};
use scc::mix::slump::yield_stress_from_spread;
use scc::mix::{Densities, Mix, StrengthLaw, mix_properties, paste_viscosity};

use crate::output::{CliResult, parse_quantity, print_json};

const STRESS_UNITS: &[(&str, f64)] = &[("Pa", 1.0), ("kPa", 1e3), ("MPa", 1e6)];
const VISCOSITY_UNITS: &[(&str, f64)] = &[("Pa.s", 1.0), ("Pas", 1.0), ("Pa s", 1.0)];
const FRACTION_UNITS: &[(&str, f64)] = &[("%", 0.01)];
const LENGTH_UNITS: &[(&str, f64)] = &[("m", 1.0), ("cm", 1e-2), ("mm", 1e-3)];
const VOLUME_UNITS: &[(&str, f64)] = &[("m3", 1.0), ("m^3", 1.0), ("l", 1e-3), ("L", 1e-3)];
const DENSITY_UNITS: &[(&str, f64)] = &[("kg/m3", 1.0), ("kg/m^3", 1.0)];

/// The §4.4.1 and §4.5.1 worked examples, compiled in to print the thesis beside a matching run.
const EXAMPLES_CSV: &str =
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/data/mix_design_examples.csv"));

fn stress(s: &str) -> Result<f64, String> {
    parse_quantity(s, STRESS_UNITS)
}
/// A grade: a bare number is MPa (`--grade 70`), a suffixed one is converted (`70MPa`).
fn grade(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(mpa) => Ok(mpa * 1e6),
        Err(_) => parse_quantity(s, STRESS_UNITS),
    }
}
fn viscosity(s: &str) -> Result<f64, String> {
    parse_quantity(s, VISCOSITY_UNITS)
}
fn fraction(s: &str) -> Result<f64, String> {
    parse_quantity(s, FRACTION_UNITS)
}
fn length(s: &str) -> Result<f64, String> {
    parse_quantity(s, LENGTH_UNITS)
}
fn volume(s: &str) -> Result<f64, String> {
    parse_quantity(s, VOLUME_UNITS)
}
fn density(s: &str) -> Result<f64, String> {
    parse_quantity(s, DENSITY_UNITS)
}
fn triple(s: &str) -> Result<[f64; 3], String> {
    let v = numbers(s, 3)?;
    Ok([v[0], v[1], v[2]])
}
fn quadruple(s: &str) -> Result<[f64; 4], String> {
    let v = numbers(s, 4)?;
    Ok([v[0], v[1], v[2], v[3]])
}
fn numbers(s: &str, n: usize) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|_| format!("'{x}' is not a number")))
        .collect::<Result<_, _>>()?;
    if v.len() != n {
        return Err(format!("expected {n} comma-separated numbers, got {}", v.len()));
    }
    Ok(v)
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Law {
    /// Eq. 4.1 as fitted.
    Abrams,
    /// Eq. 4.1 with the low-strength correction of §4.2 (-14 % at 30 MPa, -8 % at 40 MPa).
    Corrected,
}

impl From<Law> for StrengthLaw {
    fn from(l: Law) -> Self {
        match l {
            Law::Abrams => StrengthLaw::Abrams,
            Law::Corrected => StrengthLaw::LowStrengthCorrected,
        }
    }
}

#[derive(Subcommand)]
pub enum MixCommand {
    /// Cube strength from w/cm, or the w/cm for a strength (Eq. 4.1).
    Strength {
        /// Water to cementitious mass ratio.
        #[arg(long, conflicts_with = "strength", required_unless_present = "strength")]
        wcm: Option<f64>,
        /// Target 28-day cube strength, e.g. 70MPa (bare numbers are Pa).
        #[arg(long, value_parser = stress)]
        strength: Option<f64>,
        /// Form of the strength law.
        #[arg(long, value_enum, default_value = "abrams")]
        law: Law,
    },
    /// Paste (+ air) plastic viscosity from w/cm (Table 4.2).
    Paste {
        /// Water to cementitious mass ratio, 0.35-0.63.
        #[arg(long)]
        wcm: f64,
    },
    /// Volumes, fractions, Eq. 4.7 viscosity, p/s, w/p of a mix (flags or a CSV row).
    #[command(allow_negative_numbers = true)]
    Properties(PropertiesArgs),
    /// Design a mix to a target strength and plastic viscosity (§4.4 steps 1-8).
    #[command(allow_negative_numbers = true)]
    Design(DesignArgs),
    /// Design chart of a grade (Figs. 4.3-4.9): CSV of all accepted mixes and an SVG.
    Chart {
        /// Target cube strength, 30-80 (MPa; a unit suffix is also accepted).
        #[arg(long, value_parser = grade)]
        grade: f64,
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Lower bound of the w/p (by volume) filter (Appendix A: 0.85).
        #[arg(long)]
        min_water_powder: Option<f64>,
        /// Step of the target viscosity, Pa s (Appendix A: 0.05).
        #[arg(long, value_parser = viscosity)]
        step: Option<f64>,
    },
    /// Yield stress from the slump-flow spread (Roussel & Coussot 2005).
    #[command(allow_negative_numbers = true)]
    Slump {
        /// Final spread diameter, e.g. 655mm (bare numbers are m).
        #[arg(long, value_parser = length)]
        spread: f64,
        /// Density of the concrete, kg/m^3.
        #[arg(long, value_parser = density)]
        density: f64,
        /// Cone volume, e.g. 5.5l (default: Abrams cone).
        #[arg(long, value_parser = volume)]
        cone_volume: Option<f64>,
        /// Largest aggregate size for the continuum check (thesis §5.2: 20 mm).
        #[arg(long, value_parser = length, default_value = "20mm")]
        max_aggregate: f64,
    },
}

#[derive(Args)]
pub struct PropertiesArgs {
    /// Read the mix from this CSV (columns as lbox_c_mixes.csv or the SccMix field names).
    #[arg(long, requires = "row")]
    csv: Option<PathBuf>,
    /// Row of the CSV: the value of its first column (e.g. 60C) or a 1-based row number.
    #[arg(long)]
    row: Option<String>,
    #[arg(long, default_value_t = 0.0)]
    cement: f64,
    #[arg(long, default_value_t = 0.0)]
    ggbs: f64,
    #[arg(long, default_value_t = 0.0)]
    water: f64,
    /// Superplasticizer, kg/m^3.
    #[arg(long, default_value_t = 0.0)]
    sp: f64,
    /// Limestone powder < 125 um, kg/m^3.
    #[arg(long, default_value_t = 0.0)]
    lp: f64,
    /// Coarser limestone fraction 125 um - 2 mm, kg/m^3.
    #[arg(long, default_value_t = 0.0)]
    fine_limestone: f64,
    #[arg(long, default_value_t = 0.0)]
    sand: f64,
    /// Coarse aggregate, kg/m^3.
    #[arg(long, default_value_t = 0.0)]
    ca: f64,
    /// Paste (+ air) viscosity, Pa s (default: Table 4.2 at the mix's w/cm).
    #[arg(long, value_parser = viscosity)]
    paste_viscosity: Option<f64>,
    /// Entrapped air, m^3 per m^3 or %.
    #[arg(long, value_parser = fraction, default_value = "0.02")]
    air: f64,
}

#[derive(Args)]
pub struct DesignArgs {
    /// Target 28-day cube strength, e.g. 70MPa.
    #[arg(long, value_parser = stress)]
    strength: f64,
    /// Target mix plastic viscosity, Pa s.
    #[arg(long, value_parser = viscosity)]
    viscosity: f64,
    /// Water before scaling, kg/m^3 (step 3).
    #[arg(long, default_value_t = 180.0)]
    water: f64,
    /// SP dosage of cm, e.g. 0.65% (step 4).
    #[arg(long, value_parser = fraction, default_value = "0.65%")]
    sp: f64,
    /// ggbs share of cm, e.g. 25%.
    #[arg(long, value_parser = fraction, default_value = "25%")]
    ggbs: f64,
    /// Entrapped air, m^3 per m^3 or %.
    #[arg(long, value_parser = fraction, default_value = "0.02")]
    air: f64,
    /// w/cm (default: Table 4.2 at its grades, else Eq. 4.1 rounded to 0.01).
    #[arg(long)]
    wcm: Option<f64>,
    /// Paste (+ air) viscosity, Pa s (default: Table 4.2).
    #[arg(long, value_parser = viscosity)]
    paste_viscosity: Option<f64>,
    /// Form of the strength law between the Table 4.2 grades.
    #[arg(long, value_enum, default_value = "corrected")]
    law: Law,
    /// Step 6 by a split t1,t2,t3 (product 1), e.g. 1.25,0.64,1.25; no retry.
    #[arg(long, value_parser = triple, conflicts_with_all = ["amounts", "from_chart"])]
    split: Option<[f64; 3]>,
    /// Step 6 by chart-read masses cm,LP,FA,CA in kg/m^3 (§4.5.1); water = w/cm * cm.
    #[arg(long, value_parser = quadruple, conflicts_with = "from_chart")]
    amounts: Option<[f64; 4]>,
    /// Step 6 from the best-fit lines of this library's design chart for the grade.
    #[arg(long)]
    from_chart: bool,
}

#[derive(Serialize)]
struct StrengthReport {
    w_cm: f64,
    f_cu: f64,
}

pub fn run(cmd: MixCommand, json: bool) -> CliResult {
    match cmd {
        MixCommand::Strength { wcm, strength, law } => {
            let law = StrengthLaw::from(law);
            let report = match (wcm, strength) {
                (Some(w_cm), _) => StrengthReport {
                    w_cm,
                    f_cu: scc::mix::strength::strength_from_wcm_with(w_cm, law)?,
                },
                (None, Some(f_cu)) => {
                    StrengthReport { w_cm: scc::mix::wcm_for_strength_with(f_cu, law)?, f_cu }
                }
                (None, None) => unreachable!("clap requires one of --wcm, --strength"),
            };
            if json {
                print_json(&report)
            } else {
                println!("w/cm  {:>8.4}", report.w_cm);
                println!(
                    "f_cu  {:>8.2} MPa  (Eq. 4.1{})",
                    report.f_cu / 1e6,
                    match law {
                        StrengthLaw::Abrams => "",
                        StrengthLaw::LowStrengthCorrected => ", low-strength correction of §4.2",
                    }
                );
                Ok(())
            }
        }
        MixCommand::Paste { wcm } => {
            let eta = paste_viscosity(wcm)?;
            let without = scc::mix::paste::paste_viscosity_without_air(wcm)?;
            if json {
                print_json(
                    &serde_json::json!({"w_cm": wcm, "eta_paste": eta, "eta_paste_without_air": without}),
                )
            } else {
                println!("w/cm                {wcm:>8.3}");
                println!("paste + air         {eta:>8.4} Pa s  (Table 4.2, linear between rows)");
                println!("paste without air   {without:>8.4} Pa s");
                Ok(())
            }
        }
        MixCommand::Properties(args) => properties(args, json),
        MixCommand::Design(args) => run_design(args, json),
        MixCommand::Chart { grade, out, min_water_powder, step } => {
            chart(grade, out, min_water_powder, step, json)
        }
        MixCommand::Slump { spread, density, cone_volume, max_aggregate } => {
            let e = yield_stress_from_spread(
                spread,
                density,
                cone_volume.unwrap_or(0.0),
                max_aggregate,
            )?;
            for w in &e.warnings {
                eprintln!("warning: {w}");
            }
            if json {
                print_json(&e)
            } else {
                println!("spread              {:>8.0} mm", spread * 1e3);
                println!("density             {density:>8.0} kg/m^3");
                println!(
                    "yield stress tau_y  {:>8.1} Pa   (Roussel & Coussot 2005, spread regime)",
                    e.tau_y
                );
                println!(
                    "mean layer          {:>8.1} mm   (h/R = {:.3})",
                    e.mean_thickness * 1e3,
                    e.aspect_ratio
                );
                println!("centre thickness    {:>8.1} mm", e.centre_thickness * 1e3);
                Ok(())
            }
        }
    }
}

fn csv_mix(path: &PathBuf, row: &str) -> Result<(Mix, HashMap<String, String>), String> {
    let mut reader =
        csv::Reader::from_path(path).map_err(|e| format!("--csv {}: {e}", path.display()))?;
    let headers = reader.headers().map_err(|e| format!("--csv: {e}"))?.clone();
    let records: Vec<csv::StringRecord> =
        reader.records().collect::<Result<_, _>>().map_err(|e| format!("--csv: {e}"))?;
    let record = records
        .iter()
        .find(|r| r.get(0) == Some(row))
        .or_else(|| {
            row.parse::<usize>().ok().and_then(|i| i.checked_sub(1)).and_then(|i| records.get(i))
        })
        .ok_or_else(|| format!("--row {row}: no such row in {}", path.display()))?;
    let fields: HashMap<String, String> =
        headers.iter().zip(record.iter()).map(|(h, v)| (h.to_string(), v.to_string())).collect();
    let get = |names: &[&str]| -> Result<f64, String> {
        match names.iter().find_map(|n| fields.get(*n)) {
            None => Ok(0.0),
            Some(v) if v.trim().is_empty() => Ok(0.0),
            Some(v) => v
                .trim()
                .parse()
                .map_err(|_| format!("--csv column {}: '{v}' is not a number", names[0])),
        }
    };
    let mix = Mix {
        cement: get(&["cement"])?,
        ggbs: get(&["ggbs"])?,
        water: get(&["water"])?,
        superplasticizer: get(&["sp", "superplasticizer"])?,
        limestone_powder: get(&["lp", "limestone_powder"])?,
        fine_limestone: get(&["fa_lp_coarse", "fine_limestone"])?,
        sand: get(&["fa_sand", "sand"])?,
        coarse_aggregate: get(&["ca", "coarse_aggregate"])?,
    };
    Ok((mix, fields))
}

fn properties(args: PropertiesArgs, json: bool) -> CliResult {
    let (mix, fields) = match (&args.csv, &args.row) {
        (Some(path), Some(row)) => csv_mix(path, row)?,
        _ => (
            Mix {
                cement: args.cement,
                ggbs: args.ggbs,
                water: args.water,
                superplasticizer: args.sp,
                limestone_powder: args.lp,
                fine_limestone: args.fine_limestone,
                sand: args.sand,
                coarse_aggregate: args.ca,
            },
            HashMap::new(),
        ),
    };
    mix.validate()?;
    let eta_paste = match args.paste_viscosity {
        Some(eta) => eta,
        None => paste_viscosity(mix.water / mix.cementitious())?,
    };
    let rho = Densities::default();
    let p = mix_properties(&mix, &rho, eta_paste, args.air)?;
    if json {
        return print_json(
            &serde_json::json!({"mix": mix, "paste_viscosity": eta_paste, "air_volume": args.air, "properties": p}),
        );
    }
    let thesis = |key: &str| fields.get(key).map(|v| format!("   thesis {v}")).unwrap_or_default();
    println!("mix{}", fields.get("mix").map(|m| format!(" {m}")).unwrap_or_default());
    for (name, mass) in mix.named() {
        println!("  {name:<18} {mass:>8.1} kg/m^3");
    }
    println!("paste viscosity      {eta_paste:>8.3} Pa s  (paste + air)");
    println!("volume               {:>8.4} m^3 (air {:.3})", p.volume, args.air);
    println!(
        "phi filler/fine/coarse {:.4} / {:.4} / {:.4}  (Eq. 4.3)",
        p.phi_filler, p.phi_fine, p.phi_coarse
    );
    println!(
        "plastic viscosity    {:>8.2} Pa s  (Eq. 4.7){}",
        p.plastic_viscosity,
        thesis("plastic_viscosity_pa_s")
    );
    println!(
        "paste fraction       {:>8.3}       (binder + water + SP + air + LP)",
        p.paste_volume / p.volume
    );
    println!(
        "solids fraction      {:>8.3}       (fine + coarse aggregate)",
        p.solids_volume / p.volume
    );
    println!("p/s by volume        {:>8.3}{}", p.paste_to_solids, thesis("p_s"));
    println!("w/p by volume        {:>8.3}", p.water_to_powder);
    println!("w/cm by mass         {:>8.3}{}", p.w_cm, thesis("w_cm"));
    println!("density              {:>8.1} kg/m^3", p.density);
    Ok(())
}

fn request_of(args: &DesignArgs) -> DesignRequest {
    let mut r = DesignRequest::new(args.strength, args.viscosity);
    r.water = args.water;
    r.sp_fraction = args.sp;
    r.ggbs_fraction = args.ggbs;
    r.air_volume = args.air;
    r.w_cm = args.wcm;
    r.paste_viscosity = args.paste_viscosity;
    r.strength_law = args.law.into();
    r
}

/// The thesis row matching a request and its outcome, if any.
fn thesis_row(request: &DesignRequest, d: &Design) -> Option<HashMap<String, String>> {
    let mut reader = csv::Reader::from_reader(EXAMPLES_CSV.as_bytes());
    let headers = reader.headers().ok()?.clone();
    let close = |a: f64, b: &str| {
        b.trim().parse::<f64>().is_ok_and(|b| (a - b).abs() <= 1e-6 * b.abs().max(1.0))
    };
    reader.records().filter_map(Result::ok).find_map(|r| {
        let f: HashMap<String, String> =
            headers.iter().zip(r.iter()).map(|(h, v)| (h.to_string(), v.to_string())).collect();
        let same_targets = close(request.target_strength / 1e6, &f["target_fcu_mpa"])
            && close(request.target_viscosity, &f["target_eta_pa_s"])
            && close(100.0 * request.sp_fraction, &f["sp_pct_cm"])
            && close(d.w_cm, &f["w_cm"]);
        let same_solids = match (d.split, request.solids) {
            (Some(t), _) => {
                close(request.water, &f["water_in"])
                    && close(t[0], &f["t1"])
                    && close(t[1], &f["t2"])
                    && close(t[2], &f["t3"])
            }
            (None, SolidPhases::Amounts { cementitious, limestone_powder, fine, coarse }) => {
                close(cementitious, &f["cm_in"])
                    && close(limestone_powder, &f["lp_in"])
                    && close(fine, &f["fa_in"])
                    && close(coarse, &f["ca_in"])
            }
            _ => false,
        };
        (same_targets && same_solids).then_some(f)
    })
}

/// Splits of the thesis examples with the same targets as `request`, other than the even one.
fn thesis_splits(request: &DesignRequest, first: &Design) -> Vec<[f64; 3]> {
    let mut reader = csv::Reader::from_reader(EXAMPLES_CSV.as_bytes());
    let Ok(headers) = reader.headers().cloned() else { return Vec::new() };
    let col = |name: &str| headers.iter().position(|h| h == name);
    let (Some(fcu), Some(eta), Some(water), Some(w_cm), Some(t1), Some(t2), Some(t3)) = (
        col("target_fcu_mpa"),
        col("target_eta_pa_s"),
        col("water_in"),
        col("w_cm"),
        col("t1"),
        col("t2"),
        col("t3"),
    ) else {
        return Vec::new();
    };
    let num = |r: &csv::StringRecord, i: usize| r.get(i).and_then(|v| v.trim().parse::<f64>().ok());
    reader
        .records()
        .filter_map(Result::ok)
        .filter(|r| {
            num(r, fcu) == Some(request.target_strength / 1e6)
                && num(r, eta) == Some(request.target_viscosity)
                && num(r, water) == Some(request.water)
                && num(r, w_cm).is_some_and(|w| (w - first.w_cm).abs() < 1e-9)
        })
        .filter_map(|r| Some([num(&r, t1)?, num(&r, t2)?, num(&r, t3)?]))
        .filter(|t| *t != [1.0, 1.0, 1.0])
        .collect()
}

fn run_design(args: DesignArgs, json: bool) -> CliResult {
    let mut request = request_of(&args);
    let mut attempts = Vec::new();
    match (args.split, args.amounts, args.from_chart) {
        (Some(split), _, _) => {
            request.solids = SolidPhases::Split(split);
            attempts.push((request, design(&request)?));
        }
        (None, Some([cementitious, limestone_powder, fine, coarse]), _) => {
            request.solids = SolidPhases::Amounts { cementitious, limestone_powder, fine, coarse };
            attempts.push((request, design(&request)?));
        }
        (None, None, true) => {
            request.solids = SolidPhases::Chart;
            attempts.push((request, design(&request)?));
        }
        (None, None, false) => {
            // §4.4.1: the even split first; step 8's retry when it is rejected.
            request.solids = SolidPhases::Split([1.0, 1.0, 1.0]);
            let first = design(&request)?;
            let retry = !(first.accepted && first.efnarc_violations == 0);
            attempts.push((request, first));
            if retry {
                let mut auto = request;
                auto.solids = SolidPhases::Auto;
                attempts.push((auto, design(&auto)?));
            }
        }
    }
    if json {
        let list: Vec<_> =
            attempts.iter().map(|(r, d)| serde_json::json!({"request": r, "design": d})).collect();
        return print_json(&serde_json::json!({"attempts": list}));
    }
    let (_, first) = &attempts[0];
    println!(
        "Mix design C{:.0}, target plastic viscosity {:.2} Pa s (thesis §4.4)",
        args.strength / 1e6,
        args.viscosity
    );
    let water = if args.amounts.is_some() || args.from_chart {
        "water = w/cm cm".to_string()
    } else {
        format!("water {:.1} kg", request.water)
    };
    println!(
        "  w/cm {:.2}, paste + air {:.3} Pa s, {water}, SP {:.2} % of cm, ggbs {:.0} % of cm, air {:.1} %",
        first.w_cm,
        first.paste_viscosity,
        100.0 * request.sp_fraction,
        100.0 * request.ggbs_fraction,
        100.0 * request.air_volume
    );
    for (i, (r, d)) in attempts.iter().enumerate() {
        println!();
        let how = match (d.split, r.solids) {
            (Some(t), SolidPhases::Auto) => format!(
                "split t = {:.3} {:.3} {:.3} (step 8 retry: nearest to even that passes)",
                t[0], t[1], t[2]
            ),
            (Some(t), _) => format!("split t = {} {} {}", t[0], t[1], t[2]),
            (None, SolidPhases::Chart) => {
                "masses from the best-fit lines of the design chart".to_string()
            }
            (None, _) => "masses from the design chart (§4.5.1)".to_string(),
        };
        println!("Attempt {}: {how}", i + 1);
        print_design(r, d, thesis_row(r, d).as_ref());
    }
    let (_, last) = attempts.last().expect("one attempt");
    let verdict_of = attempts.len();
    if args.split.is_none() && args.amounts.is_none() && !args.from_chart {
        for split in thesis_splits(&request, first) {
            let mut r = request;
            r.solids = SolidPhases::Split(split);
            if let Ok(d) = design(&r) {
                println!();
                println!(
                    "For comparison, the split the thesis chose for these targets: t = {} {} {}",
                    split[0], split[1], split[2]
                );
                print_design(&r, &d, thesis_row(&r, &d).as_ref());
            }
        }
    }
    println!();
    println!(
        "Verdict (attempt {verdict_of}): {}",
        if last.accepted {
            "ACCEPTED (viscosity within ±5 %, EFNARC limits met)".to_string()
        } else if last.viscosity_accepted {
            "viscosity within ±5 % but EFNARC limits violated: choose other proportions".to_string()
        } else {
            format!(
                "REJECTED: viscosity off by {:+.2} % (> ±5 %)",
                100.0 * last.viscosity_deviation
            )
        }
    );
    Ok(())
}

fn print_design(request: &DesignRequest, d: &Design, thesis: Option<&HashMap<String, String>>) {
    let t = |key: &str| {
        thesis.and_then(|f| f.get(key)).map(|v| v.trim().to_string()).unwrap_or_default()
    };
    let header =
        if thesis.is_some() { format!("thesis {} (after)", t("example")) } else { String::new() };
    println!("  {:<22} {:>12} {:>12}   {}", "kg/m^3", "before", "scaled", header);
    let b = &d.before_scaling;
    let m = &d.mix;
    let rows: [(&str, f64, f64, String); 7] = [
        ("cement", b.cement, m.cement, String::new()),
        ("ggbs", b.ggbs, m.ggbs, String::new()),
        ("cm = cement + ggbs", b.cementitious(), m.cementitious(), t("cm_out")),
        ("water", b.water, m.water, t("water_out")),
        ("superplasticizer", b.superplasticizer, m.superplasticizer, t("sp_out")),
        ("limestone powder", b.limestone_powder, m.limestone_powder, t("lp_out")),
        ("fine aggregate", b.sand, m.sand, t("fa_out")),
    ];
    for (name, before, after, thesis) in rows {
        println!("  {name:<22} {before:>12.2} {after:>12.2}   {thesis}");
    }
    println!(
        "  {:<22} {:>12.2} {:>12.2}   {}",
        "coarse aggregate",
        b.coarse_aggregate,
        m.coarse_aggregate,
        t("ca_out")
    );
    let thesis_volume = t("volume_before_m3");
    println!(
        "  {:<22} {:>12.4} {:>12.4}   {}",
        "volume, m^3",
        d.volume_before_scaling,
        d.properties.volume,
        if thesis_volume.is_empty() { String::new() } else { format!("(before: {thesis_volume})") }
    );
    let p = &d.properties;
    println!(
        "  phi filler/fine/coarse {:.4} / {:.4} / {:.4}   p/s {:.3}   density {:.0} kg/m^3",
        p.phi_filler, p.phi_fine, p.phi_coarse, p.paste_to_solids, p.density
    );
    println!(
        "  plastic viscosity      {:>8.2} Pa s  (Eq. 4.7)   {}",
        p.plastic_viscosity,
        if thesis.is_some() { format!("thesis {}", t("eta_mix_out")) } else { String::new() }
    );
    println!(
        "  deviation from target  {:>+8.2} %  -> {} (±5 %)   {}",
        100.0 * d.viscosity_deviation,
        if d.viscosity_accepted { "accepted" } else { "REJECTED" },
        if thesis.is_some() { format!("thesis {} %", t("diff_pct")) } else { String::new() }
    );
    println!("  EFNARC 2005 (Table 4.1):");
    for v in &d.efnarc {
        println!(
            "    {:<36} {:>9.2} {:<7} [{} - {}]  {}",
            v.limit.name,
            v.value,
            v.limit.unit,
            v.limit.low,
            v.limit.high,
            if v.inside { "ok" } else { "OUTSIDE" }
        );
    }
    let _ = request;
}

#[derive(Serialize)]
struct ChartSummary {
    grade: f64,
    water_to_powder_min: f64,
    water_to_powder_relaxed: bool,
    w_cm: f64,
    paste_viscosity: f64,
    points: usize,
    viscosity_range: Option<(f64, f64)>,
    fits: Option<[scc::mix::chart::PowerFit; 4]>,
    csv: PathBuf,
    svg: PathBuf,
}

fn chart(
    grade: f64,
    out: PathBuf,
    min_wp: Option<f64>,
    step: Option<f64>,
    json: bool,
) -> CliResult {
    let mut config = ChartConfig::for_grade(grade)?;
    if let Some(wp) = min_wp {
        config.water_to_powder_min = wp;
        config.water_to_powder_relaxed = false;
    }
    if let Some(s) = step {
        config.viscosity_step = s;
    }
    let c = design_chart(&config)?;
    if c.points.is_empty() {
        return Err(format!(
            "no mix of the {:.0} MPa chart meets the Appendix A filters: with w/cm {:.2} and at \
             least 10 % filler the water/powder by volume is at most {:.2}, below the lower bound \
             {:.2}; pass e.g. --min-water-powder {:.2}",
            grade / 1e6,
            config.w_cm,
            max_water_to_powder(&config),
            config.water_to_powder_min,
            (max_water_to_powder(&config) - 0.05).max(0.0)
        )
        .into());
    }
    std::fs::create_dir_all(&out).map_err(|e| format!("--out {}: {e}", out.display()))?;
    let stem = format!("chart_C{:.0}", grade / 1e6);
    let csv_path = out.join(format!("{stem}.csv"));
    let svg_path = out.join(format!("{stem}.svg"));
    std::fs::write(&csv_path, chart_csv(&c)).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    std::fs::write(&svg_path, chart_svg(&c)?)
        .map_err(|e| format!("{}: {e}", svg_path.display()))?;
    let summary = ChartSummary {
        grade,
        water_to_powder_min: config.water_to_powder_min,
        water_to_powder_relaxed: config.water_to_powder_relaxed,
        w_cm: config.w_cm,
        paste_viscosity: config.paste_viscosity,
        points: c.points.len(),
        viscosity_range: c.viscosity_range,
        fits: c.fits,
        csv: csv_path,
        svg: svg_path,
    };
    if json {
        return print_json(&summary);
    }
    println!(
        "Design chart C{:.0}: w/cm {:.2}, paste {:.3} Pa s, {} accepted mixes",
        grade / 1e6,
        config.w_cm,
        config.paste_viscosity,
        summary.points
    );
    if config.water_to_powder_relaxed {
        println!(
            "  note: the w/p filter 0.85 of Appendix A admits no mix at w/cm {:.2} (at most {:.2} \
             with 10 % filler); lowered to {:.2} (--min-water-powder sets it)",
            config.w_cm,
            max_water_to_powder(&config),
            config.water_to_powder_min
        );
    }
    if let Some((lo, hi)) = summary.viscosity_range {
        println!("  plastic viscosity {lo:.2} - {hi:.2} Pa s");
    }
    if let Some(fits) = summary.fits {
        println!("  best-fit lines, mass/eta = a eta^b (kg/m^3 per Pa s):");
        for (name, f) in LINE_NAMES.iter().zip(fits) {
            println!("    {name:<12} a = {:>8.1}  b = {:>7.4}  R^2 = {:.4}", f.a, f.b, f.r_squared);
        }
    }
    println!("  wrote {} and {}", summary.csv.display(), summary.svg.display());
    Ok(())
}
