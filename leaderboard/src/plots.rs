//! Success-versus-resets (log x) and success-versus-steps plots, PNG and SVG, with plotters.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Once;

use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;
use spp_benchmark::results::{write_atomic, EvalRecord};

use crate::stats::estimate;
use crate::GroupKey;

const SIZE: (u32, u32) = (900, 560);
static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // DejaVu Sans ships with the crate (its licence is beside it) so plots render the same
        // on every machine, with or without system fonts.
        let bytes: &'static [u8] = include_bytes!("../assets/DejaVuSans.ttf");
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// One line of a plot: x, and the success estimate with its band, per checkpoint.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, value, low, high) per checkpoint.
    pub points: Vec<(f64, f64, f64, f64)>,
}

/// Which x axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// Resets spent (log scale).
    Resets,
    /// Env steps.
    Steps,
}

/// One series per group: at each checkpoint index, x is the mean over seeds, y the estimate.
pub fn series(groups: &BTreeMap<GroupKey, Vec<Vec<EvalRecord>>>, axis: Axis) -> Vec<Series> {
    groups
        .iter()
        .map(|(key, runs)| {
            let n = runs.iter().map(Vec::len).min().unwrap_or(0);
            let points = (0..n)
                .filter_map(|c| {
                    let xs: Vec<f64> = runs
                        .iter()
                        .map(|r| match axis {
                            Axis::Resets => r[c].total_resets as f64,
                            Axis::Steps => r[c].total_steps as f64,
                        })
                        .collect();
                    let ys: Vec<f64> = runs.iter().map(|r| r[c].success_rate).collect();
                    let e = estimate(&ys, c as u64)?;
                    Some((xs.iter().sum::<f64>() / xs.len() as f64, e.value, e.low, e.high))
                })
                .collect();
            Series { label: format!("{} · {}", key.regime_label(), key.agent), points }
        })
        .collect()
}

/// Line colours: matplotlib's tab10, then the dark row of tab20b, so that a figure of up to 20
/// groups (the v3 claim reports have 11) never draws two groups in one colour.
const PALETTE: [RGBColor; 20] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(57, 59, 121),
    RGBColor(99, 121, 57),
    RGBColor(140, 109, 49),
    RGBColor(132, 60, 57),
    RGBColor(123, 65, 115),
    RGBColor(82, 84, 163),
    RGBColor(140, 162, 82),
    RGBColor(189, 158, 57),
    RGBColor(173, 73, 74),
    RGBColor(165, 81, 148),
];

/// The colour of the `i`-th group of a figure (cycled after 20).
fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Height of the legend band under a figure with `n` entries (two per row).
fn legend_height(n: usize) -> u32 {
    12 + 22 * n.div_ceil(2) as u32
}

/// The legend under the plot, two entries per row: it never covers a curve.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor)],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let width = area.dim_in_pixel().0 as i32;
    for (i, (label, color)) in entries.iter().enumerate() {
        let x = 70 + (i as i32 % 2) * (width - 90) / 2;
        let y = 6 + (i as i32 / 2) * 22;
        area.draw(&PathElement::new(vec![(x, y + 8), (x + 24, y + 8)], color.stroke_width(3)))
            .map_err(err)?;
        area.draw(&Text::new(label.clone(), (x + 32, y), ("sans-serif", 14))).map_err(err)?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    series: &[Series],
    axis: Axis,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let xs: Vec<f64> = series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).collect();
    let (lo, hi, ticks) = match axis {
        Axis::Resets => crate::axis_ticks::reset_ticks(&xs),
        Axis::Steps => crate::axis_ticks::step_ticks(&xs),
    };
    let (plot, legend) = root.split_vertically(SIZE.1 - legend_height(series.len()));
    let entries: Vec<(String, RGBColor)> =
        series.iter().enumerate().map(|(i, s)| (s.label.clone(), colour(i))).collect();
    draw_legend(&legend, &entries)?;
    let mut chart = ChartBuilder::on(&plot);
    chart
        .caption(title, ("sans-serif", 22))
        .margin(14)
        .margin_right(44)
        .x_label_area_size(44)
        .y_label_area_size(56);
    let label_of = |x: &f64| {
        ticks.iter().find(|(t, _)| (t - x).abs() <= 1e-9 * t.abs().max(1.0)).map_or_else(
            || match axis {
                Axis::Resets => crate::axis_ticks::thousands(x.round() as u64),
                Axis::Steps => crate::axis_ticks::short(*x),
            },
            |(_, l)| l.clone(),
        )
    };
    let key_points: Vec<f64> = ticks.iter().map(|(t, _)| *t).collect();
    macro_rules! body {
        ($chart:expr) => {{
            let mut c = $chart;
            c.configure_mesh()
                .x_desc(if axis == Axis::Resets { "resets (log scale)" } else { "env steps" })
                .y_desc("success rate")
                .x_label_formatter(&label_of)
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(err)?;
            for (i, s) in series.iter().enumerate() {
                let color = colour(i);
                let band: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .map(|p| (p.0, p.2))
                    .chain(s.points.iter().rev().map(|p| (p.0, p.3)))
                    .collect();
                c.draw_series(std::iter::once(Polygon::new(band, color.mix(0.18)))).map_err(err)?;
                c.draw_series(LineSeries::new(
                    s.points.iter().map(|p| (p.0, p.1)),
                    color.stroke_width(2),
                ))
                .map_err(err)?;
                c.draw_series(s.points.iter().map(|p| Circle::new((p.0, p.1), 3, color.filled())))
                    .map_err(err)?;
            }
        }};
    }
    match axis {
        Axis::Resets => body!(chart
            .build_cartesian_2d((lo..hi).log_scale().with_key_points(key_points), 0.0..1.0)
            .map_err(err)?),
        Axis::Steps => body!(chart.build_cartesian_2d(lo..hi, 0.0..1.0).map_err(err)?),
    }
    root.present().map_err(err)
}

/// A figure that can draw itself on any plotters backend.
trait Figure {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>
    where
        DB::ErrorType: 'static;
}

/// Writes a figure as `stem.svg` and `stem.png`, each atomically.
fn write_figure(stem: &Path, figure: &impl Figure) -> Result<(), String> {
    register_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        figure.draw_on(&root)?;
    }
    write_atomic(&stem.with_extension("svg"), svg.as_bytes()).map_err(|e| e.to_string())?;
    let mut rgb = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
        figure.draw_on(&root)?;
    }
    // Best deflate with adaptive filters: a figure is a quarter of the size of the fast
    // default's (committed reports are part of every clone), for a few milliseconds more.
    let mut png = Vec::new();
    PngEncoder::new_with_quality(&mut png, CompressionType::Best, FilterType::Adaptive)
        .write_image(&rgb, SIZE.0, SIZE.1, image::ExtendedColorType::Rgb8)
        .map_err(|e| e.to_string())?;
    write_atomic(&stem.with_extension("png"), &png).map_err(|e| e.to_string())
}

struct Curves<'a> {
    title: &'a str,
    series: &'a [Series],
    axis: Axis,
}

impl Figure for Curves<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        draw(root, self.title, self.series, self.axis)
    }
}

/// Writes success curves as `stem.png` and `stem.svg`.
pub fn write_plot(stem: &Path, title: &str, series: &[Series], axis: Axis) -> Result<(), String> {
    write_figure(stem, &Curves { title, series, axis })
}

/// A measure trace: each measure's value at the failed phase ends of one env over training,
/// with the env's resets as vertical lines (the paper's figure of measures during training).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// (measure name, (env step, value) points).
    pub measures: Vec<(String, Vec<(f64, f64)>)>,
    /// Env steps at which a reset followed.
    pub resets: Vec<f64>,
}

fn draw_trace<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    trace: &Trace,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let pts = trace.measures.iter().flat_map(|(_, p)| p.iter());
    let (x_hi, y_hi) = pts.fold((1.0f64, 0.0f64), |(x, y), p| (x.max(p.0), y.max(p.1)));
    let x_hi = trace.resets.iter().fold(x_hi, |x, &r| x.max(r)) * 1.02;
    let y_hi = if y_hi > 0.0 { y_hi * 1.1 } else { 1.0 };
    let (plot, legend) = root.split_vertically(SIZE.1 - legend_height(trace.measures.len() + 1));
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 20))
        .margin(14)
        .margin_right(44)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x_hi, 0.0..y_hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("env steps (this env)")
        .y_desc("measure value")
        .x_label_formatter(&|x| crate::axis_ticks::short(*x))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(err)?;
    let reset_color = RGBColor(200, 30, 30).mix(0.6);
    for &r in &trace.resets {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(r, 0.0), (r, y_hi)],
                reset_color.stroke_width(2),
            )))
            .map_err(err)?;
    }
    let palette = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
    ];
    let mut entries = Vec::new();
    for (i, (name, points)) in trace.measures.iter().enumerate() {
        let color = palette[i % palette.len()];
        chart
            .draw_series(LineSeries::new(points.iter().copied(), color.stroke_width(2)))
            .map_err(err)?;
        entries.push((name.clone(), color));
    }
    entries.push(("reset".to_string(), RGBColor(200, 30, 30)));
    draw_legend(&legend, &entries)?;
    root.present().map_err(err)
}

struct TraceFigure<'a> {
    title: &'a str,
    trace: &'a Trace,
}

impl Figure for TraceFigure<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        draw_trace(root, self.title, self.trace)
    }
}

/// Writes a measure trace as `stem.png` and `stem.svg`.
pub fn write_trace(stem: &Path, title: &str, trace: &Trace) -> Result<(), String> {
    write_figure(stem, &TraceFigure { title, trace })
}

/// Env 0's measure trace from a run's phase records (measure counts such as `low_phases` left out).
pub fn trace_of(phases: &[spp_benchmark::results::PhaseRecord]) -> Trace {
    let mut measures: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut resets = Vec::new();
    for p in phases.iter().filter(|p| p.env == 0) {
        for m in p.measures.iter().filter(|m| !m.name.ends_with("/low_phases")) {
            match measures.iter_mut().find(|(n, _)| *n == m.name) {
                Some((_, v)) => v.push((p.env_steps as f64, m.value)),
                None => measures.push((m.name.clone(), vec![(p.env_steps as f64, m.value)])),
            }
        }
        if p.reset.is_some() {
            resets.push(p.env_steps as f64);
        }
    }
    Trace { measures, resets }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twenty_groups_get_twenty_colours() {
        let colours: std::collections::BTreeSet<(u8, u8, u8)> =
            (0..20).map(|i| colour(i).rgb()).collect();
        assert_eq!(colours.len(), 20);
        assert_eq!(colour(20).rgb(), colour(0).rgb());
    }
}
