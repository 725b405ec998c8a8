//! Fuzzing the loader and the runner: mutated scenes (the shipped ones and the reproducers of
//! tests/repro/) never panic, abort or hang: each loads or is refused with a message, and what
//! loads builds its controller and runs its first control periods to a summary and a trace.
//! The cases are seeded (the same every run); `UNDERARM_FUZZ_CASES` sets how many (default 300),
//! `UNDERARM_FUZZ_SEED` another seed.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use underarm::experiment::Experiment;
use underarm::scene::Scene;

/// Values that have broken parsers and numerics before.
const NASTY: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1",
    "2",
    "0.5",
    "3.0000001",
    "1e-9",
    "1e-300",
    "5e-324",
    "1e6",
    "1e9",
    "1e15",
    "1e300",
    "-1e300",
    "1.7976931348623157e308",
    "-1.7976931348623157e308",
    "nan",
    "inf",
    "-inf",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "\"pi/0\"",
    "\"1e308 deg\"",
    "\"-2pi/3\"",
    "\"\"",
    "\"../x\"",
    "\"/dev/zero\"",
    "[]",
    "[1e300]",
    "[0, 0]",
    "{}",
    "true",
    "\"release\"",
    "\"passive\"",
    "\"analytic\"",
    "\"holding\"",
    "\"motor\"",
];

/// Lines inserted whole (`{}` takes a nasty value).
const INSERTS: &[&str] = &[
    "control_period = {}",
    "seed = {}",
    "[sweep]\nseeds = {}",
    "[sweep]\ngrid = { \"duration\" = [{}] }",
    "[sweep]\ngrid = { \"initial.psi\" = { from = 0, to = 1, step = {} } }",
    "[sensors]\nlowpass_hz = {}",
    "[plant]\nsubsteps = {}",
    "[plant]\nengine = \"analytic\"",
    "[brake]\ninitially = \"holding\"",
    "[arm.gear]\nstiffness = {}\ndamping = 3.0\nrotor_inertia = 0.1",
];

const FACTORS: &[f64] = &[
    2.0,
    0.5,
    1.5,
    10.0,
    0.1,
    1e3,
    1e-3,
    -1.0,
    0.0,
    1e100,
    1e-100,
    0.999_999_9,
];

#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the value after the `at`-th `= ` (mod their count) with a nasty one.
    Value {
        at: usize,
        value: usize,
    },
    /// Multiply the number after the `at`-th `= ` by a factor.
    Scale {
        at: usize,
        factor: usize,
    },
    Insert {
        line: usize,
        insert: usize,
        value: usize,
    },
    Delete {
        line: usize,
    },
    Duplicate {
        line: usize,
    },
    Truncate {
        at: usize,
    },
    Byte {
        at: usize,
        byte: u8,
    },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), 0..NASTY.len()).prop_map(|(at, value)| Mutation::Value { at, value }),
        6 => (any::<usize>(), 0..FACTORS.len()).prop_map(|(at, factor)| Mutation::Scale { at, factor }),
        2 => (any::<usize>(), 0..INSERTS.len(), 0..NASTY.len())
            .prop_map(|(line, insert, value)| Mutation::Insert { line, insert, value }),
        1 => any::<usize>().prop_map(|line| Mutation::Delete { line }),
        1 => any::<usize>().prop_map(|line| Mutation::Duplicate { line }),
        1 => any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::Byte { at, byte }),
    ]
}

/// The byte range of the value after the `at`-th `= ` (mod their count): up to a `,`, `}`, a
/// comment or the line's end.
fn value_span(text: &str, at: usize) -> Option<(usize, usize)> {
    let starts: Vec<usize> = text.match_indices("= ").map(|(i, _)| i + 2).collect();
    let start = *starts.get(at % starts.len().max(1))?;
    let len = text[start..]
        .find([',', '}', '#', '\n'])
        .unwrap_or(text.len() - start);
    Some((start, start + len))
}

fn apply(text: &str, m: &Mutation) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let pick = |i: usize| i % lines.len().max(1);
    match *m {
        Mutation::Value { at, value } => match value_span(text, at) {
            Some((a, b)) => format!("{}{}{}", &text[..a], NASTY[value], &text[b..]),
            None => text.to_string(),
        },
        Mutation::Scale { at, factor } => match value_span(text, at) {
            Some((a, b)) => match text[a..b].trim().parse::<f64>() {
                Ok(x) => format!("{}{:e}{}", &text[..a], x * FACTORS[factor], &text[b..]),
                Err(_) => text.to_string(),
            },
            None => text.to_string(),
        },
        Mutation::Insert {
            line,
            insert,
            value,
        } => {
            let mut out = lines.clone();
            let new = INSERTS[insert].replace("{}", NASTY[value]);
            out.insert(pick(line).min(out.len()), &new);
            out.join("\n")
        }
        Mutation::Delete { line } => {
            let mut out = lines.clone();
            if !out.is_empty() {
                out.remove(pick(line));
            }
            out.join("\n")
        }
        Mutation::Duplicate { line } => {
            let mut out = lines.clone();
            if !out.is_empty() {
                let l = out[pick(line)];
                out.insert(pick(line), l);
            }
            out.join("\n")
        }
        Mutation::Truncate { at } => {
            let mut cut = at % (text.len() + 1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
        Mutation::Byte { at, byte } => {
            let mut bytes = text.as_bytes().to_vec();
            if !bytes.is_empty() {
                let i = at % bytes.len();
                bytes[i] = byte;
            }
            String::from_utf8_lossy(&bytes).into_owned()
        }
    }
}

/// Control periods each loaded case runs (the runner's loop, not the whole duration).
const STEPS: usize = 200;

/// How far a case got: refused at load, refused its plan, or ran.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reached {
    Refused,
    PlanRefused,
    Ran,
}

/// Loads, checks, builds and runs one mutated scene; any panic fails the case.
fn exercise(file: &str, text: &str, dir: &Path) -> Reached {
    let scene = match Scene::parse(file, text, dir) {
        Ok(s) => s,
        Err(e) => {
            assert!(e.to_string().starts_with(file), "{e}");
            return Reached::Refused;
        }
    };
    let Ok(mut experiment) = Experiment::new(&scene) else {
        return Reached::PlanRefused;
    };
    let mut divergence = None;
    for _ in 0..STEPS {
        if experiment.is_done() {
            break;
        }
        if let Err(d) = experiment.step() {
            divergence = Some(d);
            break;
        }
    }
    let result = experiment.finish(0.0, divergence);
    let summary = underarm::output::summary(&result);
    serde_json::to_string(&summary).expect("the summary serializes");
    underarm::record::write_trace(&mut std::io::sink(), &result.trace, 1)
        .expect("a sink takes all");
    Reached::Ran
}

fn corpus() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut dirs = vec![root.join("scenes"), root.join("tests/repro")];
    let mut files = Vec::new();
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "toml") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

/// The slowest a single case may be: far over the slowest seen (a plan build), far under a hang.
const CASE_LIMIT: Duration = Duration::from_secs(20);

/// The case running and since when; a thread ends the test with the case's text when one runs
/// past [`CASE_LIMIT`] (a hang never returns to the runner).
fn watchdog() -> std::sync::Arc<std::sync::Mutex<Option<(Instant, String)>>> {
    let current = std::sync::Arc::new(std::sync::Mutex::new(None::<(Instant, String)>));
    let seen = current.clone();
    std::thread::spawn(move || {
        loop {
            std::thread::sleep(Duration::from_secs(1));
            if let Some((start, case)) = &*seen.lock().unwrap()
                && start.elapsed() > CASE_LIMIT
            {
                eprintln!("a case ran past {CASE_LIMIT:?}, a hang: {case}");
                std::process::exit(1);
            }
        }
    });
    current
}

#[test]
fn mutated_scenes_never_panic_or_hang() {
    let cases: u32 = std::env::var("UNDERARM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let seed: u8 = std::env::var("UNDERARM_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10);
    let corpus = corpus();
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let strategy = (0..corpus.len(), prop::collection::vec(mutation(), 1..3));
    let slowest = std::sync::Mutex::new((Duration::ZERO, String::new()));
    let reached = std::sync::Mutex::new(Vec::new());
    let current = watchdog();
    let outcome = runner.run(&strategy, |(i, mutations)| {
        let (path, text) = &corpus[i];
        let mutated = mutations.iter().fold(text.clone(), |t, m| apply(&t, m));
        let start = Instant::now();
        *current.lock().unwrap() = Some((start, format!("{}\n{mutated}", path.display())));
        let got = exercise("fuzzed.toml", &mutated, path.parent().unwrap());
        *current.lock().unwrap() = None;
        let took = start.elapsed();
        reached.lock().unwrap().push(got);
        let mut s = slowest.lock().unwrap();
        if took > s.0 {
            *s = (took, format!("{} with {mutations:?}", path.display()));
        }
        if took > CASE_LIMIT {
            return Err(TestCaseError::fail(format!("{took:?}: too slow")));
        }
        Ok(())
    });
    let (took, case) = slowest.into_inner().unwrap();
    let reached = reached.into_inner().unwrap();
    let count = |r| reached.iter().filter(|x| **x == r).count();
    let ran = count(Reached::Ran);
    println!(
        "{cases} cases: {} refused at load, {} plans refused, {ran} ran; slowest {took:?}: {case}",
        count(Reached::Refused),
        count(Reached::PlanRefused),
    );
    if let Err(e) = outcome {
        panic!("{e}");
    }
    // The mutations must leave enough scenes loadable for the runner to be fuzzed too.
    assert!(
        ran * 10 >= reached.len(),
        "only {ran} of {} cases ran",
        reached.len()
    );
}
