//! Every figure the paper scenes give is fit for print: text at least 1/50 of the figure's
//! height, no legend over the data (`plot::lint`), and each scene's paper figure is written as
//! PNG and SVG under the paper's name. The figures are kept in the test's target folder
//! (`target/tmp/figures/`) to be looked at.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::Path;
use underarm::experiment::Experiment;
use underarm::plot::{self, RunInfo, Window};
use underarm::scene::Scene;

/// Each scene and the paper figure it names.
const SCENES: &[(&str, &str)] = &[
    ("scenes/default.toml", "arai_fig8"),
    ("scenes/arai/step_law5.toml", "arai_fig6a"),
    ("scenes/arai/step_law8.toml", "arai_fig6b"),
    ("scenes/arai/track.toml", "arai_fig7"),
    ("scenes/hong/averaging_4pi.toml", "hong_fig2"),
    ("scenes/hong/averaging_2rad.toml", "hong_fig4"),
    ("scenes/hong/pattern1.toml", "hong_fig7"),
    ("scenes/hong/free_0p4.toml", "hong_fig8"),
    ("scenes/hong/averaging_passive.toml", "hong_fig9"),
    ("scenes/hong/passive_compensated.toml", "hong_fig10"),
    ("scenes/hong/passive_20_30.toml", "hong_fig11"),
];

#[test]
fn every_run_figure_is_print_ready() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures");
    let mut problems = Vec::new();
    for (file, paper) in SCENES {
        let scene = Scene::load(&root.join(file)).unwrap();
        assert_eq!(
            scene.output.figure.map(|f| f.name()),
            Some(*paper),
            "{file} names its figure"
        );
        let result = Experiment::new(&scene).unwrap().run();
        let info = RunInfo::of_run(&result, Window::default());
        let figures = plot::run_figures(&info, &result.trace);
        assert!(figures.iter().any(|(stem, _)| stem == paper), "{file}");
        for (stem, figure) in &figures {
            for p in plot::lint(figure) {
                problems.push(format!("{file}: {stem}: {p}"));
            }
        }
        // Plots are written as new files, and two scenes share a name.
        let dir = out.join(&scene.name);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let written = plot::write_plots(&dir, &info, &result.trace).unwrap();
        for ext in ["png", "svg"] {
            let path = dir.join(format!("{paper}.{ext}"));
            assert!(written.contains(&path), "{}", path.display());
            assert!(std::fs::metadata(&path).unwrap().len() > 5000);
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
