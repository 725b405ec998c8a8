//! The plan's refusal of a passive move that one centre crossing cannot make (Hong's Pattern #2
//! on a joint with friction), from the averaged motion of the crossing (`reach`).

use super::averaging::Phase;
use super::error::PlanError;
use super::machine::Settings;
use super::patterns::{Base, Pattern};
use super::reach::{Crossing, REACH};
use super::vibration::whole_period;
use crate::model::sign;
use std::f64::consts::{FRAC_PI_2, PI};

/// Amplitudes tried, from 0 to `alpha_max`, for the fastest crossing and the furthest turn.
const AMPLITUDES: usize = 40;

/// Refuses a rest move of a passive joint over its well's centre (Pattern #2) that one
/// crossing cannot make. The crossing may be no faster than the start allows (from rest at
/// `psi0` under any amplitude up to `alpha_max`, eq. 38) nor than the plan's cap allows (the rate
/// from which `REACH * alpha_max` turns joint 2 on the target's nearer image, as
/// the machine caps `alpha1`); from the slower of the two, no amplitude up to
/// `alpha_max`, nor none at all (the bare slide on the friction), may turn it more than `delta`
/// short of the target: within `delta` the landing at `omega2` takes over, and a turn short of
/// the target starts over from there (1.8 -> 0.8 turns 0.14 rad short and lands on the round
/// after); a turn further out leaves the round after no better placed. A free joint, or any
/// other pattern, passes.
pub fn check(s: &Settings, psi0: f64, target: f64) -> Result<(), PlanError> {
    if s.f_v == 0.0 && s.f_c == 0.0 {
        return Ok(());
    }
    let p = Pattern::table1(psi0, target);
    if p.base != Base::Two {
        return Ok(());
    }
    let target = p.landing_angle(psi0, target);
    let centre = (psi0 / PI).floor() * PI + FRAC_PI_2;
    let j = Crossing {
        d: s.d,
        f_v: s.f_v,
        f_c: s.f_c,
    };
    let phase = |alpha: f64, omega: f64| Phase {
        d: s.d,
        alpha,
        omega: whole_period(omega, s.control_period).1,
        tau: 0.0,
    };
    let start = (1..=AMPLITUDES)
        .map(|i| {
            let alpha = s.alpha_max * i as f64 / AMPLITUDES as f64;
            let y = phase(alpha, s.omega1).to_averaged([psi0, 0.0]);
            j.crossing_rate(alpha, y, centre).unwrap_or(0.0)
        })
        .fold(0.0, f64::max);
    let reach = REACH * s.alpha_max;
    let image = [s.omega1, s.omega2]
        .map(|w| phase(reach, w).to_averaged([target, 0.0])[0])
        .into_iter()
        .min_by(|a, b| a.cos().abs().total_cmp(&b.cos().abs()))
        .expect("two images");
    let rate = start.min(j.stop_rate(reach, centre, image));
    let way = sign(target - centre);
    let furthest = (0..=AMPLITUDES)
        .map(|i| {
            j.turn(
                s.alpha_max * i as f64 / AMPLITUDES as f64,
                centre,
                way * rate,
            )
        })
        .fold(centre, |a, b| if way * (b - a) > 0.0 { b } else { a });
    if way * (furthest - target) < -s.delta {
        return Err(PlanError::OutOfReach {
            from: psi0,
            to: target,
            rate,
            furthest,
        });
    }
    Ok(())
}
