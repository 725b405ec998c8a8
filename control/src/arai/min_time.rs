//! The minimum-time PTP plan (`plan = "min_time"`): Sec. III-D's three periods and brake
//! windows, with the joint-1 torque chosen to end the move soonest under a bound on the whole
//! joint-1 torque, friction included.
//!
//! A bang-bang parameterization with switching-time optimization:
//! - (i), brake holding: `+-u` then `-+u` from rest to `(x1, v1)`;
//! - the release window (20 ms, any release lag of 10-20 ms): the torque that keeps joint 2 at
//!   rest without the brake, Arai eq. 3 with `psi'' = 0`, `phi'' = -D211 phi'^2 / M21`;
//! - joint 2's motion: `u` then `-u`, from rest at `psi0` to rest at `psi_end`;
//! - the engage window (60 ms, any engage lag of 20-50 ms plus a period): as the release window;
//! - (iii), brake holding: one switch from the window's end to rest at `phi_end`.
//!
//! Joint 2's motion and the windows depend only on `v1` (`phi` does not enter the dynamics),
//! and the braked periods are exact one-joint problems ([`Braked`]), so the
//! search is two nested one-dimensional ones: for each `v1` the split of joint 1's travel
//! between (i) and (iii), then `v1` itself, each a scan refined by golden section. Each phase
//! is then fitted to whole control periods by lowering its torque level until it ends on a
//! period boundary. The plan keeps [`HEADROOM`] of the bound for the feedback.

use super::braked::{BangBang, Braked, State1};
use super::error::PlanError;
use super::plan::{Joint1Path, PtpPlan, PtpRequest, check_limits};
use super::search::{golden, root};
use super::table::PassiveTable;
use super::trajectory::{ENGAGE_WINDOW, PsiTrajectory, RELEASE_WINDOW, check_controllable};
use crate::model::{ArmModel, ArmState};
use nalgebra::Vector2;

/// The share of the bound the plan leaves to the feedback.
pub const HEADROOM: f64 = 0.03;
/// The largest `|phi'(T1)|` searched, rad/s, and the scan's step.
const V_SCAN: (f64, f64) = (8.0, 0.5);
/// The finer scan's step about the best point, as a fraction of the scan's.
const FINER: f64 = 10.0;
/// The longest motion of joint 2 considered, s.
const MAX_MOTION: f64 = 5.0;
/// RK4 steps per control period for the coupled motion.
const SUBSTEPS: usize = 2;

/// The fastest plan under `|tau| <= bound` (the whole joint-1 torque), or why there is none.
pub fn plan(model: &ArmModel, r: &PtpRequest, bound: f64) -> Result<PtpPlan, PlanError> {
    if !(bound.is_finite() && bound > model.joint1.coulomb) {
        return Err(PlanError::BadParameter {
            what: "torque_bound",
            expected: "finite and over joint 1's Coulomb friction",
            got: bound,
        });
    }
    if let Some(limit) = r.torque_limit.filter(|l| bound > *l) {
        return Err(PlanError::TorqueLimit {
            needed: bound,
            limit,
            t: 0.0,
            period: "torque_bound",
        });
    }
    if !(r.dt.is_finite() && r.dt >= super::plan::MIN_DT) {
        return Err(PlanError::BadParameter {
            what: "the control period",
            expected: "at least 1e-4 s (the plan is searched over whole periods, in a time \
                       linear in their number: 2.4 s at 1e-4 s, 0.27 s at 1e-3 s)",
            got: r.dt,
        });
    }
    check_controllable(model, r.psi0, r.psi_end)?;
    let level = bound * (1.0 - HEADROOM);
    let s = Search::new(model, r, level);
    let best = s.best().ok_or(PlanError::NoMinTimePlan { bound })?;
    let plan = s
        .fit(best.v1, best.x1)
        .ok_or(PlanError::NoMinTimePlan { bound })?;
    check_limits(model, &plan)?;
    Ok(plan)
}

/// The shortest move this parameterization allows under `|tau| <= bound` in continuous time,
/// with no headroom and no rounding to control periods: the limit a plan is measured against.
pub fn limit(model: &ArmModel, r: &PtpRequest, bound: f64) -> Option<f64> {
    Search::new(model, r, bound).best().map(|c| c.time)
}

/// One candidate: `phi'(T1)`, `phi(T1)` and the move's time.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    v1: f64,
    x1: f64,
    time: f64,
}

/// Joint 2's block, from `T1` to `T2`, for one `v1`.
#[derive(Clone, Copy, Debug)]
struct Block {
    /// Joint 1's travel over it and its rate at `T2`.
    shift: f64,
    v2: f64,
    duration: f64,
}

struct Search {
    model: ArmModel,
    r: PtpRequest,
    level: f64,
    at_start: Braked,
    at_end: Braked,
    /// The sign of the first motion arc's torque.
    sigma: f64,
}

impl Search {
    fn new(model: &ArmModel, r: &PtpRequest, level: f64) -> Self {
        let braked = |psi: f64| Braked {
            m11: model.m11(psi),
            viscous: model.joint1.viscous,
            coulomb: model.joint1.coulomb,
        };
        // psi'' = -(M21 / det) tau + ...: the torque that drives joint 2 forward.
        let sigma = -(r.psi_end - r.psi0).signum() * model.m21(r.psi0).signum();
        Search {
            model: *model,
            r: *r,
            level,
            at_start: braked(r.psi0),
            at_end: braked(r.psi_end),
            sigma,
        }
    }

    /// The best `(v1, x1)`: a scan of `v1`, a finer one about its best point, then golden
    /// section. The move's time can jump up in `v1` right past its minimum (at (0, 5 pi / 12)
    /// and 19.3 N m from 0.475 s at 0.80 rad/s to 0.554 s at 0.90 rad/s): the scan in 0.5 rad/s
    /// steps and golden section about its best point settled on 0.536 s there (at 18.7 N m).
    fn best(&self) -> Option<Candidate> {
        let (vmax, step) = V_SCAN;
        let coarse = self.scan(-vmax, vmax, step)?;
        let fine = self
            .scan(coarse.v1 - step, coarse.v1 + step, step / FINER)
            .filter(|c| c.time < coarse.time)
            .unwrap_or(coarse);
        let h = step / FINER;
        let (v1, _) = golden(fine.v1 - h, fine.v1 + h, 1e-3, |v| {
            self.for_rate(v).map_or(f64::INFINITY, |c| c.time)
        });
        Some(match self.for_rate(v1) {
            Some(c) if c.time < fine.time => c,
            _ => fine,
        })
    }

    /// The best candidate of `v1` from `lo` to `hi` in steps of `step`.
    fn scan(&self, lo: f64, hi: f64, step: f64) -> Option<Candidate> {
        let n = ((hi - lo) / step).round() as usize;
        (0..=n)
            .filter_map(|i| self.for_rate(lo + i as f64 * step))
            .min_by(|a, b| a.time.total_cmp(&b.time))
    }

    /// The best split of joint 1's travel for `phi'(T1) = v1`.
    fn for_rate(&self, v1: f64) -> Option<Candidate> {
        let block = self.block(v1)?;
        let time = |x1: f64| self.braked_time(v1, x1, &block).unwrap_or(f64::INFINITY);
        let (phi0, phi_end) = (self.r.phi0, self.r.phi_end);
        let (lo, hi) = (
            phi0.min(phi_end - block.shift) - 1.0,
            phi0.max(phi_end - block.shift) + 1.0,
        );
        const SCAN: usize = 24;
        let (mut best_x, mut best_t) = (lo, f64::INFINITY);
        for i in 0..=SCAN {
            let x = lo + (hi - lo) * i as f64 / SCAN as f64;
            let t = time(x);
            if t < best_t {
                (best_x, best_t) = (x, t);
            }
        }
        if !best_t.is_finite() {
            return None;
        }
        let h = (hi - lo) / SCAN as f64;
        let (x1, t) = golden(best_x - h, best_x + h, 1e-5, time);
        let (x1, t) = if t <= best_t {
            (x1, t)
        } else {
            (best_x, best_t)
        };
        Some(Candidate {
            v1,
            x1,
            time: t + block.duration,
        })
    }

    /// `Ti + Tiii` for the split `phi(T1) = x1`.
    fn braked_time(&self, v1: f64, x1: f64, block: &Block) -> Option<f64> {
        let i = self
            .at_start
            .fastest((self.r.phi0, 0.0), (x1, v1), self.level)?;
        let iii = self.at_end.fastest(
            (x1 + block.shift, block.v2),
            (self.r.phi_end, 0.0),
            self.level,
        )?;
        Some(i[0].duration + i[1].duration + iii[0].duration + iii[1].duration)
    }

    /// Joint 2's block for `v1`, its motion found in continuous time.
    fn block(&self, v1: f64) -> Option<Block> {
        let (x_a, v_a) = self.window(self.r.psi0, (0.0, v1), RELEASE_WINDOW)?;
        let start = ArmState {
            phi: x_a,
            psi: self.r.psi0,
            phi_dot: v_a,
            psi_dot: 0.0,
        };
        let (end, motion) = self.fastest_motion(start)?;
        let (x_e, v_e) = self.window(self.r.psi_end, (end.phi, end.phi_dot), ENGAGE_WINDOW)?;
        Some(Block {
            shift: x_e,
            v2: v_e,
            duration: RELEASE_WINDOW + motion + ENGAGE_WINDOW,
        })
    }

    /// Joint 1 over a brake window with joint 2 at rest at `psi` by itself
    /// (`phi'' = -k phi'^2`, `k = D211 / M21`), exactly; `None` if that needs more than the
    /// level.
    fn window(&self, psi: f64, (x, v): State1, t: f64) -> Option<State1> {
        let torque = |v: f64| {
            let s = ArmState {
                psi,
                phi_dot: v,
                ..Default::default()
            };
            super::computed_torque::torque(&self.model, &s, 0.0)
        };
        let end = neutral(&self.model, psi, (x, v), t);
        (torque(v).abs().max(torque(end.1).abs()) <= self.level).then_some(end)
    }

    /// Joint 2 from rest to rest at `psi_end` soonest: `sigma * level` then its opposite, the
    /// switch by bisection on where joint 2 comes to rest. Returns the end state and the
    /// motion's duration.
    fn fastest_motion(&self, start: ArmState) -> Option<(ArmState, f64)> {
        if self.r.psi_end == self.r.psi0 {
            return Some((start, 0.0));
        }
        let dir = (self.r.psi_end - self.r.psi0).signum();
        let overshoot = |s: f64| {
            self.motion_to_rest(start, s)
                .map(|(e, _)| dir * (e.psi - self.r.psi_end))
        };
        let mut hi = 0.05;
        while overshoot(hi)? < 0.0 {
            hi *= 2.0;
            if hi > MAX_MOTION {
                return None;
            }
        }
        let hi = root(overshoot, 0.0, hi, 1e-10);
        self.motion_to_rest(start, hi)
    }

    /// The coupled motion with the switch at `s`, held torques per control period, until
    /// joint 2 comes to rest (interpolated within the last period).
    fn motion_to_rest(&self, start: ArmState, s: f64) -> Option<(ArmState, f64)> {
        let dt = self.r.dt;
        let dir = (self.r.psi_end - self.r.psi0).signum();
        let mut x = start;
        let max = (MAX_MOTION / dt) as usize;
        for k in 0..max {
            let u = self.held(s, k);
            let next = self.step(&x, u);
            if k as f64 * dt >= s && dir * next.psi_dot <= 0.0 {
                let f = x.psi_dot / (x.psi_dot - next.psi_dot);
                let lerp = |a: f64, b: f64| a + f * (b - a);
                let e = ArmState {
                    phi: lerp(x.phi, next.phi),
                    psi: lerp(x.psi, next.psi),
                    phi_dot: lerp(x.phi_dot, next.phi_dot),
                    psi_dot: 0.0,
                };
                return Some((e, (k as f64 + f) * dt));
            }
            x = next;
        }
        None
    }

    /// The torque held over period `k` for a switch at `s`: the level's sign flips at `s`,
    /// and the period it falls in holds the mean.
    fn held(&self, s: f64, k: usize) -> f64 {
        let dt = self.r.dt;
        let before = ((s - k as f64 * dt) / dt).clamp(0.0, 1.0);
        self.sigma * self.level * (2.0 * before - 1.0)
    }

    /// One control period of the rigid model under the held torque `u`.
    fn step(&self, s: &ArmState, u: f64) -> ArmState {
        let h = self.r.dt / SUBSTEPS as f64;
        let f = |s: &ArmState| {
            let a = self.model.accelerations(
                s,
                Vector2::new(u - self.model.joint1.torque(s.phi_dot), 0.0),
            );
            [s.phi_dot, s.psi_dot, a.x, a.y]
        };
        let mut x: [f64; 4] = (*s).into();
        for _ in 0..SUBSTEPS {
            x = crate::integrate::rk4_mean(0.0, x, h, |_, x| f(&(*x).into()));
        }
        x.into()
    }

    /// The plan for `(v1, x1)` in whole control periods.
    fn fit(&self, v1: f64, x1: f64) -> Option<PtpPlan> {
        let dt = self.r.dt;
        let r = &self.r;
        let period_i = fit_braked(self.at_start, (r.phi0, 0.0), (x1, v1), self.level, dt)?;
        let ni = (period_i.duration() / dt).round() as usize;
        let n_release = (RELEASE_WINDOW / dt).round() as usize;
        let n_engage = (ENGAGE_WINDOW / dt).round() as usize;
        let mut rows = Rows {
            table: PassiveTable {
                dt,
                trajectory: PsiTrajectory {
                    psi0: r.psi0,
                    psi_end: r.psi_end,
                    motion: 0.0,
                },
                psi_d: Vec::new(),
                psi_dot_d: Vec::new(),
                phi_d: Vec::new(),
                phi_dot_d: Vec::new(),
                tau: Vec::new(),
            },
        };
        // Release window, from T1.
        let mut state = period_i.end();
        for _ in 0..n_release {
            rows.push_window(self, r.psi0, state);
            state = neutral(&self.model, r.psi0, state, dt);
        }
        // Joint 2's motion, ending at rest on a period boundary.
        let start = ArmState {
            phi: state.0,
            psi: r.psi0,
            phi_dot: state.1,
            psi_dot: 0.0,
        };
        let (_, motion) = self.fastest_motion(start)?;
        let n_motion = (motion / dt - 1e-9).ceil().max(0.0) as usize;
        let (level, s) = self.fit_motion(start, n_motion)?;
        let fitted = Search { level, ..*self };
        let mut x = start;
        for k in 0..n_motion {
            let u = fitted.held(s, k);
            rows.push(&x, u);
            x = fitted.step(&x, u);
        }
        // Engage window, joint 2 at rest at its target.
        let mut state = (x.phi, x.phi_dot);
        for _ in 0..n_engage {
            rows.push_window(self, r.psi_end, state);
            state = neutral(&self.model, r.psi_end, state, dt);
        }
        rows.push_window(self, r.psi_end, state);
        let period_iii = fit_braked(self.at_end, state, (r.phi_end, 0.0), self.level, dt)?;
        let niii = (period_iii.duration() / dt).round() as usize;
        let trajectory = PsiTrajectory {
            psi0: r.psi0,
            psi_end: r.psi_end,
            motion: n_motion as f64 * dt,
        };
        Some(PtpPlan {
            request: *r,
            period_i: Joint1Path::BangBang(period_i),
            steps: [ni, rows.table.len() - 1, niii],
            table: PassiveTable {
                trajectory,
                ..rows.table
            },
            period_iii: Joint1Path::BangBang(period_iii),
            torque_bound: Some(self.level / (1.0 - HEADROOM)),
        })
    }

    /// The level and switch that bring joint 2 to rest at `psi_end` in exactly `n` periods:
    /// for a level, the switch that ends at rest (bisection), then the level that ends there
    /// (bisection).
    fn fit_motion(&self, start: ArmState, n: usize) -> Option<(f64, f64)> {
        if n == 0 {
            return Some((self.level, 0.0));
        }
        let dir = (self.r.psi_end - self.r.psi0).signum();
        let t = n as f64 * self.r.dt;
        let end = |level: f64, s: f64| {
            let f = Search { level, ..*self };
            (0..n).fold(start, |x, k| f.step(&x, f.held(s, k)))
        };
        // Joint 2's rate at the end grows with the switch, its position with the level.
        let switch = |level: f64| root(|s| Some(dir * end(level, s).psi_dot), 0.0, t, 1e-10);
        let reach = |level: f64| dir * (end(level, switch(level)).psi - self.r.psi_end);
        if reach(self.level) < 0.0 {
            return None;
        }
        let hi = root(|l| Some(reach(l)), 0.0, self.level, 1e-10);
        Some((hi, switch(hi)))
    }
}

/// The tables of period (ii), row by row.
struct Rows {
    table: PassiveTable,
}

impl Rows {
    fn push(&mut self, s: &ArmState, tau: f64) {
        let t = &mut self.table;
        t.psi_d.push(s.psi);
        t.psi_dot_d.push(s.psi_dot);
        t.phi_d.push(s.phi);
        t.phi_dot_d.push(s.phi_dot);
        t.tau.push(tau);
    }

    /// A window row: joint 2 at rest at `psi`, the torque that keeps it there at mid-period.
    fn push_window(&mut self, search: &Search, psi: f64, (x, v): State1) {
        let mid = neutral(&search.model, psi, (x, v), search.r.dt / 2.0);
        let s = ArmState {
            phi: x,
            psi,
            phi_dot: v,
            psi_dot: 0.0,
        };
        let at_mid = ArmState {
            phi_dot: mid.1,
            ..s
        };
        self.push(
            &s,
            super::computed_torque::torque(&search.model, &at_mid, 0.0),
        );
    }
}

/// Joint 1 with joint 2 at rest at `psi` by itself for `t`: `phi'' = -k phi'^2`,
/// `k = D211 / M21`, so `phi' = v / (1 + k v t)`, `phi = x + ln(1 + k v t) / k`.
fn neutral(model: &ArmModel, psi: f64, (x, v): State1, t: f64) -> State1 {
    let k = model.d211(psi) / model.m21(psi);
    let g = k * v * t;
    if g.abs() < 1e-12 {
        return (x + v * t, v);
    }
    (x + g.ln_1p() / k, v / (1.0 + g))
}

/// The fastest braked transfer `a -> b` under `level`, slowed to end on a period boundary.
fn fit_braked(joint: Braked, a: State1, b: State1, level: f64, dt: f64) -> Option<BangBang> {
    let time = |l: f64| {
        joint
            .fastest(a, b, l)
            .map(|arcs| (arcs, arcs[0].duration + arcs[1].duration))
    };
    let (arcs, t) = time(level)?;
    let target = (t / dt - 1e-9).ceil() * dt;
    // The time grows as the level falls: halve the margin over Coulomb until it is too slow,
    // then find the level that ends on the boundary.
    let late = |l: f64| time(l).map(|(_, t)| t - target);
    let mut lo = level;
    for _ in 0..40 {
        if late(lo).is_none_or(|d| d >= 0.0) {
            break;
        }
        lo = joint.coulomb + 0.5 * (lo - joint.coulomb);
    }
    let l = -root(|x| late(-x), -level, -lo, 1e-12);
    let (best, _) = time(l).unwrap_or((arcs, t));
    // The second arc trimmed to land on the boundary exactly (the search ends within 1e-12).
    let mut arcs = best;
    arcs[1].duration = target - arcs[0].duration;
    Some(BangBang {
        joint,
        start: a,
        arcs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ArmParams;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};

    fn request() -> PtpRequest {
        PtpRequest {
            phi0: 0.0,
            psi0: 0.0,
            phi_end: FRAC_PI_2,
            psi_end: FRAC_PI_3,
            tau_max: 12.0,
            dt: 1e-3,
            torque_limit: Some(25.0),
            holding_torque: Some(12.0),
        }
    }

    #[test]
    fn the_limits_match_a_direct_multiple_shooting_solution() {
        // Issue 11's reference (direct multiple shooting of the same move, the same windows):
        // 0.675 s at 19.3 N m, 0.625 s at 21.8 N m, 0.971 s at 12 N m.
        let m = ArmParams::arai_table1().model();
        for (bound, reference) in [(19.3, 0.675), (21.8, 0.625), (12.0, 0.971)] {
            let t = limit(&m, &request(), bound).unwrap();
            assert!((t - reference).abs() < 1.5e-3, "{bound} N m: {t} s");
        }
        // Converged in the step: a 4 x finer one moves it by under 0.1 ms (so it does at the
        // grid's (0, pi/12) and (pi/12, pi/12) too).
        let fine = PtpRequest {
            dt: 2.5e-4,
            ..request()
        };
        let (t, t_fine) = (limit(&m, &request(), 19.3), limit(&m, &fine, 19.3));
        let (t, t_fine) = (t.unwrap(), t_fine.unwrap());
        assert!((t - t_fine).abs() < 1e-4, "{t} s, {t_fine} s at 0.25 ms");
    }

    #[test]
    fn the_plan_joins_up_under_the_bound_in_well_under_a_second() {
        let m = ArmParams::arai_table1().model();
        let r = request();
        let start = std::time::Instant::now();
        let p = plan(&m, &r, 19.3).unwrap();
        let planning = start.elapsed().as_secs_f64();
        // Wall time only bounds the planner from far above (release build, loaded machine).
        assert!(planning < 1.0, "{planning} s");
        let dt = r.dt;
        let e1 = p.period_i.at(p.steps[0] as f64 * dt);
        let (x1, v1) = (p.table.phi_d[0], p.table.phi_dot_d[0]);
        assert!((e1.phi - x1).abs() < 1e-9 && (e1.phi_dot - v1).abs() < 1e-9);
        let (x2, v2) = p.table.end();
        let s3 = p.period_iii.at(0.0);
        assert!((s3.phi - x2).abs() < 1e-12 && (s3.phi_dot - v2).abs() < 1e-12);
        let e3 = p.period_iii.at(p.period_iii.duration());
        assert!(
            (e3.phi - r.phi_end).abs() < 1e-9 && e3.phi_dot.abs() < 1e-9,
            "{e3:?}"
        );
        // Joint 2 ends at rest at its target at T2'.
        let row = (p.table.trajectory.t2p() / dt).round() as usize;
        assert!((p.table.psi_d[row] - r.psi_end).abs() < 1e-8);
        assert!(p.table.psi_dot_d[row].abs() < 1e-7);
        assert!(p.table.peak_torque().1 <= 19.3 * (1.0 - HEADROOM) + 1e-9);
        // The headroom costs about half its share (time goes as 1 / sqrt(torque)), the
        // rounding of three phases to whole periods under 3 ms.
        let t = p.positioning_time();
        let limit = limit(&m, &r, 19.3).unwrap();
        assert!(t <= limit * (1.0 + HEADROOM) + 3.0 * dt, "{t} vs {limit}");
    }

    #[test]
    fn no_plan_is_refused_with_the_reason() {
        let m = ArmParams::arai_table1().model();
        let e = plan(&m, &request(), 4.0).unwrap_err();
        assert!(e.to_string().contains("Coulomb"), "{e}");
        let e = plan(&m, &request(), 30.0).unwrap_err();
        assert!(matches!(e, PlanError::TorqueLimit { .. }), "{e}");
        let e = plan(
            &m,
            &PtpRequest {
                holding_torque: Some(0.5),
                ..request()
            },
            19.3,
        )
        .unwrap_err();
        assert!(matches!(e, PlanError::BrakeSlip { .. }), "{e}");
        // Issue 25, reproducer 05: at 1e-6 s the search took 114 s; it is refused at once.
        for dt in [1e-6, 9.9e-5, f64::NAN] {
            let e = plan(&m, &PtpRequest { dt, ..request() }, 19.3).unwrap_err();
            assert!(
                matches!(
                    e,
                    PlanError::BadParameter {
                        what: "the control period",
                        ..
                    }
                ),
                "{dt}: {e}"
            );
        }
    }
}
