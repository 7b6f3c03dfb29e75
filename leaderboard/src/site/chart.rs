//! Success curves as inline SVG: a line per configuration with its uncertainty band, a dot per
//! checkpoint and per seed whose hover text (an SVG `<title>`) gives the exact numbers. The
//! legend is HTML beside the figure, so it never hides a curve.

use super::html::esc;

/// Line colours (matplotlib's tab10, as the PNG plots), cycled.
pub const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

const WIDTH: f64 = 640.0;
const HEIGHT: f64 = 340.0;
const LEFT: f64 = 56.0;
const RIGHT: f64 = 18.0;
const TOP: f64 = 14.0;
const BOTTOM: f64 = 46.0;

/// One point of a line: x, the value and its band, and the hover text.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Resets or env steps.
    pub x: f64,
    /// Success.
    pub y: f64,
    /// Lower edge of the band.
    pub low: f64,
    /// Upper edge of the band.
    pub high: f64,
    /// What hovering the point shows.
    pub tip: String,
}

/// One line: a configuration's estimate per checkpoint, and each seed's own points.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Legend label.
    pub label: String,
    /// The estimate per checkpoint, in x order.
    pub points: Vec<Point>,
    /// Each seed's checkpoints (`low`/`high` are the seed's own interval).
    pub seeds: Vec<Point>,
}

/// Which x axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum XAxis {
    /// Resets spent, log scale.
    Resets,
    /// Env steps, linear.
    Steps,
}

/// A figure: the x axis and its lines.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Accessible title of the figure.
    pub title: String,
    /// The x axis.
    pub axis: XAxis,
    /// The lines.
    pub lines: Vec<Line>,
}

/// The x range and tick positions (`axis_ticks`, as the report's figures).
fn ticks(axis: XAxis, xs: &[f64]) -> (f64, f64, Vec<(f64, String)>) {
    match axis {
        XAxis::Resets => crate::axis_ticks::reset_ticks(xs),
        XAxis::Steps => crate::axis_ticks::step_ticks(xs),
    }
}

/// The plot area's scales: data to SVG coordinates.
struct Frame {
    x0: f64,
    x1: f64,
    log: bool,
}

impl Frame {
    fn x(&self, x: f64) -> f64 {
        let t = if self.log {
            (x.max(self.x0).log10() - self.x0.log10()) / (self.x1.log10() - self.x0.log10())
        } else {
            (x - self.x0) / (self.x1 - self.x0)
        };
        LEFT + t * (WIDTH - LEFT - RIGHT)
    }

    fn y(&self, y: f64) -> f64 {
        TOP + (1.0 - y.clamp(0.0, 1.0)) * (HEIGHT - TOP - BOTTOM)
    }
}

/// The grid, the ticks and the axis names.
fn axes(f: &Frame, xticks: &[(f64, String)]) -> String {
    let mut s = String::new();
    for i in 0..=4 {
        let y = f64::from(i) / 4.0;
        s.push_str(&format!(
            "<line class=\"grid\" x1=\"{LEFT}\" x2=\"{right:.1}\" y1=\"{py:.1}\" y2=\"{py:.1}\"/>\
             <text class=\"tick\" x=\"{tx:.1}\" y=\"{ty:.1}\" text-anchor=\"end\">{y:.2}</text>\n",
            right = WIDTH - RIGHT,
            py = f.y(y),
            tx = LEFT - 6.0,
            ty = f.y(y) + 4.0,
        ));
    }
    for (x, label) in xticks {
        s.push_str(&format!(
            "<line class=\"grid\" x1=\"{0:.1}\" x2=\"{0:.1}\" y1=\"{TOP}\" y2=\"{1:.1}\"/>\
             <text class=\"tick\" x=\"{0:.1}\" y=\"{2:.1}\" text-anchor=\"middle\">{3}</text>\n",
            f.x(*x),
            HEIGHT - BOTTOM,
            HEIGHT - BOTTOM + 16.0,
            esc(label)
        ));
    }
    let x_name = if f.log { "resets spent (log scale)" } else { "env steps" };
    s.push_str(&format!(
        "<text class=\"axis\" x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{x_name}</text>\
         <text class=\"axis\" transform=\"translate(14 {:.1}) rotate(-90)\" \
         text-anchor=\"middle\">success</text>\n",
        (LEFT + WIDTH - RIGHT) / 2.0,
        HEIGHT - 8.0,
        (TOP + HEIGHT - BOTTOM) / 2.0
    ));
    s
}

/// One line as an SVG group: its band, its polyline, a ring per seed point and a dot per
/// estimate, each with its hover text.
fn series(f: &Frame, line: &Line, colour: &str) -> String {
    let mut s = format!("<g class=\"series\" data-label=\"{}\">\n", esc(&line.label));
    if line.points.len() > 1 {
        let upper = line.points.iter().map(|p| format!("{:.1},{:.1}", f.x(p.x), f.y(p.high)));
        let lower = line.points.iter().rev().map(|p| format!("{:.1},{:.1}", f.x(p.x), f.y(p.low)));
        let band: Vec<String> = upper.chain(lower).collect();
        s.push_str(&format!(
            "<polygon class=\"band\" fill=\"{colour}\" points=\"{}\"/>\n",
            band.join(" ")
        ));
        let path: Vec<String> =
            line.points.iter().map(|p| format!("{:.1},{:.1}", f.x(p.x), f.y(p.y))).collect();
        s.push_str(&format!(
            "<polyline class=\"line\" stroke=\"{colour}\" points=\"{}\"/>\n",
            path.join(" ")
        ));
    }
    for (class, r, paint, points) in
        [("seed", 3, "stroke", &line.seeds), ("point", 4, "fill", &line.points)]
    {
        for p in points {
            s.push_str(&format!(
                "<circle class=\"{class}\" cx=\"{:.1}\" cy=\"{:.1}\" r=\"{r}\" \
                 {paint}=\"{colour}\"><title>{}</title></circle>\n",
                f.x(p.x),
                f.y(p.y),
                esc(&p.tip)
            ));
        }
    }
    s.push_str("</g>\n");
    s
}

/// The legend: each item is a button that hides (or shows again) its line in every chart of
/// the page (`site.js`).
fn legend(lines: &[Line]) -> String {
    let mut s = String::from("<figcaption><ul class=\"legend\">");
    for (i, line) in lines.iter().enumerate() {
        s.push_str(&format!(
            "<li><button type=\"button\" class=\"toggle\" data-series=\"{label}\" \
             aria-pressed=\"true\" title=\"hide or show {label}\"><span class=\"swatch\" \
             style=\"background:{}\"></span>{label}</button></li>",
            PALETTE[i % PALETTE.len()],
            label = esc(&line.label)
        ));
    }
    s.push_str("</ul></figcaption>");
    s
}

/// The figure as an SVG element with an HTML legend after it, wrapped in a `<figure>`.
pub fn render(chart: &Chart) -> String {
    let xs: Vec<f64> =
        chart.lines.iter().flat_map(|l| l.points.iter().chain(&l.seeds).map(|p| p.x)).collect();
    let (x0, x1, xticks) = ticks(chart.axis, &xs);
    let frame = Frame { x0, x1, log: chart.axis == XAxis::Resets };
    let mut s = format!(
        "<figure class=\"chart\"><svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {WIDTH} \
         {HEIGHT}\" role=\"img\" aria-label=\"{}\">\n",
        esc(&chart.title)
    );
    s.push_str(&axes(&frame, &xticks));
    for (i, line) in chart.lines.iter().enumerate() {
        s.push_str(&series(&frame, line, PALETTE[i % PALETTE.len()]));
    }
    s.push_str("</svg>\n");
    s.push_str(&legend(&chart.lines));
    s.push_str("</figure>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(x: f64, y: f64) -> Point {
        Point { x, y, low: y - 0.1, high: y + 0.1, tip: format!("{x} resets: {y}") }
    }

    #[test]
    fn every_point_and_seed_carries_its_numbers_on_hover() {
        let chart = Chart {
            title: "spp-v2 train".into(),
            axis: XAxis::Resets,
            lines: vec![Line {
                label: "ours-std · ppo".into(),
                points: vec![point(16.0, 0.2), point(600.0, 0.9)],
                seeds: vec![point(16.0, 0.25)],
            }],
        };
        let svg = render(&chart);
        assert_eq!(svg.matches("<circle").count(), 3);
        assert!(svg.contains("<title>600 resets: 0.9</title>"));
        assert!(svg.contains("<polyline"));
        assert!(svg.contains("ours-std · ppo</button></li>"));
        assert!(svg.contains("<g class=\"series\" data-label=\"ours-std · ppo\">"));
        assert!(svg.contains("data-series=\"ours-std · ppo\" aria-pressed=\"true\""));
    }
}
