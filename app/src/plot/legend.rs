//! Legends drawn beside the plotting areas, never over the data.

use super::{DrawError, FONT, Layers, rgb};
use crate::style::Rgb;
use plotters::coord::Shift;
use plotters::prelude::*;

/// How an entry's sample looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Swatch {
    Line(Rgb),
    Dashed(Rgb),
    Dotted(Rgb),
    Dot(Rgb),
    /// A shaded band at this opacity.
    Band(Rgb, f64),
    /// Text only (a note such as a limit off the scale).
    None,
}

/// One legend entry.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Entry {
    pub(crate) label: String,
    pub(crate) swatch: Swatch,
}

impl Entry {
    pub(crate) fn new(label: impl Into<String>, swatch: Swatch) -> Entry {
        Entry {
            label: label.into(),
            swatch,
        }
    }
}

/// The width a legend column needs for `entries`, px (swatch, gap and the longest label at
/// about 0.6 em per character).
pub(crate) fn width(entries: &[Entry], layers: &Layers) -> u32 {
    let em = super::Text::em(layers.text.small);
    let chars = entries
        .iter()
        .map(|e| e.label.chars().count())
        .max()
        .unwrap_or(0);
    (em * (3.4 + 0.62 * chars as f64)).ceil() as u32
}

/// `area` split into the plots and, on the right, a legend column wide enough for `entries` (at
/// most half the width).
pub(crate) fn split<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    layers: &Layers,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let (w, _) = area.dim_in_pixel();
    area.split_horizontally(w - width(entries, layers).min(w / 2))
}

/// Draws `entries` top-down in `area` (a strip beside the plots), from `top` px.
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    top: i32,
    layers: &Layers,
) -> Result<(), DrawError> {
    if !layers.legend {
        return Ok(());
    }
    let size = layers.text.small;
    let em = super::Text::em(size);
    let line = (1.5 * em).round() as i32;
    let sw = (2.2 * em).round() as i32;
    let x0 = (0.4 * em).round() as i32;
    let style = (FONT, size).into_font().color(&BLACK);
    for (i, e) in entries.iter().enumerate() {
        let y = top + i as i32 * line + line / 2;
        let (a, b) = ((x0, y), (x0 + sw, y));
        match e.swatch {
            Swatch::Line(c) => {
                area.draw(&PathElement::new(vec![a, b], rgb(c).stroke_width(3)))?;
            }
            Swatch::Dashed(c) | Swatch::Dotted(c) => {
                let (on, off) = if matches!(e.swatch, Swatch::Dashed(_)) {
                    (8, 5)
                } else {
                    (3, 4)
                };
                let mut x = a.0;
                while x < b.0 {
                    let x1 = (x + on).min(b.0);
                    area.draw(&PathElement::new(
                        vec![(x, y), (x1, y)],
                        rgb(c).stroke_width(2),
                    ))?;
                    x = x1 + off;
                }
            }
            Swatch::Dot(c) => {
                area.draw(&Circle::new((x0 + sw / 2, y), 4, rgb(c).filled()))?;
            }
            Swatch::Band(c, alpha) => {
                area.draw(&Rectangle::new(
                    [(a.0, y - line / 3), (b.0, y + line / 3)],
                    rgb(c).mix(alpha).filled(),
                ))?;
            }
            Swatch::None => {}
        }
        area.draw(&Text::new(
            e.label.clone(),
            (x0 + sw + (0.5 * em) as i32, y - (0.6 * em) as i32),
            style.clone(),
        ))?;
    }
    Ok(())
}
