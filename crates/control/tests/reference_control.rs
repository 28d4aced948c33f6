//! `primitives.json` (rand, ParamUncertainty), `control.json` and the public
//! tracking runs `run_track_*.json`.

use manip_control::{
    ActuatorUncertainty, ControlLaw, Controller, ControllerModel, Desired, MsRand, NoiseMode,
    Quintic, TrackingSettings, run_tracking, sat_over,
};
use manip_dynamics::{GearedPlanarModel, Integrator, Plant};
use manip_testdata::{
    assert_all_close, assert_close, cases_of, check_field, flat, load_cases, load_file, num,
    tolerance,
};
use serde_json::Value;

fn model(arm: &Value) -> GearedPlanarModel {
    GearedPlanarModel::new(
        &flat(&arm["link_lengths_m"]),
        &flat(&arm["m_kg"]),
        &flat(&arm["d_com_from_joint_m"]),
        &flat(&arm["z_inertia_about_joint_kg_m2"]),
        &flat(&arm["za_rotor_inertia_kg_m2"]),
        &flat(&arm["n_gear_ratio"]),
    )
    .unwrap()
}

#[test]
fn ms_rand_cases() {
    let cases = load_cases("primitives.json");
    for case in cases_of(&cases, "MSCRand") {
        let i = &case["inputs"];
        let mut r = MsRand::new(i["seed"].as_u64().unwrap() as u32);
        if let Some(count) = i.get("count") {
            let values: Vec<f64> = (0..count.as_u64().unwrap())
                .map(|_| f64::from(r.next_value()))
                .collect();
            check_field(case, "values", &values);
        } else {
            let index = (0..1_000_000u64)
                .find(|_| r.next_value() == MsRand::MAX)
                .unwrap();
            assert_eq!(index, case["expected"]["first_index"].as_u64().unwrap());
        }
    }
}

#[test]
fn param_uncertainty_cases() {
    let cases = load_cases("primitives.json");
    for case in cases_of(&cases, "param_uncertainty") {
        let i = &case["inputs"];
        let mode = match case["options"]["mode"].as_str().unwrap() {
            "code" => NoiseMode::Code,
            "uniform" => NoiseMode::Uniform,
            "gain" => NoiseMode::Gain,
            other => panic!("{other}"),
        };
        let mut unc =
            ActuatorUncertainty::new(num(&i["noise"]), mode, i["seed"].as_u64().unwrap() as u32);
        let u = flat(&i["u_Nm"]);
        let mut out = vec![0.0; u.len()];
        let mut all = Vec::new();
        for _ in 0..i["calls"].as_u64().unwrap() {
            unc.apply(&u, &mut out);
            all.extend_from_slice(&out);
        }
        check_field(case, "u1_Nm_per_call", &all);
    }
}

fn nested(case: &Value, group: &str, field: &str, actual: &[f64]) {
    let id = case["id"].as_str().unwrap();
    let e = flat(&case["expected"][group][field]);
    assert_all_close(
        id,
        &format!("{group}.{field}"),
        actual,
        &e,
        tolerance(case, field),
    );
}

#[test]
fn controller_cases() {
    let cases = load_cases("control.json");
    for case in cases_of(&cases, "update_error") {
        let i = &case["inputs"];
        let m = model(&i["arm"]);
        let mut ws = m.new_workspace();
        let (q, dq) = (flat(&i["q_rad"]), flat(&i["dq_rad_per_s"]));
        m.update(&mut ws, &q, &dq).unwrap();
        let (qd, dqd, ddqd) = (
            flat(&i["qd_rad"]),
            flat(&i["dqd_rad_per_s"]),
            flat(&i["ddqd_rad_per_s2"]),
        );
        let desired = Desired {
            q: &qd,
            dq: &dqd,
            ddq: &ddqd,
        };
        let dt = num(&i["dt_s"]);
        let lambda = num(&i["lambda_per_s"]);
        let sliding = ControlLaw::Sliding {
            lambda,
            k: flat(&i["k_Nm"]),
            phi: flat(&i["fai_prev_rad_per_s"]),
            adaptive_phi: true,
            model: ControllerModel::Listing,
        };
        let mut c = Controller::new(sliding, 4, lambda).unwrap();
        c.compute(&m, &ws, &q, &dq, desired, dt);
        check_field(case, "s_rad_per_s", &c.s);
        check_field(case, "fai_new_rad_per_s", &c.phi);
        nested(case, "sliding", "u_motor_Nm", &c.motor);
        nested(case, "sliding", "u5_generalised_Nm", &c.generalised);
        nested(case, "sliding", "robust_term_Nm", &c.robust);
        check_field(case, "V", &[c.lyapunov]);
        let computed = ControlLaw::ComputedTorque {
            kp: num(&i["kp_per_s2"]),
            kd: num(&i["kd_per_s"]),
            ki: num(&i["ki_per_s3"]),
            model: ControllerModel::Listing,
        };
        let mut c = Controller::new(computed, 4, lambda).unwrap();
        // The case gives the integral after this step's update: start one update earlier.
        let integral = flat(&i["integral_q_err_rad_s"]);
        for k in 0..4 {
            c.integral[k] = integral[k] - (q[k] - qd[k]) * dt;
        }
        c.compute(&m, &ws, &q, &dq, desired, dt);
        nested(case, "computed", "u_motor_Nm", &c.motor);
        nested(case, "computed", "u5_generalised_Nm", &c.generalised);
    }
    let case = cases_of(&cases, "sat_over")[0];
    let (s, phi) = (flat(&case["inputs"]["s"]), flat(&case["inputs"]["phi"]));
    let values: Vec<f64> = s.iter().zip(&phi).map(|(a, b)| sat_over(*a, *b)).collect();
    check_field(case, "value", &values);
}

fn run(
    file: &str,
) -> (
    Value,
    manip_control::TrackingRecord,
    manip_control::TrackingSummary,
) {
    let r = load_file(file);
    let m = model(&r["arm"]);
    let c = &r["controller"];
    let law = if c["law"].as_str().unwrap().starts_with("sliding") {
        ControlLaw::Sliding {
            lambda: num(&c["lambda_per_s"]),
            k: flat(&c["k_Nm"]),
            phi: flat(&c["fai0_rad_per_s"]),
            adaptive_phi: c["adaptive_fai"].as_bool().unwrap(),
            model: ControllerModel::Listing,
        }
    } else {
        ControlLaw::ComputedTorque {
            kp: num(&c["kp_per_s2"]),
            kd: num(&c["kd_per_s"]),
            ki: num(&c["ki_per_s3"]),
            model: ControllerModel::Listing,
        }
    };
    let mut controller = Controller::new(law, 4, 10.0).unwrap();
    let o = &r["options"];
    let mode = match o["noise_mode"].as_str().unwrap() {
        "code" => NoiseMode::Code,
        "uniform" => NoiseMode::Uniform,
        _ => NoiseMode::Gain,
    };
    let mut unc = ActuatorUncertainty::new(
        num(&o["noise"]),
        mode,
        o["rand_seed"].as_u64().unwrap() as u32,
    );
    let t = &r["desired_trajectory"];
    let path = Quintic {
        start: flat(&t["q_start_rad"]),
        end: flat(&t["q_end_rad"]),
        duration: num(&t["T_move_s"]),
    };
    let settings = TrackingSettings {
        plant: if o["plant"] == "code" {
            Plant::Code
        } else {
            Plant::Exact
        },
        integrator: match o["rk_variant"].as_str().unwrap() {
            "code" => Integrator::Code,
            "nystrom" => Integrator::Nystrom,
            _ => Integrator::Rk4,
        },
        dt: num(&r["dt_s"]),
        steps: r["steps"].as_u64().unwrap() as usize,
    };
    let s0 = &r["initial_state"];
    let (record, summary) = run_tracking(
        &m,
        &mut controller,
        &mut unc,
        &path,
        &flat(&s0["q_rad"]),
        &flat(&s0["dq_rad_per_s"]),
        &settings,
    )
    .unwrap();
    (r, record, summary)
}

/// Compares the records at the given step indices (`every` apart).
fn compare_records(
    file: &str,
    r: &Value,
    records: &Value,
    record: &manip_control::TrackingRecord,
    every: usize,
    tol_of: &dyn Fn(&str) -> (f64, f64),
) {
    let n = record.dof;
    let rows = records["t_s"].as_array().unwrap().len();
    for row in 0..rows {
        let k = row * every;
        let pick = |v: &[f64]| v[k * n..(k + 1) * n].to_vec();
        let e: Vec<f64> = (0..n)
            .map(|i| record.q[k * n + i] - record.q_des[k * n + i])
            .collect();
        let fields: [(&str, Vec<f64>); 6] = [
            ("e_rad", e),
            ("s_rad_per_s", pick(&record.s)),
            ("u_motor_Nm", pick(&record.u)),
            ("u1_motor_Nm", pick(&record.u_applied)),
            ("fai", pick(&record.phi)),
            ("q_rad", pick(&record.q)),
        ];
        for (field, actual) in fields {
            let expected = flat(&records[field][row]);
            assert_all_close(
                file,
                &format!("step {k} {field}"),
                &actual,
                &expected,
                tol_of(field),
            );
        }
        if let Some(v) = records.get("V") {
            assert_close(
                file,
                &format!("step {k} V"),
                record.v[k],
                num(&v[row]),
                tol_of("V"),
            );
        }
        let _ = r;
    }
}

#[test]
fn pointwise_tracking_runs() {
    for file in [
        "run_track_thesis_computed_torque_noise0.json",
        "run_track_exact_sliding_constphi_noise0.json",
    ] {
        let (r, record, summary) = run(file);
        let every = r["records_every_steps"].as_u64().unwrap() as usize;
        compare_records(file, &r, &r["records"], &record, every, &|f| {
            tolerance(&r, f)
        });
        let s = &r["summary"];
        assert_close(
            file,
            "max_abs_e_all",
            summary.max_tracking_error,
            num(&s["max_abs_e_all_joints_rad"]),
            (1e-9, 1e-7),
        );
        assert_close(
            file,
            "rms_e_all",
            summary.rms_tracking_error,
            num(&s["rms_e_all_joints_rad"]),
            (1e-9, 1e-7),
        );
    }
}

#[test]
fn adaptive_sliding_run_prefix_and_statistics() {
    let file = "run_track_thesis_sliding_adaptive_noise60_code.json";
    let (r, record, summary) = run(file);
    let t = &r["tolerance"];
    let prefix_tol = (num(&t["prefix"]["abs"]), num(&t["prefix"]["rel"]));
    compare_records(
        file,
        &r,
        &r["prefix_records_every_step"],
        &record,
        1,
        &|_| prefix_tol,
    );
    let s = &r["summary"];
    let stat = |k: &str| (num(&t["summary"][k]["abs"]), num(&t["summary"][k]["rel"]));
    assert_close(
        file,
        "max_abs_e_all",
        summary.max_tracking_error,
        num(&s["max_abs_e_all_joints_rad"]),
        stat("max_abs_e_all_joints_rad"),
    );
    assert_close(
        file,
        "rms_e_all",
        summary.rms_tracking_error,
        num(&s["rms_e_all_joints_rad"]),
        stat("rms_e_all_joints_rad"),
    );
    assert_all_close(
        file,
        "max_abs_e",
        &summary.max_abs_error,
        &flat(&s["max_abs_e_rad"]),
        stat("max_abs_e_rad"),
    );
    assert_all_close(
        file,
        "rms_e",
        &summary.rms_error,
        &flat(&s["rms_e_rad"]),
        stat("rms_e_rad"),
    );
}

#[test]
fn sgn_is_the_saturation_of_a_zero_boundary_layer() {
    // eq. 3.25 with sgn(0) = 0 (Q-C1): sat(s/φ) with φ ≤ 0 is sgn(s).
    let cases = manip_testdata::load_cases("primitives.json");
    let case = cases_of(&cases, "sgn ")[0];
    let x = flat(&case["inputs"]["x"]);
    let signs: Vec<f64> = x.iter().map(|s| sat_over(*s, 0.0)).collect();
    check_field(case, "sgn", &signs);
    let negative: Vec<f64> = x.iter().map(|s| sat_over(*s, -1.0)).collect();
    check_field(case, "sgn", &negative);
}
