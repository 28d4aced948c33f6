//! The thesis' 4-link geared planar arm (chapter 3 and its tracking listing).

use manip_kinematics::{AngleConvention, PlanarChain, Vec2};

/// Inertial data of a planar arm with geared rotors, as the thesis' listing
/// defines them (GetParameter). Horizontal plane, no gravity (Q-Y7).
#[derive(Debug, Clone, PartialEq)]
pub struct GearedPlanarArmData {
    /// Link lengths (m).
    pub link_lengths: Vec<f64>,
    /// Link masses (kg) — GetMass.
    pub masses: Vec<f64>,
    /// Distance from each joint to its link's centre of mass (m) —
    /// GetCenterOfMass.
    pub com_distances: Vec<f64>,
    /// Moment of inertia of each link about its joint (kg·m²) —
    /// GetMomentOfInertia.
    pub inertias: Vec<f64>,
    /// Rotor inertias (kg·m²) — GetMomentOfInertiaOfRotor; rotor `i` sits on
    /// link `i − 1` (the ground for `i = 0`), Q-Y2.
    pub rotor_inertias: Vec<f64>,
    /// Gear ratios (negative: the rotor turns opposite to the joint, Q-Y6) —
    /// GetGearRatio.
    pub gear_ratios: Vec<f64>,
}

/// The listing's data; link lengths from docs/thesis-notes.md §11.
pub fn thesis_4link_data() -> GearedPlanarArmData {
    GearedPlanarArmData {
        link_lengths: vec![0.25, 0.25, 0.25, 0.15],
        masses: vec![1.410, 1.410, 1.135, 0.756],
        com_distances: vec![0.1135, 0.1135, 0.1255, 0.0762],
        inertias: vec![0.0297, 0.0297, 0.0297, 0.0067],
        rotor_inertias: vec![5.02e-6, 5.02e-6, 5.02e-6, 1.89e-6],
        gear_ratios: vec![-146.0, -146.0, -98.5, -46.875],
    }
}

/// The kinematic chain of the 4-link arm, base at the origin, absolute angles.
///
/// # Panics
/// Never: the bundled lengths are valid.
pub fn thesis_4link() -> PlanarChain {
    PlanarChain::new(
        &thesis_4link_data().link_lengths,
        Vec2::zeros(),
        AngleConvention::Absolute,
    )
    .expect("bundled lengths are valid")
}

/// The dynamic model of the 4-link arm (the listing's GetParameter data).
///
/// # Panics
/// Never: the bundled data are valid.
pub fn thesis_4link_dynamics() -> manip_dynamics::GearedPlanarModel {
    let d = thesis_4link_data();
    manip_dynamics::GearedPlanarModel::new(
        &d.link_lengths,
        &d.masses,
        &d.com_distances,
        &d.inertias,
        &d.rotor_inertias,
        &d.gear_ratios,
    )
    .expect("bundled data are valid")
}
