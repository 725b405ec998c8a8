//! The three-period PTP plan (Arai Sec. III-D) and the automatic choice of
//! `phi_d(T1), phi'_d(T1)` that minimises the positioning time `T3 - T0`.
//!
//! Joint 1's motion in period (ii) depends only on `phi'_d(T1)` (`phi` does not enter the
//! dynamics), so for each candidate rate `v1` the table of Sec. III-C fixes the displacement
//! and the end rate `phi'_d(T2)`. For period lengths `Ti, Tiii` the patterns of
//! [`profile`](super::profile) that stay under the acceleration bound reach an interval of
//! `phi_d(T1)` each; the plan is feasible when the intervals meet. The search takes the
//! shortest `Ti + Tiii` over whole control periods, then `v1` on a coarse and a fine grid.

use super::braked::BangBang;
use super::error::PlanError;
use super::profile::{PhiPoint, Transfer, c2_bound_fast};
use super::table::PassiveTable;
use super::trajectory::{PsiTrajectory, check_controllable, motion_duration};
use crate::model::ArmModel;
use std::f64::consts::PI;

/// What a PTP move asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PtpRequest {
    /// Joint 1's angle at the start (at rest), rad.
    pub phi0: f64,
    /// Joint 2's angle at the start (at rest, held), rad.
    pub psi0: f64,
    /// Joint 1's target, rad.
    pub phi_end: f64,
    /// Joint 2's target, rad.
    pub psi_end: f64,
    /// Bound on the inertial part of the joint-1 torque (Arai eq. 15), N m.
    pub tau_max: f64,
    /// The control period, s.
    pub dt: f64,
    /// The actuator's limit on the whole torque, if any.
    pub torque_limit: Option<f64>,
    /// The brake's holding torque, if known.
    pub holding_torque: Option<f64>,
}

/// The chosen plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PtpPlan {
    /// What the plan was made for.
    pub request: PtpRequest,
    /// Period (i), from `T0 = 0` to `T1`.
    pub period_i: Joint1Path,
    /// Period (ii), from `T1` to `T2`.
    pub table: PassiveTable,
    /// Period (iii), from `T2` to `T3`.
    pub period_iii: Joint1Path,
    /// Control periods in (i), (ii), (iii).
    pub steps: [usize; 3],
    /// The bound on the whole joint-1 torque the plan keeps (the minimum-time plan's), which
    /// the controller's command keeps too.
    pub torque_bound: Option<f64>,
}

/// Joint 1's path with the brake holding: the paper's sinusoidal pattern, or the
/// minimum-time plan's bang-bang arcs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Joint1Path {
    /// The paper's pattern (Arai Sec. III-D).
    Sinusoid(Transfer),
    /// The minimum-time plan's two constant-torque arcs.
    BangBang(BangBang),
}

impl Joint1Path {
    /// `phi_d, phi'_d, phi''_d` at `t` from the path's start.
    pub fn at(&self, t: f64) -> PhiPoint {
        match self {
            Joint1Path::Sinusoid(p) => p.at(t),
            Joint1Path::BangBang(p) => p.at(t),
        }
    }

    /// The path's length, s.
    pub fn duration(&self) -> f64 {
        match self {
            Joint1Path::Sinusoid(p) => p.duration,
            Joint1Path::BangBang(p) => p.duration(),
        }
    }
}

impl PtpPlan {
    /// `T1`, the end of period (i) and release of the brake, s from `T0 = 0`.
    pub fn t1(&self) -> f64 {
        self.steps[0] as f64 * self.request.dt
    }

    /// `T2`, the end of period (ii) (the brake holding again), s from `T0 = 0`.
    pub fn t2(&self) -> f64 {
        (self.steps[0] + self.steps[1]) as f64 * self.request.dt
    }

    /// `T3 - T0`, the positioning time.
    pub fn positioning_time(&self) -> f64 {
        self.steps.iter().sum::<usize>() as f64 * self.request.dt
    }

    /// The chosen `phi_d(T1), phi'_d(T1)`.
    pub fn phi_t1(&self) -> (f64, f64) {
        (self.table.phi_d[0], self.table.phi_dot_d[0])
    }
}

/// The longest period (i) or (iii) the search considers, s.
const MAX_PERIOD: f64 = 5.0;
/// The finest control period a plan search takes, s (50 000 periods in [`MAX_PERIOD`]): the
/// paper's and the minimum-time searches both go over whole periods, so `check` stays within
/// seconds (issue 25: the minimum-time plan took 114 s at 1e-6 s).
pub(super) const MIN_DT: f64 = 1e-4;
/// The grids of `phi'_d(T1)` searched in turn, each centred on the best point of the one
/// before: (half width, step), rad/s.
const GRIDS: [(f64, f64); 3] = [(8.0, 0.25), (0.25, 0.01), (0.01, 0.001)];

/// Builds the fastest plan, or says which constraint refuses it.
pub fn plan(model: &ArmModel, r: &PtpRequest) -> Result<PtpPlan, PlanError> {
    for (what, v) in [("tau_max", r.tau_max), ("the control period", r.dt)] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(PlanError::BadParameter {
                what,
                expected: "positive",
                got: v,
            });
        }
    }
    if r.dt < MIN_DT {
        return Err(PlanError::BadParameter {
            what: "the control period",
            expected: "at least 1e-4 s (the plan is searched over whole periods, in a time \
                       quadratic in their number: 3.5 s at 1e-4 s, 0.1 s at 1e-3 s)",
            got: r.dt,
        });
    }
    check_controllable(model, r.psi0, r.psi_end)?;
    let motion = motion_duration(model, r.psi0, r.psi_end, r.tau_max);
    if motion.is_nan() || motion > MAX_PERIOD {
        return Err(PlanError::TooSlow {
            tau_max: r.tau_max,
            motion,
            max: MAX_PERIOD,
        });
    }
    let motion = ((motion / r.dt).ceil() * r.dt).max(r.dt);
    let trajectory = PsiTrajectory {
        psi0: r.psi0,
        psi_end: r.psi_end,
        motion,
    };
    let search = Search::new(model, r, trajectory);

    let mut best: Option<Candidate> = None;
    let consider = |v1: f64, best: &mut Option<Candidate>| {
        let bound = best.as_ref().map_or(usize::MAX, |b| b.total);
        if let Some(c) = search.fastest(v1, bound) {
            *best = Some(c);
        }
    };
    // From v1 = 0 first, so that every later candidate is pruned by a finite bound.
    consider(0.0, &mut best);
    let mut centre = 0.0;
    for (half_width, step) in GRIDS {
        let n = (half_width / step).round() as i64;
        for i in -n..=n {
            consider(centre + i as f64 * step, &mut best);
        }
        centre = best.as_ref().map_or(centre, |b| b.v1);
    }
    let c = best.ok_or(PlanError::Unreachable {
        phi_end: r.phi_end,
        max_period: MAX_PERIOD,
    })?;

    let table = PassiveTable::build(model, trajectory, c.x1, c.v1, r.dt);
    let (x2, v2) = table.end();
    let (ti, tiii) = (c.ni as f64 * r.dt, c.niii as f64 * r.dt);
    let plan = PtpPlan {
        request: *r,
        period_i: Joint1Path::Sinusoid(Transfer::between(r.phi0, 0.0, c.x1, c.v1, ti)),
        steps: [c.ni, table.len() - 1, c.niii],
        table,
        period_iii: Joint1Path::Sinusoid(Transfer::between(x2, v2, r.phi_end, 0.0, tiii)),
        torque_bound: None,
    };
    check_limits(model, &plan)?;
    Ok(plan)
}

/// The best split for one `v1`.
struct Candidate {
    v1: f64,
    x1: f64,
    ni: usize,
    niii: usize,
    total: usize,
}

struct Search {
    r: PtpRequest,
    model: ArmModel,
    trajectory: PsiTrajectory,
    a_i: f64,
    a_iii: f64,
    max_steps: usize,
}

impl Search {
    fn new(model: &ArmModel, r: &PtpRequest, trajectory: PsiTrajectory) -> Self {
        Search {
            r: *r,
            model: *model,
            trajectory,
            a_i: r.tau_max / model.m11(r.psi0),
            a_iii: r.tau_max / model.m11(r.psi_end),
            max_steps: (MAX_PERIOD / r.dt).round() as usize,
        }
    }

    /// The shortest `Ti + Tiii` (in control periods, below `bound`) for `phi'_d(T1) = v1`.
    fn fastest(&self, v1: f64, bound: usize) -> Option<Candidate> {
        let table = PassiveTable::build(&self.model, self.trajectory, 0.0, v1, self.r.dt);
        let (shift, v2) = table.end();
        let dt = self.r.dt;
        // Reachable phi_d(T1) after n periods of (i), and the phi_d(T1) from which (iii) of n
        // periods reaches the target.
        let interval = |n: usize, v_from: f64, v_to: f64, a_max: f64| {
            let t = n as f64 * dt;
            let h = c2_bound_fast(PI * (v_to - v_from) / (2.0 * t), a_max)?;
            Some(((v_from + v_to) * t / 2.0, h * t * t / (2.0 * PI)))
        };
        let last = bound.min(2 * self.max_steps);
        let periods = last.min(self.max_steps + 1);
        let reach_i: Vec<Option<(f64, f64)>> = (0..periods)
            .map(|n| {
                let i = (n > 0).then(|| interval(n, 0.0, v1, self.a_i))??;
                Some((self.r.phi0 + i.0, i.1))
            })
            .collect();
        let reach_iii: Vec<Option<(f64, f64)>> = (0..periods)
            .map(|n| {
                let i = (n > 0).then(|| interval(n, v2, 0.0, self.a_iii))??;
                Some((self.r.phi_end - i.0 - shift, i.1))
            })
            .collect();
        // The search below is quadratic in the periods: when the span of every phi_d(T1) that
        // (i) reaches misses the span of those (iii) leaves from, no split meets, and it is
        // skipped (a far target used to keep `check` busy for minutes).
        let hull = |r: &[Option<(f64, f64)>]| {
            r.iter()
                .flatten()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (c, h)| {
                    (lo.min(c - h), hi.max(c + h))
                })
        };
        let (hull_i, hull_iii) = (hull(&reach_i), hull(&reach_iii));
        let meets = hull_i.0.max(hull_iii.0) <= hull_i.1.min(hull_iii.1);
        if !meets {
            return None;
        }
        for total in 2..last {
            let lo = total.saturating_sub(self.max_steps).max(1);
            for ni in lo..total.min(self.max_steps + 1) {
                let (Some((ci, hi)), Some((ciii, hiii))) = (reach_i[ni], reach_iii[total - ni])
                else {
                    continue;
                };
                let (a, b) = ((ci - hi).max(ciii - hiii), (ci + hi).min(ciii + hiii));
                if a <= b {
                    return Some(Candidate {
                        v1,
                        x1: 0.5 * (a + b),
                        ni,
                        niii: total - ni,
                        total,
                    });
                }
            }
        }
        None
    }
}

/// Refuses a plan that needs more torque than the actuator gives or loads the brake past its
/// holding torque.
pub(super) fn check_limits(model: &ArmModel, p: &PtpPlan) -> Result<(), PlanError> {
    let r = &p.request;
    let dt = r.dt;
    let mut worst_torque = (0.0, 0.0, "");
    let mut worst_brake = (0.0, 0.0, "");
    let mut braked = |tr: &Joint1Path, psi: f64, t0: f64, n: usize, period: &'static str| {
        for k in 0..=n {
            let d = tr.at(k as f64 * dt);
            let tau = model.m11(psi) * d.phi_dd + model.joint1.torque(d.phi_dot);
            let brake = model.m21(psi) * d.phi_dd + model.d211(psi) * d.phi_dot * d.phi_dot;
            let t = t0 + k as f64 * dt;
            if tau.abs() > worst_torque.0 {
                worst_torque = (tau.abs(), t, period);
            }
            if brake.abs() > worst_brake.0 {
                worst_brake = (brake.abs(), t, period);
            }
        }
    };
    braked(&p.period_i, r.psi0, 0.0, p.steps[0], "period (i)");
    braked(&p.period_iii, r.psi_end, p.t2(), p.steps[2], "period (iii)");
    let (k, tau) = p.table.peak_torque();
    if tau > worst_torque.0 {
        worst_torque = (tau, p.t1() + k as f64 * dt, "period (ii)");
    }
    if let Some(limit) = r.torque_limit.filter(|l| worst_torque.0 > *l) {
        let (needed, t, period) = worst_torque;
        return Err(PlanError::TorqueLimit {
            needed,
            limit,
            t,
            period,
        });
    }
    if let Some(limit) = r.holding_torque.filter(|l| worst_brake.0 > *l) {
        let (needed, t, period) = worst_brake;
        return Err(PlanError::BrakeSlip {
            needed,
            limit,
            t,
            period,
        });
    }
    Ok(())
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
            torque_limit: None,
            holding_torque: Some(12.0),
        }
    }

    #[test]
    fn the_plan_joins_up_and_respects_the_bound() {
        let m = ArmParams::arai_table1().model();
        let r = request();
        let p = plan(&m, &r).unwrap();
        let dt = r.dt;
        // Period (i) ends where (ii) starts, (ii) ends where (iii) starts, (iii) at the target.
        let e1 = p.period_i.at(p.steps[0] as f64 * dt);
        let (x1, v1) = p.phi_t1();
        assert!((e1.phi - x1).abs() < 1e-9 && (e1.phi_dot - v1).abs() < 1e-9);
        let (x2, v2) = p.table.end();
        assert!(
            (p.period_iii.at(0.0).phi - x2).abs() < 1e-12
                && (p.period_iii.at(0.0).phi_dot - v2).abs() < 1e-12
        );
        let e3 = p.period_iii.at(p.steps[2] as f64 * dt);
        assert!((e3.phi - r.phi_end).abs() < 1e-9 && e3.phi_dot.abs() < 1e-9);
        for (tr, psi) in [(&p.period_i, r.psi0), (&p.period_iii, r.psi_end)] {
            let Joint1Path::Sinusoid(tr) = tr else {
                panic!("the paper's plan is sinusoidal")
            };
            assert!(m.m11(psi) * tr.peak_acceleration() <= r.tau_max * (1.0 + 1e-9));
        }
        // The paper's move took 1.05 s on the hardware.
        assert!(p.positioning_time() <= 1.06, "{}", p.positioning_time());
    }

    #[test]
    fn no_other_rate_at_t1_is_faster() {
        // Brute force over a grid independent of the search's: none beats the chosen plan.
        let m = ArmParams::arai_table1().model();
        let r = request();
        let p = plan(&m, &r).unwrap();
        let best = p.steps[0] + p.steps[2];
        let motion = p.table.trajectory.motion;
        let search = Search::new(
            &m,
            &r,
            PsiTrajectory {
                psi0: 0.0,
                psi_end: r.psi_end,
                motion,
            },
        );
        for i in 0..=300 {
            let v1 = -1.0 + i as f64 * 0.0137;
            if let Some(c) = search.fastest(v1, best) {
                panic!("v1 = {v1}: {} < {best}", c.total);
            }
        }
    }

    #[test]
    fn a_tiny_tau_max_is_refused_before_any_table_is_built() {
        // The reliability reproducer 05: tau_max = 1e-100 once indexed past a table's end.
        let m = ArmParams::arai_table1().model();
        for tau_max in [1e-100, 1e-30, 1e-6] {
            let e = plan(
                &m,
                &PtpRequest {
                    tau_max,
                    ..request()
                },
            )
            .unwrap_err();
            assert!(matches!(e, PlanError::TooSlow { .. }), "{e}");
            assert!(e.to_string().contains("raise tau_max"), "{e}");
        }
    }

    #[test]
    fn limits_refuse_with_the_excess() {
        let m = ArmParams::arai_table1().model();
        let r = PtpRequest {
            torque_limit: Some(12.0),
            ..request()
        };
        let e = plan(&m, &r).unwrap_err();
        assert!(matches!(e, PlanError::TorqueLimit { .. }), "{e}");
        assert!(
            e.to_string()
                .contains("over the actuator's limit of 12.000 N m by"),
            "{e}"
        );
        let r = PtpRequest {
            holding_torque: Some(0.5),
            ..request()
        };
        assert!(matches!(
            plan(&m, &r).unwrap_err(),
            PlanError::BrakeSlip { .. }
        ));
        let r = PtpRequest {
            psi_end: 2.28,
            ..request()
        };
        assert!(matches!(
            plan(&m, &r).unwrap_err(),
            PlanError::NearUncontrollable { .. }
        ));
    }
}
