//! A scatter-table heatmap: cells on H_s × period bins coloured by a utilisation (≤ 1 passes),
//! failing cells marked, empty cells left white.

use super::error::FigureError;
use super::legend::draw_legend;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One drawn cell.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatCell {
    /// Utilisation (may be infinite).
    pub value: f64,
    pub pass: bool,
    /// A run of the cell diverged.
    pub diverged: bool,
}

/// A heatmap: bin edges and a cell per [y bin][x bin] (`None`: empty).
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    pub x_edges: Vec<f64>,
    pub y_edges: Vec<f64>,
    pub cells: Vec<Vec<Option<HeatCell>>>,
}

fn mix(a: (u8, u8, u8), b: (u8, u8, u8), t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let m = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * t).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

/// The colour of utilisation `u`: pale green to yellow up to 1, orange to dark red from 1 to 2
/// and beyond, grey for a diverged run.
fn colour(c: &HeatCell) -> RGBColor {
    if c.diverged {
        return RGBColor(110, 110, 110);
    }
    if c.pass {
        mix((214, 239, 214), (250, 226, 110), c.value)
    } else {
        mix((244, 160, 90), (170, 25, 25), c.value - 1.0)
    }
}

/// Draws `h` into `plot` with its legend in `legend`.
pub fn draw<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    legend: &DrawingArea<DB, Shift>,
    title: &str,
    labels: (&str, &str),
    h: &Heatmap,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| FigureError::draw(x);
    let (x0, x1) = (h.x_edges[0], *h.x_edges.last().unwrap_or(&1.0));
    let (y0, y1) = (h.y_edges[0], *h.y_edges.last().unwrap_or(&1.0));
    let mut chart = ChartBuilder::on(plot)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    let text = ("sans-serif", 11).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Center));
    for (i, row) in h.cells.iter().enumerate() {
        for (j, c) in row.iter().enumerate() {
            let Some(c) = c else { continue };
            let (a, b) = ((h.x_edges[j], h.y_edges[i]), (h.x_edges[j + 1], h.y_edges[i + 1]));
            chart.draw_series(std::iter::once(Rectangle::new([a, b], colour(c).filled()))).map_err(e)?;
            chart.draw_series(std::iter::once(Rectangle::new([a, b], WHITE.stroke_width(1)))).map_err(e)?;
            // three significant digits up to 100; beyond, only that it is far off
            let value = match c.value {
                v if v < 10.0 => format!("{v:.2}"),
                v if v < 100.0 => format!("{v:.1}"),
                _ => "> 100".to_string(),
            };
            let label = match (c.diverged, c.pass) {
                (true, _) => "div.".to_string(),
                (false, true) => value,
                (false, false) => format!("× {value}"),
            };
            let style = if c.value > 1.6 { text.clone().color(&WHITE) } else { text.clone() };
            let centre = (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
            chart.draw_series(std::iter::once(Text::new(label, centre, style))).map_err(e)?;
        }
    }
    let entries = vec![
        ("pass: utilisation ≤ 1".to_string(), colour(&HeatCell { value: 0.5, pass: true, diverged: false }), true),
        ("fail (×)".to_string(), colour(&HeatCell { value: 1.5, pass: false, diverged: false }), true),
        ("diverged".to_string(), colour(&HeatCell { value: f64::INFINITY, pass: false, diverged: true }), true),
    ];
    draw_legend(legend, &entries)
}
