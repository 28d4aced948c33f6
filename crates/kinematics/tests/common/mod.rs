//! Shared helpers for the kinematics tests.
#![allow(dead_code, unused_imports)]

pub mod strategies;

pub use manip_testdata::{check_field, flat, load_cases};

/// A 2D vector from a JSON pair.
pub fn vec2(v: &serde_json::Value) -> manip_kinematics::Vec2 {
    let f = flat(v);
    manip_kinematics::Vec2::new(f[0], f[1])
}
