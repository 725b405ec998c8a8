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
pub fn inverse(lengths: [f64; 2], end: (f64, f64), psi_sign: f64) -> (f64, f64) {
    let [l1, l2] = lengths;
    let r = end.0.hypot(end.1).clamp((l1 - l2).abs(), l1 + l2);
    let c = ((r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let psi = if psi_sign < 0.0 { -c.acos() } else { c.acos() };
    let phi = end.1.atan2(end.0) - (l2 * psi.sin()).atan2(l1 + l2 * psi.cos());
    (phi, psi)
}

#[cfg(test)]
mod tests {
    use super::*;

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
