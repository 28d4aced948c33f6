//! `manip`: the command line of the manip workspace.
//!
//! Exit codes: 0 success, 1 a run failed, 2 bad input.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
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
    /// Show every bundled arm's forward kinematics and tip Jacobian at a
    /// sample configuration (the scenario runner will extend this).
    Demo,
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

fn models() {
    println!("{:<14} {:<8} {:>3}  description", "name", "space", "dof");
    for m in MODELS {
        println!(
            "{:<14} {:<8} {:>3}  {}",
            m.name, m.space, m.dof, m.description
        );
    }
}

fn demo() -> Result<(), String> {
    println!("manip demo: forward kinematics of the bundled arms at a sample configuration\n");
    for m in MODELS {
        let arm = load(m.name).map_err(|e| e.to_string())?;
        let q = match &arm {
            BundledArm::Planar(a) => sample_q(a.joint_limits()),
            BundledArm::Spatial(a) => sample_q(a.joint_limits()),
        };
        println!("{} ({}, {} dof): {}", m.name, m.space, m.dof, m.description);
        println!("  q        = {}", format_vector(&q));
        match arm {
            BundledArm::Planar(arm) => {
                let mut ws = arm.new_workspace();
                arm.update(&mut ws, &q).map_err(|e| e.to_string())?;
                let tip = arm.tip_position(&ws);
                println!("  tip      = {}", format_vector(tip.as_slice()));
                let mut j = manip_kinematics::nalgebra::DMatrix::zeros(2, arm.dof());
                arm.point_jacobian(&ws, arm.dof() - 1, &tip, j.as_view_mut());
                let jjt = (&j * j.transpose()).determinant();
                println!("  det(J Jᵀ) = {jjt:.6} m⁴");
            }
            BundledArm::Spatial(arm) => {
                let mut ws = arm.new_workspace();
                arm.update(&mut ws, &q).map_err(|e| e.to_string())?;
                let tip = arm.tip_position(&ws);
                println!("  tip      = {}", format_vector(tip.as_slice()));
                let mut j = manip_kinematics::nalgebra::DMatrix::zeros(6, arm.dof());
                arm.tip_jacobian(&ws, FrameReference::WorldAligned, j.as_view_mut());
                let sigma = j.singular_values();
                println!(
                    "  σ(J_tip) = {} (max {:.4}, min {:.4})",
                    format_vector(sigma.as_slice()),
                    sigma.max(),
                    sigma.min()
                );
            }
        }
        println!();
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Models => {
            models();
            Ok(())
        }
        Command::Demo => demo(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("manip: {message}");
            ExitCode::from(1)
        }
    }
}
