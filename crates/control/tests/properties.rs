//! Sliding condition (3.14) on random states, and model mismatch.

use manip_control::{
    ActuatorUncertainty, ControlLaw, Controller, ControllerModel, Desired, NoiseMode, Quintic,
    TrackingSettings, run_tracking,
};
use manip_dynamics::{GearedPlanarModel, Integrator, Plant};
use proptest::prelude::*;

fn thesis() -> GearedPlanarModel {
    manip_models::thesis_4link_dynamics()
}

fn vec4(range: std::ops::Range<f64>) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(range, 4)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// With the true model (H_eff) and no noise, outside the boundary layer
    /// `d/dt (sᵀ H s) = −2 Σ k_i |s_i| < 0` because `Ḣ − 2C` is skew.
    #[test]
    fn lyapunov_function_decreases_outside_the_boundary_layer(
        q in vec4(-3.0..3.0), dq in vec4(-2.0..2.0), eq in vec4(-0.3..0.3), edq in vec4(-1.0..1.0), ddqd in vec4(-3.0..3.0),
    ) {
        let model = thesis();
        let mut ws = model.new_workspace();
        let phi = vec![1e-3; 4];
        let k = vec![1.0, 0.8, 0.4, 0.1];
        let law = ControlLaw::Sliding { lambda: 10.0, k: k.clone(), phi, adaptive_phi: false, model: ControllerModel::Effective };
        let mut controller = Controller::new(law, 4, 10.0).unwrap();
        let qd: Vec<f64> = q.iter().zip(&eq).map(|(a, e)| a - e).collect();
        let dqd: Vec<f64> = dq.iter().zip(&edq).map(|(a, e)| a - e).collect();
        model.update(&mut ws, &q, &dq).unwrap();
        let u = controller.compute(&model, &ws, &q, &dq, Desired { q: &qd, dq: &dqd, ddq: &ddqd }, 1e-3).to_vec();
        let s = controller.s.clone();
        prop_assume!(s.iter().all(|v| v.abs() > 1e-3));
        model.acceleration(&mut ws, Plant::Exact, &q, &dq, &u, &[0.0; 4]).unwrap();
        let n = 4;
        let s_dot: Vec<f64> = (0..n).map(|i| ws.acceleration()[i] - (ddqd[i] - 10.0 * (dq[i] - dqd[i]))).collect();
        let quad = |m: &[f64], a: &[f64], b: &[f64]| (0..n).map(|i| a[i] * (0..n).map(|j| m[i * n + j] * b[j]).sum::<f64>()).sum::<f64>();
        let v_dot = 2.0 * quad(ws.effective_inertia(), &s, &s_dot) + quad(ws.inertia_rate(), &s, &s);
        let expected = -2.0 * (0..n).map(|i| k[i] * s[i].abs()).sum::<f64>();
        prop_assert!(v_dot < 0.0);
        prop_assert!((v_dot - expected).abs() < 1e-8 * (1.0 + expected.abs()), "{v_dot} vs {expected}");
    }
}

#[test]
fn sliding_tolerates_model_mismatch() {
    // The controller believes masses 20 % heavier and inertias 10 % lighter
    // (still a physical arm: each inertia about its joint above m·d²).
    let plant = thesis();
    let belief = plant.with_parameter_errors(&[1.2; 4], &[0.9; 4]).unwrap();
    let path = Quintic {
        start: vec![0.3, 0.9, 1.5, 2.0],
        end: vec![1.1, 0.3, 2.4, 1.3],
        duration: 2.0,
    };
    let settings = TrackingSettings {
        plant: Plant::Exact,
        integrator: Integrator::Nystrom,
        dt: 1e-3,
        steps: 3000,
    };
    let run = |law: ControlLaw| {
        let mut controller = Controller::new(law, 4, 10.0)
            .unwrap()
            .with_model(belief.clone())
            .unwrap();
        let mut noise = ActuatorUncertainty::new(0.0, NoiseMode::Code, 1);
        run_tracking(
            &plant,
            &mut controller,
            &mut noise,
            &path,
            &path.start,
            &[0.0; 4],
            &settings,
        )
        .unwrap()
        .1
        .max_tracking_error
    };
    let sliding = run(ControlLaw::Sliding {
        lambda: 10.0,
        k: vec![1.0, 0.8, 0.4, 0.1],
        phi: vec![0.05; 4],
        adaptive_phi: false,
        model: ControllerModel::Effective,
    });
    let computed = run(ControlLaw::ComputedTorque {
        kp: 100.0,
        kd: 20.0,
        ki: 0.0,
        model: ControllerModel::Effective,
    });
    assert!(sliding < 5e-3, "sliding {sliding}");
    assert!(
        computed > 2.0 * sliding,
        "computed {computed} vs sliding {sliding}"
    );
    assert!(
        Controller::new(
            ControlLaw::Pid {
                kp: 1.0,
                kd: 0.1,
                ki: 0.0,
                integral_limit: None
            },
            3,
            10.0
        )
        .unwrap()
        .with_model(belief)
        .is_err()
    );
}
