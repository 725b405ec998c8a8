//! What a frame shows, and how it is laid out and painted (as egui shapes, so the off-screen
//! renderer and the window draw the same picture).

use crate::brake::BrakeState;
use crate::kinematics::joints;
use crate::record::Trace;
use crate::scene::Scene;
use crate::style::{self, Rgb};
use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Shape, Stroke, pos2};
use underarm_control::ArmParams;

/// The arm as drawn: angles, geometry, brake state, torque, and the controller's desired arm.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmPose {
    /// `[L, link 2 length]`, m.
    pub lengths: [f64; 2],
    /// Joint 1's angle, rad.
    pub phi: f64,
    /// Joint 2's angle, rad.
    pub psi: f64,
    /// The brake's state.
    pub brake: BrakeState,
    /// Applied joint-1 torque (`tau1`) and the actuator's limit, N m.
    pub torque: f64,
    /// See `torque`.
    pub torque_limit: f64,
    /// Applied joint-2 torque (`tau2`), N m.
    pub torque2: f64,
    /// Which joints have a motor, `[joint 1, joint 2]`: each draws its torque arc.
    pub motors: [bool; 2],
    /// The joint the brake disk is drawn on (`[brake] joint`: 1 or 2); none on a driven joint.
    pub brake_joint: usize,
    /// The desired `(phi_d, psi_d)`, drawn as a ghost arm.
    pub desired: Option<(f64, f64)>,
    /// The time shown, s.
    pub t: f64,
    /// The controller's phase name.
    pub phase: String,
    /// The direction gravity pulls in, rad (as `phi`, `[plant] down`): the picture turns it to
    /// the bottom of the screen.
    pub down: f64,
    /// The arm's total energy, J, shown where gravity acts (`None` in the horizontal plane).
    pub energy: Option<f64>,
}

impl ArmPose {
    /// Sample `k` of a run of `scene`. The ghost uses the `phi_d` / `psi_d` channels when
    /// recorded (a missing one takes the true angle).
    pub(crate) fn from_trace(trace: &Trace, k: usize, scene: &Scene) -> ArmPose {
        let arm = &scene.arm;
        let lengths = [arm.link1.length, arm.link2.length];
        let s = &trace.samples[k];
        let channel = |name: &str| {
            let i = trace.channels.iter().position(|c| c == name)?;
            Some(trace.values_at(k)[i])
        };
        let desired = match (channel("phi_d"), channel("psi_d")) {
            (None, None) => None,
            (phi_d, psi_d) => Some((phi_d.unwrap_or(s.truth.phi), psi_d.unwrap_or(s.truth.psi))),
        };
        ArmPose {
            lengths,
            phi: s.truth.phi,
            psi: s.truth.psi,
            brake: s.brake,
            torque: s.tau,
            torque_limit: scene.actuator.torque_limit,
            torque2: s.tau2,
            motors: motors(scene),
            brake_joint: brake_joint(scene),
            desired,
            t: trace.time(k),
            phase: s.phase.to_string(),
            down: arm.gravity.down,
            energy: energy(arm, &s.truth),
        }
    }

    /// Base, elbow and end point in metres.
    pub fn joints(&self) -> [(f64, f64); 3] {
        joints(self.lengths, self.phi, self.psi)
    }

    /// Whether the brake disk is drawn: the brake's joint is not driven.
    fn shows_brake(&self) -> bool {
        !self.motors[self.brake_joint - 1]
    }
}

/// Which of `scene`'s joints have a motor.
pub(crate) fn motors(scene: &Scene) -> [bool; 2] {
    scene.joints.map(|j| j.is_driven())
}

/// The joint `scene`'s brake sits on (2 without a brake, where the papers' arm has it).
pub(crate) fn brake_joint(scene: &Scene) -> usize {
    scene.brake.map_or(2, |b| b.joint)
}

/// `arm`'s total energy at `s` where gravity acts.
pub(crate) fn energy(arm: &ArmParams, s: &underarm_control::ArmState) -> Option<f64> {
    let model = arm.model();
    model.has_gravity().then(|| model.energy(s))
}

/// World (metres, y up) to screen (pixels, y down): the base at the rect's centre, the full
/// reach filling 45 % of the shorter side, the plane turned so that gravity points down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub(crate) centre: Pos2,
    /// Pixels per metre.
    pub(crate) scale: f32,
    /// How far the plane turns on screen, rad: `-pi/2 - down` (0 for the default `down`).
    pub(crate) turn: f64,
}

impl View {
    /// The view that fits an arm of `lengths` (m) in `rect`, its base at the centre.
    pub fn fit(rect: Rect, lengths: [f64; 2]) -> View {
        let reach = (lengths[0] + lengths[1]).max(1e-6) as f32;
        View {
            centre: rect.center(),
            scale: 0.45 * rect.width().min(rect.height()) / reach,
            turn: 0.0,
        }
    }

    /// The same view, turned so that `down` (rad, as `phi`) points to the screen's bottom.
    pub fn turned(self, down: f64) -> View {
        View {
            turn: -std::f64::consts::FRAC_PI_2 - down,
            ..self
        }
    }

    /// The screen position of the point `p` (m, the arm's plane).
    pub fn to_screen(&self, p: (f64, f64)) -> Pos2 {
        let p = rotate(p, self.turn);
        pos2(
            self.centre.x + self.scale * p.0 as f32,
            self.centre.y - self.scale * p.1 as f32,
        )
    }

    pub(crate) fn to_world(self, p: Pos2) -> (f64, f64) {
        let p = (
            ((p.x - self.centre.x) / self.scale) as f64,
            ((self.centre.y - p.y) / self.scale) as f64,
        );
        rotate(p, -self.turn)
    }

    /// Link width in pixels (28 mm drawn, at least 4 px).
    pub(crate) fn link_width(&self) -> f32 {
        (0.028 * self.scale).max(4.0)
    }
}

/// `p` turned by `a` about the origin (`p` itself, untouched, for `a = 0`).
fn rotate(p: (f64, f64), a: f64) -> (f64, f64) {
    if a == 0.0 {
        return p;
    }
    let (s, c) = a.sin_cos();
    (c * p.0 - s * p.1, s * p.0 + c * p.1)
}

pub(crate) fn color(c: Rgb) -> Color32 {
    Color32::from_rgb(c[0], c[1], c[2])
}

fn faded(c: Rgb, alpha: f32) -> Color32 {
    Color32::from_rgba_unmultiplied(c[0], c[1], c[2], (alpha * 255.0) as u8)
}

/// Paints the workspace, trail (end points in metres, oldest first), ghost arm, torque arc, arm
/// and text overlay into `rect`, over a background of `style::BACKGROUND` (the caller's: a
/// full-size fill costs a CPU renderer far more than clearing to that colour).
pub(crate) fn paint(painter: &Painter, rect: Rect, pose: &ArmPose, trail: &[(f64, f64)]) {
    let view = View::fit(rect, pose.lengths).turned(pose.down);
    let w = view.link_width();
    let reach = (pose.lengths[0] + pose.lengths[1]) as f32 * view.scale;
    ring(
        painter,
        view.centre,
        reach,
        Stroke::new(1.0, faded(style::DESIRED, 0.35)),
    );

    // The trail as one path fading in with age: each vertex takes the alpha of the nearest trail
    // point (one path has half the triangles of a segment each, and no darker joints).
    if trail.len() > 1 {
        let pts: Vec<Pos2> = trail.iter().map(|&q| view.to_screen(q)).collect();
        let near = pts.clone();
        let n = pts.len() as f32;
        let stroke = egui::epaint::PathStroke::new_uv(2.0, move |_, at| {
            let i = (0..near.len())
                .min_by(|&i, &j| near[i].distance_sq(at).total_cmp(&near[j].distance_sq(at)))
                .unwrap_or(0);
            faded(style::TRAIL, 0.15 + 0.7 * i as f32 / n)
        });
        painter.add(Shape::line(pts, stroke));
    }

    if let Some((phi_d, psi_d)) = pose.desired {
        let [b, e, p] = joints(pose.lengths, phi_d, psi_d).map(|q| view.to_screen(q));
        let ghost = Stroke::new(w, faded(style::DESIRED, 0.45));
        painter.line_segment([b, e], ghost);
        painter.line_segment([e, p], ghost);
        painter.circle_filled(p, 0.5 * w, faded(style::DESIRED, 0.45));
    }

    let [base, elbow, end] = pose.joints().map(|q| view.to_screen(q));
    if pose.motors[0] {
        paint_torque_arc(
            painter,
            &view,
            view.centre,
            pose.phi,
            pose.torque,
            pose.torque_limit,
        );
    }
    if pose.motors[1] {
        let along = pose.phi + pose.psi;
        paint_torque_arc(
            painter,
            &view,
            elbow,
            along,
            pose.torque2,
            pose.torque_limit,
        );
    }

    painter.line_segment([base, elbow], Stroke::new(w, color(style::LINK1)));
    painter.line_segment([elbow, end], Stroke::new(w, color(style::LINK2)));
    painter.circle_filled(end, 0.5 * w, color(style::LINK2));
    painter.circle_filled(base, 0.9 * w, color(style::JOINT));
    if pose.shows_brake() {
        // The brake disk, coloured by its state.
        let at = if pose.brake_joint == 1 { base } else { elbow };
        painter.circle_filled(at, 0.95 * w, color(style::JOINT));
        painter.circle_filled(at, 0.75 * w, color(style::brake(pose.brake)));
    } else {
        painter.circle_filled(elbow, 0.75 * w, color(style::JOINT));
    }

    let torques = match pose.motors {
        [true, false] => format!("tau = {:+.2} N m", pose.torque),
        [false, true] => format!("tau2 = {:+.2} N m", pose.torque2),
        _ => format!(
            "tau1 = {:+.2} N m   tau2 = {:+.2} N m",
            pose.torque, pose.torque2
        ),
    };
    let brake = if pose.shows_brake() {
        format!("   brake: {}", pose.brake.as_str())
    } else {
        String::new()
    };
    let mut text = format!(
        "t = {:.3} s   phase: {}\nphi = {:+.4} rad   psi = {:+.4} rad\n{torques}{brake}",
        pose.t, pose.phase, pose.phi, pose.psi,
    );
    if let Some(e) = pose.energy {
        text.push_str(&format!("\nenergy = {e:+.4} J   (gravity down)"));
    }
    painter.text(
        rect.left_top() + egui::vec2(8.0, 6.0),
        Align2::LEFT_TOP,
        text,
        FontId::proportional(14.0),
        color(style::JOINT),
    );
}

/// A circle outline as a closed polyline of as few sides as keep it within 0.25 px of the true
/// circle (sagitta `r (1 - cos(pi / n))`); egui's own circles take 64 or 128 sides, and every
/// side is triangles a CPU rasterizer sets up.
fn ring(painter: &Painter, centre: Pos2, r: f32, stroke: Stroke) {
    let n = ((std::f32::consts::PI * (r / 0.5).sqrt()).ceil() as usize).max(8);
    let pts = (0..n)
        .map(|i| {
            let a = std::f32::consts::TAU * i as f32 / n as f32;
            centre + r * egui::vec2(a.cos(), a.sin())
        })
        .collect();
    painter.add(Shape::closed_line(pts, stroke));
}

/// An arc about a joint (`at`, on screen) starting along its outer link (at angle `along`, as
/// `phi` is), of angle `pi * torque / limit` (a half turn at the limit), counter-clockwise for
/// positive torque, with an arrowhead.
fn paint_torque_arc(painter: &Painter, view: &View, at: Pos2, along: f64, torque: f64, limit: f64) {
    let r = 1.9 * view.link_width() + 6.0;
    let limit = limit.abs().max(1e-9);
    let sweep = std::f64::consts::PI * (torque / limit).clamp(-1.0, 1.0);
    ring(painter, at, r, Stroke::new(1.0, faded(style::TORQUE, 0.25)));
    if sweep.abs() < 1e-3 {
        return;
    }
    let n = ((sweep.abs() * 24.0).ceil() as usize).max(2);
    let point = |a: f64, rr: f32| {
        let a = if view.turn == 0.0 { a } else { a + view.turn };
        pos2(at.x + rr * a.cos() as f32, at.y - rr * a.sin() as f32)
    };
    let pts: Vec<Pos2> = (0..=n)
        .map(|i| point(along + sweep * i as f64 / n as f64, r))
        .collect();
    painter.add(Shape::line(pts, Stroke::new(3.0, color(style::TORQUE))));
    let tip = along + sweep;
    let back = tip - sweep.signum() * 0.35;
    painter.add(Shape::convex_polygon(
        vec![point(tip, r), point(back, r + 6.0), point(back, r - 6.0)],
        color(style::TORQUE),
        Stroke::NONE,
    ));
}

/// Arai's Fig. 8 as a frame: every pose superimposed (first and last bold), link 2 in the
/// brake's colour (over the background, as for [`paint`]).
pub(crate) fn paint_stick(painter: &Painter, rect: Rect, poses: &[ArmPose], interval: f64) {
    let Some(first) = poses.first() else { return };
    let view = View::fit(rect, first.lengths).turned(first.down);
    let w = view.link_width();
    let last = poses.len() - 1;
    for (i, pose) in poses.iter().enumerate() {
        let (width, alpha) = if i == 0 || i == last {
            (w, 1.0)
        } else {
            (0.3 * w, 0.6)
        };
        let [b, e, p] = pose.joints().map(|q| view.to_screen(q));
        painter.line_segment([b, e], Stroke::new(width, faded(style::LINK1, alpha)));
        painter.line_segment(
            [e, p],
            Stroke::new(width, faded(style::brake(pose.brake), alpha)),
        );
        painter.circle_filled(p, 0.5 * width + 1.0, faded(style::JOINT, alpha));
    }
    painter.circle_filled(view.centre, 0.9 * w, color(style::JOINT));
    let text = format!(
        "stick diagram: {} poses every {:.0} ms, t = {:.2}..{:.2} s\nlink 2 green: brake released, red: held",
        poses.len(),
        1e3 * interval,
        first.t,
        poses[last].t
    );
    painter.text(
        rect.left_top() + egui::vec2(8.0, 6.0),
        Align2::LEFT_TOP,
        text,
        FontId::proportional(14.0),
        color(style::JOINT),
    );
}
