//! Arai & Tachi Fig. 8: the PTP move (0, 0) -> (pi/2, pi/3) on both plants.

mod arai_support;

use arai_support::{PSI_COUNT, final_error, number, on, run, scene};
use underarm::scene::Engine;

#[test]
fn ptp_positions_within_1_06_s_and_two_counts_without_slip() {
    for engine in [Engine::Rapier, Engine::Analytic] {
        let r = run(&on(scene("ptp.toml"), engine));
        let t3 = number(&r.report, "positioning_time");
        let e_psi = final_error(&r.report, "psi");
        // The paper: 1.05 s on the hardware.
        assert!(t3 <= 1.06, "{engine:?}: positioning time {t3} s");
        // The brake sets joint 2's error when it bites; the feedback before it sees psi only
        // through the 24 000 P/R encoder: two counts.
        assert!(
            e_psi.abs() <= 2.0 * PSI_COUNT,
            "{engine:?}: psi error {e_psi}"
        );
        assert!(
            r.first_slip.is_none(),
            "{engine:?}: the brake slipped at {:?}",
            r.first_slip
        );
        // Joint 1 is at its target at T3 (within the stiction band of the 4.3 N m Coulomb
        // friction against the PID's proportional gain 3 p^2 M11, about 1.3e-3 rad), and
        // settles closer while the integral acts.
        let k3 = (t3 / r.scene.control_period).round() as usize;
        let at_t3 = r.trace.samples[k3].truth;
        assert!(
            (at_t3.phi - std::f64::consts::FRAC_PI_2).abs() < 2e-3,
            "{engine:?}: {at_t3:?}"
        );
        assert!(final_error(&r.report, "phi").abs() < 5e-4, "{engine:?}");
        // Measured on the arm, not the plan: from some instant on, both joints stay within
        // those bands with the brake holding joint 2; that instant is within the time too.
        let settled = |s: &underarm::record::Sample| {
            (s.truth.phi - std::f64::consts::FRAC_PI_2).abs() < 2e-3
                && (s.truth.psi - std::f64::consts::FRAC_PI_3).abs() <= 2.0 * PSI_COUNT
                && s.brake == underarm::brake::BrakeState::Holding
        };
        let arrived = r
            .trace
            .samples
            .iter()
            .rposition(|s| !settled(s))
            .map_or(0, |k| k + 1);
        let t_arrived = arrived as f64 * r.scene.control_period;
        assert!(t_arrived <= 1.06, "{engine:?}: settled at {t_arrived} s");
        // The plan never asks for more than the actuator gives (the applied torque is clipped,
        // so the commanded one is what shows a saturating plan).
        let peak_cmd = r
            .trace
            .samples
            .iter()
            .map(|s| s.tau_cmd.abs())
            .fold(0.0, f64::max);
        assert!(
            peak_cmd <= r.scene.torque_limit,
            "{engine:?}: {peak_cmd} N m commanded"
        );
    }
}

#[test]
fn plans_near_the_singular_configuration_are_refused() {
    let mut s = scene("ptp.toml");
    let underarm::scene::ControllerSpec::AraiPtp(spec) = &mut s.controller else {
        panic!("ptp.toml is an arai_ptp scene");
    };
    spec.target.psi.0 = 2.25;
    let why = underarm::experiment::Experiment::new(&s)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        why.contains("M21") && why.contains("below the controllability margin"),
        "{why}"
    );
    let mut s = scene("ptp.toml");
    s.torque_limit = 15.0;
    let why = underarm::experiment::Experiment::new(&s)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        why.contains("over the actuator's limit of 15.000 N m by"),
        "{why}"
    );
}
