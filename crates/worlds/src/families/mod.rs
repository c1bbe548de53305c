//! The families' generators, one module each: a layout of obstacles (and, for `doors`,
//! its start and goal) drawn from one random stream, and each family's parameter checks.

pub mod blocks;
pub mod crossing;
pub mod doors;
pub mod maze;
pub mod rooms;

use rand::Rng;
use rlpath_core::FieldError;

use crate::layout::{Failure, Layout};
use crate::spec::{Family, FamilySpec};

/// The family's own parameter checks (the common fields are checked before).
pub(crate) fn validate(spec: &FamilySpec) -> Result<(), FieldError> {
    match spec.family {
        Family::Sparse | Family::Clutter => blocks::validate(spec),
        Family::Rooms => rooms::validate(spec),
        Family::Maze => maze::validate(spec),
        Family::Doors => doors::validate(spec),
        Family::Crossing => crossing::validate(spec),
    }
}

/// One layout attempt.
pub(crate) fn layout<R: Rng + ?Sized>(spec: &FamilySpec, rng: &mut R) -> Result<Layout, Failure> {
    match spec.family {
        Family::Sparse | Family::Clutter => blocks::layout(spec, rng),
        Family::Rooms => rooms::layout(spec, rng),
        Family::Maze => maze::layout(spec, rng),
        Family::Doors => doors::layout(spec, rng),
        Family::Crossing => crossing::layout(spec, rng),
    }
}
