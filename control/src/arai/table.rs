//! The precomputed tables of Sec. III-C: `phi_d(t), phi'_d(t), tau(t)` on `[T1, T2]`, from
//! Arai eq. 3 integrated along the trajectory of eq. 14 at the control period.

use super::computed_torque;
use super::trajectory::PsiTrajectory;
use crate::model::{ArmModel, ArmState};

/// One row per control period from `T1` (row 0) to `T2` (the last row).
#[derive(Clone, Debug, PartialEq)]
pub struct PassiveTable {
    /// The control period (the rows' spacing), s.
    pub dt: f64,
    /// The trajectory of eq. 14 the rows follow; for the minimum-time plan, whose rows follow
    /// its own bang-bang motion, only its brake windows and motion time hold.
    pub trajectory: PsiTrajectory,
    /// `psi_d`, rad.
    pub psi_d: Vec<f64>,
    /// `psi'_d`, rad/s.
    pub psi_dot_d: Vec<f64>,
    /// `phi_d`, rad (Arai eq. 3 integrated).
    pub phi_d: Vec<f64>,
    /// `phi'_d`, rad/s.
    pub phi_dot_d: Vec<f64>,
    /// The feedforward torque of Arai eq. 4 along the plan.
    pub tau: Vec<f64>,
}

impl PassiveTable {
    /// Steps 1-5 of Sec. III-C from `phi(T1), phi'(T1)`: eq. 3 integrated by RK4 over each
    /// control period with `psi_d` taken from eq. 14 inside the step.
    pub(crate) fn build(
        model: &ArmModel,
        trajectory: PsiTrajectory,
        phi_t1: f64,
        phi_dot_t1: f64,
        dt: f64,
    ) -> Self {
        let rows = (trajectory.duration() / dt).round() as usize + 1;
        let mut t = PassiveTable {
            dt,
            trajectory,
            psi_d: Vec::with_capacity(rows),
            psi_dot_d: Vec::with_capacity(rows),
            phi_d: Vec::with_capacity(rows),
            phi_dot_d: Vec::with_capacity(rows),
            tau: Vec::with_capacity(rows),
        };
        let accel = |time: f64, phi_dot: f64| {
            let p = trajectory.at(time);
            computed_torque::phi_dd(model, p.psi, phi_dot, p.psi_dd)
        };
        let (mut phi, mut phi_dot) = (phi_t1, phi_dot_t1);
        for k in 0..rows {
            let time = k as f64 * dt;
            let p = trajectory.at(time);
            let s = ArmState {
                phi,
                psi: p.psi,
                phi_dot,
                psi_dot: p.psi_dot,
            };
            t.psi_d.push(p.psi);
            t.psi_dot_d.push(p.psi_dot);
            t.phi_d.push(phi);
            t.phi_dot_d.push(phi_dot);
            t.tau.push(computed_torque::torque(model, &s, p.psi_dd));
            // RK4 on (phi, phi').
            let k1 = accel(time, phi_dot);
            let k2 = accel(time + dt / 2.0, phi_dot + dt / 2.0 * k1);
            let k3 = accel(time + dt / 2.0, phi_dot + dt / 2.0 * k2);
            let k4 = accel(time + dt, phi_dot + dt * k3);
            phi += dt * phi_dot + dt * dt / 6.0 * (k1 + k2 + k3);
            phi_dot += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        t
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.tau.len()
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.tau.is_empty()
    }

    /// The last row's joint-1 state, `phi_d(T2), phi'_d(T2)`.
    pub fn end(&self) -> (f64, f64) {
        let n = self.len() - 1;
        (self.phi_d[n], self.phi_dot_d[n])
    }

    /// The largest `|tau|` in the table and its row.
    pub fn peak_torque(&self) -> (usize, f64) {
        self.tau.iter().enumerate().fold((0, 0.0), |best, (k, &v)| {
            if v.abs() > best.1 { (k, v.abs()) } else { best }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ArmParams;
    use nalgebra::Vector2;

    #[test]
    fn the_table_drives_the_rigid_model_along_the_trajectory() {
        // Integrate the model itself (fine RK4) under the tabulated torque with the tabulated
        // accelerations: joint 2 must follow eq. 14 to the integration error.
        let model = ArmParams::arai_table1().model();
        let tr = PsiTrajectory {
            psi0: 0.0,
            psi_end: 1.0,
            motion: 0.42,
        };
        let dt = 1e-3;
        let table = PassiveTable::build(&model, tr, 0.2, 1.5, dt);
        assert_eq!(table.len(), 501);
        let mut s = ArmState {
            phi: 0.2,
            psi: 0.0,
            phi_dot: 1.5,
            psi_dot: 0.0,
        };
        let sub = 20;
        let h = dt / sub as f64;
        let mut worst: f64 = 0.0;
        for k in 0..table.len() - 1 {
            for j in 0..sub {
                // The torque that makes psi'' follow eq. 14 exactly at this instant (eq. 4 on
                // the actual state): the table's value at the step start, corrected for the
                // time inside the step, is what a zero-order hold can only approximate, so the
                // reference uses eq. 4 continuously.
                let time = k as f64 * dt + j as f64 * h;
                let f = |s: &ArmState, time: f64| {
                    let p = tr.at(time);
                    let tau = computed_torque::torque(&model, s, p.psi_dd)
                        - model.joint1.torque(s.phi_dot);
                    model.accelerations(s, Vector2::new(tau, 0.0))
                };
                s = rk4(s, time, h, &f);
            }
            worst = worst.max((s.psi - table.psi_d[k + 1]).abs());
            worst = worst.max((s.phi - table.phi_d[k + 1]).abs());
            worst = worst.max((s.phi_dot - table.phi_dot_d[k + 1]).abs());
        }
        assert!(worst < 1e-9, "{worst}");
    }

    fn rk4(s: ArmState, t: f64, h: f64, f: &dyn Fn(&ArmState, f64) -> Vector2<f64>) -> ArmState {
        crate::integrate::rk4(t, s.into(), h, |t, x| {
            let s = ArmState::from(*x);
            let a = f(&s, t);
            [s.phi_dot, s.psi_dot, a.x, a.y]
        })
        .into()
    }
}
