//! Load an arm from URDF (the bundled Panda, or a file given on the command
//! line), print its joints, the tip pose and Jacobian at a configuration,
//! and its mass matrix and gravity torques.
//!
//! `cargo run -p manip --example load_urdf [-- FILE.urdf [TIP_LINK]]`

use manip::dynamics::SpatialDynamics;
use manip::kinematics::nalgebra::DMatrix;
use manip::kinematics::{ArmModel, FrameReference, UrdfChain, UrdfOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let options = UrdfOptions {
        tip_link: args.get(1).cloned(),
        ..UrdfOptions::default()
    };
    let urdf = match args.first() {
        Some(path) => UrdfChain::from_urdf_file(std::path::Path::new(path), &options)?,
        None => UrdfChain::from_urdf_str(manip::models::PANDA_URDF, &options)?,
    };
    let arm = &urdf.chain;
    println!(
        "{} → {}, {} joints:",
        urdf.base_link,
        urdf.tip_link,
        arm.dof()
    );
    for (joint, limits) in arm.joints().iter().zip(arm.joint_limits()) {
        println!(
            "  {:<16} {:?}, [{:.4}, {:.4}]",
            joint.name, joint.kind, limits.lower, limits.upper
        );
    }
    for locked in &urdf.locked_joints {
        println!("  (locked) {} at {}", locked.name, locked.position);
    }
    // Mid-range configuration (0 for unlimited joints).
    let q: Vec<f64> = arm
        .joint_limits()
        .iter()
        .map(|l| {
            if l.lower.is_finite() && l.upper.is_finite() {
                0.5 * (l.lower + l.upper)
            } else {
                0.0
            }
        })
        .collect();
    let dynamics = SpatialDynamics::from_urdf(&urdf)?;
    let mut ws = dynamics.new_workspace();
    dynamics.crba(&mut ws, &q)?;
    println!("q = {q:.4?}");
    println!(
        "tip pose (world):{}",
        ws.kinematics.world_from_tip().to_homogeneous()
    );
    let mut jacobian = DMatrix::zeros(6, arm.dof());
    arm.tip_jacobian(
        &ws.kinematics,
        FrameReference::WorldAligned,
        jacobian.as_view_mut(),
    );
    println!("tip Jacobian (linear rows first):{jacobian:.4}");
    println!("mass matrix (kg·m²):{:.4}", ws.mass_matrix);
    dynamics.gravity_torque(&mut ws, &q)?;
    println!("gravity torques (N·m): {:.4?}", ws.gravity);
    Ok(())
}
