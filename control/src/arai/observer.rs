//! The minimal-order (Gopinath) observer of `psi'` from `psi` and `phi'` (Arai eq. 10-13),
//! with `h1 = 0`, `h3 = -M21 / M22`.

use crate::model::ArmModel;

/// Arai eq. 12, `z' = -h2 z - h2^2 psi + (M21/M22) h2 phi'`,
/// `psi'_hat = z + h2 psi - (M21/M22) phi'`, run in its transfer-function form eq. 13:
/// `psi'_hat = h2/(s + h2) s psi + s/(s + h2) (-(M21/M22) phi')
///           = -(M21/M22) phi' + h2/(s + h2) (s psi + (M21/M22) phi')`,
/// with `s psi` the encoder's backward difference (as `phi'` is), and the low-pass stepped
/// exactly for inputs held over a period. Stepping eq. 12 directly with `psi` held would bias
/// the estimate by `h2 psi' dt / 2`. Its pole is `-h2`; `h2 = 0` gives the velocity that law
/// A(8) feeds back.
#[derive(Clone, Debug)]
pub(super) struct Observer {
    pub h2: f64,
    /// The low-passed `s psi + (M21/M22) phi'`.
    filtered: Option<f64>,
}

impl Observer {
    pub(super) fn new(h2: f64) -> Self {
        Observer { h2, filtered: None }
    }

    /// The estimate for this period's measurements. The filter starts at its input, so the
    /// first estimate is the measured `psi'`.
    pub(super) fn estimate(
        &mut self,
        model: &ArmModel,
        psi: f64,
        psi_dot: f64,
        phi_dot: f64,
        dt: f64,
    ) -> f64 {
        let r = model.m21(psi) / model.m22;
        let input = psi_dot + r * phi_dot;
        let e = (-self.h2 * dt).exp();
        let f = match self.filtered {
            Some(f) => e * f + (1.0 - e) * input,
            None => input,
        };
        self.filtered = Some(f);
        f - r * phi_dot
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ArmParams;

    #[test]
    fn estimate_follows_psi_rate_off_the_coupling_relation() {
        // psi rising at 2 rad/s while phi' stays put (off the A(7) relation): the estimate
        // converges to the measured rate with the pole -h2, up to the lag of the varying
        // M21/M22 through the filter, |d(M21/M22)/dt| phi' / h2 < 1.5 * 0.2 * 2 * 0.5 / 200.
        let m = ArmParams::arai_table1().model();
        let mut o = Observer::new(200.0);
        let dt = 1e-3;
        let mut last = 0.0;
        for k in 0..100 {
            last = o.estimate(
                &m,
                2.0 * k as f64 * dt,
                if k == 0 { 0.0 } else { 2.0 },
                0.5,
                dt,
            );
        }
        assert!((last - 2.0).abs() < 1.5e-3, "{last}");
    }

    #[test]
    fn h2_zero_feeds_back_the_coupled_phi_rate() {
        let m = ArmParams::arai_table1().model();
        let mut o = Observer::new(0.0);
        assert_eq!(o.estimate(&m, 0.0, 0.0, 0.0, 1e-3), 0.0);
        // Whatever psi's encoder says later, h2 = 0 only sees phi'.
        let r = m.m21(0.0) / m.m22;
        assert!((o.estimate(&m, 0.0, 0.7, 1.0, 1e-3) + r).abs() < 1e-12);
    }
}
