//! `dynamics.json`: GetParameter, DynamicsParameter, dyn (code and exact),
//! the integrators, the Lagrangian checks and energy conservation.

use manip_dynamics::{GearedPlanarModel, Integrator, Plant};
use manip_testdata::{
    assert_all_close, assert_close, cases_of, check_field, flat, load_cases, num, tolerance,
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

fn check_nested(case: &Value, group: &str, field: &str, actual: &[f64]) {
    let id = case["id"].as_str().unwrap();
    let expected = flat(&case["expected"][group][field]);
    assert_all_close(
        id,
        &format!("{group}.{field}"),
        actual,
        &expected,
        tolerance(case, field),
    );
}

#[test]
fn get_parameter_cases() {
    let cases = load_cases("dynamics.json");
    for case in cases_of(&cases, "get_parameter") {
        let m = model(&case["inputs"]["arm"]);
        check_field(case, "mq_kg_m2", m.mq());
        check_field(case, "M0_kg_m2", m.m0());
        check_field(case, "M1_kg_m2", m.m1());
        check_field(case, "P0_kg_m2", m.p0());
        check_field(case, "UT", m.ut());
    }
}

#[test]
fn dynamics_parameter_cases() {
    let cases = load_cases("dynamics.json");
    for case in cases_of(&cases, "dynamics_parameter") {
        let i = &case["inputs"];
        let m = model(&i["arm"]);
        let mut ws = m.new_workspace();
        m.update(&mut ws, &flat(&i["q_rad"]), &flat(&i["dq_rad_per_s"]))
            .unwrap();
        check_field(case, "M_kg_m2", ws.inertia());
        check_field(case, "Ch", ws.coriolis_matrix());
        check_field(case, "dM", ws.inertia_rate());
        check_field(case, "h_Nm", ws.coriolis_forces());
        check_field(case, "H_eff_kg_m2", ws.effective_inertia());
    }
}

#[test]
fn dyn_cases() {
    let cases = load_cases("dynamics.json");
    for case in cases_of(&cases, "dyn (C dyn)") {
        let i = &case["inputs"];
        let m = model(&i["arm"]);
        let mut ws = m.new_workspace();
        let dt = num(&i["dt_s"]);
        let (q, dq, u, ddqm) = (
            flat(&i["q_rad"]),
            flat(&i["dq_rad_per_s"]),
            flat(&i["u_motor_Nm"]),
            flat(&i["ddqm_rad_per_s2"]),
        );
        m.acceleration(&mut ws, Plant::Code, &q, &dq, &u, &ddqm)
            .unwrap();
        check_nested(case, "code", "qdd_rad_per_s2", ws.acceleration());
        check_nested(
            case,
            "code",
            "k_rad_per_s",
            &ws.acceleration().iter().map(|a| a * dt).collect::<Vec<_>>(),
        );
        check_nested(case, "code", "g_joint_Nm", ws.joint_torques());
        check_nested(case, "code", "tau_generalised_Nm", ws.generalised_forces());
        m.acceleration(&mut ws, Plant::Exact, &q, &dq, &u, &ddqm)
            .unwrap();
        check_nested(case, "exact", "qdd_rad_per_s2", ws.acceleration());
        check_nested(
            case,
            "exact",
            "k_rad_per_s",
            &ws.acceleration().iter().map(|a| a * dt).collect::<Vec<_>>(),
        );
        check_nested(case, "exact", "Q_generalised_Nm", ws.generalised_forces());
    }
}

fn integrator(name: &str) -> Integrator {
    match name {
        "code" => Integrator::Code,
        "nystrom" => Integrator::Nystrom,
        "rk4" => Integrator::Rk4,
        other => panic!("{other}"),
    }
}

fn plant(name: &str) -> Plant {
    match name {
        "code" => Plant::Code,
        "exact" => Plant::Exact,
        other => panic!("{other}"),
    }
}

#[test]
fn runge_kutta_cases() {
    let cases = load_cases("dynamics.json");
    for case in cases_of(&cases, "runge_kutta (C") {
        let i = &case["inputs"];
        let o = &case["options"];
        let m = model(&i["arm"]);
        let mut ws = m.new_workspace();
        let (mut q, mut dq) = (flat(&i["q_rad"]), flat(&i["dq_rad_per_s"]));
        m.step(
            &mut ws,
            integrator(o["variant"].as_str().unwrap()),
            plant(o["plant"].as_str().unwrap()),
            num(&i["dt_s"]),
            &mut q,
            &mut dq,
            &flat(&i["u_motor_Nm"]),
            &flat(&i["ddqm_rad_per_s2"]),
        )
        .unwrap();
        check_field(case, "q_next_rad", &q);
        check_field(case, "dq_next_rad_per_s", &dq);
    }
}

#[test]
fn lagrangian_checks() {
    let cases = load_cases("dynamics.json");
    for case in cases_of(&cases, "lagrangian_check") {
        let i = &case["inputs"];
        let m = model(&i["arm"]);
        let mut ws = m.new_workspace();
        let (q, dq) = (flat(&i["q_rad"]), flat(&i["dq_rad_per_s"]));
        m.update(&mut ws, &q, &dq).unwrap();
        let n = m.dof();
        // Ḣ − 2C skew-symmetric; H_eff symmetric; C q̇ = h.
        assert!(
            m.skew_symmetry_residual(&ws) < 1e-14,
            "skew residual {}",
            m.skew_symmetry_residual(&ws)
        );
        for r in 0..n {
            for c in 0..n {
                assert!(
                    (ws.effective_inertia()[r * n + c] - ws.effective_inertia()[c * n + r]).abs()
                        < 1e-15,
                    "H_eff symmetric"
                );
            }
            let cq: f64 = (0..n)
                .map(|c| ws.coriolis_matrix()[r * n + c] * dq[c])
                .sum();
            assert!((cq - ws.coriolis_forces()[r]).abs() < 1e-15, "C q̇ = h");
        }
        // dM is Ḣ: compare with a central difference of H_eff along (q̇).
        let h = 1e-6;
        let mut plus = m.new_workspace();
        let mut minus = m.new_workspace();
        let qp: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a - h * b).collect();
        m.update(&mut plus, &qp, &dq).unwrap();
        m.update(&mut minus, &qm, &dq).unwrap();
        for k in 0..n * n {
            let fd = (plus.effective_inertia()[k] - minus.effective_inertia()[k]) / (2.0 * h);
            assert!(
                (fd - ws.inertia_rate()[k]).abs() < 1e-8,
                "Ḣ entry {k}: {fd} vs {}",
                ws.inertia_rate()[k]
            );
        }
        let asym = (0..n)
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .map(|(r, c)| (ws.inertia()[r * n + c] - ws.inertia()[c * n + r]).abs())
            .fold(0.0, f64::max);
        let expected = num(&case["expected"]["M_code_asymmetry"]);
        assert!(
            (asym - expected).abs() <= 1e-12 + 1e-6 * expected,
            "M asymmetry {asym} vs {expected}"
        );
    }
}

#[test]
fn zero_torque_energy() {
    let cases = load_cases("dynamics.json");
    let case = cases_of(&cases, "runge_kutta + energy")[0];
    let i = &case["inputs"];
    let steps = i["steps"].as_u64().unwrap() as usize;
    let dt = num(&i["dt_s"]);
    for (key, integ, pl, rotors) in [
        ("nystrom_exact", Integrator::Nystrom, Plant::Exact, true),
        ("rk4_exact", Integrator::Rk4, Plant::Exact, true),
        ("code_exact", Integrator::Code, Plant::Exact, true),
        ("code_code_rotors_off", Integrator::Code, Plant::Code, false),
    ] {
        let mut arm = i["arm"].clone();
        if !rotors {
            arm["za_rotor_inertia_kg_m2"] = serde_json::json!([0.0, 0.0, 0.0, 0.0]);
        }
        let m = model(&arm);
        let mut ws = m.new_workspace();
        let (mut q, mut dq) = (flat(&i["q0_rad"]), flat(&i["dq0_rad_per_s"]));
        m.update(&mut ws, &q, &dq).unwrap();
        let e0 = m.kinetic_energy(&ws, &dq);
        let mut drift: f64 = 0.0;
        for _ in 0..steps {
            m.step(
                &mut ws, integ, pl, dt, &mut q, &mut dq, &[0.0; 4], &[0.0; 4],
            )
            .unwrap();
            m.update(&mut ws, &q, &dq).unwrap();
            drift = drift.max((m.kinetic_energy(&ws, &dq) - e0).abs() / e0);
        }
        let exp = &case["expected"][key];
        let tol = tolerance(case, "q_final_rad");
        assert_close(key, "E0", e0, num(&exp["E0_J"]), tol);
        assert_all_close(key, "q_final", &q, &flat(&exp["q_final_rad"]), tol);
        assert_all_close(key, "dq_final", &dq, &flat(&exp["dq_final_rad_per_s"]), tol);
        assert_close(
            key,
            "drift",
            drift,
            num(&exp["max_rel_energy_drift"]),
            tolerance(case, "max_rel_energy_drift"),
        );
    }
}
