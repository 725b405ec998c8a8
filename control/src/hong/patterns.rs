//! Hong's control patterns #1-#4 and their reverses, chosen by Hong's Table I from the
//! quadrants of the start and the target.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The four patterns (Hong Sec. III-B, Fig. 6). Each is a sequence of amplitude switches at
/// crossings of a centre `(k pi + pi/2, 0)` of the averaged system, ending in the cruising quarter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Base {
    /// Over the centre, turn on the far side, back over it, cruise.
    One,
    /// Over the centre, cruise.
    Two,
    /// Over the centre, over the saddle into the next well, over its centre, turn, back, cruise.
    Three,
    /// Over the centre, over the saddle, over the next centre, cruise.
    Four,
}

/// A pattern; `reversed` is Hong's prime: the mirror image, starting and landing the other way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Pattern {
    pub base: Base,
    pub reversed: bool,
}

/// The quadrant `0..4` of an angle: `[0, pi/2)`, `[pi/2, pi)`, `[pi, 3pi/2)`, `[3pi/2, 2pi)`.
pub(super) fn quadrant(theta: f64) -> usize {
    ((theta.rem_euclid(TAU) / FRAC_PI_2) as usize).min(3)
}

impl Pattern {
    /// Hong's Table I: rows by the quadrant of `theta2d`, columns by that of `theta2(0)`
    /// (both at rest).
    pub(super) fn table1(theta2_0: f64, theta2d: f64) -> Pattern {
        use Base::*;
        const P: [[(Base, bool); 4]; 4] = [
            [(One, false), (Two, false), (Three, false), (Four, false)],
            [(Two, true), (One, true), (Four, true), (Three, true)],
            [(Three, false), (Four, false), (One, false), (Two, false)],
            [(Four, true), (Three, true), (Two, true), (One, true)],
        ];
        let (base, reversed) = P[quadrant(theta2d)][quadrant(theta2_0)];
        Pattern { base, reversed }
    }

    pub(super) fn name(&self) -> &'static str {
        match (self.base, self.reversed) {
            (Base::One, false) => "#1",
            (Base::Two, false) => "#2",
            (Base::Three, false) => "#3",
            (Base::Four, false) => "#4",
            (Base::One, true) => "#1'",
            (Base::Two, true) => "#2'",
            (Base::Three, true) => "#3'",
            (Base::Four, true) => "#4'",
        }
    }

    /// The way joint 2 first moves from rest: towards the centre of its well, which is to the
    /// right from a left quarter (#1, #3, #2', #4').
    pub(super) fn first_direction(&self) -> f64 {
        let rightwards = matches!(self.base, Base::One | Base::Three) != self.reversed;
        if rightwards { 1.0 } else { -1.0 }
    }

    /// Whether the target lies in the neighbouring well (over a saddle).
    pub(super) fn crosses_saddle(&self) -> bool {
        matches!(self.base, Base::Three | Base::Four)
    }

    /// The target as the angle joint 2 will actually reach from `theta2_0` (unwrapped): in the
    /// start's well, or in the next one the way the joint first moves.
    pub(super) fn landing_angle(&self, theta2_0: f64, theta2d: f64) -> f64 {
        let mut well = (theta2_0 / PI).floor();
        if self.crosses_saddle() {
            well += self.first_direction();
        }
        let base = theta2d.rem_euclid(TAU);
        let turns = ((well * PI - base) / TAU).ceil();
        base + TAU * turns
    }
}

/// The way a rest target is approached: it is a turning point of its averaged orbit, reached
/// moving right in a right quarter of its well and moving left in a left quarter.
pub(super) fn approach_direction(theta2d: f64) -> f64 {
    if theta2d.rem_euclid(PI) >= FRAC_PI_2 {
        1.0
    } else {
        -1.0
    }
}

/// Whether joint 2 went over a centre `pi/2 + k pi` between the angles `a` and `b`.
pub(super) fn crosses_centre(a: f64, b: f64) -> bool {
    ((a - FRAC_PI_2) / PI).floor() != ((b - FRAC_PI_2) / PI).floor()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_names_the_papers_patterns() {
        let q = [0.4, 2.0, 3.6, 5.3];
        let names = [
            ["#1", "#2", "#3", "#4"],
            ["#2'", "#1'", "#4'", "#3'"],
            ["#3", "#4", "#1", "#2"],
            ["#4'", "#3'", "#2'", "#1'"],
        ];
        for (row, &target) in q.iter().enumerate() {
            for (col, &start) in q.iter().enumerate() {
                assert_eq!(Pattern::table1(start, target).name(), names[row][col]);
            }
        }
    }

    /// The physics behind the table: the joint leaves rest towards its well's centre, and the
    /// pattern must arrive moving the way the target is approached, in the target's well.
    #[test]
    fn table1_agrees_with_the_averaged_flow() {
        let q = [0.4, 2.0, 3.6, 5.3];
        for &target in &q {
            for &start in &q {
                let p = Pattern::table1(start, target);
                let first = if start.rem_euclid(PI) < FRAC_PI_2 {
                    1.0
                } else {
                    -1.0
                };
                assert_eq!(p.first_direction(), first, "{}", p.name());
                let same_parity =
                    (start / PI).floor() as i64 % 2 == (target / PI).floor() as i64 % 2;
                assert_eq!(p.crosses_saddle(), !same_parity, "{}", p.name());
                // centre crossings before the cruise: #2 one, #1 and #4 two, #3 three; each
                // flips the direction of motion after a turn, so the arrival direction is
                // `first` for #2, #4 and `-first` for #1, #3.
                let arrival = match p.base {
                    Base::Two | Base::Four => first,
                    Base::One | Base::Three => -first,
                };
                assert_eq!(
                    arrival,
                    approach_direction(target),
                    "{} {start} -> {target}",
                    p.name()
                );
                let landing = p.landing_angle(start, target);
                assert!(
                    (landing - target).rem_euclid(TAU) < 1e-12
                        || (target - landing).rem_euclid(TAU) < 1e-12
                );
                let wells = ((landing / PI).floor() - (start / PI).floor()) as i64;
                let expected = if p.crosses_saddle() { first as i64 } else { 0 };
                assert_eq!(
                    wells,
                    expected,
                    "{} {start} -> {target}: lands at {landing}",
                    p.name()
                );
            }
        }
    }

    #[test]
    fn landing_keeps_the_written_target_when_it_is_in_reach() {
        let p = Pattern::table1(0.5, FRAC_PI_2 / 2.0);
        assert_eq!(p.landing_angle(0.5, FRAC_PI_2 / 2.0), FRAC_PI_2 / 2.0);
        // from -0.8 (a right quarter of the well (-pi, 0)) to 0.8: over the saddle at 0? No:
        // #4 goes left, into (-2 pi, -pi)
        let p = Pattern::table1(-0.8, 0.8);
        assert_eq!(p.name(), "#4");
        assert!((p.landing_angle(-0.8, 0.8) - (0.8 - TAU)).abs() < 1e-12);
    }
}
