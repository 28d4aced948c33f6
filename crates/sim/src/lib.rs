//! Scenario files, the runner and its recordings (`manip run`).
//!
//! A scenario (`docs/scenario-format.md`) names an arm, its start, the goal and
//! obstacles, and a planner; [`Scenario::from_toml`] validates it with errors
//! that name the key, the line and the column; [`run`] steps the planner and
//! records every step; [`write_run`] writes `trajectory.csv` and
//! `summary.json`. [`run_into`] writes the same files as the run goes, in
//! memory that does not grow with the steps (what `manip run` does).
//!
//! ```
//! let text = manip_sim::bundled("thesis-pi-corrected").unwrap().text;
//! let scenario = manip_sim::Scenario::from_toml(text, std::path::Path::new("."))?;
//! let run = manip_sim::run(&scenario)?;
//! assert!(run.arms[0].summary.reached);
//! # Ok::<(), manip_sim::ScenarioError>(())
//! ```
#![warn(missing_docs)]

mod bundled;
mod error;
mod output;
mod run;
mod scenario;

pub use bundled::{BUNDLED, BundledScenario, bundled};
pub use error::{RunFailure, ScenarioError};
pub use output::{
    ANIMATION_FRAMES, AnimatedArm, AnimatedPoint, Animation, Chart, Figure, OUTPUT_MARKER,
    OutputDir, ReportEntry, Series, animation, figures, html_report, line_chart, summary_json,
    tracking_csv, trajectory_csv, write_figures, write_run,
};
pub use run::{
    ArmRun, FIGURE_ROWS, RunOutput, Summary, TrackingRun, Trajectory, run, run_into,
    run_with_progress, total_steps,
};
pub use scenario::file::ScenarioFile;
pub use scenario::tracking::{
    DesiredChoice, GearedTracking, SpatialTracking, TrackingArm, TrackingSetup,
};
pub use scenario::{
    ArmSetup, MAX_STEPS, MovingPoint, ObstacleShape, PlannerChoice, Scenario, ScenarioArm,
    SelfCollisionSetup,
};
