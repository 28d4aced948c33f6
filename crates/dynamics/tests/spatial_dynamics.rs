//! The spatial algorithms checked against each other and against finite
//! differences on random arms and states (issue #5's cross-checks).

use manip_dynamics::{
    BodyInertia, DynamicsError, GearedPlanarModel, Integrator, SpatialDynamics,
    skew_symmetry_residual,
};
use manip_kinematics::nalgebra::{DMatrix, Rotation3, Translation3, Unit};
use manip_kinematics::{Mat3, Pose3, SpatialChain, SpatialJoint, Vec3};
use proptest::prelude::*;

/// One joint of a random arm: kind, placement, axis, and the body it moves.
#[derive(Debug, Clone)]
struct RandomLink {
    prismatic: bool,
    offset: [f64; 3],
    rpy: [f64; 3],
    axis: [f64; 3],
    mass: f64,
    com: [f64; 3],
    inertia: [f64; 6],
    armature: f64,
}

fn link() -> impl Strategy<Value = RandomLink> {
    (
        prop::bool::weighted(0.2),
        prop::array::uniform3(-0.4..0.4f64),
        prop::array::uniform3(-3.0..3.0f64),
        prop::array::uniform3(-1.0..1.0f64),
        0.2..5.0f64,
        prop::array::uniform3(-0.2..0.2f64),
        prop::array::uniform6(-0.1..0.1f64),
        prop_oneof![Just(0.0), 0.0..0.5f64],
    )
        .prop_filter("axis must not vanish", |l| Vec3::from(l.3).norm() > 0.1)
        .prop_map(
            |(prismatic, offset, rpy, axis, mass, com, inertia, armature)| RandomLink {
                prismatic,
                offset,
                rpy,
                axis,
                mass,
                com,
                inertia,
                armature,
            },
        )
}

fn arm() -> impl Strategy<Value = (SpatialDynamics, Vec<f64>, Vec<f64>, Vec<f64>)> {
    (1usize..=7)
        .prop_flat_map(|n| {
            (
                prop::collection::vec(link(), n),
                prop::collection::vec(-2.0..2.0f64, n),
                prop::collection::vec(-2.0..2.0f64, n),
                prop::collection::vec(-2.0..2.0f64, n),
                prop::array::uniform3(-10.0..10.0f64),
            )
        })
        .prop_map(|(links, q, dq, ddq, g)| (build(&links, Vec3::from(g)), q, dq, ddq))
}

fn build(links: &[RandomLink], gravity: Vec3) -> SpatialDynamics {
    let joints = links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let place = Pose3::from_parts(
                Translation3::new(l.offset[0], l.offset[1], l.offset[2]),
                Rotation3::from_euler_angles(l.rpy[0], l.rpy[1], l.rpy[2]),
            );
            let axis = Unit::new_normalize(Vec3::from(l.axis));
            if l.prismatic {
                SpatialJoint::prismatic(&format!("j{i}"), place, axis)
            } else {
                SpatialJoint::revolute(&format!("j{i}"), place, axis)
            }
        })
        .collect();
    let tip = Pose3::from_parts(Translation3::new(0.1, 0.0, 0.2), Default::default());
    let chain = SpatialChain::new(joints, Pose3::identity(), tip).unwrap();
    let bodies = links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let [a, b, c, d, e, f] = l.inertia;
            let root = Mat3::new(a, b, c, 0.0, d, e, 0.0, 0.0, f);
            let inertia = root * root.transpose() + Mat3::identity() * 0.01;
            BodyInertia::new(&format!("b{i}"), l.mass, Vec3::from(l.com), inertia).unwrap()
        })
        .collect();
    let armature: Vec<f64> = links.iter().map(|l| l.armature).collect();
    SpatialDynamics::new(chain, bodies)
        .unwrap()
        .with_armature(&armature)
        .unwrap()
        .with_gravity(gravity)
        .unwrap()
}

fn mass_matrix(model: &SpatialDynamics, q: &[f64]) -> DMatrix<f64> {
    let mut ws = model.new_workspace();
    model.crba(&mut ws, q).unwrap();
    ws.mass_matrix
}

fn shifted(q: &[f64], k: usize, h: f64) -> Vec<f64> {
    let mut out = q.to_vec();
    out[k] += h;
    out
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, b| a.max(b.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn mass_matrix_columns_are_rnea_differences((model, q, dq, _ddq) in arm()) {
        let n = model.dof();
        let mut ws = model.new_workspace();
        model.crba(&mut ws, &q).unwrap();
        let h = ws.mass_matrix.clone();
        prop_assert!(max_abs(&(&h - h.transpose())) == 0.0);
        prop_assert!(h.clone().cholesky().is_some(), "H is positive definite");
        model.nonlinear_effects(&mut ws, &q, &dq).unwrap();
        let bias = ws.nonlinear.clone();
        for k in 0..n {
            let mut unit = vec![0.0; n];
            unit[k] = 1.0;
            model.rnea(&mut ws, &q, &dq, &unit).unwrap();
            for i in 0..n {
                let column = ws.tau[i] - bias[i];
                prop_assert!((column - h[(i, k)]).abs() <= 1e-10 * (1.0 + h[(i, k)].abs()));
            }
        }
    }

    #[test]
    fn coriolis_times_rate_is_the_velocity_part_of_rnea((model, q, dq, _ddq) in arm()) {
        let n = model.dof();
        let mut ws = model.new_workspace();
        model.nonlinear_effects(&mut ws, &q, &dq).unwrap();
        let nle = ws.nonlinear.clone();
        model.gravity_torque(&mut ws, &q).unwrap();
        let g = ws.gravity.clone();
        model.rnea(&mut ws, &q, &vec![0.0; n], &vec![0.0; n]).unwrap();
        for i in 0..n {
            prop_assert!((ws.tau[i] - g[i]).abs() <= 1e-10 * (1.0 + g[i].abs()));
        }
        model.coriolis_matrix(&mut ws, &q, &dq).unwrap();
        let cdq = &ws.coriolis * DMatrix::from_column_slice(n, 1, &dq);
        for i in 0..n {
            let expected = nle[i] - g[i];
            prop_assert!((cdq[i] - expected).abs() <= 1e-10 * (1.0 + expected.abs()),
                "C dq [{i}] = {} vs {}", cdq[i], expected);
        }
    }

    #[test]
    fn coriolis_matrix_is_made_of_christoffel_symbols((model, q, dq, _ddq) in arm()) {
        // Γ_ijk = ½ (∂H_ij/∂q_k + ∂H_ik/∂q_j − ∂H_jk/∂q_i) by central differences.
        let n = model.dof();
        let step = 1e-5;
        let dh: Vec<DMatrix<f64>> = (0..n)
            .map(|k| (mass_matrix(&model, &shifted(&q, k, step)) - mass_matrix(&model, &shifted(&q, k, -step))) / (2.0 * step))
            .collect();
        let mut ws = model.new_workspace();
        model.coriolis_matrix(&mut ws, &q, &dq).unwrap();
        let scale = 1.0 + max_abs(&ws.coriolis);
        for i in 0..n {
            for j in 0..n {
                let c: f64 = (0..n)
                    .map(|k| 0.5 * (dh[k][(i, j)] + dh[j][(i, k)] - dh[i][(j, k)]) * dq[k])
                    .sum();
                prop_assert!((c - ws.coriolis[(i, j)]).abs() <= 1e-6 * scale,
                    "C[{i},{j}] = {} vs Christoffel {c}", ws.coriolis[(i, j)]);
            }
        }
    }

    #[test]
    fn mass_matrix_rate_matches_finite_differences_and_is_skew_against_2c((model, q, dq, _ddq) in arm()) {
        let step = 1e-6;
        let plus: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + step * b).collect();
        let minus: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a - step * b).collect();
        let fd = (mass_matrix(&model, &plus) - mass_matrix(&model, &minus)) / (2.0 * step);
        let mut ws = model.new_workspace();
        model.mass_matrix_rate(&mut ws, &q, &dq).unwrap();
        let scale = 1.0 + max_abs(&fd);
        prop_assert!(max_abs(&(&ws.mass_matrix_rate - &fd)) <= 1e-6 * scale);
        let residual = skew_symmetry_residual(&model, &mut ws, &q, &dq).unwrap();
        prop_assert!(residual <= 1e-9 * scale, "recursive residual {residual}");
        model.coriolis_matrix(&mut ws, &q, &dq).unwrap();
        let n_fd = &fd - 2.0 * &ws.coriolis;
        prop_assert!(max_abs(&(&n_fd + n_fd.transpose())) <= 1e-7 * scale, "finite-difference residual");
    }

    #[test]
    fn forward_dynamics_inverts_rnea((model, q, dq, ddq) in arm()) {
        let n = model.dof();
        let mut ws = model.new_workspace();
        model.rnea(&mut ws, &q, &dq, &ddq).unwrap();
        let tau = ws.tau.clone();
        model.aba(&mut ws, &q, &dq, &tau).unwrap();
        let aba = ws.ddq.clone();
        model.forward_dynamics_cholesky(&mut ws, &q, &dq, &tau).unwrap();
        for i in 0..n {
            prop_assert!((aba[i] - ddq[i]).abs() <= 1e-8 * (1.0 + ddq[i].abs()), "aba[{i}] {} vs {}", aba[i], ddq[i]);
            prop_assert!((ws.ddq[i] - ddq[i]).abs() <= 1e-8 * (1.0 + ddq[i].abs()));
        }
    }

    #[test]
    fn gravity_torque_is_the_gradient_of_potential_energy((model, q, _dq, _ddq) in arm()) {
        let n = model.dof();
        let mut ws = model.new_workspace();
        let step = 1e-6;
        let mut potential = |q: &[f64]| {
            model.crba(&mut ws, q).unwrap();
            model.potential_energy(&ws)
        };
        let gradient: Vec<f64> = (0..n)
            .map(|k| (potential(&shifted(&q, k, step)) - potential(&shifted(&q, k, -step))) / (2.0 * step))
            .collect();
        let mut ws = model.new_workspace();
        model.gravity_torque(&mut ws, &q).unwrap();
        for i in 0..n {
            prop_assert!((ws.gravity[i] - gradient[i]).abs() <= 1e-6 * (1.0 + gradient[i].abs()));
        }
    }
}

#[test]
fn energy_is_conserved_without_torque_or_gravity() {
    let links: Vec<RandomLink> = (0..7)
        .map(|i| {
            let x = f64::from(i);
            RandomLink {
                prismatic: i == 3,
                offset: [0.05 * x, 0.1, 0.2 - 0.03 * x],
                rpy: [0.3 * x, -0.2, 0.5 + 0.1 * x],
                axis: [0.1 * x, 1.0 - 0.1 * x, 0.5],
                mass: 1.0 + 0.3 * x,
                com: [0.05, -0.02 * x, 0.1],
                inertia: [0.1, 0.01, -0.02, 0.08, 0.01, 0.06],
                armature: 0.01 * x,
            }
        })
        .collect();
    let model = build(&links, Vec3::zeros());
    let mut ws = model.new_workspace();
    for integrator in [Integrator::Nystrom, Integrator::Rk4] {
        let mut q = vec![0.2, -0.4, 0.9, 0.1, -1.2, 0.5, 0.3];
        let mut dq = vec![1.0, -0.8, 0.6, 0.3, -1.1, 0.7, 1.4];
        model.crba(&mut ws, &q).unwrap();
        let e0 = model.kinetic_energy(&ws, &dq).unwrap();
        for _ in 0..1000 {
            model
                .step(&mut ws, integrator, 1e-3, &mut q, &mut dq, &[0.0; 7])
                .unwrap();
        }
        model.crba(&mut ws, &q).unwrap();
        let e1 = model.kinetic_energy(&ws, &dq).unwrap();
        assert!(
            // Measured: 2.9e-14 (Nyström); the bound leaves room for rounding
            // on other machines.
            ((e1 - e0) / e0).abs() < 1e-12,
            "{integrator:?}: energy {e0} -> {e1}"
        );
    }
}

/// The thesis 4-link arm without rotors, as the absolute-angle Lagrangian
/// (A.26) and as a 3D chain of z-axis joints in relative angles.
#[test]
fn planar_lagrangian_agrees_with_the_spatial_algorithms() {
    let lengths = [0.25, 0.25, 0.25, 0.15];
    let masses = [1.41, 1.41, 1.135, 0.756];
    let com = [0.1135, 0.1135, 0.1255, 0.0762];
    let about_joint = [0.0297, 0.0297, 0.0297, 0.0067];
    let planar =
        GearedPlanarModel::new(&lengths, &masses, &com, &about_joint, &[0.0; 4], &[1.0; 4])
            .unwrap();
    let z = Unit::new_normalize(Vec3::z());
    let joints = (0..4)
        .map(|i| {
            let offset = if i == 0 { 0.0 } else { lengths[i - 1] };
            SpatialJoint::revolute(
                &format!("j{i}"),
                Pose3::from_parts(Translation3::new(offset, 0.0, 0.0), Default::default()),
                z,
            )
        })
        .collect();
    let tip = Pose3::from_parts(Translation3::new(lengths[3], 0.0, 0.0), Default::default());
    let chain = SpatialChain::new(joints, Pose3::identity(), tip).unwrap();
    let bodies = (0..4)
        .map(|i| {
            let central = about_joint[i] - masses[i] * com[i] * com[i];
            let inertia = Mat3::from_diagonal(&Vec3::new(central, central, central));
            BodyInertia::new("link", masses[i], Vec3::new(com[i], 0.0, 0.0), inertia).unwrap()
        })
        .collect();
    let spatial = SpatialDynamics::new(chain, bodies)
        .unwrap()
        .with_gravity(Vec3::zeros())
        .unwrap();
    // λ = T θ with T lower triangular of ones; H_θ = Tᵀ H_λ T, C_θ = Tᵀ C_λ T.
    let t = DMatrix::from_fn(4, 4, |i, j| if j <= i { 1.0 } else { 0.0 });
    let theta = [0.3, 0.6, -0.4, 1.1];
    let dtheta = [0.7, -1.2, 0.5, 2.0];
    let (mut lambda, mut dlambda) = ([0.0; 4], [0.0; 4]);
    manip_kinematics::absolute_from_relative(&theta, &mut lambda);
    manip_kinematics::absolute_from_relative(&dtheta, &mut dlambda);
    let mut pws = planar.new_workspace();
    planar.update(&mut pws, &lambda, &dlambda).unwrap();
    let h_abs = DMatrix::from_row_slice(4, 4, pws.effective_inertia());
    let c_abs = DMatrix::from_row_slice(4, 4, pws.coriolis_matrix());
    let mut ws = spatial.new_workspace();
    spatial.crba(&mut ws, &theta).unwrap();
    let h = t.transpose() * &h_abs * &t;
    assert!(
        max_abs(&(&ws.mass_matrix - &h)) < 1e-14,
        "{} vs {h}",
        ws.mass_matrix
    );
    spatial.coriolis_matrix(&mut ws, &theta, &dtheta).unwrap();
    let c = t.transpose() * &c_abs * &t;
    assert!(
        max_abs(&(&ws.coriolis - &c)) < 1e-14,
        "{} vs {c}",
        ws.coriolis
    );
}

#[test]
fn bad_inputs_are_typed_errors() {
    let z = Unit::new_normalize(Vec3::z());
    let chain = SpatialChain::new(
        vec![SpatialJoint::revolute("j0", Pose3::identity(), z)],
        Pose3::identity(),
        Pose3::identity(),
    )
    .unwrap();
    let inertia = Mat3::identity() * 0.1;
    assert!(matches!(
        BodyInertia::new("b", -1.0, Vec3::zeros(), inertia),
        Err(DynamicsError::InvalidInertia { .. })
    ));
    assert!(matches!(
        BodyInertia::new("b", 0.0, Vec3::zeros(), inertia),
        Err(DynamicsError::InvalidInertia { .. })
    ));
    let indefinite = Mat3::from_diagonal(&Vec3::new(0.1, 0.1, -0.1));
    let err = BodyInertia::new("forearm", 1.0, Vec3::zeros(), indefinite).unwrap_err();
    assert!(err.to_string().contains("forearm") && err.to_string().contains("positive definite"));
    let asymmetric = Mat3::new(0.1, 0.05, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.1);
    assert!(BodyInertia::new("b", 1.0, Vec3::zeros(), asymmetric).is_err());
    assert!(BodyInertia::new("b", f64::NAN, Vec3::zeros(), inertia).is_err());
    assert!(matches!(
        SpatialDynamics::new(chain.clone(), vec![]),
        Err(DynamicsError::WrongLength { .. })
    ));
    let body = BodyInertia::new("b", 1.0, Vec3::new(0.5, 0.0, 0.0), inertia).unwrap();
    let model = SpatialDynamics::new(chain.clone(), vec![body]).unwrap();
    let mut ws = model.new_workspace();
    assert!(matches!(
        model.crba(&mut ws, &[0.0, 1.0]),
        Err(DynamicsError::WrongLength { what: "q", .. })
    ));
    assert!(model.rnea(&mut ws, &[f64::NAN], &[0.0], &[0.0]).is_err());
    assert!(
        model
            .aba(&mut ws, &[0.0], &[0.0], &[f64::INFINITY])
            .is_err()
    );
    assert!(model.with_armature(&[-1.0]).is_err());
    let massless = SpatialDynamics::new(chain, vec![BodyInertia::ZERO]).unwrap();
    let mut ws = massless.new_workspace();
    assert_eq!(
        massless.aba(&mut ws, &[0.0], &[0.0], &[1.0]),
        Err(DynamicsError::SingularInertia)
    );
    assert_eq!(
        massless.forward_dynamics_cholesky(&mut ws, &[0.0], &[0.0], &[1.0]),
        Err(DynamicsError::SingularInertia)
    );
}
