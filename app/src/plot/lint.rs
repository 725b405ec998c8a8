//! Print checks on a drawn figure: every text at least 1/50 of the figure's height (at least
//! [`PRINT_MIN_PT`] times the font scale when laid out for print), and no legend over the data.

use super::{Figure, Layers, PRINT_DPI, PRINT_MIN_PT, Sizing, raster, svg};

/// Pixels of clearance a legend keeps from the data.
const CLEARANCE: usize = 3;

/// What keeps `figure` from print: text smaller than 1/50 of its height (the SVG's font sizes),
/// and legends that touch the data. A legend's pixels are those that change when it is left
/// out, the data's those that change when it is left out; no data pixel may lie within
/// `CLEARANCE` of a legend pixel. Empty when the figure passes.
pub fn lint(figure: &impl Figure) -> Vec<String> {
    lint_sized(figure, &Sizing::default())
}

/// [`lint`] of the figure as `sizing` draws it; laid out for print, its text must be at least
/// [`PRINT_MIN_PT`] times the font scale at the printed width.
pub fn lint_sized(figure: &impl Figure, sizing: &Sizing) -> Vec<String> {
    let ((w, h), text) = sizing.canvas(figure);
    let mut problems = Vec::new();
    let min_em = match sizing.width_in {
        None => f64::from(h) / 50.0,
        Some(_) => PRINT_MIN_PT * sizing.font_scale * PRINT_DPI / 72.0,
    };
    match svg(figure, sizing) {
        Ok(text) => {
            let sizes = font_sizes(&text);
            if sizes.is_empty() {
                problems.push("no text".to_string());
            }
            if let Some(small) = sizes.iter().copied().reduce(f64::min)
                && small < min_em
            {
                problems.push(format!(
                    "text {small:.1} px on a {h} px figure (at least {min_em:.1})"
                ));
            }
        }
        Err(e) => problems.push(format!("cannot draw the SVG: {}", e.0)),
    }
    let all = Layers::all(text, sizing.width_in.is_some());
    let drawn = [
        all,
        Layers {
            legend: false,
            ..all
        },
        Layers { data: false, ..all },
    ]
    .map(|l| raster(figure, (w, h), &l));
    let [Ok(full), Ok(no_legend), Ok(no_data)] = drawn else {
        problems.push("cannot draw the PNG".to_string());
        return problems;
    };
    let (w, h) = (w as usize, h as usize);
    let differs = |other: &[u8]| -> Vec<bool> {
        full.chunks(3)
            .zip(other.chunks(3))
            .map(|(a, b)| a != b)
            .collect()
    };
    let legend = differs(&no_legend);
    let data = differs(&no_data);
    // Mark every pixel within the clearance of a legend pixel.
    let mut near = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            if legend[y * w + x] {
                for yy in y.saturating_sub(CLEARANCE)..(y + CLEARANCE + 1).min(h) {
                    for xx in x.saturating_sub(CLEARANCE)..(x + CLEARANCE + 1).min(w) {
                        near[yy * w + xx] = true;
                    }
                }
            }
        }
    }
    if let Some(i) = (0..w * h).find(|&i| near[i] && data[i]) {
        problems.push(format!(
            "a legend touches the data at ({}, {}) px",
            i % w,
            i / w
        ));
    }
    problems
}

/// The em sizes of every text element of an SVG written by plotters.
fn font_sizes(svg: &str) -> Vec<f64> {
    svg.split("font-size=\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next()?.parse().ok())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::{DrawError, FONT, Figure, Layers, Range};
    use plotters::coord::Shift;
    use plotters::prelude::*;

    /// A diagonal line with plotters' own legend box in the corner it runs through, at a given
    /// text size.
    struct Diagonal {
        text: f64,
        legend_inside: bool,
    }

    impl Figure for Diagonal {
        fn size(&self) -> (u32, u32) {
            (400, 300)
        }
        fn panels(&self) -> Vec<(Range, Range)> {
            vec![]
        }
        fn draw<DB: DrawingBackend>(
            &self,
            root: &DrawingArea<DB, Shift>,
            layers: &Layers,
        ) -> Result<(), DrawError> {
            root.fill(&WHITE)?;
            let (plot, side) = root.split_horizontally(300);
            let mut c = ChartBuilder::on(&plot)
                .margin(5)
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
            if layers.data {
                c.draw_series(LineSeries::new([(0.0, 0.0), (1.0, 1.0)], BLUE))?
                    .label("line")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 10, y)], BLUE));
            }
            if layers.legend {
                if self.legend_inside {
                    c.configure_series_labels()
                        .position(SeriesLabelPosition::UpperRight)
                        .background_style(WHITE)
                        .label_font((FONT, self.text))
                        .draw()?;
                } else {
                    side.draw(&Text::new("line", (5, 5), (FONT, self.text)))?;
                }
            }
            Ok(())
        }
    }

    #[test]
    fn small_text_and_a_legend_on_the_data_are_found() {
        // 300 px tall: text must be 6 px; plotters size 12.4 is a 10 px em.
        let good = Diagonal {
            text: 12.4,
            legend_inside: false,
        };
        assert_eq!(super::lint(&good), Vec::<String>::new());
        let small = Diagonal {
            text: 6.2,
            legend_inside: false,
        };
        let p = super::lint(&small);
        assert!(p.len() == 1 && p[0].starts_with("text 5.0 px"), "{p:?}");
        let over = Diagonal {
            text: 12.4,
            legend_inside: true,
        };
        let p = super::lint(&over);
        assert!(
            p.len() == 1 && p[0].starts_with("a legend touches"),
            "{p:?}"
        );
    }

    #[test]
    fn font_sizes_are_read_from_the_svg() {
        let svg = r#"<text font-size="16.5" x="1">a</text><text x="2" font-size="20">b</text>"#;
        assert_eq!(super::font_sizes(svg), vec![16.5, 20.0]);
    }
}
