//! Closed-loop benchmarks. Ids are stable: compare medians over time.
//!
//! - `planar4/sliding_closed_loop_step`: model update, sliding controller
//!   (adaptive layer), 60 % uniform actuator uncertainty and one Nyström step
//!   of the exact 4-link plant.
//! - `planar4/computed_torque_step`: the same with computed torque.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manip_control::{
    ActuatorUncertainty, ControlLaw, Controller, ControllerModel, Desired, NoiseMode, Quintic,
};
use manip_dynamics::{GearedPlanarModel, Integrator, Plant};

fn thesis() -> GearedPlanarModel {
    manip_models::thesis_4link_dynamics()
}

fn bench_law(c: &mut Criterion, id: &str, law: ControlLaw) {
    let model = thesis();
    let mut ws = model.new_workspace();
    let mut controller = Controller::new(law, 4, 10.0).unwrap();
    let mut uncertainty = ActuatorUncertainty::new(0.6, NoiseMode::Uniform, 1);
    let path = Quintic {
        start: vec![0.3, 0.9, 1.5, 2.0],
        end: vec![1.1, 0.3, 2.4, 1.3],
        duration: 2.0,
    };
    let (mut qd, mut dqd, mut ddqd) = (vec![0.0; 4], vec![0.0; 4], vec![0.0; 4]);
    path.sample(0.7, &mut qd, &mut dqd, &mut ddqd);
    let (q0, dq0) = (qd.clone(), dqd.clone());
    let (mut q, mut dq, mut applied) = (q0.clone(), dq0.clone(), vec![0.0; 4]);
    c.bench_function(id, |b| {
        b.iter(|| {
            q.copy_from_slice(&q0);
            dq.copy_from_slice(&dq0);
            model.update(&mut ws, &q, &dq).unwrap();
            let u = controller.compute(
                &model,
                &ws,
                &q,
                &dq,
                Desired {
                    q: &qd,
                    dq: &dqd,
                    ddq: &ddqd,
                },
                1e-3,
            );
            uncertainty.apply(u, &mut applied);
            model
                .step(
                    &mut ws,
                    Integrator::Nystrom,
                    Plant::Exact,
                    1e-3,
                    &mut q,
                    &mut dq,
                    &applied,
                    &ddqd,
                )
                .unwrap();
            black_box(q[0])
        });
    });
}

fn planar4(c: &mut Criterion) {
    bench_law(
        c,
        "planar4/sliding_closed_loop_step",
        ControlLaw::Sliding {
            lambda: 10.0,
            k: vec![1.0, 0.8, 0.4, 0.1],
            phi: vec![0.1; 4],
            adaptive_phi: true,
            model: ControllerModel::Listing,
        },
    );
    bench_law(
        c,
        "planar4/computed_torque_step",
        ControlLaw::ComputedTorque {
            kp: 100.0,
            kd: 20.0,
            ki: 0.0,
            model: ControllerModel::Listing,
        },
    );
}

criterion_group!(benches, planar4);
criterion_main!(benches);
