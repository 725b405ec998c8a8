//! The command line: `run`, `check`, `bench`.

use crate::experiment::Experiment;
use crate::output;
use crate::scene::Scene;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "underarm",
    version,
    about = "Experiments on underactuated planar arms"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a scene (the embedded default if none) and write trace.csv and summary.json.
    Run {
        scene: Option<PathBuf>,
        /// Output folder (default: the scene's `[output] dir`, else out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Check scenes without running them.
    Check {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
    },
    /// Measure plant and end-to-end speed.
    Bench {
        /// Shorter runs (a smoke check of the benchmark itself).
        #[arg(long)]
        quick: bool,
    },
}

/// Exit status for bad input (a scene that does not parse or check, or a refused plan).
pub const EXIT_BAD_INPUT: u8 = 2;

pub fn main_with(cli: Cli) -> ExitCode {
    match cli.command.unwrap_or(Command::Run {
        scene: None,
        out: None,
    }) {
        Command::Run { scene, out } => run(scene.as_deref(), out),
        Command::Check { scenes } => check(&scenes),
        Command::Bench { quick } => {
            crate::bench::run(quick);
            ExitCode::SUCCESS
        }
    }
}

pub fn load(scene: Option<&Path>) -> Result<Scene, ExitCode> {
    match scene {
        None => Ok(Scene::default_scene()),
        Some(path) => Scene::load(path).map_err(|e| {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_BAD_INPUT)
        }),
    }
}

fn run(path: Option<&Path>, out: Option<PathBuf>) -> ExitCode {
    let scene = match load(path) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let dir = out
        .or_else(|| scene.output_dir.clone())
        .unwrap_or_else(|| PathBuf::from("out").join(&scene.name));
    let experiment = match Experiment::new(&scene) {
        Ok(e) => e,
        Err(why) => {
            eprintln!("error: {}: plan refused: {why}", scene.file);
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    if path.is_none() {
        println!(
            "running the default scene `{}` (give a scene file to run another)",
            scene.name
        );
    }
    let result = experiment.run();
    if let Err(e) = output::write_run(&dir, &result) {
        eprintln!("error: cannot write the results to {}: {e}", dir.display());
        return ExitCode::FAILURE;
    }
    let s = &result.final_state;
    println!(
        "{}: {} steps in {:.3} s wall; final phi = {:.6} rad, psi = {:.6} rad; peak torque {:.3} N m{}",
        scene.name,
        result.trace.samples.len(),
        result.wall_time,
        s.phi,
        s.psi,
        result.peak_torque,
        if result.first_slip.is_some() {
            "; the brake slipped"
        } else {
            ""
        }
    );
    println!(
        "results: {}/trace.csv, {}/summary.json",
        dir.display(),
        dir.display()
    );
    match &result.divergence {
        Some(d) => {
            eprintln!(
                "error: {}: {d}; the trace up to that point is kept",
                scene.file
            );
            ExitCode::FAILURE
        }
        None => ExitCode::SUCCESS,
    }
}

fn check(paths: &[PathBuf]) -> ExitCode {
    let mut bad = 0;
    for path in paths {
        let outcome = Scene::load(path)
            .map_err(|e| e.to_string())
            .and_then(|scene| {
                Experiment::new(&scene)
                    .map(|_| ())
                    .map_err(|why| format!("{}: plan refused: {why}", path.display()))
            });
        match outcome {
            Ok(()) => println!("ok: {}", path.display()),
            Err(e) => {
                eprintln!("error: {e}");
                bad += 1;
            }
        }
    }
    if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_BAD_INPUT)
    }
}
