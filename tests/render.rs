//! The renderer: a known pose drawn off-screen lands where the kinematics put it, in the right
//! colours, and matches a golden image within anti-aliasing tolerance.
//!
//! Without a graphics adapter these tests say so and pass, unless `UNDERARM_REQUIRE_GPU` is set
//! (CI sets it), which makes a missing adapter a failure.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap
#![cfg(feature = "render")]

use underarm::brake::BrakeState;
use underarm::render::{ArmPose, Frame, Offscreen, RenderError, View, gpu_required};
use underarm::style::{self, Rgb};

const W: u32 = 640;
const H: u32 = 480;

fn offscreen() -> Option<Offscreen> {
    match Offscreen::new(W, H) {
        Ok(o) => Some(o),
        Err(e @ RenderError::NoAdapter(_)) if !gpu_required() => {
            eprintln!("skipped: {e}");
            None
        }
        Err(e) => panic!("{e}"),
    }
}

fn pose(brake: BrakeState) -> ArmPose {
    ArmPose {
        lengths: [0.3, 0.3],
        phi: 0.5,
        psi: 0.9,
        brake,
        torque: 3.0,
        torque_limit: 12.0,
        torque2: 0.0,
        motors: [true, false],
        brake_joint: 2,
        desired: None,
        t: 1.25,
        phase: "ii".into(),
        down: -std::f64::consts::FRAC_PI_2,
        energy: None,
    }
}

fn view() -> View {
    View::fit(
        egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(W as f32, H as f32)),
        [0.3, 0.3],
    )
}

/// Whether some pixel within 2 px of `at` has colour `c` (each channel within 6 counts).
fn near(frame: &Frame, at: egui::Pos2, c: Rgb) -> bool {
    let (x0, y0) = (at.x.round() as i64, at.y.round() as i64);
    (-2..=2).any(|dy| {
        (-2..=2).any(|dx| {
            let p = frame.pixel((x0 + dx) as u32, (y0 + dy) as u32);
            (0..3).all(|i| (p[i] as i32 - c[i] as i32).abs() <= 6)
        })
    })
}

fn pixel(frame: &Frame, at: egui::Pos2) -> [u8; 4] {
    frame.pixel(at.x.round() as u32, at.y.round() as u32)
}

#[test]
fn a_known_pose_lands_on_its_joint_positions() {
    let Some(mut gpu) = offscreen() else { return };
    let p = pose(BrakeState::Holding);
    let frame = gpu.render(&p, &[]).unwrap();
    let v = view();
    let [base, elbow, end] = p.joints();
    let mid = |a: (f64, f64), b: (f64, f64)| (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
    let checks = [
        ("base", base, style::JOINT),
        ("link 1", mid(base, elbow), style::LINK1),
        ("brake at joint 2", elbow, style::brake(BrakeState::Holding)),
        ("link 2", mid(elbow, end), style::LINK2),
        ("end point", end, style::LINK2),
    ];
    for (what, world, c) in checks {
        let at = v.to_screen(world);
        assert!(
            near(&frame, at, c),
            "{what} at {at:?}: {:?}, expected {c:?}",
            pixel(&frame, at)
        );
    }
    // Away from the arm, the torque arc, the workspace circle and the text: background.
    for world in [(-0.2, -0.2), (0.35, -0.3), (-0.4, 0.1), (0.1, -0.45)] {
        let at = v.to_screen(world);
        let px = pixel(&frame, at);
        assert_eq!(
            &px[..3],
            &style::BACKGROUND,
            "background at {world:?} ({at:?})"
        );
    }
    // The end point is where the arm ends: one link width further along link 2 is background.
    let beyond = (
        end.0 + 0.03 * (p.phi + p.psi).cos(),
        end.1 + 0.03 * (p.phi + p.psi).sin(),
    );
    assert_eq!(&pixel(&frame, v.to_screen(beyond))[..3], &style::BACKGROUND);
}

#[test]
fn the_brake_disk_takes_the_brake_state_colour() {
    let Some(mut gpu) = offscreen() else { return };
    let at = view().to_screen(pose(BrakeState::Released).joints()[1]);
    for state in [
        BrakeState::Released,
        BrakeState::Engaging,
        BrakeState::Holding,
        BrakeState::Slipping,
    ] {
        let frame = gpu.render(&pose(state), &[]).unwrap();
        let px = pixel(&frame, at);
        let c = style::brake(state);
        assert!(
            (0..3).all(|i| (px[i] as i32 - c[i] as i32).abs() <= 2),
            "{state:?}: {px:?} vs {c:?}"
        );
    }
}

/// The golden frame: a pose with a ghost arm, a trail and a negative torque.
fn golden_pose() -> (ArmPose, Vec<(f64, f64)>) {
    let mut p = pose(BrakeState::Slipping);
    p.desired = Some((0.8, 0.4));
    p.torque = -7.5;
    let trail = (0..50)
        .map(|i| {
            let s = i as f64 / 49.0;
            underarm::kinematics::joints(
                p.lengths,
                p.phi - 0.6 * (1.0 - s),
                p.psi + 0.3 * (1.0 - s),
            )[2]
        })
        .collect();
    (p, trail)
}

#[test]
fn the_frame_matches_the_golden_image() {
    let Some(mut gpu) = offscreen() else { return };
    let (p, trail) = golden_pose();
    let frame = gpu.render(&p, &trail).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/pose.png");
    if std::env::var_os("UNDERARM_BLESS").is_some() {
        underarm::render::write_png(&frame, &path).unwrap();
    }
    let golden = image::open(&path)
        .expect("tests/golden/pose.png (UNDERARM_BLESS=1 writes it)")
        .to_rgb8();
    assert_eq!((golden.width(), golden.height()), (W, H));
    // Anti-aliased edges differ between drivers: compare statistics, never bytes. A misplaced
    // link or a wrong colour moves thousands of pixels by far more than these bounds.
    let mut sum = 0u64;
    let mut far = 0usize;
    for (a, b) in frame
        .rgb()
        .chunks_exact(3)
        .zip(golden.as_raw().chunks_exact(3))
    {
        let d = (0..3)
            .map(|i| (a[i] as i32 - b[i] as i32).unsigned_abs())
            .max()
            .unwrap();
        sum += d as u64;
        far += usize::from(d > 64);
    }
    let n = (W * H) as f64;
    let (mean, far_share) = (sum as f64 / n, far as f64 / n);
    eprintln!(
        "golden: adapter {}, mean |d| {mean:.3}, share over 64: {far_share:.5}",
        gpu.adapter_name()
    );
    assert!(
        mean < 1.0 && far_share < 0.002,
        "mean |d| {mean:.3}, share over 64: {far_share:.5}"
    );
}

#[test]
fn the_view_turns_the_plane_so_that_gravity_points_down() {
    let v = view();
    assert_eq!(
        v.turned(-std::f64::consts::FRAC_PI_2),
        v,
        "the default down turns nothing"
    );
    // With `down = 0` angles are measured from the hanging arm: phi = 0 points down the screen.
    let hanging = v.turned(0.0);
    let (base, end) = (hanging.to_screen((0.0, 0.0)), hanging.to_screen((0.6, 0.0)));
    assert!((end.x - base.x).abs() < 1e-3, "{base:?} {end:?}");
    assert!(end.y > base.y + 100.0, "{base:?} {end:?}");
}
