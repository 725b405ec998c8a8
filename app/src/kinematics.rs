//! Planar two-link kinematics: joint positions from angles and angles from an end point.

/// Base, elbow and end point of the arm at `(phi, psi)` (`psi` relative to link 1), metres.
pub fn joints(lengths: [f64; 2], phi: f64, psi: f64) -> [(f64, f64); 3] {
    let elbow = (lengths[0] * phi.cos(), lengths[0] * phi.sin());
    let end = (
        elbow.0 + lengths[1] * (phi + psi).cos(),
        elbow.1 + lengths[1] * (phi + psi).sin(),
    );
    [(0.0, 0.0), elbow, end]
}

/// The `(phi, psi)` placing the end point at `end`, with `psi` of the sign of `psi_sign`
/// (elbow side); a point out of reach is pulled onto the workspace's boundary along its ray.
pub(crate) fn inverse(lengths: [f64; 2], end: (f64, f64), psi_sign: f64) -> (f64, f64) {
    let [l1, l2] = lengths;
    let r = end.0.hypot(end.1).clamp((l1 - l2).abs(), l1 + l2);
    let c = ((r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let psi = if psi_sign < 0.0 { -c.acos() } else { c.acos() };
    let phi = end.1.atan2(end.0) - (l2 * psi.sin()).atan2(l1 + l2 * psi.cos());
    (phi, psi)
}

/// A point of the arm: on link `link` (0 or 1), `s` metres out from the joint it turns about.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LinkPoint {
    pub(crate) link: usize,
    pub(crate) s: f64,
}

impl LinkPoint {
    /// The point of either link nearest to `p` (metres).
    pub(crate) fn nearest(lengths: [f64; 2], phi: f64, psi: f64, p: (f64, f64)) -> LinkPoint {
        let j = joints(lengths, phi, psi);
        let on = |link: usize| {
            let (a, b) = (j[link], j[link + 1]);
            let d = (b.0 - a.0, b.1 - a.1);
            let s = ((p.0 - a.0) * d.0 + (p.1 - a.1) * d.1) / lengths[link].powi(2);
            let s = s.clamp(0.0, 1.0) * lengths[link];
            let at = LinkPoint { link, s }.position(lengths, phi, psi);
            (LinkPoint { link, s }, (at.0 - p.0).hypot(at.1 - p.1))
        };
        let (a, b) = (on(0), on(1));
        if b.1 <= a.1 { b.0 } else { a.0 }
    }

    /// Where the point is at `(phi, psi)`, metres.
    pub(crate) fn position(self, lengths: [f64; 2], phi: f64, psi: f64) -> (f64, f64) {
        let [base, elbow, _] = joints(lengths, phi, psi);
        let (from, angle) = if self.link == 0 {
            (base, phi)
        } else {
            (elbow, phi + psi)
        };
        (from.0 + self.s * angle.cos(), from.1 + self.s * angle.sin())
    }

    /// The joint torques `J^T f` (N m) of a force `f` (N) applied at the point.
    pub(crate) fn torques(self, lengths: [f64; 2], phi: f64, psi: f64, f: (f64, f64)) -> [f64; 2] {
        let p = self.position(lengths, phi, psi);
        // Joint 1 turns the whole point about the base, joint 2 only a point of link 2 about
        // the elbow: tau_i = (r_i x f), r_i from the joint to the point.
        let elbow = joints(lengths, phi, psi)[1];
        let moment = |about: (f64, f64)| (p.0 - about.0) * f.1 - (p.1 - about.1) * f.0;
        let tau2 = if self.link == 1 { moment(elbow) } else { 0.0 };
        [moment((0.0, 0.0)), tau2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_force_does_the_work_of_its_joint_torques() {
        // Virtual work: f . dp = tau . dq for a small joint motion dq.
        let l = [0.3, 0.25];
        let (phi, psi, f) = (0.4, -0.9, (1.3, -0.7));
        for point in [LinkPoint { link: 0, s: 0.2 }, LinkPoint { link: 1, s: 0.1 }] {
            let tau = point.torques(l, phi, psi, f);
            let h = 1e-7;
            for (i, dq) in [(h, 0.0), (0.0, h)].into_iter().enumerate() {
                let a = point.position(l, phi + dq.0, psi + dq.1);
                let b = point.position(l, phi - dq.0, psi - dq.1);
                let work = (f.0 * (a.0 - b.0) + f.1 * (a.1 - b.1)) / (2.0 * h);
                assert!(
                    (work - tau[i]).abs() < 1e-7,
                    "{point:?} joint {i}: {work} {tau:?}"
                );
            }
        }
        assert_eq!(
            LinkPoint { link: 0, s: 0.2 }.torques(l, phi, psi, f)[1],
            0.0
        );
    }

    #[test]
    fn the_nearest_point_is_on_the_link_under_the_pointer() {
        let l = [0.3, 0.3];
        // Arm along x: link 1 from 0 to 0.3, link 2 from 0.3 to 0.6.
        let near = |p| LinkPoint::nearest(l, 0.0, 0.0, p);
        for (p, link, s) in [
            ((0.1, 0.02), 0, 0.1),
            ((0.5, -0.01), 1, 0.2),
            ((0.9, 0.0), 1, 0.3),
        ] {
            let got = near(p);
            assert!(
                got.link == link && (got.s - s).abs() < 1e-12,
                "{p:?}: {got:?}"
            );
        }
    }

    #[test]
    fn inverse_undoes_joints() {
        let l = [0.3, 0.3];
        for (phi, psi) in [(0.3, 0.7), (-1.0, -0.4), (2.0, 1.2)] {
            let end = joints(l, phi, psi)[2];
            let (p, q) = inverse(l, end, psi);
            assert!(
                (p - phi).abs() < 1e-12 && (q - psi).abs() < 1e-12,
                "{phi} {psi} -> {p} {q}"
            );
        }
    }
}
