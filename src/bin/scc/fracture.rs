//! `scc fracture ...`: fracture mechanics (thesis Ch. 6, Appendices C-E).

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use serde::Serialize;

use crate::output::{CliResult, parse_quantity, print_json};
use scc::fracture::{self, Beam, BilinearLaw, HingeModel};

const LENGTH: &[(&str, f64)] = &[("m", 1.0), ("cm", 1e-2), ("mm", 1e-3), ("um", 1e-6)];
const STRESS: &[(&str, f64)] = &[("Pa", 1.0), ("kPa", 1e3), ("MPa", 1e6), ("GPa", 1e9)];
const ENERGY: &[(&str, f64)] = &[("N/m", 1.0), ("J/m2", 1.0), ("J/m^2", 1.0)];
const SLOPE: &[(&str, f64)] = &[("1/m", 1.0), ("/m", 1.0), ("1/mm", 1e3), ("/mm", 1e3)];

fn length(s: &str) -> Result<f64, String> {
    parse_quantity(s, LENGTH)
}
fn stress(s: &str) -> Result<f64, String> {
    parse_quantity(s, STRESS)
}
fn energy(s: &str) -> Result<f64, String> {
    parse_quantity(s, ENERGY)
}
fn slope(s: &str) -> Result<f64, String> {
    parse_quantity(s, SLOPE)
}

/// The notched beam; defaults are the thesis's 100 x 100 mm beams on a 400 mm span.
#[derive(Args, Clone)]
pub struct BeamArgs {
    /// Beam depth W (bare numbers are m; e.g. 100mm).
    #[arg(long, default_value = "100mm", value_parser = length)]
    depth: f64,
    /// Beam width B.
    #[arg(long, default_value = "100mm", value_parser = length)]
    width: f64,
    /// Span between the supports.
    #[arg(long, default_value = "400mm", value_parser = length)]
    span: f64,
    /// Notch depth a0.
    #[arg(long, value_parser = length)]
    notch: f64,
    /// Hinge width s (default 0.5 (W - a0), as Appendix E).
    #[arg(long, default_value = "0", value_parser = length)]
    hinge_width: f64,
}

impl BeamArgs {
    fn beam(&self) -> scc::Result<Beam> {
        Beam::new(self.depth, self.width, self.span, self.notch, self.hinge_width)
    }
}

/// A bilinear softening law, by slopes (--a1 --a2 --b2) or by its knee (--w1 --wc --sigma1).
#[derive(Args, Clone)]
pub struct LawArgs {
    /// Tensile strength f_t (e.g. 2.38MPa).
    #[arg(long, value_parser = stress)]
    f_t: f64,
    /// Slope of the first branch (e.g. 18.76/mm).
    #[arg(long, value_parser = slope, requires_all = ["a2", "b2"], conflicts_with_all = ["w1", "wc", "sigma1"])]
    a1: Option<f64>,
    /// Slope of the second branch (e.g. 1.2/mm).
    #[arg(long, value_parser = slope)]
    a2: Option<f64>,
    /// Intercept of the second branch (dimensionless).
    #[arg(long)]
    b2: Option<f64>,
    /// Knee opening w1 (e.g. 0.043mm).
    #[arg(long, value_parser = length, requires_all = ["wc", "sigma1"])]
    w1: Option<f64>,
    /// Critical opening w_c.
    #[arg(long, value_parser = length)]
    wc: Option<f64>,
    /// Knee stress ratio sigma1/f_t.
    #[arg(long)]
    sigma1: Option<f64>,
}

impl LawArgs {
    fn law(&self) -> scc::Result<BilinearLaw> {
        match (self.a1, self.a2, self.b2, self.w1, self.wc, self.sigma1) {
            (Some(a1), Some(a2), Some(b2), ..) => BilinearLaw::new(self.f_t, a1, a2, b2),
            (_, _, _, Some(w1), Some(wc), Some(s1)) => BilinearLaw::from_knee(self.f_t, w1, wc, s1),
            _ => Err(scc::Error::InvalidArgument(
                "give the law as --a1 --a2 --b2 or as --w1 --wc --sigma1".into(),
            )),
        }
    }
}

#[derive(Subcommand)]
pub enum FractureCommand {
    /// RILEM work of fracture G_f (Eq. 6.1) of one or more load-deflection curves.
    ///
    /// Each CSV has a header row with a deflection column `deflection_mm` (or `deflection_m`)
    /// and a load column `load_kn` (or `load_n`); other columns are ignored. With several
    /// files the mean, SD and COV of G_f are printed as in Appendix C.
    Wof {
        /// Load-deflection curve(s), CSV (repeat for several beams).
        #[arg(long, required = true)]
        csv: Vec<PathBuf>,
        #[command(flatten)]
        beam: BeamArgs,
        /// RILEM self-weight term m g (N): beam between supports + 2 x loose fixture; 0 neglects it.
        #[arg(long, default_value_t = 0.0)]
        self_weight: f64,
    },
    /// Size-independent G_F and a_l by the simplified boundary effect (Eqs. 6.6-6.7).
    ///
    /// Either the two means of the simplified method (--gf-shallow, --gf-deep), or the G_f of
    /// every beam of each notch (--shallow-values, --deep-values: their mean, SD and COV are
    /// printed as Appendix C does), or, for the Hu-Duan least squares, --point a/W=G_f
    /// repeated for each notch depth.
    Sbe {
        /// Mean G_f of the shallow notch (N/m).
        #[arg(long, value_parser = energy, requires = "gf_deep", conflicts_with_all = ["point", "shallow_values"])]
        gf_shallow: Option<f64>,
        /// Mean G_f of the deep notch (N/m).
        #[arg(long, value_parser = energy)]
        gf_deep: Option<f64>,
        /// G_f of each shallow-notched beam (N/m, comma separated).
        #[arg(long, value_delimiter = ',', value_parser = energy, requires = "deep_values", conflicts_with = "point")]
        shallow_values: Vec<f64>,
        /// G_f of each deep-notched beam (N/m, comma separated).
        #[arg(long, value_delimiter = ',', value_parser = energy)]
        deep_values: Vec<f64>,
        /// a/W of the shallow notch.
        #[arg(long, default_value_t = 0.1)]
        alpha_shallow: f64,
        /// a/W of the deep notch.
        #[arg(long, default_value_t = 0.6)]
        alpha_deep: f64,
        /// Pairs `a/W=G_f` (N/m) for the least-squares form, e.g. --point 0.1=73.4.
        #[arg(long)]
        point: Vec<String>,
        /// Beam depth W.
        #[arg(long, default_value = "100mm", value_parser = length)]
        depth: f64,
    },
    /// Load of the non-linear hinge model (Eqs. D.4-D.20) at given CMODs.
    Hinge {
        #[command(flatten)]
        beam: BeamArgs,
        #[command(flatten)]
        law: LawArgs,
        /// Young's modulus (e.g. 32GPa).
        #[arg(long, value_parser = stress)]
        e_modulus: f64,
        /// CMOD values, ascending (comma separated, e.g. 0.01mm,0.05mm).
        #[arg(long, value_delimiter = ',', value_parser = length, conflicts_with = "cmod_max")]
        cmod: Vec<f64>,
        /// Or: evenly spaced CMODs from 0 to this value.
        #[arg(long, value_parser = length)]
        cmod_max: Option<f64>,
        /// Number of points with --cmod-max.
        #[arg(long, default_value_t = 21)]
        points: usize,
    },
    /// Inverse analysis (Eq. D.21): fit the bilinear law and E to a measured load-CMOD curve.
    ///
    /// The CSV has a header row with `cmod_mm` (or `cmod_m`) and `load_kn` (or `load_n`),
    /// CMOD ascending.
    Fit {
        /// Measured load-CMOD curve, CSV.
        #[arg(long)]
        csv: PathBuf,
        #[command(flatten)]
        beam: BeamArgs,
        /// Write the measured and fitted curves as SVG (Fig. 6.16 style).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Write the fitted normalised softening diagram as SVG (Fig. 6.17 style).
        #[arg(long)]
        softening_plot: Option<PathBuf>,
    },
    /// Scale a fitted law to the size-independent G_F (Eqs. D.22-D.27).
    Scale {
        #[command(flatten)]
        law: LawArgs,
        /// Size-independent G_F (N/m), e.g. from `scc fracture sbe`.
        #[arg(long, value_parser = energy)]
        g_f: f64,
        /// Measured direct tensile strength f_ct.
        #[arg(long, value_parser = stress, conflicts_with = "f_st")]
        f_ct: Option<f64>,
        /// Split-cylinder strength f_st: f_t = 0.65 f_st (Eq. D.24), the default route.
        #[arg(long, value_parser = stress)]
        f_st: Option<f64>,
        /// Slope a1 of the deep-notch fit, to scale the shallow (--a1 ...) and deep fits together.
        #[arg(long, value_parser = slope, requires_all = ["deep_a2", "deep_b2"])]
        deep_a1: Option<f64>,
        /// Slope a2 of the deep-notch fit.
        #[arg(long, value_parser = slope)]
        deep_a2: Option<f64>,
        /// Intercept b2 of the deep-notch fit.
        #[arg(long)]
        deep_b2: Option<f64>,
        /// Write fitted and scaled normalised softening diagrams as SVG (Fig. 6.17 style).
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Characteristic length l_ch = E G_F / f_t^2 (Eq. 6.9).
    Lch {
        /// Young's modulus (e.g. 32GPa).
        #[arg(long, value_parser = stress)]
        e_modulus: f64,
        /// Size-independent fracture energy (N/m).
        #[arg(long, value_parser = energy)]
        g_f: f64,
        /// Tensile strength (e.g. 2.38MPa).
        #[arg(long, value_parser = stress)]
        f_t: f64,
    },
}

/// Two columns of a CSV in SI, each found under one of its accepted (name, factor) headers.
fn read_columns(
    path: &Path,
    x: &[(&str, f64)],
    y: &[(&str, f64)],
) -> Result<(Vec<f64>, Vec<f64>), Box<dyn std::error::Error>> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let headers = reader.headers()?.clone();
    let find = |names: &[(&str, f64)]| {
        names.iter().find_map(|(name, factor)| {
            headers.iter().position(|h| h.eq_ignore_ascii_case(name)).map(|i| (i, *factor))
        })
    };
    let wanted = |names: &[(&str, f64)]| names.iter().map(|n| n.0).collect::<Vec<_>>().join(" or ");
    let (xi, xf) = find(x).ok_or_else(|| format!("{}: no column {}", path.display(), wanted(x)))?;
    let (yi, yf) = find(y).ok_or_else(|| format!("{}: no column {}", path.display(), wanted(y)))?;
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for (row, record) in reader.records().enumerate() {
        let record = record?;
        let parse = |i: usize| -> Result<f64, String> {
            let field = record.get(i).unwrap_or("");
            field.parse::<f64>().map_err(|_| {
                format!("{} row {}: '{field}' is not a number", path.display(), row + 2)
            })
        };
        xs.push(parse(xi)? * xf);
        ys.push(parse(yi)? * yf);
    }
    Ok((xs, ys))
}

const LOAD_COLUMNS: &[(&str, f64)] = &[("load_kn", 1e3), ("load_n", 1.0)];

#[derive(Serialize)]
struct WofReport {
    files: Vec<String>,
    g_f: Vec<f64>,
    statistics: Option<fracture::Statistics>,
}

#[derive(Serialize)]
struct HingeRow {
    cmod: f64,
    load: f64,
    phase: fracture::Phase,
    crack_depth_ratio: f64,
}

#[derive(Serialize)]
struct ScaleReport {
    fitted: BilinearLaw,
    fitted_g_f: f64,
    f_t: f64,
    scaled: fracture::ScaledLaw,
}

fn print_law(law: &BilinearLaw) {
    println!("f_t          {:>10.3} MPa", law.f_t / 1e6);
    println!("a1           {:>10.3} 1/mm", law.a1 / 1e3);
    println!("a2           {:>10.3} 1/mm", law.a2 / 1e3);
    println!("b2           {:>10.4}", law.b2);
    println!("w1           {:>10.4} mm   (Eq. D.3)", law.w1() * 1e3);
    println!("w_c = w2     {:>10.4} mm   (Eq. D.3)", law.w2() * 1e3);
    println!("sigma1/f_t   {:>10.4}", law.sigma1_over_ft());
    println!("G_f (area)   {:>10.2} N/m  (Eq. D.22)", law.fracture_energy());
}

fn write_file(path: &Path, text: &str) -> CliResult {
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

pub fn run(cmd: FractureCommand, json: bool) -> CliResult {
    match cmd {
        FractureCommand::Wof { csv, beam, self_weight } => {
            work_of_fracture(csv, beam, self_weight, json)
        }
        FractureCommand::Sbe {
            gf_shallow,
            gf_deep,
            shallow_values,
            deep_values,
            alpha_shallow,
            alpha_deep,
            point,
            depth,
        } => size_independent_energy(
            gf_shallow,
            gf_deep,
            shallow_values,
            deep_values,
            alpha_shallow,
            alpha_deep,
            point,
            depth,
            json,
        ),
        FractureCommand::Hinge { beam, law, e_modulus, cmod, cmod_max, points } => {
            hinge_load(beam, law, e_modulus, cmod, cmod_max, points, json)
        }
        FractureCommand::Fit { csv, beam, plot, softening_plot } => {
            fit_law(csv, beam, plot, softening_plot, json)
        }
        FractureCommand::Scale { law, g_f, f_ct, f_st, deep_a1, deep_a2, deep_b2, plot } => {
            scale_law(law, g_f, f_ct, f_st, deep_a1, deep_a2, deep_b2, plot, json)
        }
        FractureCommand::Lch { e_modulus, g_f, f_t } => {
            characteristic_length(e_modulus, g_f, f_t, json)
        }
    }
}

/// `scc fracture wof`: G_f of each curve, with statistics when there are several.
fn work_of_fracture(csv: Vec<PathBuf>, beam: BeamArgs, self_weight: f64, json: bool) -> CliResult {
    let mut g_f = Vec::new();
    for path in &csv {
        let (d, p) =
            read_columns(path, &[("deflection_mm", 1e-3), ("deflection_m", 1.0)], LOAD_COLUMNS)?;
        let value =
            fracture::work_of_fracture(&d, &p, beam.depth, beam.width, beam.notch, self_weight)
                .map_err(|e| format!("{}: {e}", path.display()))?;
        g_f.push(value);
    }
    let statistics = if g_f.len() >= 2 { Some(fracture::statistics(&g_f)?) } else { None };
    let files: Vec<String> = csv.iter().map(|p| p.display().to_string()).collect();
    if json {
        return print_json(&WofReport { files, g_f, statistics });
    }
    for (f, g) in files.iter().zip(&g_f) {
        println!("G_f {:>9.2} N/m  {f}  (Eq. 6.1)", g);
    }
    if let Some(s) = statistics {
        println!(
            "mean {:.2} N/m, SD {:.2} N/m, COV {:.1} %  (n = {})",
            s.mean,
            s.standard_deviation,
            100.0 * s.cov,
            s.count
        );
    }
    Ok(())
}

/// `scc fracture sbe`: size-independent G_F and a_l, from notch means, per-beam values or points.
#[allow(clippy::too_many_arguments)] // one parameter per flag of `scc fracture sbe`
fn size_independent_energy(
    gf_shallow: Option<f64>,
    gf_deep: Option<f64>,
    shallow_values: Vec<f64>,
    deep_values: Vec<f64>,
    alpha_shallow: f64,
    alpha_deep: f64,
    point: Vec<String>,
    depth: f64,
    json: bool,
) -> CliResult {
    let mut notch_statistics = None;
    let (gf_shallow, gf_deep) = if !shallow_values.is_empty() {
        let shallow = fracture::statistics(&shallow_values)?;
        let deep = fracture::statistics(&deep_values)?;
        notch_statistics = Some((shallow, deep));
        (Some(shallow.mean), Some(deep.mean))
    } else {
        (gf_shallow, gf_deep)
    };
    let result = match (gf_shallow, gf_deep) {
        (Some(g1), Some(g2)) => {
            fracture::simplified_boundary_effect(g1, alpha_shallow, g2, alpha_deep, depth)?
        }
        _ => {
            let mut alphas = Vec::new();
            let mut g_fs = Vec::new();
            for p in &point {
                let (a, g) = p
                    .split_once('=')
                    .ok_or_else(|| format!("--point '{p}': write a/W=G_f, e.g. 0.1=73.4"))?;
                alphas.push(a.trim().parse::<f64>().map_err(|_| format!("--point '{p}'"))?);
                g_fs.push(energy(g.trim())?);
            }
            if alphas.is_empty() {
                return Err("give --gf-shallow and --gf-deep, or --point a/W=G_f".into());
            }
            fracture::sbe_least_squares(&alphas, &g_fs, depth)?
        }
    };
    if json {
        #[derive(Serialize)]
        struct SbeReport<'a> {
            #[serde(flatten)]
            result: &'a fracture::SbeResult,
            shallow: Option<fracture::Statistics>,
            deep: Option<fracture::Statistics>,
        }
        return print_json(&SbeReport {
            result: &result,
            shallow: notch_statistics.map(|s| s.0),
            deep: notch_statistics.map(|s| s.1),
        });
    }
    print_sbe(&result, notch_statistics, alpha_shallow, alpha_deep);
    Ok(())
}

/// The text report of `scc fracture sbe`.
fn print_sbe(
    result: &fracture::SbeResult,
    notch_statistics: Option<(fracture::Statistics, fracture::Statistics)>,
    alpha_shallow: f64,
    alpha_deep: f64,
) {
    if let Some((shallow, deep)) = notch_statistics {
        for (name, alpha, s) in [("shallow", alpha_shallow, shallow), ("deep", alpha_deep, deep)] {
            println!(
                "{name:<8} a/W {alpha:.2}: mean G_f {:.2} N/m, SD {:.2}, COV {:.1} % (n = {})",
                s.mean,
                s.standard_deviation,
                100.0 * s.cov,
                s.count
            );
        }
    }
    println!("G_F   {:>8.2} N/m  (size-independent, Eq. 6.7)", result.g_f_size_independent);
    println!("a_l   {:>8.2} mm   (transition ligament length)", result.transition_length * 1e3);
    let names: Vec<String> = result.branches.iter().map(|b| format!("{b:?}")).collect();
    println!("Eq. 6.7 branch per notch: {}", names.join(", "));
    if result.rms_residual > 0.0 {
        println!("rms misfit {:.3} N/m", result.rms_residual);
    }
}

/// `scc fracture hinge`: load of the hinge model at the given (or evenly spaced) CMODs.
fn hinge_load(
    beam: BeamArgs,
    law: LawArgs,
    e_modulus: f64,
    cmod: Vec<f64>,
    cmod_max: Option<f64>,
    points: usize,
    json: bool,
) -> CliResult {
    let model = HingeModel::new(&beam.beam()?, &law.law()?, e_modulus)?;
    let cmods = match cmod_max {
        Some(max) => {
            let n = points.max(2);
            (0..n).map(|i| max * i as f64 / (n - 1) as f64).collect()
        }
        None if !cmod.is_empty() => cmod,
        None => return Err("give --cmod values or --cmod-max".into()),
    };
    let thetas = model.thetas_at_cmods(&cmods)?;
    let rows: Vec<HingeRow> = thetas
        .iter()
        .zip(&cmods)
        .map(|(&t, &c)| {
            let p = model.point(t);
            HingeRow { cmod: c, load: p.load, phase: p.phase, crack_depth_ratio: p.alpha }
        })
        .collect();
    if json {
        return print_json(&rows);
    }
    println!("{:>10} {:>10} {:>8} {:>8}", "CMOD mm", "load kN", "phase", "d/h");
    for r in &rows {
        println!(
            "{:>10.4} {:>10.4} {:>8} {:>8.3}",
            r.cmod * 1e3,
            r.load / 1e3,
            format!("{:?}", r.phase),
            r.crack_depth_ratio
        );
    }
    Ok(())
}

/// `scc fracture fit`: inverse analysis of a measured load-CMOD curve, with optional plots.
fn fit_law(
    csv: PathBuf,
    beam: BeamArgs,
    plot: Option<PathBuf>,
    softening_plot: Option<PathBuf>,
    json: bool,
) -> CliResult {
    let beam = beam.beam()?;
    let (cmod, load) = read_columns(&csv, &[("cmod_mm", 1e-3), ("cmod_m", 1.0)], LOAD_COLUMNS)?;
    let fit = fracture::fit_hinge(&beam, &cmod, &load)?;
    if let Some(path) = plot {
        let model = HingeModel::new(&beam, &fit.law, fit.e_modulus)?;
        let cmod_max = cmod.last().copied().unwrap_or(0.0);
        let curve = model.curve_to_cmod(cmod_max, 200)?;
        let measured: Vec<(f64, f64)> = cmod.iter().copied().zip(load.iter().copied()).collect();
        let fitted: Vec<(f64, f64)> = curve.iter().map(|p| (p.cmod, p.load)).collect();
        let title = format!(
            "Load-CMOD, a/W = {:.2}: hinge fit (rms {:.1} % of peak)",
            beam.notch_ratio(),
            100.0 * fit.relative_rms_error
        );
        write_file(&path, &fracture::plots::load_cmod_svg(&title, &measured, &fitted)?)?;
    }
    if let Some(path) = softening_plot {
        let svg = fracture::plots::softening_svg(
            "Fitted bilinear softening (normalised)",
            &[("fit".to_string(), fit.law)],
        )?;
        write_file(&path, &svg)?;
    }
    if json {
        return print_json(&fit);
    }
    print_law(&fit.law);
    let u = &fit.uncertainty;
    println!("E            {:>10.2} GPa", fit.e_modulus / 1e9);
    println!(
        "std. errors  f_t {:.3} MPa, E {:.2} GPa, w1 {:.4} mm, w_c {:.4} mm",
        u.f_t / 1e6,
        u.e_modulus / 1e9,
        u.w1 * 1e3,
        u.w2 * 1e3
    );
    println!(
        "rms error    {:>10.1} N ({:.2} % of peak), {} iterations",
        fit.rms_error,
        100.0 * fit.relative_rms_error,
        fit.iterations
    );
    Ok(())
}

/// `scc fracture scale`: scale a fitted law (and optionally a deep-notch fit) to G_F.
#[allow(clippy::too_many_arguments)] // one parameter per flag of `scc fracture scale`
fn scale_law(
    law: LawArgs,
    g_f: f64,
    f_ct: Option<f64>,
    f_st: Option<f64>,
    deep_a1: Option<f64>,
    deep_a2: Option<f64>,
    deep_b2: Option<f64>,
    plot: Option<PathBuf>,
    json: bool,
) -> CliResult {
    let fitted = law.law()?;
    let f_t = match (f_ct, f_st) {
        (Some(f), _) => f,
        (None, Some(f)) => fracture::scaling::tensile_strength_from_split(f)?,
        (None, None) => return Err("give --f-ct, or --f-st for f_t = 0.65 f_st".into()),
    };
    let deep = match (deep_a1, deep_a2, deep_b2) {
        (Some(a1), Some(a2), Some(b2)) => Some(BilinearLaw::new(fitted.f_t, a1, a2, b2)?),
        _ => None,
    };
    let scaled = match &deep {
        Some(deep) => fracture::scale_shallow_and_deep(&fitted, deep, g_f, f_t)?,
        None => fracture::scale_to_size_independent(&fitted, g_f, f_t)?,
    };
    if let Some(path) = plot {
        let mut laws = vec![("fitted".to_string(), fitted)];
        if let Some(deep) = deep {
            laws[0].0 = "shallow fit".into();
            laws.push(("deep fit".into(), deep));
        }
        laws.push((format!("G_F = {g_f:.1} N/m"), scaled.law));
        let svg = fracture::plots::softening_svg(
            "Bilinear softening: fitted and scaled to G_F (normalised)",
            &laws,
        )?;
        write_file(&path, &svg)?;
    }
    if json {
        return print_json(&ScaleReport {
            fitted,
            fitted_g_f: fitted.fracture_energy(),
            f_t,
            scaled,
        });
    }
    println!("scaled to G_F = {g_f:.2} N/m with f_t = {:.3} MPa (Eqs. D.22-D.27):", f_t / 1e6);
    print_law(&scaled.law);
    Ok(())
}

/// `scc fracture lch`: characteristic length l_ch.
fn characteristic_length(e_modulus: f64, g_f: f64, f_t: f64, json: bool) -> CliResult {
    let l_ch = fracture::characteristic_length(e_modulus, g_f, f_t)?;
    if json {
        #[derive(Serialize)]
        struct Lch {
            l_ch: f64,
        }
        return print_json(&Lch { l_ch });
    }
    println!("l_ch = {:.1} mm  (Eq. 6.9)", l_ch * 1e3);
    Ok(())
}
