//! Validation of the L-box simulation against the laboratory (thesis Table 5.4) and against
//! the thesis's own SPH (Table 7.4), for the six C mixes and either source of the yield
//! stress; and the aggregate distribution of §7.5.3 against Tables 7.2, 7.5 and 7.6.
//!
//! The computation lives here so that tests and the CLI (`scc lbox validate`, `scc lbox
//! aggregates`) share it; the CLI only formats.

use std::time::Instant;

use serde::Serialize;

use crate::lbox::aggregates::thesis_classes;
use crate::lbox::config::{LboxConfig, LboxObservation};
use crate::lbox::mixes::{CMix, YieldSource};
use crate::lbox::simulation::Lbox;
use crate::{Error, Result};

/// The section counts of Tables 7.2 and 7.5 as shipped with the project.
const AGGREGATE_COUNTS_CSV: &str =
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/data/aggregate_counts.csv"));

/// `base` with the rheology of `mix` (yield stress from `source`).
pub fn mix_config(mix: &CMix, source: YieldSource, base: &LboxConfig) -> Result<LboxConfig> {
    Ok(LboxConfig {
        yield_stress: mix.yield_stress(source)?,
        plastic_viscosity: mix.plastic_viscosity(source)?,
        density: mix.density,
        ..base.clone()
    })
}

/// Relative error `(simulated - reference) / reference`; None when the front never arrived.
pub fn relative_error(simulated: f64, reference: f64) -> Option<f64> {
    (simulated >= 0.0 && reference > 0.0).then(|| simulated / reference - 1.0)
}

/// One simulated mix next to the laboratory and the thesis.
#[derive(Debug, Clone, Serialize)]
pub struct MixRun {
    /// Mix name.
    pub mix: String,
    /// Where the yield stress came from.
    pub source: YieldSource,
    /// Yield stress used, Pa.
    pub yield_stress: f64,
    /// Plastic viscosity used, Pa s.
    pub plastic_viscosity: f64,
    /// Final measurements of the run.
    pub simulated: LboxObservationSummary,
    /// Measured t200, t400 (s), H2/H1 (Table 5.4).
    pub measured: [f64; 3],
    /// The thesis's simulated t200, t400 (s) (Table 7.4).
    pub thesis: [f64; 2],
    /// Relative errors of t200 and t400 against the measurement (None: not reached).
    pub error_t200: Option<f64>,
    /// See `error_t200`.
    pub error_t400: Option<f64>,
    /// Simulated minus measured H2/H1.
    pub error_h2_h1: f64,
    /// Wall-clock time of the run, s.
    pub wall_time: f64,
    /// Fluid particles simulated.
    pub particles: usize,
    /// Particle spacing simulated, m.
    pub spacing: f64,
    /// Whether the half-width domain was used.
    pub half_width: bool,
}

/// The measurements of a run that the validation compares.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct LboxObservationSummary {
    /// Simulated time at the end, s.
    pub time: f64,
    /// t200, s (-1: never reached).
    pub t200: f64,
    /// t400, s (-1: never reached).
    pub t400: f64,
    /// H1, m.
    pub h1: f64,
    /// H2, m.
    pub h2: f64,
    /// H2/H1.
    pub h2_h1: f64,
    /// Whether the flow had come to rest.
    pub stopped: bool,
    /// Relative volume change at the end.
    pub volume_error: f64,
}

impl From<&LboxObservation> for LboxObservationSummary {
    fn from(o: &LboxObservation) -> Self {
        LboxObservationSummary {
            time: o.time,
            t200: o.t200,
            t400: o.t400,
            h1: o.h1,
            h2: o.h2,
            h2_h1: o.h2_h1,
            stopped: o.stopped,
            volume_error: o.volume_error,
        }
    }
}

/// Compares a finished run with the data of its mix.
pub fn compare(mix: &CMix, source: YieldSource, lbox: &Lbox, wall_time: f64) -> MixRun {
    let o = lbox.observe();
    MixRun {
        mix: mix.name.clone(),
        source,
        yield_stress: lbox.config().yield_stress,
        plastic_viscosity: lbox.config().plastic_viscosity,
        simulated: o.into(),
        measured: [mix.t200_measured, mix.t400_measured, mix.h2_h1_measured],
        thesis: [mix.t200_thesis_sph, mix.t400_thesis_sph],
        error_t200: relative_error(o.t200, mix.t200_measured),
        error_t400: relative_error(o.t400, mix.t400_measured),
        error_h2_h1: o.h2_h1 - mix.h2_h1_measured,
        wall_time,
        particles: lbox.fluid_count(),
        spacing: lbox.spacing(),
        half_width: lbox.is_half_width(),
    }
}

/// Runs `mix` with the yield stress from `source` on the apparatus and resolution of `base`.
pub fn run_mix(
    mix: &CMix,
    source: YieldSource,
    base: &LboxConfig,
    progress: impl FnMut(&LboxObservation),
) -> Result<MixRun> {
    let start = Instant::now();
    let mut lbox = Lbox::new(mix_config(mix, source, base)?)?;
    lbox.run(progress)?;
    Ok(compare(mix, source, &lbox, start.elapsed().as_secs_f64()))
}

/// Averages and worst cases of a set of runs of one yield-stress source.
#[derive(Debug, Clone, Serialize)]
pub struct ValidationSummary {
    /// The source.
    pub source: YieldSource,
    /// Mean |relative error| of t200 over the mixes where it was reached.
    pub mean_abs_error_t200: f64,
    /// Mean |relative error| of t400 over the mixes where it was reached.
    pub mean_abs_error_t400: f64,
    /// Largest |relative error| of t200 or t400, and its mix.
    pub worst_time_error: f64,
    /// The mix of `worst_time_error`.
    pub worst_time_mix: String,
    /// Largest |H2/H1 simulated - measured|.
    pub worst_h2_h1_error: f64,
    /// Mixes whose front never reached 400 mm.
    pub not_reached: Vec<String>,
    /// Mixes not at rest at the end time: their H1, H2 are not yet the test's values.
    pub not_at_rest: Vec<String>,
}

/// Summarises the runs of `source` in `runs` (None when there is none).
pub fn summarise(runs: &[MixRun], source: YieldSource) -> Option<ValidationSummary> {
    let mine: Vec<&MixRun> = runs.iter().filter(|r| r.source == source).collect();
    if mine.is_empty() {
        return None;
    }
    let mean = |f: fn(&MixRun) -> Option<f64>| {
        let v: Vec<f64> = mine.iter().filter_map(|r| f(r)).map(f64::abs).collect();
        if v.is_empty() { f64::NAN } else { v.iter().sum::<f64>() / v.len() as f64 }
    };
    let (mut worst, mut worst_mix) = (0.0_f64, String::new());
    for r in &mine {
        for e in [r.error_t200, r.error_t400].into_iter().flatten() {
            if e.abs() > worst {
                worst = e.abs();
                worst_mix = r.mix.clone();
            }
        }
    }
    Some(ValidationSummary {
        source,
        mean_abs_error_t200: mean(|r| r.error_t200),
        mean_abs_error_t400: mean(|r| r.error_t400),
        worst_time_error: worst,
        worst_time_mix: worst_mix,
        worst_h2_h1_error: mine.iter().map(|r| r.error_h2_h1.abs()).fold(0.0, f64::max),
        not_at_rest: mine.iter().filter(|r| !r.simulated.stopped).map(|r| r.mix.clone()).collect(),
        not_reached: mine
            .iter()
            .filter(|r| r.simulated.t400 < 0.0)
            .map(|r| r.mix.clone())
            .collect(),
    })
}

fn seconds(t: f64) -> String {
    if t >= 0.0 { format!("{t:.2}") } else { "—".into() }
}

fn percent(e: Option<f64>) -> String {
    e.map_or("—".into(), |e| format!("{:+.0} %", 100.0 * e))
}

/// The validation table as markdown, ready for docs/VALIDATION.md, with a summary line per
/// yield-stress source.
pub fn markdown_table(runs: &[MixRun]) -> String {
    let mut out = String::from(
        "| mix | tau_y source | tau_y (Pa) | t200 sim / meas / thesis (s) | err | \
         t400 sim / meas / thesis (s) | err | H2/H1 sim / meas | diff | spacing (mm) | particles | \
         wall (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in runs {
        out.push_str(&format!(
            "| {} | {} | {:.1} | {} / {:.2} / {:.2} | {} | {} / {:.2} / {:.2} | {} | {:.2} / {:.2} | \
             {:+.2} | {:.1}{} | {} | {:.0} |\n",
            r.mix,
            r.source.name(),
            r.yield_stress,
            seconds(r.simulated.t200),
            r.measured[0],
            r.thesis[0],
            percent(r.error_t200),
            seconds(r.simulated.t400),
            r.measured[1],
            r.thesis[1],
            percent(r.error_t400),
            r.simulated.h2_h1,
            r.measured[2],
            r.error_h2_h1,
            r.spacing * 1e3,
            if r.half_width { " (half width)" } else { "" },
            r.particles,
            r.wall_time,
        ));
    }
    for source in [YieldSource::Slump, YieldSource::Table] {
        if let Some(s) = summarise(runs, source) {
            out.push_str(&format!(
                "\n{}: mean |error| t200 {:.1} %, t400 {:.1} %; worst {:.1} % ({}); worst \
                 |H2/H1 error| {:.3}{}{}\n",
                source.name(),
                100.0 * s.mean_abs_error_t200,
                100.0 * s.mean_abs_error_t400,
                100.0 * s.worst_time_error,
                s.worst_time_mix,
                s.worst_h2_h1_error,
                if s.not_reached.is_empty() {
                    String::new()
                } else {
                    format!("; 400 mm never reached by {}", s.not_reached.join(", "))
                },
                if s.not_at_rest.is_empty() {
                    String::new()
                } else {
                    format!("; still moving at the end time: {}", s.not_at_rest.join(", "))
                }
            ));
        }
    }
    out
}

/// The runs as CSV, one row per run, SI units.
pub fn csv_table(runs: &[MixRun]) -> String {
    let mut out = String::from(
        "mix,source,yield_stress_pa,plastic_viscosity_pa_s,t200_s,t400_s,h1_m,h2_m,h2_h1,stopped,\
         end_time_s,volume_error,t200_exp_s,t400_exp_s,h2_h1_exp,t200_thesis_sph_s,\
         t400_thesis_sph_s,error_t200,error_t400,error_h2_h1,spacing_m,particles,half_width,\
         wall_time_s\n",
    );
    let opt = |e: Option<f64>| e.map_or(String::new(), |e| format!("{e:.5}"));
    for r in runs {
        let s = &r.simulated;
        out.push_str(&format!(
            "{},{},{:.4},{:.4},{:.5},{:.5},{:.6},{:.6},{:.5},{},{:.4},{:.3e},{},{},{},{},{},{},{},\
             {:.5},{:.6},{},{},{:.2}\n",
            r.mix,
            r.source.name(),
            r.yield_stress,
            r.plastic_viscosity,
            s.t200,
            s.t400,
            s.h1,
            s.h2,
            s.h2_h1,
            s.stopped,
            s.time,
            s.volume_error,
            r.measured[0],
            r.measured[1],
            r.measured[2],
            r.thesis[0],
            r.thesis[1],
            opt(r.error_t200),
            opt(r.error_t400),
            r.error_h2_h1,
            r.spacing,
            r.particles,
            r.half_width,
            r.wall_time,
        ));
    }
    out
}

/// Section counts of one mix from Tables 7.2 (experiment) and 7.5 (thesis SPH): the mean of
/// A-A and B-B per class (largest first), as `(experiment, thesis_sph)`.
pub fn table_section_counts(mix: &str) -> Result<([f64; 4], [f64; 4])> {
    let bad = |e: csv::Error| Error::InvalidArgument(format!("aggregate_counts.csv: {e}"));
    let mut reader = csv::Reader::from_reader(AGGREGATE_COUNTS_CSV.as_bytes());
    let headers = reader.headers().map_err(bad)?.clone();
    let classes = thesis_classes();
    let cols: Vec<usize> = classes
        .iter()
        .map(|c| {
            headers.iter().position(|h| h == c.name).ok_or_else(|| {
                Error::InvalidArgument(format!("aggregate_counts.csv has no column {}", c.name))
            })
        })
        .collect::<Result<_>>()?;
    let (mut experiment, mut thesis) = ([0.0; 4], [0.0; 4]);
    let (mut n_experiment, mut n_thesis) = (0, 0);
    for record in reader.records() {
        let record = record.map_err(bad)?;
        if !record[0].eq_ignore_ascii_case(mix) {
            continue;
        }
        let (sum, n) = match &record[2] {
            "experiment" => (&mut experiment, &mut n_experiment),
            "thesis_sph" => (&mut thesis, &mut n_thesis),
            _ => continue,
        };
        *n += 1;
        for (k, &c) in cols.iter().enumerate().take(4) {
            sum[k] += record[c].parse::<f64>().map_err(|_| {
                Error::InvalidArgument(format!("aggregate_counts.csv: bad count {}", &record[c]))
            })?;
        }
    }
    if n_experiment == 0 || n_thesis == 0 {
        return Err(Error::InvalidArgument(format!(
            "no section counts for mix {mix} (Tables 7.2 and 7.5 have 40C and 60C)"
        )));
    }
    Ok((experiment.map(|v| v / n_experiment as f64), thesis.map(|v| v / n_thesis as f64)))
}

/// One aggregate class after a run, beside Tables 7.2, 7.5 and 7.6.
#[derive(Debug, Clone, Serialize)]
pub struct AggregateClassReport {
    /// Class label (`g_ge_20`, ...).
    pub class: String,
    /// Representative diameter, m.
    pub diameter: f64,
    /// Stones of this class in the run.
    pub count: usize,
    /// Simulated mean count over sections A-A and B-B.
    pub section_simulated: f64,
    /// Measured mean (Table 7.2).
    pub section_measured: f64,
    /// The thesis's simulated mean (Table 7.5).
    pub section_thesis: f64,
    /// Ratios to the largest class (Table 7.6 style): simulated, measured, thesis.
    pub ratio_simulated: f64,
    /// See `ratio_simulated`.
    pub ratio_measured: f64,
    /// See `ratio_simulated`.
    pub ratio_thesis: f64,
    /// Stones downstream of the bars at the end.
    pub passed: u32,
    /// Mean height of the centres at placement, m.
    pub mean_height_before: f64,
    /// Mean height of the centres at the end, m.
    pub mean_height_after: f64,
}

/// The aggregate report of a finished run with aggregates on, against the tables of `mix`.
pub fn aggregate_report(lbox: &Lbox, mix: &str) -> Result<Vec<AggregateClassReport>> {
    if lbox.aggregates().is_empty() {
        return Err(Error::InvalidArgument("the run has no aggregates (aggregates off)".into()));
    }
    let (measured, thesis) = table_section_counts(mix)?;
    let o = lbox.observe();
    let classes = thesis_classes();
    let ratio = |v: &[f64; 4], k: usize| if v[0] > 0.0 { v[k] / v[0] } else { f64::NAN };
    Ok(classes
        .iter()
        .enumerate()
        .take(4)
        .map(|(k, c)| {
            let stones: Vec<_> = lbox.aggregates().iter().filter(|a| a.class == k).collect();
            let n = stones.len().max(1) as f64;
            AggregateClassReport {
                class: c.name.clone(),
                diameter: c.diameter,
                count: stones.len(),
                section_simulated: o.agg_section[k],
                section_measured: measured[k],
                section_thesis: thesis[k],
                ratio_simulated: ratio(&o.agg_section, k),
                ratio_measured: ratio(&measured, k),
                ratio_thesis: ratio(&thesis, k),
                passed: o.agg_passed[k],
                mean_height_before: stones.iter().map(|a| a.initial_height).sum::<f64>() / n,
                mean_height_after: stones.iter().map(|a| a.position[2]).sum::<f64>() / n,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lbox::mixes::c_mixes;

    #[test]
    fn section_counts_are_the_means_of_the_two_sections() {
        let (measured, thesis) = table_section_counts("40C").unwrap();
        let text: Vec<Vec<String>> = AGGREGATE_COUNTS_CSV
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(str::to_string).collect())
            .filter(|r: &Vec<String>| r[0] == "40C" && r[2] == "experiment")
            .collect();
        let a: f64 = text[0][3].parse().unwrap();
        let b: f64 = text[1][3].parse().unwrap();
        assert_eq!(measured[0], 0.5 * (a + b));
        // Table 7.6's point: the thesis's simulated counts are fewer but in the same proportion.
        assert!(thesis.iter().zip(&measured).all(|(t, m)| t < m));
        assert!(table_section_counts("30C").is_err());
    }

    #[test]
    fn errors_are_relative_and_missing_arrivals_are_none() {
        assert_eq!(relative_error(-1.0, 1.4), None);
        assert!((relative_error(1.12, 1.4).unwrap() + 0.2).abs() < 1e-12);
        let m = &c_mixes()[0];
        let config = mix_config(m, YieldSource::Table, &LboxConfig::default()).unwrap();
        assert_eq!(config.yield_stress, m.yield_stress_table);
        assert_eq!(config.density, m.density);
    }
}
