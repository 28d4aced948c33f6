//! `manip`: the command line of the manip workspace.
//!
//! Exit codes: 0 success, 1 a run failed, 2 bad input.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod eval;
use manip_kinematics::{ArmModel, FrameReference};
use manip_models::{BundledArm, MODELS, load};

#[derive(Parser)]
#[command(
    name = "manip",
    version,
    about = "Redundant-arm kinematics, planning, dynamics and control"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the bundled arms.
    Models,
    /// Run every bundled scenario and write its trajectory and summary under
    /// DIR/NAME/, then print a table of the outcomes.
    Demo {
        /// Output folder (replaced whole when the demo is complete).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace an --out folder that holds files of something else.
        #[arg(long)]
        force: bool,
        /// Also write every figure into this folder, flat, as
        /// SCENARIO-FIGURE.svg (how docs/figures is regenerated).
        #[arg(long)]
        figures: Option<PathBuf>,
    },
    /// Run a scenario file and write trajectory.csv and summary.json.
    Run {
        /// The scenario (TOML, see docs/scenario-format.md), or a bundled name.
        scenario: String,
        /// Output folder (replaced whole when the run is complete).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace an --out folder that holds files of something else.
        #[arg(long)]
        force: bool,
        /// Exit with 1 when an arm ends more than 1 cm from its goal (by
        /// default such a run succeeds, and its summary says reached: false).
        #[arg(long)]
        require_reached: bool,
    },
    /// Validate a scenario file (or a bundled scenario by name) without running it.
    Check {
        /// The scenario file, or the name of a bundled scenario.
        scenario: String,
    },
    /// List the bundled scenarios.
    Scenarios,
    /// Print a bundled scenario (a template for your own).
    Show {
        /// The scenario's name (see `manip scenarios`).
        name: String,
    },
    /// Print the kinematics and dynamics of a URDF arm at one state as one
    /// JSON object: joint and tip placements, the tip Jacobian (6 x n, linear
    /// rows first, world-aligned axes at the tip origin), H, C, g, C dq + g,
    /// the RNEA torque for (q, dq, ddq) and the forward dynamics of that
    /// torque (which gives back ddq). Without --base and --tip, a URDF with
    /// several leaves is evaluated as a whole tree: every moving joint a
    /// coordinate, in the order of "joint_names" (depth first from the root,
    /// a link's children in the file's order), the tip keys null.
    Eval {
        /// The URDF file.
        #[arg(long)]
        urdf: PathBuf,
        /// The chain's base link (default: the tree's root).
        #[arg(long)]
        base: Option<String>,
        /// The chain's tip link (default: the only leaf below the base; with
        /// several leaves and no --base, the whole tree).
        #[arg(long)]
        tip: Option<String>,
        /// Joint positions, comma-separated, base to tip, or for a tree in the
        /// order of "joint_names" (rad or m).
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Joint velocities (default: zeros).
        #[arg(long, allow_hyphen_values = true)]
        dq: Option<String>,
        /// Joint accelerations for the RNEA torque (default: zeros).
        #[arg(long, allow_hyphen_values = true)]
        ddq: Option<String>,
        /// Gravity in world axes, gx,gy,gz (m/s², default 0,0,-9.81).
        #[arg(long, allow_hyphen_values = true)]
        gravity: Option<String>,
        /// Frames to report, comma-separated (link, joint or `tip` names): each
        /// frame's placement and 6 × n Jacobian (linear rows first, world-aligned
        /// axes at the frame's origin) under "frames".
        #[arg(long)]
        frames: Option<String>,
    },
}

/// The exit code of a failure: 1 for a failed run, 2 for bad input; 0 for
/// a closed stdout, which ends the command without a message.
struct Failure {
    code: u8,
    message: String,
}

impl Failure {
    /// A failed run (exit code 1).
    fn run(message: impl std::fmt::Display) -> Failure {
        Failure {
            code: 1,
            message: message.to_string(),
        }
    }
}

impl From<manip_sim::ScenarioError> for Failure {
    fn from(e: manip_sim::ScenarioError) -> Failure {
        Failure {
            code: e.exit_code(),
            message: e.to_string(),
        }
    }
}

/// A failure to write to stdout. A closed pipe (`manip demo | head`) is not
/// an error: the reader has what it wanted, and the command stops quietly.
#[allow(clippy::needless_pass_by_value)] // the shape `map_err` takes
fn stdout_failure(e: std::io::Error) -> Failure {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        Failure {
            code: 0,
            message: String::new(),
        }
    } else {
        Failure::run(format!("writing to stdout: {e}"))
    }
}

fn load_scenario(scenario: &str) -> Result<manip_sim::Scenario, Failure> {
    let path = Path::new(scenario);
    if let (false, Some(b)) = (path.exists(), manip_sim::bundled(scenario)) {
        return Ok(manip_sim::Scenario::from_toml(b.text, Path::new("."))?);
    }
    Ok(manip_sim::Scenario::load(path)?)
}

/// Runs a scenario into `dir` (its files written as it goes) with a
/// progress bar on stderr when it is a terminal and the run is long enough
/// to watch; quiet otherwise.
fn run_with_bar(
    scenario: &manip_sim::Scenario,
    dir: &Path,
) -> Result<manip_sim::RunOutput, Failure> {
    use std::io::IsTerminal;
    let total = manip_sim::total_steps(scenario);
    if !std::io::stderr().is_terminal() || total < 100_000 {
        return Ok(manip_sim::run_into(scenario, dir, &|_, _| {})?);
    }
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} steps, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(scenario.name.clone());
    let result = manip_sim::run_into(scenario, dir, &|done, _| bar.set_position(done));
    bar.finish_and_clear();
    Ok(result?)
}

/// A failure after the output folder was prepared: the target is unchanged.
fn kept(out: &Path) -> impl Fn(Failure) -> Failure + '_ {
    move |f| Failure {
        code: f.code,
        message: format!("{} ({} is left as it was)", f.message, out.display()),
    }
}

fn run_command(
    scenario: &str,
    out: &Path,
    force: bool,
    require_reached: bool,
) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    let scenario = load_scenario(scenario)?;
    let dir = manip_sim::OutputDir::prepare(out, force)?;
    let write = || -> Result<manip_sim::RunOutput, Failure> {
        let run = run_with_bar(&scenario, dir.path())?;
        manip_sim::write_figures(dir.path(), &manip_sim::figures(&scenario, &run))?;
        Ok(run)
    };
    let run = write().map_err(kept(out))?;
    dir.commit()?;
    let s = manip_sim::summary_json(&run);
    writeln!(
        stdout,
        "{}",
        serde_json::to_string_pretty(&s).unwrap_or_default()
    )
    .map_err(stdout_failure)?;
    if require_reached {
        let missed: Vec<String> = run
            .arms
            .iter()
            .enumerate()
            .filter(|(_, a)| !a.summary.reached)
            .map(|(k, a)| {
                format!(
                    "arm {k} ends {:e} m from its goal",
                    a.summary.final_goal_distance
                )
            })
            .collect();
        if !missed.is_empty() {
            return Err(Failure::run(format!(
                "the goal was not reached (--require-reached: within 1 cm): {}",
                missed.join("; ")
            )));
        }
    }
    Ok(())
}

fn demo(out: &Path, force: bool, flat_figures: Option<&Path>) -> Result<(), Failure> {
    let dir = manip_sim::OutputDir::prepare(out, force)?;
    write_demo(dir.path(), out, flat_figures).map_err(kept(out))?;
    dir.commit()?;
    Ok(())
}

/// A progress bar over every bundled scenario's steps, on stderr when it is
/// a terminal, drawn once the demo has run for a second.
fn demo_bar() -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    let total: u64 = manip_sim::BUNDLED
        .iter()
        .filter_map(|b| manip_sim::Scenario::from_toml(b.text, Path::new(".")).ok())
        .map(|s| manip_sim::total_steps(&s))
        .sum();
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(total),
        indicatif::ProgressDrawTarget::hidden(),
    );
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg:38} [{bar:40}] {percent:>3}%")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    if std::io::stderr().is_terminal() {
        let shown = bar.clone();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_secs(1));
            if !shown.is_finished() {
                shown.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            }
        });
    }
    bar
}

/// Runs every bundled scenario into `staging`, which becomes `out`.
fn write_demo(staging: &Path, out: &Path, flat_figures: Option<&Path>) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    if let Some(dir) = flat_figures {
        std::fs::create_dir_all(dir)
            .map_err(|e| Failure::run(format!("{}: {e}", dir.display())))?;
    }
    writeln!(
        stdout,
        "manip demo: the bundled scenarios (outputs under {})\n",
        out.display()
    )
    .map_err(stdout_failure)?;
    writeln!(
        stdout,
        "{:<38} {:>6} {:>12} {:>12} {:>12} {:>8} {:>8}",
        "scenario", "steps", "final d_eg", "min d_co", "max |dq|", "reached", "time"
    )
    .map_err(stdout_failure)?;
    let mut entries = Vec::new();
    let bar = demo_bar();
    for b in manip_sim::BUNDLED {
        let scenario = manip_sim::Scenario::from_toml(b.text, Path::new("."))?;
        let folder = staging.join(b.name);
        bar.set_message(b.name);
        let before = bar.position();
        let run = manip_sim::run_into(&scenario, &folder, &|done, _| {
            bar.set_position(before + done);
        })?;
        bar.set_position(before + manip_sim::total_steps(&scenario));
        let figures = manip_sim::figures(&scenario, &run);
        manip_sim::write_figures(&folder, &figures)?;
        if let Some(dir) = flat_figures {
            let renamed: Vec<manip_sim::Figure> = figures
                .iter()
                .map(|f| manip_sim::Figure {
                    file: format!("{}-{}", b.name, f.file),
                    ..f.clone()
                })
                .collect();
            manip_sim::write_figures(dir, &renamed)?;
        }
        entries.push(manip_sim::ReportEntry {
            name: b.name.to_owned(),
            description: scenario.description.clone(),
            summary: manip_sim::summary_json(&run),
            animation: manip_sim::animation(&scenario, &run),
            figures,
        });
        for arm in &run.arms {
            let s = &arm.summary;
            writeln!(
                stdout,
                "{:<38} {:>6} {:>10.5} m {:>10.5} m {:>7.3} rad/s {:>8} {:>6.1} ms",
                b.name,
                s.steps,
                s.final_goal_distance,
                s.min_clearance,
                s.max_joint_rate,
                if s.reached { "yes" } else { "no" },
                s.wall_seconds * 1e3
            )
            .map_err(stdout_failure)?;
        }
        if let Some(t) = &run.tracking {
            writeln!(
                stdout,
                "{:<38} {:>6} tracking: max |q - q_d| {:.3e} rad, rms {:.3e} rad {:>14.1} ms",
                b.name,
                t.steps,
                t.summary.max_tracking_error,
                t.summary.rms_tracking_error,
                t.wall_seconds * 1e3
            )
            .map_err(stdout_failure)?;
        }
    }
    bar.finish_and_clear();
    let index = staging.join("index.html");
    std::fs::write(&index, manip_sim::html_report(&entries))
        .map_err(|e| Failure::run(format!("{}: {e}", index.display())))?;
    writeln!(stdout, "\nreport: {}\n", out.join("index.html").display()).map_err(stdout_failure)?;
    Ok(())
}

/// The sample configuration of `manip demo`: `0.4 sin(0.9 i + 0.5)` rad,
/// moved into the joint's range when it has finite limits (a quarter of the
/// half-range around its middle).
fn sample_q(limits: &[manip_kinematics::JointLimits]) -> Vec<f64> {
    limits
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let wave = (0.9 * i as f64 + 0.5).sin();
            if l.lower.is_finite()
                && l.upper.is_finite()
                && l.upper - l.lower < 2.0 * std::f64::consts::TAU
            {
                0.5 * (l.lower + l.upper) + 0.25 * (l.upper - l.lower) * 0.5 * wave
            } else {
                0.4 * wave
            }
        })
        .collect()
}

fn format_vector(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:+.4}")).collect();
    format!("[{}]", items.join(", "))
}

fn models() -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    writeln!(
        stdout,
        "{:<14} {:<8} {:>3}  description",
        "name", "space", "dof"
    )
    .map_err(stdout_failure)?;
    for m in MODELS {
        writeln!(
            stdout,
            "{:<14} {:<8} {:>3}  {}",
            m.name, m.space, m.dof, m.description
        )
        .map_err(stdout_failure)?;
    }
    drop(stdout);
    kinematics_tour()
}

fn kinematics_tour() -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "\nEach bundled arm at a sample configuration:\n").map_err(stdout_failure)?;
    for m in MODELS {
        let arm = load(m.name).map_err(Failure::run)?;
        let q = match &arm {
            BundledArm::Planar(a) => sample_q(a.joint_limits()),
            BundledArm::Spatial(a) => sample_q(a.joint_limits()),
            BundledArm::Tree(t) => sample_q(t.joint_limits()),
        };
        writeln!(
            stdout,
            "{} ({}, {} dof): {}",
            m.name, m.space, m.dof, m.description
        )
        .map_err(stdout_failure)?;
        writeln!(stdout, "  q        = {}", format_vector(&q)).map_err(stdout_failure)?;
        match arm {
            BundledArm::Planar(arm) => {
                let mut ws = arm.new_workspace();
                arm.update(&mut ws, &q).map_err(Failure::run)?;
                let tip = arm.tip_position(&ws);
                writeln!(stdout, "  tip      = {}", format_vector(tip.as_slice()))
                    .map_err(stdout_failure)?;
                let mut j = manip_kinematics::nalgebra::DMatrix::zeros(2, arm.dof());
                arm.point_jacobian(&ws, arm.dof() - 1, &tip, j.as_view_mut());
                let jjt = (&j * j.transpose()).determinant();
                writeln!(stdout, "  det(J Jᵀ) = {jjt:.6} m⁴").map_err(stdout_failure)?;
            }
            BundledArm::Spatial(arm) => {
                let mut ws = arm.new_workspace();
                arm.update(&mut ws, &q).map_err(Failure::run)?;
                let tip = arm.tip_position(&ws);
                writeln!(stdout, "  tip      = {}", format_vector(tip.as_slice()))
                    .map_err(stdout_failure)?;
                let mut j = manip_kinematics::nalgebra::DMatrix::zeros(6, arm.dof());
                arm.tip_jacobian(&ws, FrameReference::WorldAligned, j.as_view_mut());
                let sigma = j.singular_values();
                writeln!(
                    stdout,
                    "  σ(J_tip) = {} (max {:.4}, min {:.4})",
                    format_vector(sigma.as_slice()),
                    sigma.max(),
                    sigma.min()
                )
                .map_err(stdout_failure)?;
            }
            BundledArm::Tree(tree) => {
                let mut ws = tree.new_workspace();
                tree.update(&mut ws, &q).map_err(Failure::run)?;
                for leaf in tree.leaves() {
                    let name = &tree.joints()[leaf].name;
                    let p = ws.world_from_body()[leaf].translation.vector;
                    writeln!(stdout, "  {name:<8} = {}", format_vector(p.as_slice()))
                        .map_err(stdout_failure)?;
                }
            }
        }
        writeln!(stdout).map_err(stdout_failure)?;
    }
    Ok(())
}

fn check(scenario: &str) -> Result<(), Failure> {
    let s = load_scenario(scenario)?;
    let arms: Vec<String> = s
        .arms
        .iter()
        .map(|a| format!("{} dof, {} steps", a.arm.dof(), a.steps))
        .collect();
    writeln!(std::io::stdout(), "{}: ok ({})", s.name, arms.join("; ")).map_err(stdout_failure)
}

fn scenarios() -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    for b in manip_sim::BUNDLED {
        let description = manip_sim::Scenario::from_toml(b.text, Path::new("."))
            .map(|s| s.description)
            .unwrap_or_default();
        writeln!(stdout, "{:<32} {description}", b.name).map_err(stdout_failure)?;
    }
    Ok(())
}

fn show(name: &str) -> Result<(), Failure> {
    match manip_sim::bundled(name) {
        Some(b) => write!(std::io::stdout(), "{}", b.text).map_err(stdout_failure),
        None => Err(Failure {
            code: 2,
            message: format!(
                "unknown scenario `{name}`; scenarios are: {}",
                manip_sim::BUNDLED.map(|b| b.name).join(", ")
            ),
        }),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Eval {
            urdf,
            base,
            tip,
            q,
            dq,
            ddq,
            gravity,
            frames,
        } => eval::eval(&eval::EvalRequest {
            urdf: &urdf,
            base,
            tip,
            q: &q,
            dq: dq.as_deref(),
            ddq: ddq.as_deref(),
            gravity: gravity.as_deref(),
            frames: frames.as_deref(),
        })
        .and_then(|value| {
            let text = serde_json::to_string_pretty(&value).unwrap_or_default();
            writeln!(std::io::stdout(), "{text}").map_err(stdout_failure)
        }),
        Command::Models => models(),
        Command::Demo {
            out,
            force,
            figures,
        } => demo(&out, force, figures.as_deref()),
        Command::Run {
            scenario,
            out,
            force,
            require_reached,
        } => run_command(&scenario, &out, force, require_reached),
        Command::Check { scenario } => check(&scenario),
        Command::Scenarios => scenarios(),
        Command::Show { name } => show(&name),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) if failure.code == 0 => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("manip: {}", failure.message);
            ExitCode::from(failure.code)
        }
    }
}
