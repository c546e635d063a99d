//! `plant_step`: advance the full plant (UAV + arm + payload, actuators,
//! sensors with noise) by 1 ms = one RK4 step while the arm moves.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;
use uam_core::scenario::{ArmProfile, POSE1};
use uam_plant::{Plant, PlantParams};

fn plant_step(c: &mut Criterion) {
    let (mut plant, _) = Plant::new_trimmed(
        PlantParams::default(),
        Vector3::new(0.0, 0.0, 2.0),
        Vector3::from(POSE1),
        0.0,
        0.0,
    )
    .expect("trim");
    let profile = ArmProfile {
        t0: 0.0,
        ..ArmProfile::default()
    };
    let mut inputs = *plant.inputs();
    let start = plant.clone();
    let mut k = 0u64;
    c.bench_function("plant_step", |b| {
        b.iter(|| {
            if k.is_multiple_of(10_000) {
                plant = start.clone();
            }
            inputs.q_cmd = profile.sample(k as f64 * 1e-3 % 10.0).0;
            k += 1;
            plant.set_inputs(&inputs).expect("inputs");
            plant.advance(black_box(1e-3)).expect("step");
            black_box(plant.sensors().gyro[0]);
        })
    });
}

criterion_group!(benches, plant_step);
criterion_main!(benches);
