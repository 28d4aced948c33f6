//! Measured orders of the integrators (Q-R1: 4 for rk4 and nystrom, 1 for
//! the listing's variant), and allocation-free stepping.

use manip_dynamics::{GearedPlanarModel, Integrator, Plant};
use manip_testdata::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn thesis() -> GearedPlanarModel {
    manip_models::thesis_4link_dynamics()
}

/// State after 0.2 s with constant torques, integrated with `steps` steps.
fn end_state(integrator: Integrator, steps: usize) -> Vec<f64> {
    let model = thesis();
    let mut ws = model.new_workspace();
    let (mut q, mut dq) = (vec![0.3, 0.9, 1.6, 2.0], vec![1.0, -0.8, 1.5, -2.0]);
    let u = [0.004, -0.003, 0.002, -0.001];
    let dt = 0.2 / steps as f64;
    for _ in 0..steps {
        model
            .step(
                &mut ws,
                integrator,
                Plant::Exact,
                dt,
                &mut q,
                &mut dq,
                &u,
                &[0.0; 4],
            )
            .unwrap();
    }
    q.into_iter().chain(dq).collect()
}

fn error(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn measured_orders_are_4_4_and_1() {
    for (integrator, expected) in [
        (Integrator::Rk4, 4.0),
        (Integrator::Nystrom, 4.0),
        (Integrator::Code, 1.0),
    ] {
        let reference = end_state(Integrator::Rk4, 6400);
        let coarse = error(&end_state(integrator, 100), &reference);
        let fine = error(&end_state(integrator, 200), &reference);
        let order = (coarse / fine).log2();
        assert!(
            (order - expected).abs() < 0.3,
            "{integrator:?}: measured order {order:.2}"
        );
    }
}

#[test]
fn stepping_does_not_allocate() {
    let model = thesis();
    let mut ws = model.new_workspace();
    let (mut q, mut dq) = ([0.3, 0.9, 1.6, 2.0], [1.0, -0.8, 1.5, -2.0]);
    let before = allocations();
    for integrator in [Integrator::Code, Integrator::Nystrom, Integrator::Rk4] {
        for plant in [Plant::Code, Plant::Exact] {
            for _ in 0..100 {
                model
                    .step(
                        &mut ws,
                        integrator,
                        plant,
                        1e-3,
                        &mut q,
                        &mut dq,
                        &[0.001; 4],
                        &[0.1; 4],
                    )
                    .unwrap();
            }
        }
    }
    assert_eq!(allocations() - before, 0);
}

#[test]
fn bad_parameters_are_typed_errors() {
    use manip_dynamics::DynamicsError;
    let ok = [0.25, 0.25];
    assert!(matches!(
        GearedPlanarModel::new(&ok, &[1.0, -1.0], &ok, &ok, &[0.0; 2], &[1.0; 2]),
        Err(DynamicsError::InvalidParameter {
            what: "masses",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        GearedPlanarModel::new(&ok, &[1.0], &ok, &ok, &[0.0; 2], &[1.0; 2]),
        Err(DynamicsError::WrongLength { what: "masses", .. })
    ));
    assert!(matches!(
        GearedPlanarModel::new(&ok, &[1.0; 2], &ok, &ok, &[0.0; 2], &[1.0, 0.0]),
        Err(DynamicsError::InvalidParameter {
            what: "gear_ratios",
            ..
        })
    ));
    let m = thesis();
    let mut ws = m.new_workspace();
    assert!(matches!(
        m.update(&mut ws, &[0.0, f64::NAN, 0.0, 0.0], &[0.0; 4]),
        Err(DynamicsError::NotFinite {
            what: "q",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        m.update(&mut ws, &[0.0; 3], &[0.0; 4]),
        Err(DynamicsError::WrongLength { what: "q", .. })
    ));
}
