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
    let fixed = manip_dynamics::TreeDynamics::from_urdf_str(manip_models::DUAL_PANDA_URDF).unwrap();
    tree_algorithms_allocate_nothing(&fixed);
    // A floating base with a body of its own (the URDF's root is massless).
    let base = manip_dynamics::BodyInertia {
        mass: 10.0,
        com: manip_kinematics::Vec3::new(0.0, 0.0, 0.1),
        inertia: nalgebra::Matrix3::from_diagonal_element(0.2),
    };
    let floating = fixed.with_base_inertia(base).unwrap().with_floating_base();
    tree_algorithms_allocate_nothing(&floating);
    // A mimic joint (the hand's second finger) folds without allocating.
    let hand = manip_dynamics::TreeDynamics::from_urdf_str(manip_models::PANDA_HAND_URDF).unwrap();
    tree_algorithms_allocate_nothing(&hand);
}

fn tree_algorithms_allocate_nothing(model: &manip_dynamics::TreeDynamics) {
    let mut ws = model.new_workspace();
    let n = model.dof();
    let mut q = model.tree().neutral();
    let base = model.tree().base_coordinates();
    for (i, x) in q[base..].iter_mut().enumerate() {
        *x = 0.1 * i as f64 - 0.6;
    }
    let dq: Vec<f64> = (0..n).map(|i| 0.05 * i as f64 - 0.3).collect();
    let ddq = vec![0.5; n];
    let tau = vec![1.0; n];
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
