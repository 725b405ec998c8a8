//! Every controller kind's per-period cost is bounded however long it runs: a controller that
//! kept a reading each period and went over them again (Arai's settling did, issue 25: 1.6 ms a
//! period at t = 1 360 s) holds memory that grows with the run, 8 bytes a period for a reading.
//! A counting allocator measures what each kind's `step` keeps: past the first half of a long
//! run, less than a byte a period (Hong's averaging keeps its averaged state once a vibration
//! period for the report, 24 bytes every 3 142 control periods at 2 rad/s).

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;
use std::sync::{Arc, Mutex};
use underarm::experiment::Experiment;
use underarm::scene::{Engine, Scene};
use underarm_control::{Aim, ArmState, Command, Controller, Measurement, Report, TruthRead};

/// The system allocator, counting the bytes this thread holds (tests run on threads of their
/// own, so one test's count is its own).
struct Counting;

thread_local! {
    static HELD: Cell<i64> = const { Cell::new(0) };
}

// SAFETY: every call is passed on to `System` unchanged; the count is a thread-local `Cell`
// without a destructor, which allocates nothing.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        HELD.with(|h| h.set(h.get() + layout.size() as i64));
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        HELD.with(|h| h.set(h.get() - layout.size() as i64));
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        HELD.with(|h| h.set(h.get() + new_size as i64 - layout.size() as i64));
        // SAFETY: the caller's contract, passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn held() -> i64 {
    HELD.with(Cell::get)
}

/// The scene's controller, noting the bytes each period's `step` and `record` keep.
struct Metered {
    inner: Box<dyn Controller>,
    kept: Arc<Mutex<Vec<i64>>>,
}

impl Controller for Metered {
    fn channels(&self) -> Vec<String> {
        self.inner.channels()
    }
    fn step(&mut self, m: &Measurement) -> Command {
        let before = held();
        let cmd = self.inner.step(m);
        let kept = held() - before;
        self.kept.lock().unwrap().push(kept);
        cmd
    }
    fn record(&self, values: &mut Vec<f64>) {
        self.inner.record(values);
    }
    fn phase(&self) -> &'static str {
        self.inner.phase()
    }
    fn aim(&self) -> Option<Aim> {
        self.inner.aim()
    }
    fn reads_truth(&self) -> TruthRead {
        self.inner.reads_truth()
    }
    fn report(&self, truth: &[ArmState], control_period: f64) -> Report {
        self.inner.report(truth, control_period)
    }
}

/// The kind of `path`'s controller, the periods in half a `duration` run, and the bytes it
/// keeps over the first and the second half of the run on the analytic plant (the controller's cost does not depend on the plant's).
fn kept_by_halves(path: &str, duration: f64) -> (String, i64, i64, i64) {
    let mut scene = Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    scene.timing.duration = duration;
    scene.plant.engine = Engine::Analytic;
    let kept = Arc::new(Mutex::new(Vec::with_capacity(scene.steps())));
    let inner = scene.controller.build(&scene).unwrap();
    let metered = Metered {
        inner,
        kept: kept.clone(),
    };
    let result = Experiment::builder(&scene)
        .controller(Box::new(metered))
        .build()
        .unwrap()
        .run();
    assert!(result.stopped.is_none(), "{path}: {:?}", result.stopped);
    let kept = kept.lock().unwrap();
    assert_eq!(kept.len(), scene.steps(), "{path}");
    let (first, second) = kept.split_at(kept.len() / 2);
    (
        scene.controller.kind().to_string(),
        second.len() as i64,
        first.iter().sum(),
        second.iter().sum(),
    )
}

#[test]
fn every_controller_kind_keeps_under_a_byte_a_period_as_a_run_goes_on() {
    // Each kind well past its scene's own length (Arai's PTP moves settle within 2 s and hold;
    // Hong's land within 10 s), and each settled half at least 30 000 periods.
    let mut kinds = std::collections::BTreeSet::new();
    for (path, duration) in [
        ("scenes/default.toml", 120.0),
        ("scenes/arai/ptp_min_time.toml", 120.0),
        ("scenes/arai/step_law5.toml", 120.0),
        ("scenes/arai/track.toml", 120.0),
        ("scenes/hong/free_0p4.toml", 120.0),
        ("scenes/hong/averaging_2rad.toml", 120.0),
        ("scenes/pd_setpoint.toml", 60.0),
        ("scenes/open_loop_sine.toml", 60.0),
        ("scenes/brake_bang_bang.toml", 60.0),
    ] {
        let (kind, periods, first, second) = kept_by_halves(path, duration);
        assert!(
            second < periods,
            "{path} ({kind}): its controller kept {second} bytes more over the last {periods} \
             periods of a {duration} s run ({first} over the first)"
        );
        kinds.insert(kind);
    }
    let all: Vec<&str> = kinds.iter().map(String::as_str).collect();
    assert_eq!(
        all,
        [
            "arai_ptp",
            "arai_step",
            "arai_track",
            "hong_averaging",
            "hong_vibration",
            "open_loop",
            "pd"
        ]
    );
}
