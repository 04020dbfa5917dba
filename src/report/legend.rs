//! A figure's legend column, shared by the line and bar plots and the heatmaps.

use super::error::FigureError;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Draws the legend of `entries` (name, colour, filled box or line) into its column.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor, bool)],
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| FigureError::draw(x);
    let style = ("sans-serif", 13).into_font().color(&BLACK);
    for (i, (name, c, filled)) in entries.iter().enumerate() {
        let y = 44 + 22 * i as i32;
        if *filled {
            area.draw(&Rectangle::new([(6, y - 6), (22, y + 6)], c.filled())).map_err(e)?;
        } else {
            area.draw(&PathElement::new(vec![(4, y), (24, y)], c.stroke_width(3))).map_err(e)?;
        }
        // long names are cut to the column
        let shown: String =
            if name.chars().count() > 24 { name.chars().take(23).chain(['…']).collect() } else { name.clone() };
        area.draw(&Text::new(shown, (30, y - 8), style.clone())).map_err(e)?;
    }
    Ok(())
}
