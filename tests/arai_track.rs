//! Arai & Tachi Fig. 7: tracking of eq. 14, 0 -> 1 rad in T2 - T1 = 0.5 s, law A(8), pole -41.5.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod arai_support;

use arai_support::{number, on, run, scene};
use underarm::scene::Engine;

#[test]
fn tracking_error_stays_under_1e_3() {
    for engine in [Engine::Rapier, Engine::Analytic] {
        let r = run(&on(scene("track.toml"), engine));
        let worst = number(&r.report, "max_tracking_error");
        assert!(worst < 1e-3, "{engine:?}: {worst}");
    }
}
