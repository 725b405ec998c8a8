//! Off-screen 640x480 frame plus read-back (issue target: under 2 ms on lavapipe).

use criterion::{Criterion, criterion_group, criterion_main};
use underarm::brake::BrakeState;
use underarm::render::{ArmPose, Offscreen};

fn frame(c: &mut Criterion) {
    let mut gpu = match Offscreen::new(640, 480) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("render benchmark skipped: {e}");
            return;
        }
    };
    eprintln!("adapter: {}", gpu.adapter_name());
    let mut pose = ArmPose {
        lengths: [0.3, 0.3],
        phi: 0.5,
        psi: 0.9,
        brake: BrakeState::Released,
        torque: 3.0,
        torque_limit: 12.0,
        torque2: 0.0,
        motors: [true, false],
        brake_joint: 2,
        desired: Some((0.7, 0.6)),
        t: 0.0,
        phase: "ii".into(),
        down: -std::f64::consts::FRAC_PI_2,
        energy: None,
    };
    let trail: Vec<(f64, f64)> = (0..100)
        .map(|i| underarm::kinematics::joints(pose.lengths, 0.005 * i as f64, 0.9)[2])
        .collect();
    c.bench_function("render 640x480 frame + read-back", |b| {
        b.iter(|| {
            pose.phi += 1e-3;
            pose.t += 1e-3;
            gpu.render(&pose, &trail).expect("frame")
        })
    });
}

criterion_group!(benches, frame);
criterion_main!(benches);
