//! `cargo bench --bench robustness [SCENE...]`: the default benchmark of each scene (the six
//! of docs/robustness.md by default) timed once: wall time, the process's CPU time over it and
//! the machine's load average, so that a measurement on a shared machine can be read (CPU time
//! / cores is the wall time an idle machine would take).

use std::path::{Path, PathBuf};
use std::time::Instant;
use underarm::robustness::RobustnessSpec;
use underarm::scene::Scene;

const SCENES: &[&str] = &[
    "scenes/arai/ptp.toml",
    "scenes/arai/ptp_min_time.toml",
    "scenes/hong/pattern1.toml",
    "scenes/hong/passive_20_30.toml",
    "scenes/hong/pattern1_per_period.toml",
    "scenes/hong/passive_20_30_per_period.toml",
];

/// User plus system CPU time of this process so far, s.
#[allow(unsafe_code)] // getrusage: std has no safe form.
fn cpu_time() -> f64 {
    // SAFETY: getrusage writes into the zeroed struct it is given.
    let usage = unsafe {
        let mut u: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_SELF, &mut u);
        u
    };
    let secs = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    secs(usage.ru_utime) + secs(usage.ru_stime)
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let scenes: Vec<PathBuf> = if args.is_empty() {
        SCENES.iter().map(PathBuf::from).collect()
    } else {
        args.iter().map(PathBuf::from).collect()
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cores = rayon::current_num_threads();
    println!("default robustness benchmarks on {cores} threads:");
    for path in scenes {
        let scene = Scene::load(&root.join(&path)).unwrap_or_else(|e| panic!("{e}"));
        let spec = RobustnessSpec::of(&scene).unwrap_or_else(|e| panic!("{e}"));
        let out =
            std::env::temp_dir().join(format!("underarm-robustness-bench-{}", std::process::id()));
        let before = load_average();
        let (cpu0, start) = (cpu_time(), Instant::now());
        let (bench, _) =
            underarm::robustness::write(&scene, &spec, None, &out, &underarm::progress::Silent)
                .unwrap_or_else(|e| panic!("{e}"));
        let wall = start.elapsed().as_secs_f64();
        let cpu = cpu_time() - cpu0;
        let rows: usize = bench.cells.iter().map(|c| c.runs).sum();
        println!(
            "  {}: {rows} rows ({} per level) from {} runs, score {:.1} %: {wall:.1} s wall, \
             {cpu:.1} s CPU ({:.1} s on {cores} idle cores); load average {before} before, {} after",
            path.display(),
            bench.plan.runs,
            bench.runs_made,
            100.0 * bench.score(),
            cpu / cores as f64,
            load_average()
        );
        let _ = std::fs::remove_dir_all(&out);
    }
}
