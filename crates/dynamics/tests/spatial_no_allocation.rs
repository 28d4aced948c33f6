//! The spatial algorithms and the integration step allocate nothing once
//! the workspace exists.

use manip_dynamics::{Integrator, skew_symmetry_residual};
use manip_testdata::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn spatial_algorithms_do_not_allocate() {
    let model = manip_models::panda_dynamics();
    let mut ws = model.new_workspace();
    let mut q = vec![0.3, -0.5, 0.4, -1.9, 0.2, 1.6, 0.7];
    let mut dq = vec![0.8, -0.6, 0.5, 0.9, -1.2, 0.7, 1.5];
    let ddq = vec![1.1, 0.4, -0.7, 0.3, 2.0, -1.5, 0.6];
    let tau = vec![1.0, -2.0, 0.5, 3.0, -0.2, 0.1, 0.05];
    let before = allocations();
    for _ in 0..10 {
        model.crba(&mut ws, &q).unwrap();
        model.rnea(&mut ws, &q, &dq, &ddq).unwrap();
        model.nonlinear_effects(&mut ws, &q, &dq).unwrap();
        model.gravity_torque(&mut ws, &q).unwrap();
        model.coriolis_matrix(&mut ws, &q, &dq).unwrap();
        model.mass_matrix_rate(&mut ws, &q, &dq).unwrap();
        skew_symmetry_residual(&model, &mut ws, &q, &dq).unwrap();
        model.aba(&mut ws, &q, &dq, &tau).unwrap();
        model
            .forward_dynamics_cholesky(&mut ws, &q, &dq, &tau)
            .unwrap();
        for integrator in [Integrator::Code, Integrator::Nystrom, Integrator::Rk4] {
            model
                .step(&mut ws, integrator, 1e-3, &mut q, &mut dq, &tau)
                .unwrap();
        }
    }
    assert_eq!(allocations() - before, 0);
}

#[test]
fn tree_algorithms_do_not_allocate() {
    let model = manip_dynamics::TreeDynamics::from_urdf_str(manip_models::DUAL_PANDA_URDF).unwrap();
    let mut ws = model.new_workspace();
    let q: Vec<f64> = (0..15).map(|i| 0.1 * f64::from(i) - 0.6).collect();
    let dq: Vec<f64> = (0..15).map(|i| 0.05 * f64::from(i) - 0.3).collect();
    let ddq = vec![0.5; 15];
    let tau = vec![1.0; 15];
    let before = allocations();
    for _ in 0..10 {
        model.crba(&mut ws, &q).unwrap();
        model.rnea(&mut ws, &q, &dq, &ddq).unwrap();
        model.gravity_torque(&mut ws, &q).unwrap();
        model.coriolis_matrix(&mut ws, &q, &dq).unwrap();
        model.aba(&mut ws, &q, &dq, &tau).unwrap();
    }
    assert_eq!(allocations() - before, 0);
}
