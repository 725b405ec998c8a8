//! Figures laid out for print: at `[output] figure_width = "3.4in"` (one IEEE column) every
//! kind of figure the project draws (a run's time series, stick diagram, phase portrait and
//! amplitude schedule, each paper figure, a sweep's error map and histogram, the corner errors,
//! the comparison and the robustness curves) has no text under 8 pt, read from the SVG file as
//! written: its `font-size`s (pixels of the `viewBox`) scaled by the printed width in the
//! `width` attribute. The files are kept in `target/tmp/print_figures/` to be looked at.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use underarm::experiment::Experiment;
use underarm::plot::{self, Comparison, CornerErrors, RunInfo, Sizing, Window};
use underarm::robustness::{Family, RobustnessSpec};
use underarm::scene::sweep::GridValue::Float;
use underarm::scene::{Engine, Scene};
use underarm::sweep::{Row, SweepResult};

/// One IEEE column.
const COLUMN: &str = "[output]\nfigure_width = \"3.4in\"\n";

/// Scenes whose runs give every run figure and every paper figure, and a brake that slips.
const SCENES: &[&str] = &[
    "scenes/default.toml",
    "scenes/arai/step_law5.toml",
    "scenes/arai/step_law8.toml",
    "scenes/arai/track.toml",
    "scenes/hong/averaging_4pi.toml",
    "scenes/hong/averaging_2rad.toml",
    "scenes/hong/pattern1.toml",
    "scenes/hong/free_0p4.toml",
    "scenes/hong/averaging_passive.toml",
    "scenes/hong/passive_compensated.toml",
    "scenes/hong/passive_20_30.toml",
    "scenes/brake_bang_bang.toml",
];

/// `file` with its `[output]` table's `figure_width` set to one column (the key as a user
/// writes it, so the scene loader reads it).
fn in_a_column(file: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let text = if text.contains("[output]\n") {
        text.replacen("[output]\n", COLUMN, 1)
    } else {
        format!("{text}\n{COLUMN}")
    };
    Scene::parse(file, &text, path.parent().unwrap()).unwrap_or_else(|e| panic!("{e}"))
}

/// The smallest text of an SVG as printed, pt: its font sizes (in `viewBox` pixels) times the
/// printed width (the `width` attribute, inches) over the `viewBox` width.
fn smallest_pt(svg: &str) -> f64 {
    let attribute = |name: &str| -> &str {
        let start = svg.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        &svg[start..start + svg[start..].find('"').unwrap()]
    };
    let inches: f64 = attribute("width")
        .strip_suffix("in")
        .unwrap()
        .parse()
        .unwrap();
    let view_w: f64 = attribute("viewBox")
        .split(' ')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    let sizes: Vec<f64> = svg
        .split("font-size=\"")
        .skip(1)
        .map(|rest| rest.split('"').next().unwrap().parse().unwrap())
        .collect();
    assert!(!sizes.is_empty(), "no text");
    let px = sizes.into_iter().fold(f64::INFINITY, f64::min);
    px * inches * 72.0 / view_w
}

/// Each SVG among `files` with its smallest text, pt.
fn measured(files: &[PathBuf]) -> Vec<(String, f64)> {
    files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "svg"))
        .map(|f| {
            let svg = std::fs::read_to_string(f).unwrap();
            let name = f.file_name().unwrap().to_string_lossy().into_owned();
            (name, smallest_pt(&svg))
        })
        .collect()
}

fn fresh(dir: &Path) -> PathBuf {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).unwrap();
    dir.to_path_buf()
}

#[test]
fn every_figure_in_a_column_has_text_of_8_pt_or_more() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("print_figures");
    let mut sizes: Vec<(String, f64)> = Vec::new();
    let mut problems = Vec::new();
    let column = Sizing {
        width_in: Some(3.4),
        font_scale: 1.0,
    };
    let mut comparison = Vec::new();
    for file in SCENES {
        let scene = in_a_column(file);
        assert_eq!(Sizing::of(&scene.output), column, "{file}");
        let result = Experiment::new(&scene).unwrap().run();
        let info = RunInfo::of_run(&result, Window::default());
        for (stem, figure) in plot::run_figures(&info, &result.trace) {
            for p in plot::lint_sized(&figure, &column) {
                problems.push(format!("{file}: {stem}: {p}"));
            }
        }
        let dir = fresh(&out.join(file.replace('/', "_")));
        let files = plot::write_plots(&dir, &info, &result.trace).unwrap();
        sizes.extend(
            measured(&files)
                .into_iter()
                .map(|(n, pt)| (format!("{file}: {n}"), pt)),
        );
        if comparison.len() < 2 && file.contains("step_law") {
            comparison.push(result);
        }
    }

    // The comparison of two runs side by side.
    let figure = Comparison::new(
        "Arai's step response: feedback (5) and feedback (8)",
        &[("(a) law 5", &comparison[0]), ("(b) law 8", &comparison[1])],
    );
    let dir = fresh(&out.join("comparison"));
    problems.extend(plot::lint_sized(&figure, &column));
    let files = plot::write_sized(&figure, &dir, "comparison", &column).unwrap();
    sizes.extend(measured(&files));

    // A sweep's error map and histogram: a 7 x 6 grid like Arai's.
    let mut rows = Vec::new();
    for j in 0..6 {
        for i in 0..7 {
            let e = 1e-5 * (1.0 + f64::from(i * j)) * if (i + j) % 5 == 0 { 10.0 } else { 1.0 };
            rows.push(Row {
                run: rows.len(),
                point: vec![
                    ("controller.target.phi".into(), Float(f64::from(i) * 0.25)),
                    (
                        "controller.target.psi".into(),
                        Float(0.25 + f64::from(j) * 0.25),
                    ),
                ],
                values: vec![("final_error.psi".into(), e)],
                ..Row::default()
            });
        }
    }
    let sweep = SweepResult {
        scene: "arai-grid".into(),
        rows,
        columns: vec!["final_error.psi".into()],
        aggregates: vec![],
    };
    let dir = fresh(&out.join("sweep"));
    let files = plot::write_sweep_plots_sized(&dir, &sweep, &column).unwrap();
    assert_eq!(files.len(), 4, "{files:?}");
    sizes.extend(measured(&files));

    // Hong's corner errors.
    let figure = CornerErrors {
        title: "Fig. 11 against a wrong plant: final |psi error| per corner".into(),
        x_label: "corner of model_error_grid.toml".into(),
        series: vec![
            (
                "open loop".into(),
                vec![(3e-2, true), (2e-1, false), (5e-3, true)],
            ),
            (
                "per_period".into(),
                vec![(4e-4, true), (8e-4, true), (2e-5, true)],
            ),
        ],
        band: 1e-3,
        hollow: "not at rest".into(),
    };
    problems.extend(plot::lint_sized(&figure, &column));
    let dir = fresh(&out.join("corners"));
    let files = plot::write_sized(&figure, &dir, "model_error_grid", &column).unwrap();
    sizes.extend(measured(&files));

    // The robustness benchmark's curves (Fig. 8 on the analytic plant, one run a level).
    let mut scene = in_a_column("scenes/default.toml");
    scene.plant.engine = Engine::Analytic;
    let spec = RobustnessSpec {
        runs: Some(1),
        families: Some(vec![Family::EncoderNoise, Family::ControlDelay]),
        levels: BTreeMap::from([
            (Family::EncoderNoise, vec![0.0, 1.0]),
            (Family::ControlDelay, vec![0.0, 1.0]),
        ]),
        band: None,
    };
    let dir = fresh(&out.join("robustness"));
    let (_, files) =
        underarm::robustness::write(&scene, &spec, None, &dir, &underarm::progress::Silent)
            .unwrap();
    sizes.extend(measured(&files));

    assert!(problems.is_empty(), "{}", problems.join("\n"));
    let (smallest, pt) = sizes
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
        .clone();
    println!(
        "{} figures; the smallest text is {pt:.2} pt, in {smallest}",
        sizes.len()
    );
    for (name, pt) in &sizes {
        assert!(*pt >= 8.0, "{name}: text of {pt:.2} pt");
    }
    // The README states the smallest text measured here, and where.
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let figure = smallest.rsplit(": ").next().unwrap();
    let stated = format!("{pt:.2} pt measured, in `{figure}`");
    assert!(
        readme.contains(&stated),
        "the README does not say `{stated}`"
    );
}

#[test]
fn two_columns_with_larger_text_keep_to_the_scale() {
    // "178mm" (two IEEE columns, 7 in) at font_scale 1.25: every text at least 10 pt, no legend
    // on the data.
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("print_figures_7in");
    for file in [
        "scenes/default.toml",
        "scenes/hong/passive_compensated.toml",
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        let text = std::fs::read_to_string(&path).unwrap().replacen(
            "[output]\n",
            "[output]\nfigure_width = \"178mm\"\nfont_scale = 1.25\n",
            1,
        );
        let scene =
            Scene::parse(file, &text, path.parent().unwrap()).unwrap_or_else(|e| panic!("{e}"));
        let sizing = Sizing::of(&scene.output);
        assert_eq!(sizing.font_scale, 1.25);
        assert!((sizing.width_in.unwrap() - 178.0 / 25.4).abs() < 1e-12);
        let result = Experiment::new(&scene).unwrap().run();
        let info = RunInfo::of_run(&result, Window::default());
        for (stem, figure) in plot::run_figures(&info, &result.trace) {
            let problems = plot::lint_sized(&figure, &sizing);
            assert!(problems.is_empty(), "{file}: {stem}: {problems:?}");
        }
        let dir = fresh(&out.join(file.replace('/', "_")));
        let files = plot::write_plots(&dir, &info, &result.trace).unwrap();
        for (name, pt) in measured(&files) {
            assert!(pt >= 10.0, "{file}: {name}: text of {pt:.2} pt");
        }
    }
}
