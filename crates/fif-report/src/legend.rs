//! Legends drawn in their own column to the right of the plot, never over the data.
//!
//! A figure reserves [`width`] pixels for the legend beside its plotting area and draws the
//! entries there with [`draw`]. Entries whose series has nothing to draw say so in their label
//! (see [`Entry::label`]), so the legend never lists a curve the reader cannot find.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::figure::register_fonts;

/// Font size of legend labels (px).
pub const FONT: u32 = 14;
/// Height of one legend row (px).
pub const ROW: i32 = 22;
/// Length of a line swatch (px).
const SWATCH: i32 = 24;
/// Space between the swatch and the label, and around the column (px).
const GAP: i32 = 8;

/// How an entry's swatch looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Swatch {
    /// A line of this colour and stroke width; dashed when `dashed`.
    Line {
        /// Colour.
        colour: RGBColor,
        /// Stroke width (px).
        width: u32,
        /// Dashed.
        dashed: bool,
    },
    /// A filled dot of this colour.
    Dot(RGBColor),
    /// A ring (unfilled circle) of this colour.
    Ring(RGBColor),
}

/// One legend row.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The series' name.
    pub name: String,
    /// Its swatch.
    pub swatch: Swatch,
    /// How many elements of the series are drawn (0: the label says "no data").
    pub drawn: usize,
}

impl Entry {
    /// The text shown: the name, with " (no data)" when nothing of the series is drawn.
    pub fn label(&self) -> String {
        if self.drawn == 0 {
            format!("{} (no data)", self.name)
        } else {
            self.name.clone()
        }
    }
}

/// The pixel width of the legend column for `entries` (0 without entries).
pub fn width(entries: &[Entry]) -> u32 {
    register_fonts();
    if entries.is_empty() {
        return 0;
    }
    let font = ("sans-serif", FONT).into_font();
    let text = entries
        .iter()
        .map(|e| font.box_size(&e.label()).map_or(0, |b| b.0))
        .max()
        .unwrap_or(0);
    text + (SWATCH + 3 * GAP) as u32 + 4
}

/// Draws `entries` top-down into `area` (the legend column), framed.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    top: i32,
) -> Result<(), String> {
    if entries.is_empty() {
        return Ok(());
    }
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (w, _) = area.dim_in_pixel();
    let h = ROW * entries.len() as i32 + GAP;
    area.draw(&Rectangle::new(
        [(2, top), (w as i32 - 2, top + h)],
        BLACK.stroke_width(1),
    ))
    .map_err(s)?;
    let font = ("sans-serif", FONT).into_font().color(&BLACK);
    for (i, e) in entries.iter().enumerate() {
        let y = top + GAP / 2 + ROW * i as i32 + ROW / 2;
        let x0 = 2 + GAP;
        match e.swatch {
            Swatch::Line {
                colour,
                width,
                dashed,
            } => {
                let style = colour.stroke_width(width);
                if dashed {
                    for k in 0..3 {
                        let a = x0 + k * 9;
                        area.draw(&PathElement::new(vec![(a, y), (a + 5, y)], style))
                            .map_err(s)?;
                    }
                } else {
                    area.draw(&PathElement::new(vec![(x0, y), (x0 + SWATCH, y)], style))
                        .map_err(s)?;
                }
            }
            Swatch::Dot(c) => area
                .draw(&Circle::new((x0 + SWATCH / 2, y), 4, c.filled()))
                .map_err(s)?,
            Swatch::Ring(c) => area
                .draw(&Circle::new((x0 + SWATCH / 2, y), 5, c.stroke_width(2)))
                .map_err(s)?,
        }
        let pos = plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Center,
        );
        area.draw(&Text::new(
            e.label(),
            (x0 + SWATCH + GAP, y),
            font.clone().pos(pos),
        ))
        .map_err(s)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_series_say_so_and_the_column_fits_the_longest_label() {
        let dot = Swatch::Dot(BLACK);
        let e = |n: &str, drawn| Entry {
            name: n.into(),
            swatch: dot,
            drawn,
        };
        assert_eq!(e("GP-det", 0).label(), "GP-det (no data)");
        assert_eq!(e("GP-det", 3).label(), "GP-det");
        let short = width(&[e("a", 1)]);
        let long = width(&[e("a", 1), e("a much longer series name", 1)]);
        assert!(long > short + 100, "{short} {long}");
        assert_eq!(width(&[]), 0);
    }
}
