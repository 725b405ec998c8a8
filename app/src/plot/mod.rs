//! The papers' figures redrawn from a run, as PNG and SVG (plotters, bundled DejaVu Sans).
//!
//! Each figure is a value holding plain data (so the sweep and Hong code can build one from
//! whatever they computed) that draws itself on any plotters backend; [`write()`] renders it to
//! `STEM.png` and `STEM.svg`. [`run_figures`] picks the figures a run's trace supports, and
//! [`lint`] checks that a figure is fit for print (text size, legends off the data).

pub mod axis;
mod comparison;
mod corners;
mod histogram;
mod legend;
mod lint;
mod paper;
mod paper_plot;
pub mod phase;
mod run;
mod run_info;
mod schedule;
pub mod series;
pub mod stick;
mod sweep_line;
mod sweep_map;
mod sweep_plots;
mod work_precision;

pub(crate) use axis::Range;
pub(crate) use axis::decimate;
pub use comparison::Comparison;
pub use corners::CornerErrors;
pub use histogram::Histogram;
pub use lint::{lint, lint_sized};
pub use paper_plot::PaperPlot;
pub(crate) use phase::PhasePortrait;
pub(crate) use phase::once_per_period;
pub use run::{AnyFigure, run_figures, write_plots, write_run_plots};
pub use run_info::RunInfo;
pub use schedule::AmplitudeSchedule;
pub use series::{Marks, TimeSeries, Window};
pub(crate) use stick::{StickDiagram, sample_every};
pub use sweep_line::ErrorLine;
pub use sweep_map::ErrorMap;
pub use sweep_plots::{write_sweep_plots, write_sweep_plots_sized};
pub use work_precision::{WorkPanel, WorkPoint, WorkPrecision, pareto};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The figure could not be drawn.
    #[error("cannot draw {stem}: {message}")]
    Draw {
        /// The figure's file stem.
        stem: String,
        /// The drawing backend's error.
        message: String,
    },
}

/// A drawing failure inside a figure (the backend's error, as text).
#[derive(Debug)]
pub struct DrawError(String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        DrawError(e.to_string())
    }
}

/// Text sizes, in plotters' units (the SVG font size is a size / 1.24).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Text {
    /// Tick labels, legends and notes: the smallest text.
    pub(crate) small: f64,
    /// Axis descriptions and panel titles.
    pub(crate) label: f64,
    pub(crate) title: f64,
}

impl Text {
    /// Text whose smallest em is `em` pixels, rounded up to a whole plotters size (the SVG
    /// backend writes some texts at their size's integer part).
    pub(crate) fn for_em(em: f64) -> Text {
        let small = (1.24 * em).ceil();
        Text {
            small,
            label: 1.1 * small,
            title: 1.25 * small,
        }
    }

    /// Every size times `k`.
    pub(crate) fn scaled(self, k: f64) -> Text {
        Text {
            small: k * self.small,
            label: k * self.label,
            title: k * self.title,
        }
    }

    /// For a figure `height` pixels tall: the smallest text's em is 1/47 of it (at least 13 px),
    /// readable when the figure is printed a column wide.
    pub(crate) fn for_height(height: u32) -> Text {
        let small = 1.24 * (f64::from(height) / 47.0).max(13.0);
        Text {
            small,
            label: 1.1 * small,
            title: 1.25 * small,
        }
    }

    /// The em size in pixels of text drawn at plotters size `size`.
    pub(crate) fn em(size: f64) -> f64 {
        size / 1.24
    }
}

/// What one drawing of a figure includes: the data (everything inside the plotting areas:
/// curves, shading, marks), the legends (outside them), and the text sizes for its height.
/// [`lint`] draws a figure without one or the other to find where each lands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layers {
    pub(crate) data: bool,
    pub(crate) legend: bool,
    pub(crate) text: Text,
    /// Laid out for print (`[output] figure_width`): titles wrap, panels over time share one
    /// time axis description.
    pub(crate) print: bool,
}

impl Layers {
    pub(crate) fn all(text: Text, print: bool) -> Layers {
        Layers {
            data: true,
            legend: true,
            text,
            print,
        }
    }
}

/// Pixels per inch of a figure laid out for print: the PNG's stated resolution.
pub const PRINT_DPI: f64 = 300.0;
/// The smallest text of a figure laid out for print at `font_scale = 1`, pt.
pub const PRINT_MIN_PT: f64 = 8.0;

/// How large a figure is drawn: `[output] figure_width` and `font_scale`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sizing {
    /// The printed width, inches; `None`: the figure's own size in pixels, for the screen.
    pub width_in: Option<f64>,
    /// Every text this many times its size.
    pub font_scale: f64,
}

impl Default for Sizing {
    fn default() -> Self {
        Sizing {
            width_in: None,
            font_scale: 1.0,
        }
    }
}

impl Sizing {
    /// The sizing a scene's `[output]` table asks for.
    pub fn of(output: &crate::scene::output::Settings) -> Sizing {
        Sizing {
            width_in: output.figure_width,
            font_scale: output.font_scale,
        }
    }

    /// The pixel size and the text of `figure`. For print the figure is `width_in` at
    /// [`PRINT_DPI`], its smallest text [`PRINT_MIN_PT`] times the font scale, and as tall as
    /// its [`Figure::print_ems`].
    pub(crate) fn canvas(&self, figure: &impl Figure) -> ((u32, u32), Text) {
        let (w, h) = figure.size();
        let Some(width_in) = self.width_in else {
            return ((w, h), Text::for_height(h).scaled(self.font_scale));
        };
        let text = Text::for_em(PRINT_MIN_PT * self.font_scale * PRINT_DPI / 72.0);
        let em = Text::em(text.small);
        let width = (width_in * PRINT_DPI).round().max(1.0);
        let height = (figure.print_ems(width / em) * em).round().max(1.0);
        ((width as u32, height as u32), text)
    }
}

/// A figure: its size in pixels, the axes it chose (one per panel, for checking) and how to
/// draw it.
pub trait Figure {
    /// The figure's size in pixels.
    fn size(&self) -> (u32, u32);
    /// The axes' ranges, one `(x, y)` pair per panel.
    fn panels(&self) -> Vec<(Range, Range)>;
    /// Draws the figure on `root`.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError>;
    /// Laid out for print `wide` ems wide (ems of the smallest text), how many ems tall the
    /// figure is; default: its screen height in ems, less by the square root of how much
    /// narrower it is in ems.
    fn print_ems(&self, wide: f64) -> f64 {
        narrowed_ems(self.size(), wide)
    }
}

/// Ems a figure's title takes, laid out for print.
pub(crate) const PRINT_TITLE_EMS: f64 = 3.0;
/// Ems a panel over time takes, laid out for print: its plot and the time axis below it.
pub(crate) const PRINT_PANEL_EMS: f64 = 10.0;
/// Ems a chart's axes take across: the y labels and the margins ([`chart`]).
pub(crate) const AXES_WIDE_EMS: f64 = 1.24 * (4.2 + 1.2);
/// Ems a chart's axes take down: the x labels and the margins ([`chart`]).
pub(crate) const AXES_TALL_EMS: f64 = 1.24 * (2.6 + 1.2);
/// A cell of a figure laid out for print narrower than this many ems stacks with the others
/// in one column.
pub(crate) const PRINT_CELL_EMS: f64 = 25.0;

/// Ems a cell's caption takes.
pub(crate) const CAPTION_EMS: f64 = 2.0;

/// Laid out for print, how many columns cells side by side take `wide` ems wide: `columns`, or
/// one where a cell would be narrower than [`PRINT_CELL_EMS`] (a printed column).
pub(crate) fn columns_for(columns: usize, wide: f64) -> usize {
    let columns = columns.max(1);
    if wide / columns as f64 >= PRINT_CELL_EMS {
        columns
    } else {
        1
    }
}

/// The ems of cells laid out in `columns` columns: each row as tall as its tallest cell.
pub(crate) fn rows_ems(cells: &[f64], columns: usize) -> f64 {
    cells
        .chunks(columns.max(1))
        .map(|row| row.iter().copied().fold(0.0, f64::max))
        .sum()
}

/// The height in ems of a figure `(w, h)` pixels on the screen when it is drawn `wide` ems
/// wide: its screen height in ems, less by the square root of how much narrower it is (a
/// column-wide figure keeps room for its panels).
pub(crate) fn narrowed_ems((w, h): (u32, u32), wide: f64) -> f64 {
    let em = Text::em(Text::for_height(h).small);
    let narrower = (wide / (f64::from(w) / em)).min(1.0);
    f64::from(h) / em * narrower.sqrt()
}

/// The family name under which the bundled font is registered.
pub(crate) const FONT: &str = "sans-serif";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
        // The bundled file is a valid TrueType font; a failure here is a build defect.
        let parsed = plotters::style::register_font(FONT, FontStyle::Normal, bytes);
        assert!(parsed.is_ok(), "the bundled DejaVu Sans does not parse");
    });
}

/// The figure drawn `(w, h)` pixels into an RGB buffer with the given layers.
pub(crate) fn raster(
    figure: &impl Figure,
    (w, h): (u32, u32),
    layers: &Layers,
) -> Result<Vec<u8>, DrawError> {
    register_font();
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        figure.draw(&root, layers)?;
        root.present()?;
    }
    Ok(rgb)
}

/// The figure as SVG text, sized as `sizing` asks; for print its `width` and `height` are
/// given in inches (the drawing keeps its pixel `viewBox`).
pub(crate) fn svg(figure: &impl Figure, sizing: &Sizing) -> Result<String, DrawError> {
    register_font();
    let ((w, h), text) = sizing.canvas(figure);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        figure.draw(&root, &Layers::all(text, sizing.width_in.is_some()))?;
        root.present()?;
    }
    if sizing.width_in.is_some() {
        let inches = |px: u32| f64::from(px) / PRINT_DPI;
        svg = svg.replacen(
            &format!("<svg width=\"{w}\" height=\"{h}\""),
            &format!(
                "<svg width=\"{:.3}in\" height=\"{:.3}in\"",
                inches(w),
                inches(h)
            ),
            1,
        );
    }
    Ok(svg)
}

/// Renders `figure` to `DIR/STEM.png` and `DIR/STEM.svg` at its screen size; returns both
/// paths.
pub fn write(figure: &impl Figure, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
    write_sized(figure, dir, stem, &Sizing::default())
}

/// [`write()`] sized as `sizing` asks (for print: the PNG states [`PRINT_DPI`]).
pub fn write_sized(
    figure: &impl Figure,
    dir: &Path,
    stem: &str,
    sizing: &Sizing,
) -> Result<Vec<PathBuf>, PlotError> {
    let ((w, h), text) = sizing.canvas(figure);
    let draw_err = |e: DrawError| PlotError::Draw {
        stem: stem.to_string(),
        message: e.0,
    };
    let rgb = raster(
        figure,
        (w, h),
        &Layers::all(text, sizing.width_in.is_some()),
    )
    .map_err(draw_err)?;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PlotError::Io { path, source }
    };
    let png_path = dir.join(format!("{stem}.png"));
    let dpi = sizing.width_in.map(|_| PRINT_DPI);
    let png = encode_png_at(&rgb, w, h, dpi);
    crate::safe_write::write_new(&png_path, |f| f.write_all(&png)).map_err(io(&png_path))?;
    let svg_path = dir.join(format!("{stem}.svg"));
    let svg = svg(figure, sizing).map_err(draw_err)?;
    crate::safe_write::write_new(&svg_path, |f| f.write_all(svg.as_bytes()))
        .map_err(io(&svg_path))?;
    Ok(vec![png_path, svg_path])
}

/// An 8-bit RGB PNG in memory.
pub(crate) fn encode_png(rgb: &[u8], w: u32, h: u32) -> Vec<u8> {
    encode_png_at(rgb, w, h, None)
}

/// [`encode_png`] stating `dpi` pixels per inch when given.
fn encode_png_at(rgb: &[u8], w: u32, h: u32, dpi: Option<f64>) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    if let Some(dpi) = dpi {
        let per_metre = (dpi / 0.0254).round() as u32;
        enc.set_pixel_dims(Some(png::PixelDimensions {
            xppu: per_metre,
            yppu: per_metre,
            unit: png::Unit::Meter,
        }));
    }
    // Writing to a Vec cannot fail, and the buffer has the size the header states.
    let mut writer = enc.write_header().expect("PNG header to memory");
    writer.write_image_data(rgb).expect("PNG data to memory");
    writer.finish().expect("PNG end to memory");
    out
}

/// A figure's page: `root` filled with the background, `title` above what is left for the panels,
/// its font made smaller where it would run wider than the page (a long scene name), but never
/// smaller than the smallest text: past that, and always for print, it is broken into lines.
pub(crate) fn page<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    layers: &Layers,
) -> Result<DrawingArea<DB, Shift>, DrawError> {
    root.fill(&rgb(crate::style::BACKGROUND))?;
    let size = layers.text.title;
    let width = |text: &str, size: f64| -> Result<f64, DrawError> {
        let (w, _) = root.estimate_text_size(text, &(FONT, size).into_text_style(root))?;
        Ok(f64::from(w))
    };
    let room = 0.96 * f64::from(root.dim_in_pixel().0);
    let wide = width(title, size)?;
    let shrunk = if wide > room {
        size * room / wide
    } else {
        size
    };
    if shrunk >= layers.text.small && !layers.print {
        return Ok(root.titled(title, (FONT, shrunk))?);
    }
    let size = if layers.print {
        size
    } else {
        layers.text.small
    };
    let mut lines: Vec<String> = Vec::new();
    for word in title.split(' ') {
        match lines.last_mut() {
            Some(line) if width(&format!("{line} {word}"), size)? <= room => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    let style = TextStyle::from((FONT, size).into_font())
        .color(&BLACK)
        .pos(text_anchor::Pos::new(
            text_anchor::HPos::Center,
            text_anchor::VPos::Top,
        ));
    let line = (1.2 * Text::em(size)).round() as i32;
    let pad = (0.4 * Text::em(size)).round() as i32;
    let centre = (root.dim_in_pixel().0 / 2) as i32;
    for (i, text) in lines.iter().enumerate() {
        root.draw(&plotters::element::Text::new(
            text.clone(),
            (centre, pad + i as i32 * line),
            style.clone(),
        ))?;
    }
    let top = 2 * pad + lines.len() as i32 * line;
    Ok(root.split_vertically(top).1)
}

pub(crate) fn rgb(c: crate::style::Rgb) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

pub(crate) type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The chart builder with margins and label areas sized for the text; an x axis without a
/// description (a panel over the shared time axis of the panels below it) keeps room for its
/// tick labels only.
fn builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    text: &Text,
    x_desc: bool,
    y_area: f64,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.margin(0.6 * text.small)
        .x_label_area_size(if x_desc { 2.6 } else { 1.5 } * text.small)
        .y_label_area_size(y_area);
    b
}

/// The y axis's label area, in units of the small text: its tick labels and description.
pub(crate) const Y_AREA_EM: f64 = 4.2;

/// The plotting area's size in pixels that [`chart`] leaves inside `area`.
pub(crate) fn plot_dims<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &Text,
) -> Result<(u32, u32), DrawError> {
    let c =
        builder(area, text, true, Y_AREA_EM * text.small).build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
    Ok(c.plotting_area().dim_in_pixel())
}

/// Tick labels on the y axis.
pub(crate) const Y_LABELS: usize = 5;
/// Ticks on a chart's x axis, at most.
pub(crate) const X_LABELS: usize = 6;

/// The common chart frame: optional caption, label areas sized for the text, and the axes
/// (tick labels, descriptions, a light mesh) drawn. A y range too narrow for plotters' labels
/// gets [`axis::Ticks`]' offsets, their common value written above the axis (the top margin
/// grown by a line for it).
pub(crate) fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x: (&Range, &str),
    y: (&Range, &str),
    text: &Text,
) -> Result<Chart<'a, DB>, DrawError> {
    chart_with(area, caption, x, y, text, TickLabels::default())
}

/// Tick-label formatters for [`chart_with`]; `None` keeps [`chart`]'s.
#[derive(Default)]
pub(crate) struct TickLabels<'f> {
    pub(crate) x: Option<&'f dyn Fn(&f64) -> String>,
    pub(crate) y: Option<&'f dyn Fn(&f64) -> String>,
}

/// [`chart`] with its tick labels written by `labels` (integer indices, powers of ten).
pub(crate) fn chart_with<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x: (&Range, &str),
    y: (&Range, &str),
    text: &Text,
    labels: TickLabels,
) -> Result<Chart<'a, DB>, DrawError> {
    let y_area = Y_AREA_EM * text.small;
    chart_counted(
        area,
        caption,
        x,
        y,
        text,
        labels,
        (X_LABELS, Y_LABELS),
        y_area,
    )
}

/// [`chart_with`] with at most `counts` ticks on x and y (one per category on an axis of
/// categories, at 0, 1, 2, ...) and a y label area `y_area` pixels wide.
#[allow(clippy::too_many_arguments)] // a chart's frame, each part its own
pub(crate) fn chart_counted<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    (x, x_desc): (&Range, &str),
    (y, y_desc): (&Range, &str),
    text: &Text,
    labels: TickLabels,
    (x_count, y_count): (usize, usize),
    y_area: f64,
) -> Result<Chart<'a, DB>, DrawError> {
    let ticks = axis::Ticks::new(*y, y_count);
    let offset = ticks.offset();
    let mut b = builder(area, text, !x_desc.is_empty(), y_area);
    if !caption.is_empty() {
        b.caption(caption, (FONT, text.label));
    }
    if offset.is_some() {
        b.margin_top(1.6 * text.small);
    }
    let mut c = b.build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)?;
    use plotters::coord::ranged1d::ValueFormatter;
    let plain = |v: &f64| plotters::coord::types::RangedCoordf64::format(v);
    let x_label = |v: &f64| axis::no_negative_zero(labels.x.map_or_else(|| plain(v), |f| f(v)));
    let y_label = |v: &f64| {
        axis::no_negative_zero(match labels.y {
            Some(f) => f(v),
            None => ticks.label(*v).unwrap_or_else(|| plain(v)),
        })
    };
    c.configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(x_count)
        .y_labels(y_count)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .label_style((FONT, text.small))
        .axis_desc_style((FONT, text.label))
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    if let Some(offset) = offset {
        let (left, top) = c.plotting_area().get_base_pixel();
        let (x0, y0) = area.get_base_pixel();
        let style = TextStyle::from((FONT, text.small).into_font())
            .color(&BLACK)
            .pos(text_anchor::Pos::new(
                text_anchor::HPos::Left,
                text_anchor::VPos::Bottom,
            ));
        let gap = (0.25 * text.small) as i32;
        area.draw(&plotters::element::Text::new(
            offset,
            (left - x0, top - y0 - gap),
            style,
        ))?;
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_figures_are_written_with_their_data_range() {
        let dir = std::env::temp_dir().join(format!("underarm-sweep-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let step = std::f64::consts::PI / 12.0;
        let x: Vec<f64> = (0..7).map(|i| i as f64 * step).collect();
        let y: Vec<f64> = (1..7).map(|i| i as f64 * step).collect();
        let error: Vec<f64> = (0..42)
            .map(|i| {
                if i == 9 {
                    f64::NAN
                } else {
                    1e-4 * (1.0 + i as f64)
                }
            })
            .collect();
        let map = ErrorMap {
            title: "PTP grid".into(),
            x_label: "phi_end [rad]".into(),
            y_label: "psi_end [rad]".into(),
            x,
            y,
            error,
            floor: 2.6e-4,
            ..ErrorMap::default()
        };
        let (mx, my) = map.panels()[0];
        assert!((mx.lo + 0.5 * step).abs() < 1e-12 && (mx.hi - 6.5 * step).abs() < 1e-12);
        assert!((my.lo - 0.5 * step).abs() < 1e-12 && (my.hi - 6.5 * step).abs() < 1e-12);
        let (lo, hi) = map.scale();
        assert!((lo - 2.6e-4f64.log10()).abs() < 1e-12 && (hi - 4.2e-3f64.log10()).abs() < 1e-12);

        let values: Vec<f64> = (0..100)
            .map(|i| 4.5e-4 + 1.7e-4 * ((i as f64 * 0.7).sin()))
            .collect();
        let hist = Histogram {
            title: "100 repetitions".into(),
            x_label: "|psi error| [rad]".into(),
            values: values.clone(),
            bins: 12,
            marks: vec![(2.6e-4, "encoder step".into())],
        };
        let (hx, hy) = hist.panels()[0];
        let (vmin, vmax) = values
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        let lo = vmin.min(2.6e-4); // the mark widens it
        let pad = axis::PAD * (vmax - lo);
        assert!(
            (hx.lo - (lo - pad)).abs() < 1e-15 && (hx.hi - (vmax + pad)).abs() < 1e-15,
            "{hx:?}"
        );
        assert_eq!(hist.counts().1.iter().sum::<usize>(), 100);
        assert!(hy.lo == 0.0 && hy.hi >= *hist.counts().1.iter().max().unwrap() as f64);

        assert_eq!(lint(&map), Vec::<String>::new());
        assert_eq!(lint(&hist), Vec::<String>::new());
        for (stem, paths) in [
            ("map", write(&map, &dir, "map").unwrap()),
            ("hist", write(&hist, &dir, "hist").unwrap()),
        ] {
            assert_eq!(paths.len(), 2, "{stem}");
            for p in paths {
                assert!(
                    std::fs::metadata(&p).unwrap().len() > 1000,
                    "{}",
                    p.display()
                );
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn png_round_trips() {
        let rgb: Vec<u8> = (0..4 * 3 * 3).map(|i| i as u8).collect();
        let bytes = encode_png(&rgb, 4, 3);
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (4, 3));
        assert_eq!(&buf[..rgb.len()], &rgb[..]);
    }
}
