//! Figures as SVG and PNG with plotters, text in the embedded DejaVu Sans (no system fonts).
//! A figure is a stack of panels sharing nothing but the width; long series are decimated to
//! the pixel columns (the extremes of every column kept), the CSV keeps full resolution.

use super::error::FigureError;
use super::legend::draw_legend;
use crate::output::write_atomic;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

/// Figure width in pixels.
pub const WIDTH: u32 = 1000;
/// Height of one panel in pixels.
pub const PANEL_HEIGHT: u32 = 320;

static FONT: Once = Once::new();

/// Registers the embedded font as "sans-serif" (once per process).
pub fn register_font() {
    FONT.call_once(|| {
        // DejaVu fonts: free licence (Bitstream Vera derivative), shipped in the `dejavu` crate
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    Line,
    Points,
    /// Points joined by a line.
    LinePoints,
    Dashed,
}

/// One named series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub mark: Mark,
}

impl Series {
    pub fn line(name: &str, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series { name: name.into(), x, y, mark: Mark::Line }
    }
    pub fn with(mut self, mark: Mark) -> Self {
        self.mark = mark;
        self
    }
}

/// Grouped bars: category names, and per group its name and one value per category.
pub type Bars = (Vec<String>, Vec<(String, Vec<f64>)>);

/// One panel: axes, labels with units, series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// x is drawn on a log₁₀ scale.
    pub log_x: bool,
    /// Grouped bars instead of series.
    pub bars: Option<Bars>,
    /// A heatmap instead of series.
    pub heatmap: Option<super::plot_heatmap::Heatmap>,
}

impl Panel {
    pub fn new(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            log_x: false,
            bars: None,
            heatmap: None,
        }
    }
    /// Grouped bars: one group per category, one bar per named value set.
    pub fn bars(title: &str, y_label: &str, categories: Vec<String>, groups: Vec<(String, Vec<f64>)>) -> Self {
        Panel {
            title: title.into(),
            x_label: String::new(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_x: false,
            bars: Some((categories, groups)),
            heatmap: None,
        }
    }
    /// A heatmap of binned cells (x and y edges, one cell per [y bin][x bin]).
    pub fn heatmap(title: &str, x_label: &str, y_label: &str, h: super::plot_heatmap::Heatmap) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_x: false,
            bars: None,
            heatmap: Some(h),
        }
    }
}

/// Keeps the first and last point and the smallest and largest y of every one of `columns`
/// equal x intervals, in x order: a line through them looks like the full series.
pub fn decimate(x: &[f64], y: &[f64], columns: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    if n <= 2 * columns || n < 3 {
        return (x[..n].to_vec(), y[..n].to_vec());
    }
    let (x0, x1) = (x[0], x[n - 1]);
    let w = (x1 - x0) / columns as f64;
    let (mut ox, mut oy) = (vec![x[0]], vec![y[0]]);
    let mut i = 1;
    for c in 0..columns {
        let end = if c + 1 == columns { x1 + w } else { x0 + (c + 1) as f64 * w };
        let (mut lo, mut hi) = (None::<usize>, None::<usize>);
        while i < n - 1 && x[i] < end {
            if !y[i].is_finite() {
                i += 1;
                continue;
            }
            if lo.is_none_or(|k| y[i] < y[k]) {
                lo = Some(i);
            }
            if hi.is_none_or(|k| y[i] > y[k]) {
                hi = Some(i);
            }
            i += 1;
        }
        let mut pick: Vec<usize> = lo.into_iter().chain(hi).collect();
        pick.sort_unstable();
        pick.dedup();
        for k in pick {
            ox.push(x[k]);
            oy.push(y[k]);
        }
    }
    ox.push(x[n - 1]);
    oy.push(y[n - 1]);
    (ox, oy)
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        v.filter(|x| x.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |m, x| (m.0.min(x), m.1.max(x)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        return (lo - d, hi + d);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

fn color(i: usize) -> RGBColor {
    // a fixed palette (colour-blind friendly, Okabe & Ito 2008)
    const P: [(u8, u8, u8); 8] = [
        (0, 114, 178),
        (213, 94, 0),
        (0, 158, 115),
        (204, 121, 167),
        (230, 159, 0),
        (86, 180, 233),
        (0, 0, 0),
        (240, 228, 66),
    ];
    let (r, g, b) = P[i % P.len()];
    RGBColor(r, g, b)
}

/// Width of the legend column beside a panel's plot, pixels.
const LEGEND_WIDTH: u32 = 190;

/// A tick-label formatter for an axis spanning `lo..hi`: as many decimals as the tick spacing
/// needs (no `260.0`), no `-0`, and powers of ten beyond 1e5 or below 1e-3.
fn tick_format(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let span = (hi - lo).abs().max(f64::MIN_POSITIVE);
    let step = 10f64.powf((span / 8.0).log10().floor());
    let decimals = (-step.log10().round()).max(0.0) as usize;
    let big = lo.abs().max(hi.abs());
    move |v: &f64| {
        let a = v.abs();
        let s = if a != 0.0 && !(1e-3..1e5).contains(&big) { format!("{v:.1e}") } else { format!("{v:.decimals$}") };
        // a rounded zero has no sign
        if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }
}

/// Grouped bars: one group of `groups.len()` bars of width `w` per category.
struct BarChart<'a> {
    caption: &'a str,
    y_label: &'a str,
    n: usize,
    groups: &'a [(String, Vec<f64>)],
    w: f64,
    x_fmt: &'a dyn Fn(&f64) -> String,
}

impl BarChart<'_> {
    /// Draws the bars on `y_axis` (linear or log), each from `base` up to its value, the values
    /// `keep` admits (and finite).
    fn draw<DB: DrawingBackend, Y>(
        &self,
        area: &DrawingArea<DB, Shift>,
        y_axis: Y,
        base: f64,
        y_fmt: &dyn Fn(&f64) -> String,
        keep: impl Fn(f64) -> bool,
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
        Y: plotters::coord::ranged1d::AsRangedCoord<Value = f64>,
        Y::CoordDescType: plotters::coord::ranged1d::ValueFormatter<f64>,
    {
        let e = |x: DrawingAreaErrorKind<DB::ErrorType>| FigureError::draw(x);
        let mut chart = ChartBuilder::on(area)
            .caption(self.caption, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5f64..(self.n as f64 - 0.5), y_axis)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(self.n)
            .x_label_formatter(self.x_fmt)
            .y_label_formatter(y_fmt)
            .y_desc(self.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(e)?;
        for (gi, (_, vals)) in self.groups.iter().enumerate() {
            let c = color(gi);
            chart
                .draw_series(vals.iter().enumerate().filter(|(_, v)| v.is_finite() && keep(**v)).map(|(k, v)| {
                    let x0 = k as f64 - 0.4 + gi as f64 * self.w;
                    Rectangle::new([(x0, base), (x0 + self.w * 0.9, *v)], c.filled())
                }))
                .map_err(e)?;
        }
        Ok(())
    }
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel, bitmap: bool) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| FigureError::draw(x);
    let tx = |x: f64| if p.log_x { x.log10() } else { x };
    // the legend in a column of its own, beside the data, never over it
    let (plot, legend) = area.split_horizontally(WIDTH - LEGEND_WIDTH);
    if let Some(h) = &p.heatmap {
        return super::plot_heatmap::draw(&plot, &legend, &p.title, (&p.x_label, &p.y_label), h);
    }
    if let Some((cats, groups)) = &p.bars {
        let n = cats.len().max(1);
        let names = cats.clone();
        let x_fmt = move |v: &f64| {
            let k = v.round();
            if (v - k).abs() < 1e-6 && k >= 0.0 {
                names.get(k as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        let values: Vec<f64> = groups.iter().flat_map(|g| g.1.iter().copied()).filter(|v| v.is_finite()).collect();
        let (vmin, vmax) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        // values spanning decades (0.8 mm beside 215 mm) on a log axis, so the small ones show
        let log = vmin > 0.0 && vmax / vmin > 30.0;
        let g = groups.len().max(1) as f64;
        let w = 0.8 / g;
        let caption = if log { format!("{} (log scale)", p.title) } else { p.title.clone() };
        let bars = BarChart { caption: &caption, y_label: &p.y_label, n, groups, w, x_fmt: &x_fmt };
        if log {
            let (lo, hi) = (vmin / 2.0, vmax * 2.0);
            let y_fmt = |v: &f64| {
                let d = (1 - v.log10().floor() as i32).max(0) as usize;
                format!("{v:.d$}")
            };
            // a bar on a log axis starts at the bottom of the axis and needs a positive value
            bars.draw(&plot, (lo..hi).log_scale(), lo, &y_fmt, |v| v > 0.0)?;
        } else {
            let (lo, hi) = range(values.iter().copied().chain([0.0]));
            bars.draw(&plot, lo.min(0.0)..hi, 0.0, &tick_format(lo.min(0.0), hi), |_| true)?;
        }
        let entries: Vec<(String, RGBColor, bool)> =
            groups.iter().enumerate().map(|(gi, (name, _))| (name.clone(), color(gi), true)).collect();
        return draw_legend(&legend, &entries);
    }
    let (x0, x1) = range(p.series.iter().flat_map(|s| s.x.iter().map(|&x| tx(x))));
    let (y0, y1) = range(p.series.iter().flat_map(|s| s.y.iter().copied()));
    let mut chart = ChartBuilder::on(&plot)
        .caption(&p.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    let log = p.log_x;
    let lin_x = tick_format(x0, x1);
    let fmt_x = move |v: &f64| {
        if log {
            // three significant digits on a log axis
            let x = 10f64.powf(*v);
            let d = (2 - x.abs().log10().floor() as i32).max(0) as usize;
            format!("{x:.d$}")
        } else {
            lin_x(v)
        }
    };
    let fmt_y = tick_format(y0, y1);
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .x_label_formatter(&fmt_x)
        .y_label_formatter(&fmt_y)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(e)?;
    let columns = (WIDTH - LEGEND_WIDTH) as usize;
    let mut entries = Vec::new();
    for (i, s) in p.series.iter().enumerate() {
        let c = color(i);
        let xs: Vec<f64> = s.x.iter().map(|&x| tx(x)).collect();
        let (dx, dy) = match s.mark {
            Mark::Line | Mark::Dashed => decimate(&xs, &s.y, columns),
            // scattered points: every k-th, at most 1500
            _ => {
                let k = xs.len().div_ceil(1500).max(1);
                (xs.iter().step_by(k).copied().collect(), s.y.iter().step_by(k).copied().collect())
            }
        };
        let pts: Vec<(f64, f64)> = dx.into_iter().zip(dy).filter(|(x, y)| x.is_finite() && y.is_finite()).collect();
        match s.mark {
            // plotters joins a thick bitmap polyline with unlimited miters: a sharp reversal of a
            // decimated series draws a long spike (and a gap beside it), so the bitmap gets the
            // segments one by one, without joins; the SVG's polyline is drawn by the viewer
            Mark::Line if bitmap => chart
                .draw_series(pts.windows(2).map(|w| PathElement::new(vec![w[0], w[1]], c.stroke_width(2))))
                .map_err(e)?,
            Mark::Line => chart.draw_series(LineSeries::new(pts, c.stroke_width(2))).map_err(e)?,
            Mark::Dashed => chart.draw_series(DashedLineSeries::new(pts, 8, 5, c.stroke_width(2))).map_err(e)?,
            Mark::Points => chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, c.filled()))).map_err(e)?,
            Mark::LinePoints => {
                chart.draw_series(LineSeries::new(pts.clone(), c.stroke_width(1))).map_err(e)?;
                chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, c.filled()))).map_err(e)?
            }
        };
        if !s.name.is_empty() {
            entries.push((s.name.clone(), c, matches!(s.mark, Mark::Points)));
        }
    }
    draw_legend(&legend, &entries)
}

fn draw_all<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, panels: &[Panel], bitmap: bool) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(FigureError::draw)?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (a, p) in areas.iter().zip(panels) {
        draw_panel(a, p, bitmap)?;
    }
    root.present().map_err(FigureError::draw)
}

/// Writes `<stem>.svg` and `<stem>.png` (each under a temporary name, then renamed).
pub fn save(stem: &Path, panels: &[Panel]) -> Result<(), FigureError> {
    register_font();
    let size = (WIDTH, PANEL_HEIGHT * panels.len().max(1) as u32);
    let mut svg = String::new();
    draw_all(SVGBackend::with_string(&mut svg, size).into_drawing_area(), panels, false)?;
    let svg_path = stem.with_extension("svg");
    write_atomic(&svg_path, svg.as_bytes())?;
    let png_path = stem.with_extension("png");
    let dir = png_path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| FigureError::Io { file: dir.to_path_buf(), source: e })?;
    let name = png_path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.partial.png"));
    draw_all(BitMapBackend::new(&tmp, size).into_drawing_area(), panels, true)?;
    std::fs::rename(&tmp, &png_path).map_err(|e| FigureError::Io { file: png_path.clone(), source: e })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_extremes_and_the_ends() {
        let x: Vec<f64> = (0..100_000).map(|i| i as f64 * 1e-3).collect();
        let y: Vec<f64> =
            x.iter().map(|t| (7.0 * t).sin() + if (t - 42.123).abs() < 1e-9 { 5.0 } else { 0.0 }).collect();
        let (dx, dy) = decimate(&x, &y, 500);
        assert!(dx.len() <= 1002, "{}", dx.len());
        assert_eq!((dx[0], *dx.last().unwrap()), (0.0, 99.999));
        let ymax = dy.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        assert!((ymax - y.iter().cloned().fold(f64::NEG_INFINITY, f64::max)).abs() < 1e-12);
        assert!(dx.windows(2).all(|w| w[0] <= w[1]));
    }
}

#[cfg(test)]
mod tick_tests {
    use super::tick_format;

    #[test]
    fn tick_labels_carry_the_decimals_the_spacing_needs_and_no_negative_zero() {
        let f = tick_format(200.0, 400.0);
        assert_eq!((f(&260.0), f(&-0.0)), ("260".to_string(), "0".to_string()));
        let f = tick_format(-0.5, 0.5);
        assert_eq!((f(&-0.1), f(&-0.0), f(&-0.00001)), ("-0.1".to_string(), "0.0".to_string(), "0.0".to_string()));
        let f = tick_format(0.0, 2e6);
        assert_eq!(f(&1.5e6), "1.5e6");
    }
}
