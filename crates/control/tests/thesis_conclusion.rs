//! The thesis' conclusion (Fig. 3.2/3.3): under 60 % actuator uncertainty the
//! sliding controller tracks far better than computed torque, and degrades
//! little from 0 % to 60 %. Also: exact-model computed torque tracks to
//! integrator accuracy, and the closed-loop step allocates nothing.

use manip_control::{
    ActuatorUncertainty, ControlLaw, Controller, ControllerModel, Desired, NoiseMode, Quintic,
    TrackingSettings, run_tracking,
};
use manip_dynamics::{GearedPlanarModel, Integrator, Plant};
use manip_testdata::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn thesis() -> GearedPlanarModel {
    manip_models::thesis_4link_dynamics()
}

fn path() -> Quintic {
    Quintic {
        start: vec![0.3, 0.9, 1.5, 2.0],
        end: vec![1.1, 0.3, 2.4, 1.3],
        duration: 2.0,
    }
}

fn sliding() -> ControlLaw {
    ControlLaw::Sliding {
        lambda: 10.0,
        k: vec![1.0, 0.8, 0.4, 0.1],
        phi: vec![0.1; 4],
        adaptive_phi: true,
        model: ControllerModel::Listing,
    }
}

fn computed(model: ControllerModel) -> ControlLaw {
    ControlLaw::ComputedTorque {
        kp: 100.0,
        kd: 20.0,
        ki: 0.0,
        model,
    }
}

fn max_error(law: ControlLaw, noise: f64, plant: Plant, integrator: Integrator) -> f64 {
    errors(law, noise, NoiseMode::Code, plant, integrator).0
}

/// The largest and the RMS tracking error (rad) of a run of the thesis
/// scenario (§11).
fn errors(
    law: ControlLaw,
    noise: f64,
    mode: NoiseMode,
    plant: Plant,
    integrator: Integrator,
) -> (f64, f64) {
    let model = thesis();
    let mut controller = Controller::new(law, 4, 10.0).unwrap();
    let mut uncertainty = ActuatorUncertainty::new(noise, mode, 1);
    let p = path();
    let settings = TrackingSettings {
        plant,
        integrator,
        dt: 1e-3,
        steps: 3000,
    };
    run_tracking(
        &model,
        &mut controller,
        &mut uncertainty,
        &p,
        &p.start,
        &[0.0; 4],
        &settings,
    )
    .map(|(_, s)| (s.max_tracking_error, s.rms_tracking_error))
    .unwrap()
}

/// `|actual − expected| ≤ rel · expected`.
fn near(actual: f64, expected: f64, rel: f64) -> bool {
    (actual - expected).abs() <= rel * expected
}

/// The rows of the results table of docs/tracking-control.md: controller,
/// uncertainty and the printed largest and RMS errors (rad).
fn documented_tracking_errors() -> Vec<(String, String, f64, f64)> {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/tracking-control.md");
    let text = std::fs::read_to_string(path).unwrap();
    let start = text
        .find("| controller | uncertainty |")
        .expect("the results table");
    let number = |cell: &str| -> f64 { cell.split_whitespace().next().unwrap().parse().unwrap() };
    text[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|row| {
            let cells: Vec<&str> = row.split('|').map(str::trim).collect();
            (
                cells[1].to_owned(),
                cells[2].to_owned(),
                number(cells[3]),
                number(cells[4]),
            )
        })
        .collect()
}

#[test]
fn the_documented_tracking_errors_hold_in_every_noise_mode() {
    // docs/tracking-control.md's results table, read from the guide: the
    // listing's plant and integrator, the largest and the RMS error of
    // sliding control and of computed torque at 0 %, 60 % `code` and 60 %
    // `uniform`. The adaptive sliding runs are chaotic (Q-C1): held to 25 %
    // (largest) and 15 % (RMS), the reference cases' rule; computed torque
    // to the printed digits (half a unit of 1e-3 rad).
    let (plant, rk) = (Plant::Code, Integrator::Code);
    let rows = documented_tracking_errors();
    assert_eq!(rows.len(), 6, "{rows:?}");
    let mut largest = std::collections::HashMap::new();
    for (controller, uncertainty, max, rms) in rows {
        let (noise, mode) = if uncertainty.starts_with("0 %") {
            (0.0, NoiseMode::Code)
        } else if uncertainty.contains("`uniform`") {
            (0.6, NoiseMode::Uniform)
        } else {
            (0.6, NoiseMode::Code)
        };
        let context = format!("{controller}, {uncertainty}");
        if controller.starts_with("sliding") {
            let s = errors(sliding(), noise, mode, plant, rk);
            assert!(
                near(s.0, max, 0.25) && near(s.1, rms, 0.15),
                "{context}: {s:?}"
            );
            largest.insert((format!("{noise} {mode:?}"), "sliding"), s.0);
        } else {
            let c = errors(computed(ControllerModel::Listing), noise, mode, plant, rk);
            assert!(
                (c.0 - max).abs() <= 5e-4 && (c.1 - rms).abs() <= 5e-4,
                "{context}: {c:?}"
            );
            largest.insert((format!("{noise} {mode:?}"), "computed"), c.0);
        }
    }
    // Sliding beats computed torque in every mode (53× at 60 % `code`, 122×
    // at 60 % `uniform`, 125× without noise).
    assert_eq!(largest.len(), 6, "one run per row");
    for ((uncertainty, law), c) in &largest {
        if *law == "computed" {
            let s = largest[&(uncertainty.clone(), "sliding")];
            assert!(c / s > 40.0, "{uncertainty}: ratio {}", c / s);
        }
    }
}

#[test]
fn sliding_beats_computed_torque_under_uncertainty() {
    let (plant, rk) = (Plant::Code, Integrator::Code);
    let sliding_0 = max_error(sliding(), 0.0, plant, rk);
    let sliding_60 = max_error(sliding(), 0.6, plant, rk);
    let computed_60 = max_error(computed(ControllerModel::Listing), 0.6, plant, rk);
    // 1.48e-3 against 0.078 rad: 53×, within the chaotic run's 25 %.
    assert!(
        near(computed_60 / sliding_60, 53.0, 0.25),
        "sliding {sliding_60:e} vs computed {computed_60:e}"
    );
    assert!(
        sliding_60 < 2.5 * sliding_0,
        "sliding degrades from {sliding_0:e} to {sliding_60:e}"
    );
}

#[test]
fn the_rotor_feed_forward_is_what_computed_torque_lacks() {
    // docs/thesis-reproduction.md: on the listing's plant and integrator,
    // computed torque with the true inertia (the rotors' feed-forward,
    // Q-Y4) tracks to 4e-5 rad instead of 0.128 rad.
    let e = max_error(
        computed(ControllerModel::Effective),
        0.0,
        Plant::Code,
        Integrator::Code,
    );
    assert!((e - 4e-5).abs() <= 0.5e-5, "max error {e:e}");
}

#[test]
fn exact_model_computed_torque_tracks_to_integrator_accuracy() {
    // With H_eff (rotor feed-forward, Q-Y4), the exact plant and no noise the
    // only error left is the zero-order hold of the torques over dt.
    let e = max_error(
        computed(ControllerModel::Effective),
        0.0,
        Plant::Exact,
        Integrator::Rk4,
    );
    assert!(e < 1e-4, "max error {e:e}");
}

#[test]
fn closed_loop_steps_do_not_allocate_for_any_law_plant_or_integrator() {
    let model = thesis();
    let mut ws = model.new_workspace();
    let p = path();
    let laws = [
        sliding(),
        ControlLaw::Sliding {
            lambda: 10.0,
            k: vec![1.0, 0.8, 0.4, 0.1],
            phi: vec![0.05; 4],
            adaptive_phi: false,
            model: ControllerModel::Effective,
        },
        computed(ControllerModel::Listing),
        ControlLaw::ComputedTorque {
            kp: 100.0,
            kd: 20.0,
            ki: 5.0,
            model: ControllerModel::Effective,
        },
        // PID gains act on generalised forces directly (N·m/rad, N·m·s/rad):
        // the distal link's inertia of about 0.01 kg·m² bounds `kd` at 1 ms.
        ControlLaw::Pid {
            kp: 10.0,
            kd: 1.0,
            ki: 1.0,
            integral_limit: Some(0.1),
        },
    ];
    let modes = [NoiseMode::Code, NoiseMode::Uniform, NoiseMode::Gain];
    for (l, law) in laws.into_iter().enumerate() {
        for plant in [Plant::Code, Plant::Exact] {
            for integrator in [Integrator::Code, Integrator::Nystrom, Integrator::Rk4] {
                let mut controller = Controller::new(law.clone(), 4, 10.0).unwrap();
                let mut uncertainty = ActuatorUncertainty::new(0.6, modes[l % 3], 1);
                let (mut q, mut dq) = (p.start.clone(), vec![0.0; 4]);
                let (mut qd, mut dqd, mut ddqd, mut applied) =
                    (vec![0.0; 4], vec![0.0; 4], vec![0.0; 4], vec![0.0; 4]);
                let before = allocations();
                for k in 0..300u32 {
                    p.sample(f64::from(k) * 1e-3, &mut qd, &mut dqd, &mut ddqd);
                    model.update(&mut ws, &q, &dq).unwrap();
                    let desired = Desired {
                        q: &qd,
                        dq: &dqd,
                        ddq: &ddqd,
                    };
                    let u = controller.compute(&model, &ws, &q, &dq, desired, 1e-3);
                    uncertainty.apply(u, &mut applied);
                    model
                        .step(
                            &mut ws, integrator, plant, 1e-3, &mut q, &mut dq, &applied, &ddqd,
                        )
                        .unwrap_or_else(|e| panic!("law {l}, {plant:?}, {integrator:?}: {e}"));
                }
                let made = allocations() - before;
                assert_eq!(made, 0, "law {l}, {plant:?}, {integrator:?}");
            }
        }
    }
}

#[test]
fn a_diverging_loop_reports_the_control_step_it_failed_at() {
    // PID gains too stiff for the distal link at 1 ms: the plant's state
    // blows up some steps in, and the error says which.
    let law = ControlLaw::Pid {
        kp: 100.0,
        kd: 20.0,
        ki: 0.0,
        integral_limit: None,
    };
    let model = thesis();
    let mut controller = Controller::new(law, 4, 10.0).unwrap();
    let mut uncertainty = ActuatorUncertainty::new(0.0, NoiseMode::Code, 1);
    let p = path();
    let settings = TrackingSettings {
        plant: Plant::Exact,
        integrator: Integrator::Rk4,
        dt: 1e-3,
        steps: 3000,
    };
    let err = run_tracking(
        &model,
        &mut controller,
        &mut uncertainty,
        &p,
        &p.start,
        &[0.0; 4],
        &settings,
    )
    .unwrap_err();
    let step = err.step().expect("a failure inside the loop");
    assert!(step > 0 && step < 3000, "{err}");
    assert!(
        err.to_string()
            .starts_with(&format!("control step {step}:")),
        "{err}"
    );
}

#[test]
fn negative_gains_are_refused_by_name() {
    for (law, name) in [
        (computed(ControllerModel::Listing), ""),
        (
            ControlLaw::ComputedTorque {
                kp: -1.0,
                kd: 20.0,
                ki: 0.0,
                model: ControllerModel::Listing,
            },
            "kp",
        ),
        (
            ControlLaw::Pid {
                kp: 1.0,
                kd: -2.0,
                ki: 0.0,
                integral_limit: None,
            },
            "kd",
        ),
        (
            ControlLaw::Sliding {
                lambda: 10.0,
                k: vec![1.0, -0.8, 0.4, 0.1],
                phi: vec![0.1; 4],
                adaptive_phi: true,
                model: ControllerModel::Listing,
            },
            "k",
        ),
    ] {
        match Controller::new(law, 4, 10.0) {
            Ok(_) => assert!(name.is_empty()),
            Err(manip_control::ControlError::InvalidSetting { name: got, .. }) => {
                assert_eq!(got, name);
            }
            Err(other) => panic!("{other}"),
        }
    }
}
