//! `task_priority.json`: the general N-level recursion (eq 2.30/2.31).

use manip_planning::{
    InverseMethod, NullSpaceUpdate, TaskPriority, TaskPrioritySettings, TaskRows,
};
use manip_testdata::{cases_of, check_field, flat, load_cases, num};
use nalgebra::DMatrix;
use serde_json::Value;

fn tasks_of(case: &Value) -> Vec<TaskRows> {
    let i = &case["inputs"];
    let jacobians = i["J_tasks"].as_array().unwrap();
    let rates = i["pdot_tasks"].as_array().unwrap();
    jacobians
        .iter()
        .zip(rates)
        .map(|(j, p)| {
            let rows: Vec<Vec<f64>> = j.as_array().unwrap().iter().map(flat).collect();
            let (m, n) = (rows.len(), rows[0].len());
            let mut t = TaskRows::new(m, n);
            for r in 0..m {
                for c in 0..n {
                    t.jacobian[(r, c)] = rows[r][c];
                }
            }
            t.rate.copy_from_slice(&flat(p));
            t
        })
        .collect()
}

fn settings_of(case: &Value) -> TaskPrioritySettings {
    let o = &case["options"];
    TaskPrioritySettings {
        null_update: match o["null_update"].as_str().unwrap() {
            "eq" => NullSpaceUpdate::Eq,
            "code" => NullSpaceUpdate::Code,
            other => panic!("{other}"),
        },
        inverse: match o["pinv"].as_str().unwrap() {
            "closed" => InverseMethod::THESIS,
            "svd" => InverseMethod::Svd {
                rtol: num(&o["svd_rtol"]),
                atol: num(&o["svd_atol"]),
            },
            other => panic!("{other}"),
        },
        ..TaskPrioritySettings::default()
    }
}

#[test]
fn task_priority_cases() {
    let cases = load_cases("task_priority.json");
    for case in cases_of(&cases, "task_priority") {
        let tasks = tasks_of(case);
        let n = tasks[0].dof();
        let rows: Vec<usize> = tasks.iter().map(TaskRows::rows).collect();
        let mut solver = TaskPriority::new(n, &rows, settings_of(case)).unwrap();
        let qdot = solver.solve(&tasks).to_vec();
        check_field(case, "qdot", &qdot);
        let dets: Vec<f64> = solver.reports().map(|r| r.inverse.det).collect();
        check_field(case, "dets_CCT", &dets);
        let expected = &case["expected"];
        if expected.get("B_final").is_some() {
            let mut b = DMatrix::zeros(n, n);
            solver.null_space(&mut b);
            let row_major: Vec<f64> = (0..n)
                .flat_map(|r| (0..n).map(move |c| (r, c)))
                .map(|rc| b[rc])
                .collect();
            check_field(case, "B_final", &row_major);
        }
        if expected.get("task_residuals").is_some() {
            let residuals: Vec<f64> = tasks.iter().map(|t| t.residual(&qdot)).collect();
            check_field(case, "task_residuals", &residuals);
        }
    }
}

#[test]
fn identity_2_38() {
    // (I − Je⁺Je)[Jc(I − Je⁺Je)]⁺ = [Jc(I − Je⁺Je)]⁺: the null-space factor is
    // redundant in front of the pseudo-inverse.
    let cases = load_cases("task_priority.json");
    let case = cases_of(&cases, "eq (2.38)")[0];
    let rows = |k: &str| -> DMatrix<f64> {
        let r: Vec<Vec<f64>> = case["inputs"][k]
            .as_array()
            .unwrap()
            .iter()
            .map(flat)
            .collect();
        DMatrix::from_fn(r.len(), r[0].len(), |i, j| r[i][j])
    };
    let (je, jc) = (rows("Je"), rows("Jc"));
    let n = je.ncols();
    let p = DMatrix::identity(n, n) - je.clone().pseudo_inverse(1e-12).unwrap() * &je;
    let c = &jc * &p;
    let c_pinv = c.clone().pseudo_inverse(1e-12).unwrap();
    let diff = (&p * &c_pinv - &c_pinv).abs().max();
    check_field(case, "max_abs_diff", &[diff]);
    // The resolver: its second level is C = Jc P, and its rate equals the
    // formula with the redundant factor P in front of C⁺ as well as without
    // it, for rates of every direction.
    let settings = TaskPrioritySettings {
        inverse: InverseMethod::Svd {
            rtol: 1e-12,
            atol: 1e-9,
        },
        ..TaskPrioritySettings::default()
    };
    let mut solver = TaskPriority::new(n, &[je.nrows(), jc.nrows()], settings).unwrap();
    let je_pinv = je.clone().pseudo_inverse(1e-12).unwrap();
    for k in 0..je.nrows() + jc.nrows() {
        let mut tasks = [TaskRows::new(je.nrows(), n), TaskRows::new(jc.nrows(), n)];
        tasks[0].jacobian.copy_from(&je);
        tasks[1].jacobian.copy_from(&jc);
        let rate = |i: usize| if i == k { 1.0 } else { 0.5 - 0.1 * i as f64 };
        tasks[0]
            .rate
            .iter_mut()
            .enumerate()
            .for_each(|(i, r)| *r = rate(i));
        tasks[1]
            .rate
            .iter_mut()
            .enumerate()
            .for_each(|(i, r)| *r = rate(je.nrows() + i));
        let qdot = nalgebra::DVector::from_column_slice(solver.solve(&tasks));
        let mut level = DMatrix::zeros(jc.nrows(), n);
        solver.task_matrix(1, &mut level);
        assert!((&level - &c).amax() < 1e-12, "C_2 = Jc P");
        let first = &je_pinv * &tasks[0].rate;
        let v = &tasks[1].rate - &jc * &first;
        let with_p = &first + &p * &c_pinv * &v;
        let without_p = &first + &c_pinv * &v;
        assert!((&qdot - &with_p).amax() < 1e-12, "{qdot} vs {with_p}");
        assert!((&qdot - &without_p).amax() < 1e-12, "{qdot} vs {without_p}");
    }
}
