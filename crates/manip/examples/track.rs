//! Track the thesis' rest-to-rest quintic with the 4-link geared arm under
//! 60 % actuator uncertainty, with the sliding-surface controller and with
//! computed torque, and compare their worst tracking errors (Fig. 3.2/3.3).
//!
//! `cargo run -p manip --example track`

use manip::control::{
    ActuatorUncertainty, ControlLaw, Controller, ControllerModel, NoiseMode, Quintic,
    TrackingSettings, run_tracking,
};
use manip::dynamics::{Integrator, Plant};

fn main() -> Result<(), manip::control::ControlError> {
    let model = manip::models::thesis_4link_dynamics();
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
    let laws = [
        (
            "sliding surface",
            ControlLaw::Sliding {
                lambda: 10.0,
                k: vec![1.0, 0.8, 0.4, 0.1],
                phi: vec![0.05; 4],
                adaptive_phi: false,
                model: ControllerModel::Listing,
            },
        ),
        (
            "computed torque",
            ControlLaw::ComputedTorque {
                kp: 100.0,
                kd: 20.0,
                ki: 0.0,
                model: ControllerModel::Listing,
            },
        ),
    ];
    for (name, law) in laws {
        let mut controller = Controller::new(law, 4, 10.0)?;
        let mut noise = ActuatorUncertainty::new(0.6, NoiseMode::Uniform, 1);
        let (record, summary) = run_tracking(
            &model,
            &mut controller,
            &mut noise,
            &path,
            &path.start,
            &[0.0; 4],
            &settings,
        )?;
        println!(
            "{name:>16}: max |q − q_d| = {:.3e} rad, rms = {:.3e} rad over {} steps",
            summary.max_tracking_error,
            summary.rms_tracking_error,
            record.t.len()
        );
    }
    Ok(())
}
