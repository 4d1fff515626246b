//! SVG charts of the L-box: the final free-surface profile against the measured passing
//! ratio, and the validation of t200, t400 and H2/H1 against the laboratory (Table 5.4).

use plotters::prelude::*;

use crate::lbox::mixes::YieldSource;
use crate::lbox::validation::MixRun;
use crate::{Error, Result};

fn plot_error<E: std::fmt::Display>(e: E) -> Error {
    Error::InvalidArgument(format!("could not draw the chart: {e}"))
}

/// What the profile chart marks besides the profile itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileMarks {
    /// Simulated H1 and H2, m.
    pub h1: f64,
    /// See `h1`.
    pub h2: f64,
    /// Window next to the end wall over which H2 is averaged, m.
    pub h2_window: f64,
    /// Channel length (x of the end wall), m.
    pub channel_length: f64,
    /// Hopper length, m.
    pub hopper_length: f64,
    /// The measured H2/H1 of the mix, if a named mix was run.
    pub h2_h1_measured: Option<f64>,
}

/// The free-surface profile (mean depth in mm against x in mm) with the simulated H1 over the
/// hopper, H2 over its window and, for a named mix, the depth the measured H2/H1 implies at
/// the end wall given the simulated H1.
pub fn profile_svg(title: &str, profile: &[(f64, f64)], marks: &ProfileMarks) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let depth_max = profile.iter().map(|p| p.1).fold(marks.h1, f64::max).max(1e-3) * 1e3 * 1.4;
        let x0 = -marks.hopper_length * 1e3;
        let x1 = marks.channel_length * 1e3;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(46)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, 0.0..depth_max)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("x from the gate (mm)")
            .y_desc("mean depth across the width (mm)")
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series(LineSeries::new(
                profile.iter().map(|&(x, h)| (x * 1e3, h * 1e3)),
                BLUE.stroke_width(2),
            ))
            .map_err(plot_error)?
            .label("simulated free surface")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        let h2_from = (marks.channel_length - marks.h2_window) * 1e3;
        chart
            .draw_series([
                PathElement::new(
                    vec![(x0, marks.h1 * 1e3), (0.0, marks.h1 * 1e3)],
                    RED.stroke_width(3),
                ),
                PathElement::new(
                    vec![(h2_from, marks.h2 * 1e3), (x1, marks.h2 * 1e3)],
                    RED.stroke_width(3),
                ),
            ])
            .map_err(plot_error)?
            .label(format!(
                "simulated H1 = {:.0} mm, H2 = {:.0} mm (H2/H1 = {:.2})",
                marks.h1 * 1e3,
                marks.h2 * 1e3,
                if marks.h1 > 0.0 { marks.h2 / marks.h1 } else { 0.0 }
            ))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(3)));
        if let Some(ratio) = marks.h2_h1_measured {
            let h = ratio * marks.h1 * 1e3;
            chart
                .draw_series([Cross::new(
                    (x1 - 0.5 * marks.h2_window * 1e3, h),
                    8,
                    BLACK.stroke_width(2),
                )])
                .map_err(plot_error)?
                .label(format!("measured H2/H1 = {ratio:.2} (x simulated H1 = {h:.0} mm)"))
                .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

fn source_colour(source: YieldSource) -> RGBColor {
    match source {
        YieldSource::Fit => GREEN,
        YieldSource::Slump => BLUE,
        YieldSource::Table => RED,
    }
}

/// Two panels: simulated against measured t200 and t400 (s) with the 1:1 line and a ±15 %
/// band, and simulated against measured H2/H1 with the 1:1 line and a ±0.05 band.
pub fn validation_svg(runs: &[MixRun]) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1200, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (left, right) = root.split_horizontally(620);
        let t_max = runs
            .iter()
            .flat_map(|r| [r.measured[1], r.simulated.t400, r.simulated.t200])
            .fold(1.0, f64::max)
            * 1.1;
        let mut times = ChartBuilder::on(&left)
            .caption("L-box times: simulated against measured (Table 5.4)", ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..t_max, 0.0..t_max)
            .map_err(plot_error)?;
        times
            .configure_mesh()
            .x_desc("measured time (s)")
            .y_desc("simulated time (s)")
            .draw()
            .map_err(plot_error)?;
        times
            .draw_series(LineSeries::new([(0.0, 0.0), (t_max, t_max)], BLACK))
            .map_err(plot_error)?
            .label("1:1")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        for factor in [0.85, 1.15] {
            let series = times
                .draw_series(LineSeries::new(
                    // Clipped to the plot: plotters drops a segment that leaves the range.
                    [(0.0, 0.0), (t_max.min(t_max / factor), (factor * t_max).min(t_max))],
                    BLACK.mix(0.5).stroke_width(1),
                ))
                .map_err(plot_error)?;
            if factor > 1.0 {
                series
                    .label("±15 %")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5)));
            }
        }
        for source in [YieldSource::Slump, YieldSource::Table] {
            let mine: Vec<&MixRun> = runs.iter().filter(|r| r.source == source).collect();
            if mine.is_empty() {
                continue;
            }
            let colour = source_colour(source);
            times
                .draw_series(
                    mine.iter().filter(|r| r.simulated.t200 >= 0.0).map(|r| {
                        Circle::new((r.measured[0], r.simulated.t200), 5, colour.filled())
                    }),
                )
                .map_err(plot_error)?
                .label(format!("t200, tau_y from {}", source.name()))
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, colour.filled()));
            times
                .draw_series(mine.iter().filter(|r| r.simulated.t400 >= 0.0).map(|r| {
                    TriangleMarker::new((r.measured[1], r.simulated.t400), 7, colour.filled())
                }))
                .map_err(plot_error)?
                .label(format!("t400, tau_y from {}", source.name()))
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 7, colour.filled()));
        }
        times
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;

        let mut ratio = ChartBuilder::on(&right)
            .caption("Passing ratio H2/H1: 1:1 and ±0.05", ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(plot_error)?;
        ratio
            .configure_mesh()
            .x_desc("measured H2/H1")
            .y_desc("simulated H2/H1")
            .draw()
            .map_err(plot_error)?;
        ratio.draw_series(LineSeries::new([(0.0, 0.0), (1.0, 1.0)], BLACK)).map_err(plot_error)?;
        for offset in [-0.05_f64, 0.05] {
            ratio
                .draw_series(LineSeries::new(
                    [
                        (-offset.min(0.0), offset.max(0.0)),
                        (1.0 - offset.max(0.0), 1.0 + offset.min(0.0)),
                    ],
                    BLACK.mix(0.5),
                ))
                .map_err(plot_error)?;
        }
        for source in [YieldSource::Slump, YieldSource::Table] {
            let colour = source_colour(source);
            ratio
                .draw_series(
                    runs.iter().filter(|r| r.source == source).map(|r| {
                        Circle::new((r.measured[2], r.simulated.h2_h1), 5, colour.filled())
                    }),
                )
                .map_err(plot_error)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}
