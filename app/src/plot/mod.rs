//! The papers' figures redrawn from a run, as PNG and SVG (plotters, bundled DejaVu Sans).
//!
//! Each figure is a value holding plain data (so the sweep and Hong code can build one from
//! whatever they computed) that draws itself on any plotters backend; [`write`] renders it to
//! `STEM.png` and `STEM.svg`. [`write_run_plots`] picks the figures a run's trace supports.

pub(crate) mod axis;
mod histogram;
pub(crate) mod phase;
mod run;
mod schedule;
pub(crate) mod series;
mod stick;
mod sweep_map;
mod sweep_plots;

pub use axis::{Range, decimate};
pub use histogram::Histogram;
pub use phase::{PhasePortrait, once_per_period};
pub use run::{RunInfo, write_plots, write_run_plots};
pub use schedule::AmplitudeSchedule;
pub use series::TimeSeries;
pub use stick::{StickDiagram, sample_every};
pub use sweep_map::ErrorMap;
pub use sweep_plots::write_sweep_plots;

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot draw {stem}: {message}")]
    Draw { stem: String, message: String },
}

/// A drawing failure inside a figure (the backend's error, as text).
#[derive(Debug)]
pub struct DrawError(String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        DrawError(e.to_string())
    }
}

/// A figure: its size in pixels, the axes it chose (one per panel, for checking) and how to
/// draw it.
pub trait Figure {
    fn size(&self) -> (u32, u32);
    fn panels(&self) -> Vec<(Range, Range)>;
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>;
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

/// Renders `figure` to `DIR/STEM.png` and `DIR/STEM.svg`; returns both paths.
pub fn write(figure: &impl Figure, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
    register_font();
    let (w, h) = figure.size();
    let draw_err = |e: DrawError| PlotError::Draw {
        stem: stem.to_string(),
        message: e.0,
    };

    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        figure.draw(&root).map_err(draw_err)?;
        root.present().map_err(|e| draw_err(e.into()))?;
    }
    let png_path = dir.join(format!("{stem}.png"));
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PlotError::Io { path, source }
    };
    let png = encode_png(&rgb, w, h);
    crate::output::write_new(&png_path, |f| f.write_all(&png)).map_err(io(&png_path))?;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        figure.draw(&root).map_err(draw_err)?;
        root.present().map_err(|e| draw_err(e.into()))?;
    }
    let svg_path = dir.join(format!("{stem}.svg"));
    crate::output::write_new(&svg_path, |f| f.write_all(svg.as_bytes())).map_err(io(&svg_path))?;
    Ok(vec![png_path, svg_path])
}

/// An 8-bit RGB PNG in memory.
pub fn encode_png(rgb: &[u8], w: u32, h: u32) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    // Writing to a Vec cannot fail, and the buffer has the size the header states.
    let mut writer = enc.write_header().expect("PNG header to memory");
    writer.write_image_data(rgb).expect("PNG data to memory");
    writer.finish().expect("PNG end to memory");
    out
}

pub(crate) fn rgb(c: crate::style::Rgb) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// The common chart frame: caption, label areas and a light mesh.
pub(crate) fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x: &Range,
    y: &Range,
) -> Result<
    ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    DrawError,
> {
    Ok(ChartBuilder::on(area)
        .caption(caption, (FONT, 18))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(60)
        .build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)?)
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
