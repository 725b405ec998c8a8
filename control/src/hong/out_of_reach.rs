//! The plan's refusal of a passive move that its one centre crossing cannot make (Hong's
//! Pattern #2 on a joint with friction), from the averaged motion of that crossing (`reach`),
//! and of a free joint's Pattern #1 whose turn back, slow enough to be stopped on the target,
//! comes too late.

use super::averaging::{Averaged, Phase, invariant};
use super::error::PlanError;
use super::landing::Joint2;
use super::machine::Settings;
use super::patterns::{Base, Pattern, crosses_centre};
use super::reach::{Crossing, HORIZON, REACH};
use super::vibration::whole_period;
use crate::model::sign;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Refuses a rest move of a passive joint over its well's centre (Pattern #2) that the plan's
/// first pass cannot make, on the averaged motion (eq. 38, the model's friction) of the crossing
/// the plan makes: `alpha1`, capped as the machine caps it (no faster a crossing than the one
/// from which `REACH * alpha_max` turns joint 2 on the target's image nearer the centre). A
/// start-over from a short turn is not counted on: it begins at rest beside the target and must
/// cross the centre twice more against the friction. Refused are:
/// - a crossing that does not come, or that the plan does not see: the boundary samples lead
///   the averaged motion by `(alpha / omega1)(1 + d cos theta2)`, so a joint moving left that
///   turns within that of the centre is read as never crossing it (1.7 -> 1.45 swung about the
///   focus for 40 s);
/// - a target beyond the furthest turn any amplitude up to `alpha_max`, held, gives from that
///   crossing, measured at the target's image at `omega2`, where the landing stops joint 2;
/// - a target whose `omega1` image, the one the crossing was capped on, lies within `delta` of
///   the centre while its `omega2` image lies further out, and whose `omega2` image the crossing's
///   rate does not reach on the friction alone (joint 1 held, `Joint2::coast`): the landing
///   (`omega2`) takes over at the crossing and would have to carry joint 2 the rest of the way on
///   the ripple's relief of the Coulomb friction, under amplitudes whose averaged drive brakes it
///   too (0.2 -> 1.7: 0.067 rad/s slides 0.043 rad of the 0.115 needed; eq. 40 held `alpha_max`
///   and turned it 0.03 rad short; from none of 14 starts 0.2-1.45 did 1.7 land), while a
///   crossing that slides past the image leaves the landing only braking (to 1.8, 0.187 rad/s
///   sliding 0.31 of 0.22 rad, 9 of the 14 land, 0.4 -> 1.8 among them: docs/hong.md);
/// - a first pass, the crossing and the turn under `REACH * alpha_max` after it, longer than
///   the `time` the run leaves the vibration (3.0 -> 1.45: `alpha1` capped to 0.47 crosses after
///   44 s).
///
/// A joint without friction is checked by [`turn_back`]; any other pattern passes.
pub fn check(s: &Settings, psi0: f64, target: f64, time: f64) -> Result<(), PlanError> {
    if s.f_v == 0.0 && s.f_c == 0.0 {
        return turn_back(s, psi0, target, time);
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
    let omega1 = whole_period(s.omega1, s.control_period).1;
    let phase = |alpha: f64, omega: f64| phase_at(s, alpha, omega);
    let reach = REACH * s.alpha_max;
    let [image1, image2] =
        [s.omega1, s.omega2].map(|w| phase(reach, w).to_averaged([target, 0.0])[0]);
    let near = if image1.cos().abs() <= image2.cos().abs() {
        image1
    } else {
        image2
    };
    let start = |alpha: f64| phase(alpha, s.omega1).to_averaged([psi0, 0.0]);
    let alpha = j.cap(s.alpha1, j.stop_rate(reach, centre, near), centre, start);
    let way = sign(target - centre);
    let seen_past = centre - alpha / omega1;
    let Some((rate, crossing)) = j
        .crossing(alpha, start(alpha), centre)
        .filter(|&(r, _)| way * (j.turn(alpha, centre, way * r) - seen_past) > 0.0)
    else {
        return Err(PlanError::NoCrossing { from: psi0, alpha });
    };
    let (furthest, _) = j.furthest(s.alpha_max, [centre, way * rate]);
    if way * (furthest - image2) < 0.0 {
        return Err(PlanError::OutOfReach {
            from: psi0,
            to: target,
            rate,
            furthest,
            image: image2,
        });
    }
    let slide = Joint2 {
        d: s.d,
        f_v: s.f_v,
        f_c: s.f_c,
    }
    .coast(rate);
    let needed = (image2 - centre).abs();
    if near == image1 && image1 != image2 && (image1 - centre).abs() < s.delta && slide < needed {
        return Err(PlanError::LandingBand {
            to: target,
            image: image1,
            delta: s.delta,
            rate,
            slide,
            needed,
        });
    }
    let pass = crossing + j.turn_timed(reach, [centre, way * rate]).1;
    if pass > time {
        return Err(PlanError::OutOfTime {
            from: psi0,
            alpha,
            pass,
            time,
        });
    }
    Ok(())
}

/// RK4 steps an `omega1` period in [`turn_back`]'s averaged motion.
const PERIOD_STEPS: usize = 32;

/// Refuses a free joint's Pattern #1 (over the centre, turn beyond it under `alpha_max`, back
/// over it, cruise) whose turn back comes too late. The machine turns joint 2 back from rest at
/// the turn (`Machine::before_turn` brakes the period before it where the boundary after would
/// already find it coming back too fast) on an amplitude capped so that joint 2 crosses the
/// centre no faster than `REACH * alpha_max` stops it on the target's image nearer the centre
/// (eq. 33, 34): from the turn `y_t`, `cap = sqrt(2 I(yd)) / (d |cos y_t|)`. The averaged motion
/// under `cap` is slow as `1 / (d cap)` (a quarter swing from `y_t` takes about `2.4 / cap` s),
/// and a target whose image lies near the centre needs a small one (2.6 -> 1.66: the `omega1`
/// image 0.017 rad from it, `cap` 0.043, the turn back still under way after 45 s). Refused
/// where that first pass, to the turn under `alpha_max` and back over the centre under `cap`
/// (followed on the averaged motion, eq. 31's change of variables at each switch), takes longer
/// than the `time` the run leaves the vibration.
pub fn turn_back(s: &Settings, psi0: f64, target: f64, time: f64) -> Result<(), PlanError> {
    let p = Pattern::table1(psi0, target);
    if p.base != Base::One {
        return Ok(());
    }
    let target = p.landing_angle(psi0, target);
    let omega1 = whole_period(s.omega1, s.control_period).1;
    let phase = |alpha: f64, omega: f64| phase_at(s, alpha, omega);
    let reach = REACH * s.alpha_max;
    let image = [s.omega1, s.omega2]
        .map(|w| phase(reach, w).to_averaged([target, 0.0])[0])
        .into_iter()
        .min_by(|a, b| a.cos().abs().total_cmp(&b.cos().abs()))
        .expect("two images");
    let bound = invariant(s.d, reach, [image, 0.0]);
    let centre = (psi0 / PI).floor() * PI + FRAC_PI_2;
    let h = TAU / omega1 / PERIOD_STEPS as f64;
    let [mut alpha, mut x, mut way] = [s.alpha1, psi0, 0.0];
    let mut y = phase(alpha, s.omega1).to_averaged([psi0, 0.0]);
    for k in 0..(HORIZON * omega1 / TAU) as usize {
        let sys = Averaged {
            d: s.d,
            alpha,
            f_v: 0.0,
            f_c: 0.0,
        };
        for j in 1..=PERIOD_STEPS {
            y = sys.step(y, h);
            if way != 0.0 && y[1] * way <= 0.0 {
                let turned = (k * PERIOD_STEPS + j) as f64 * h;
                let cap = s
                    .alpha3
                    .min((2.0 * bound).sqrt() / (s.d * y[0].cos().abs()));
                let free = Crossing {
                    d: s.d,
                    f_v: 0.0,
                    f_c: 0.0,
                };
                let pass = turned
                    + free
                        .crossing(cap, [y[0], 0.0], centre)
                        .map_or(HORIZON, |(_, t)| t);
                if pass > time {
                    return Err(PlanError::SlowTurnBack {
                        from: psi0,
                        to: target,
                        image,
                        rate: bound.sqrt(),
                        turn: y[0],
                        alpha: cap,
                        pass,
                        time,
                    });
                }
                return Ok(());
            }
        }
        let full = phase(alpha, s.omega1).to_full(y);
        let last = x;
        x = full[0];
        if way == 0.0 && crosses_centre(last, x) {
            way = sign(x - last);
            alpha = s.alpha_max;
            y = phase(alpha, s.omega1).to_averaged(full);
        }
    }
    Ok(())
}

/// The change of variables (eq. 31) at a boundary of the vibration `alpha` at `omega` as the plan
/// runs it (a whole number of control periods).
fn phase_at(s: &Settings, alpha: f64, omega: f64) -> Phase {
    Phase {
        d: s.d,
        alpha,
        omega: whole_period(omega, s.control_period).1,
        tau: 0.0,
    }
}
