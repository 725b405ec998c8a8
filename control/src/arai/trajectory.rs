//! The passive joint's trajectory with its brake windows (Arai eq. 14) and its duration from the
//! torque bound (Arai eq. 15, 16).

use super::error::PlanError;
use crate::model::ArmModel;
use std::f64::consts::TAU;

/// `T1' - T1`: the brake-release window before joint 2 moves.
pub const RELEASE_WINDOW: f64 = 0.020;
/// `T2 - T2'`: the brake-engage window after joint 2 stops.
pub const ENGAGE_WINDOW: f64 = 0.060;

/// Arai eq. 14: `psi_d` is `psi0` on `[T1, T1']`, then
/// `psi0 + (psi_end - psi0)(s - sin(2 pi s) / (2 pi))` with `s = (t - T1') / (T2' - T1')`, then
/// `psi_end` on `[T2', T2]`. Times are relative to `T1 = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PsiTrajectory {
    /// `psi_d(T1)`, rad.
    pub psi0: f64,
    /// `psi_d(T2)`, rad.
    pub psi_end: f64,
    /// `T2' - T1'`.
    pub motion: f64,
}

/// `psi_d`, `psi'_d`, `psi''_d` at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PsiPoint {
    /// rad.
    pub psi: f64,
    /// rad/s.
    pub psi_dot: f64,
    /// rad/s^2.
    pub psi_dd: f64,
}

impl PsiTrajectory {
    /// `T1'` (brake released, motion starts).
    pub fn t1p(&self) -> f64 {
        RELEASE_WINDOW
    }

    /// `T2'` (motion ends, brake engage commanded).
    pub fn t2p(&self) -> f64 {
        RELEASE_WINDOW + self.motion
    }

    /// `T2 - T1`.
    pub fn duration(&self) -> f64 {
        RELEASE_WINDOW + self.motion + ENGAGE_WINDOW
    }

    /// The trajectory at `t` (from `T1`).
    pub fn at(&self, t: f64) -> PsiPoint {
        let s = ((t - self.t1p()) / self.motion).clamp(0.0, 1.0);
        let delta = self.psi_end - self.psi0;
        let moving = t > self.t1p() && t < self.t2p();
        let (sn, cs) = (TAU * s).sin_cos();
        PsiPoint {
            psi: self.psi0 + delta * (s - sn / TAU),
            psi_dot: if moving {
                delta * (1.0 - cs) / self.motion
            } else {
                0.0
            },
            psi_dd: if moving {
                delta * TAU * sn / (self.motion * self.motion)
            } else {
                0.0
            },
        }
    }
}

/// The largest `|A(psi)|` on the way from `psi0` to `psi_end` (the worst case the torque
/// bound must cover; SPEC §6).
pub(crate) fn max_abs_a(model: &ArmModel, psi0: f64, psi_end: f64) -> f64 {
    const SAMPLES: usize = 256;
    (0..=SAMPLES)
        .map(|i| {
            model
                .a(psi0 + (psi_end - psi0) * i as f64 / SAMPLES as f64)
                .abs()
        })
        .fold(0.0, f64::max)
}

/// `T2' - T1'` from the torque bound (Arai eq. 15, 16): `psi''_max = tau_max / max |A|`,
/// `T2' - T1' = sqrt(2 pi |psi_end - psi0| / psi''_max)`.
pub(crate) fn motion_duration(model: &ArmModel, psi0: f64, psi_end: f64, tau_max: f64) -> f64 {
    let psi_dd_max = tau_max / max_abs_a(model, psi0, psi_end);
    (TAU * (psi_end - psi0).abs() / psi_dd_max).sqrt()
}

/// The smallest `|M21|` a plan may pass through, as a fraction of `M22`: below a tenth, joint 1
/// must swing ten times as fast as joint 2 moves (`phi'' = -(M22/M21) psi''`, Arai eq. 3) and
/// the gains of eq. 6 grow without bound.
pub(crate) const M21_MARGIN: f64 = 0.1;

/// Refuses a path of joint 2 that comes near the uncontrollable configuration `M21 = 0`.
pub fn check_controllable(model: &ArmModel, psi0: f64, psi_end: f64) -> Result<(), PlanError> {
    const SAMPLES: usize = 256;
    let margin = M21_MARGIN * model.m22;
    let worst = (0..=SAMPLES)
        .map(|i| psi0 + (psi_end - psi0) * i as f64 / SAMPLES as f64)
        .min_by(|a, b| model.m21(*a).abs().total_cmp(&model.m21(*b).abs()))
        .unwrap_or(psi0);
    let sign_change = model.m21(psi0).signum() != model.m21(psi_end).signum();
    let m21 = if sign_change { 0.0 } else { model.m21(worst) };
    if m21.abs() < margin {
        return Err(PlanError::NearUncontrollable {
            psi: worst,
            m21,
            margin,
            singular: model.uncontrollable_psi().unwrap_or(f64::NAN),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ArmParams;

    #[test]
    fn trajectory_meets_the_papers_conditions() {
        let tr = PsiTrajectory {
            psi0: 0.0,
            psi_end: 1.0,
            motion: 0.42,
        };
        assert!((tr.duration() - 0.5).abs() < 1e-12);
        for t in [0.0, 0.01, tr.t1p()] {
            assert_eq!(tr.at(t).psi, 0.0);
            assert_eq!(tr.at(t).psi_dot, 0.0);
        }
        for t in [tr.t2p(), tr.t2p() + 0.03, tr.duration()] {
            assert!((tr.at(t).psi - 1.0).abs() < 1e-12);
            assert_eq!(tr.at(t).psi_dot, 0.0);
        }
        // psi' and psi'' are the derivatives of psi.
        let h = 1e-6;
        for t in [0.05, 0.2, 0.3, 0.41] {
            let p = tr.at(t);
            let num_v = (tr.at(t + h).psi - tr.at(t - h).psi) / (2.0 * h);
            let num_a = (tr.at(t + h).psi_dot - tr.at(t - h).psi_dot) / (2.0 * h);
            assert!((num_v - p.psi_dot).abs() < 1e-6);
            assert!((num_a - p.psi_dd).abs() < 1e-4);
        }
    }

    #[test]
    fn duration_keeps_the_inertial_torque_at_tau_max() {
        let m = ArmParams::arai_table1().model();
        let (psi_end, tau_max) = (std::f64::consts::FRAC_PI_3, 12.0);
        let tr = PsiTrajectory {
            psi0: 0.0,
            psi_end,
            motion: motion_duration(&m, 0.0, psi_end, tau_max),
        };
        // The paper's PTP move (0 -> pi/3 at 12 N m) takes T2 - T1 of about 0.5 s.
        assert!((tr.duration() - 0.5).abs() < 0.01, "{}", tr.duration());
        let peak = (0..=1000)
            .map(|i| {
                let p = tr.at(tr.duration() * i as f64 / 1000.0);
                (m.a(p.psi) * p.psi_dd).abs()
            })
            .fold(0.0, f64::max);
        assert!(peak <= tau_max + 1e-9 && peak > 0.9 * tau_max, "{peak}");
    }

    #[test]
    fn paths_near_m21_zero_are_refused() {
        let m = ArmParams::arai_table1().model();
        assert!(check_controllable(&m, 0.0, 1.5).is_ok());
        let e = check_controllable(&m, 0.0, 2.25).unwrap_err();
        assert!(matches!(e, PlanError::NearUncontrollable { .. }));
        assert!(e.to_string().contains("M21"), "{e}");
        assert!(check_controllable(&m, 2.0, 2.6).is_err());
    }
}
