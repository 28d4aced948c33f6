//! The outcomes the guides print for bundled scenarios are read from the
//! guides and checked against the runs, at the precision they are printed
//! with: a change of either fails here.

use std::path::Path;

fn guide(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn summary(name: &str) -> manip_sim::Summary {
    let text = manip_sim::bundled(name)
        .unwrap_or_else(|| panic!("no bundled scenario {name}"))
        .text;
    let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
    manip_sim::run(&scenario).unwrap().arms.remove(0).summary
}

/// The first number of a table cell ("**0.343 rad**", "9.0e-6 m", "0.77 rad/s
/// (limit 1.0)") and half a unit of its last printed digit; a bare "0" means
/// zero (to 1e-9).
fn printed(cell: &str) -> (f64, f64) {
    let text: String = cell.chars().filter(|c| *c != '*').collect();
    let token = text
        .split_whitespace()
        .next()
        .unwrap_or_else(|| panic!("empty cell"));
    let value: f64 = token
        .parse()
        .unwrap_or_else(|_| panic!("not a number: {token}"));
    let (mantissa, exponent) = match token.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap()),
        None => (token, 0),
    };
    if token == "0" {
        return (0.0, 1e-9);
    }
    let decimals = i32::try_from(mantissa.split_once('.').map_or(0, |(_, d)| d.len())).unwrap();
    (value, 0.5 * 10f64.powi(exponent - decimals))
}

#[test]
fn the_qp_guide_comparison_table_holds() {
    let text = guide("qp.md");
    let start = text
        .find("| scenario | resolver | final goal distance |")
        .expect("the comparison table");
    let rows: Vec<&str> = text[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert_eq!(rows.len(), 4, "{rows:?}");
    for row in rows {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let name = cells[1]
            .split('`')
            .nth(1)
            .unwrap_or_else(|| panic!("no scenario name in {row}"));
        let s = summary(name);
        let checks = [
            ("final goal distance", cells[3], s.final_goal_distance),
            ("max limit violation", cells[4], s.max_limit_violation),
            ("min clearance", cells[5], s.min_clearance),
            ("max joint rate", cells[6], s.max_joint_rate),
        ];
        for (what, cell, actual) in checks {
            let (value, half_unit) = printed(cell);
            assert!(
                (actual - value).abs() <= half_unit,
                "{name} {what}: the guide prints {cell}, the run gives {actual}"
            );
        }
    }
}

#[test]
fn printed_precision_is_half_a_unit_of_the_last_digit() {
    assert_eq!(printed("**0.343 rad**"), (0.343, 0.0005));
    let (v, h) = printed("9.0e-6 m");
    assert!((v - 9.0e-6).abs() < 1e-20 && (h - 0.05e-6).abs() < 1e-20);
    assert_eq!(printed("0.77 rad/s (limit 1.0)"), (0.77, 0.005));
    assert_eq!(printed("**0**"), (0.0, 1e-9));
    assert_eq!(printed("12 m"), (12.0, 0.5));
}

/// A printed quantity with its unit, in SI: `(value, half a unit of the last
/// digit)`.
fn printed_si(cell: &str) -> (f64, f64) {
    let (value, half) = printed(cell);
    let unit = cell.split_whitespace().nth(1).unwrap_or("");
    let scale = match unit {
        "mm" => 1e-3,
        "cm" => 1e-2,
        _ => 1.0,
    };
    (value * scale, half * scale)
}

/// The first time (s) a run's goal distance is below 1 cm.
fn within_a_centimetre_after(name: &str) -> f64 {
    let text = manip_sim::bundled(name).unwrap().text;
    let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
    let run = manip_sim::run(&scenario).unwrap();
    let trajectory = &run.arms[0].trajectory;
    let distances = trajectory.column("goal_distance").unwrap();
    let times = trajectory.column("t").unwrap();
    let first = distances.iter().position(|d| *d < 0.01).unwrap();
    times[first]
}

#[test]
fn the_steepest_descent_guide_table_2_1_holds() {
    let text = guide("steepest-descent.md");
    let start = text
        .find("| | pseudo-inverse (`thesis-code`) |")
        .expect("the Table 2.1 comparison");
    let row = |label: &str| -> Vec<String> {
        let line = text[start..]
            .lines()
            .find(|l| l.starts_with(&format!("| {label} |")))
            .unwrap_or_else(|| panic!("no row {label}"));
        line.split('|')
            .skip(2)
            .take(3)
            .map(|c| c.trim().to_owned())
            .collect()
    };
    let names = ["thesis-pi-code", "thesis-pi-corrected", "thesis-sd-v6"];
    for (k, name) in names.iter().enumerate() {
        let s = summary(name);
        let checks = [
            ("final goal distance", s.final_goal_distance),
            ("minimum clearance", s.min_clearance),
            ("largest joint rate", s.max_joint_rate),
            ("within 1 cm after", within_a_centimetre_after(name)),
        ];
        for (label, actual) in checks {
            let cell = &row(label)[k];
            let (value, half) = printed_si(cell);
            assert!(
                (actual - value).abs() <= half,
                "{name} {label}: the guide prints {cell}, the run gives {actual}"
            );
        }
    }
}

/// A column of a bundled run's trajectory (arm `arm`).
fn column(name: &str, arm: usize, column: &str) -> Vec<f64> {
    let text = manip_sim::bundled(name).unwrap().text;
    let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
    let run = manip_sim::run(&scenario).unwrap();
    run.arms[arm].trajectory.column(column).unwrap()
}

/// `value` is the bound `printed` and within one unit of its last digit
/// above it (a "≥ 1.5e-3" printed for 1.54e-3).
fn tight_lower_bound(value: f64, printed: &str) -> bool {
    let (bound, half) = self::printed(printed);
    value >= bound && value < bound + 2.0 * half
}

#[test]
fn the_thesis_reproduction_figures_hold() {
    // Fig. 2.3/2.4: det(J_e J_eᵀ) ≥ 0.077 m⁴ in both runs; when active,
    // det(C₂C₂ᵀ) ≥ 1.5e-3 and, for `code`, det(C₃C₃ᵀ) ≥ 4e-4.
    let active_min = |v: Vec<f64>| {
        v.into_iter()
            .filter(|d| *d > 1e-9)
            .fold(f64::INFINITY, f64::min)
    };
    let all_min = |v: Vec<f64>| v.into_iter().fold(f64::INFINITY, f64::min);
    let code_det1 = all_min(column("thesis-pi-code", 0, "det1"));
    let corrected_det1 = all_min(column("thesis-pi-corrected", 0, "det1"));
    assert!(
        tight_lower_bound(code_det1.min(corrected_det1), "0.077"),
        "{code_det1} {corrected_det1}"
    );
    for name in ["thesis-pi-code", "thesis-pi-corrected"] {
        let det2 = active_min(column(name, 0, "det2"));
        assert!(tight_lower_bound(det2, "1.5e-3"), "{name}: {det2}");
    }
    let det3 = active_min(column("thesis-pi-code", 0, "det3"));
    assert!(tight_lower_bound(det3, "4e-4"), "{det3}");
    // Fig. 2.15: both arms within 1 cm after 5.6 s and 7.6 s, at 9e-6 m after
    // 10 s, never closer than 0.107 m.
    for (arm, after) in [(0, "5.6"), (1, "7.6")] {
        let distance = column("dual-arm", arm, "goal_distance");
        let t = column("dual-arm", arm, "t");
        let first = distance.iter().position(|d| *d < 0.01).unwrap();
        let (value, half) = printed(after);
        assert!((t[first] - value).abs() <= half, "arm {arm}: {}", t[first]);
        let (end, half) = printed("9e-6");
        assert!((distance[distance.len() - 1] - end).abs() <= half);
        let clearance = all_min(column("dual-arm", arm, "clearance"));
        let (value, half) = printed("0.107");
        assert!(clearance >= value - half, "arm {arm}: {clearance}");
    }
}
