//! Observations: the agent's input.
//!
//! The input is split as a goal-conditioned environment needs it: a goal-free
//! *observation* of the robot's state, then the *desired goal* as the agent sees it. With
//! the default [`ObservationConfig::Position`] the input is exactly PATHWORLD.md's
//! `(x, y, gx, gy)` scaled to [-1, 1] by the world's size.
//! [`ObservationConfig::RangeSensors`] appends range readings between the position and the
//! goal; [`ObservationConfig::Ego`] has no absolute input at all (readings, and the goal
//! relative to the robot), which is what transfers to maps never seen.

mod builder;
mod config;
mod symmetry;
#[cfg(test)]
mod tests;

pub use builder::ObservationBuilder;
pub use config::{
    ObservationConfig, Visits, DEFAULT_EGO_RANGE, DEFAULT_EGO_RAYS, DEFAULT_GOAL_RANGE,
};
pub use symmetry::Dihedral;

/// Scales a coordinate in `[0, size]` to `[-1, 1]`.
#[inline]
pub fn scale(v: f64, size: f64) -> f32 {
    (2.0 * v / size - 1.0) as f32
}

/// The inverse of [`scale`].
#[inline]
pub fn unscale(s: f32, size: f64) -> f64 {
    (f64::from(s) + 1.0) * 0.5 * size
}
