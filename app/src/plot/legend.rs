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
    (em * width_ems(entries)).ceil() as u32
}

/// [`width`] in ems of the smallest text.
pub(crate) fn width_ems(entries: &[Entry]) -> f64 {
    let chars = entries
        .iter()
        .map(|e| e.label.chars().count())
        .max()
        .unwrap_or(0);
    3.4 + 0.62 * chars as f64
}

/// The ems a legend of `entries` adds to a figure's height, laid out `wide` ems wide: none
/// beside the plots, its rows below them ([`split`]).
pub(crate) fn below_ems(entries: &[Entry], wide: f64) -> f64 {
    let entry = width_ems(entries);
    if entry <= BESIDE * wide {
        return 0.0;
    }
    let columns = ((wide / entry).floor() as usize).max(1);
    1.5 * entries.len().div_ceil(columns) as f64 + 1.5
}

/// A square-ish panel's legend laid out `wide` ems wide: the ems it takes beside the plot (none
/// when it goes below) and below it ([`below_ems`]).
pub(crate) fn side_and_below_ems(entries: &[Entry], wide: f64) -> (f64, f64) {
    let below = below_ems(entries, wide);
    let side = if below == 0.0 {
        width_ems(entries).min(0.5 * wide)
    } else {
        0.0
    };
    (side, below)
}

/// The most of a figure's width a legend column beside the plots may take when laid out for
/// print; a wider one goes below them, in columns (a printed column).
const BESIDE: f64 = 0.3;

/// Where a legend goes: its area and how many columns its entries fill.
pub(crate) struct Placed<DB: DrawingBackend> {
    pub(crate) area: DrawingArea<DB, Shift>,
    pub(crate) columns: usize,
}

/// Whether `entries` go beside plots `w` pixels wide: always on the screen, within [`BESIDE`]
/// for print.
pub(crate) fn fits_beside(entries: &[Entry], layers: &Layers, w: u32) -> bool {
    !layers.print || f64::from(width(entries, layers)) <= BESIDE * f64::from(w)
}

/// The height, px, of `entries` below plots `w` pixels wide: their rows and a margin.
pub(crate) fn height_below(entries: &[Entry], layers: &Layers, w: u32) -> u32 {
    let columns = (w / width(entries, layers).max(1)).max(1) as usize;
    let rows = entries.len().div_ceil(columns);
    let em = super::Text::em(layers.text.small);
    ((1.5 * em).round() * rows as f64 + 1.2 * layers.text.small).ceil() as u32
}

/// `area` split into the plots and a legend for `entries`: a column on the right (at most half
/// the width) where it fits ([`fits_beside`]), else rows below the plots.
pub(crate) fn split<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    layers: &Layers,
) -> (DrawingArea<DB, Shift>, Placed<DB>) {
    let (w, h) = area.dim_in_pixel();
    if fits_beside(entries, layers, w) {
        let (plots, side) = area.split_horizontally(w - width(entries, layers).min(w / 2));
        return (
            plots,
            Placed {
                area: side,
                columns: 1,
            },
        );
    }
    let below = height_below(entries, layers, w).min(h / 2);
    let (plots, legend) = area.split_vertically(h - below);
    let columns = (w / width(entries, layers).max(1)).max(1) as usize;
    (
        plots,
        Placed {
            area: legend,
            columns,
        },
    )
}

/// Draws `entries` in `placed`'s columns, from `top` px.
pub(crate) fn draw_placed<DB: DrawingBackend>(
    placed: &Placed<DB>,
    entries: &[Entry],
    top: i32,
    layers: &Layers,
) -> Result<(), DrawError> {
    draw_columns(&placed.area, entries, top, placed.columns, layers)
}

/// Draws `entries` top-down in `area` (a strip beside the plots), from `top` px.
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    top: i32,
    layers: &Layers,
) -> Result<(), DrawError> {
    draw_columns(area, entries, top, 1, layers)
}

/// Draws `entries` in `columns` columns of `area`, down each column, from `top` px.
pub(crate) fn draw_columns<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    top: i32,
    columns: usize,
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
    let columns = columns.max(1);
    let rows = entries.len().div_ceil(columns).max(1);
    let column_w = (area.dim_in_pixel().0 / columns as u32) as i32;
    for (i, e) in entries.iter().enumerate() {
        let (row, column) = ((i % rows) as i32, (i / rows) as i32);
        let y = top + row * line + line / 2;
        let x0 = x0 + column * column_w;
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
