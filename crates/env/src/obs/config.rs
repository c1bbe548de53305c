//! [`ObservationConfig`]: which observation the agent gets, and the sizes of its parts.

use serde::{Deserialize, Serialize};

use rlpath_core::FieldError;

/// Which observation the agent gets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObservationConfig {
    /// `(x, y)` scaled; with the goal, the agent's input is `(x, y, gx, gy)`.
    #[default]
    Position,
    /// `(x, y)` scaled, then `rays` range readings evenly spaced over the full circle
    /// (the first along +x), each the free distance to the nearest grown obstacle or
    /// border, capped at `max_range` and scaled to [-1, 1]; then, with `frequencies`
    /// above 0, the Fourier features of [`ObservationConfig::Fourier`].
    RangeSensors {
        rays: u32,
        max_range: f64,
        /// Fourier octaves of the position and goal after the readings (0: none).
        #[serde(default)]
        frequencies: u32,
        /// Whether the actor sees the Fourier features too (it always sees the readings).
        #[serde(default)]
        actor_features: bool,
    },
    /// `(x, y)` scaled, then Fourier features of the scaled position:
    /// `sin(pi 2^k x), cos(pi 2^k x), sin(pi 2^k y), cos(pi 2^k y)` for `k < frequencies`
    /// (Tancik et al. 2020: a low-dimensional input so encoded lets a small network learn
    /// the sharp edges obstacles put in the value function).
    Fourier {
        frequencies: u32,
        /// Whether the actor (policy network) sees the features too; by default only the
        /// critics do, and the actor gets the bare position, readings and goal, which
        /// keeps the policy smooth.
        #[serde(default)]
        actor_features: bool,
    },
    /// What transfers between maps: nothing absolute. The goal-free observation is
    /// `rays` range readings as in [`ObservationConfig::RangeSensors`] (capped at
    /// `max_range`, scaled to [-1, 1]), then, with `last_action`, the previous action in
    /// [-1, 1] (zeros at the start); the goal is seen relative to the robot: its distance
    /// capped at `goal_range` and scaled to [-1, 1], then the unit vector towards it
    /// (zeros on the goal). No input depends on the world's size or on absolute
    /// coordinates, so a policy trained on some maps can be run on any other. With
    /// `changes`, the observation ends with each reading's change since the last step
    /// (zeros at the start), so that motion (the movers') is observable. With `visits`,
    /// [`Visits`] sectors round the robot come between the last action and the changes:
    /// a memory of where the robot has been in this episode.
    Ego {
        #[serde(default = "default_ego_rays")]
        rays: u32,
        #[serde(default = "default_ego_range")]
        max_range: f64,
        #[serde(default = "default_goal_range")]
        goal_range: f64,
        #[serde(default)]
        last_action: bool,
        /// Absent from configurations without it, so their hashes stay as they were.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        changes: bool,
        /// Absent from configurations without it, so their hashes stay as they were.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        visits: Option<Visits>,
    },
}

/// The `ego` observation's memory of the episode's earlier positions
/// (`observation.visits = { sectors = 8, range = 3.0 }`; `range` is 3 by default):
/// `sectors` sectors round the robot, sector `k` centred on the direction
/// `k * 360 / sectors` degrees (the first along +x, counter-clockwise, as the readings),
/// each holding how many of the positions the robot held at earlier steps of the episode
/// lie within `range` of it in that sector, capped at [`Visits::CAP`] and scaled to
/// [-1, 1] (-1: none). A memoryless policy that has circled in front of an obstacle sees
/// the same readings as when it arrived and may circle for ever; with visits, what it sees
/// changes as it comes back, and the places it has been look different from those it has
/// not.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Visits {
    pub sectors: u32,
    #[serde(default = "default_visit_range")]
    pub range: f64,
    /// With a far range: a second ring of `sectors` sectors after the first, counting the
    /// earlier positions farther than `range` and within `far_range`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub far_range: Option<f64>,
}

impl Visits {
    /// The count at which a sector is full (reads 1).
    pub const CAP: u32 = 8;

    /// The number of sector values: `sectors`, twice that with a far ring.
    pub fn dim(&self) -> usize {
        self.sectors as usize * if self.far_range.is_some() { 2 } else { 1 }
    }
}

fn default_visit_range() -> f64 {
    3.0
}

/// Rays of the `ego` observation by default.
pub const DEFAULT_EGO_RAYS: u32 = 32;
/// Range of the `ego` observation's readings by default, in world units.
pub const DEFAULT_EGO_RANGE: f64 = 5.0;
/// Distance at which the `ego` observation caps the goal's distance by default.
pub const DEFAULT_GOAL_RANGE: f64 = 10.0;

fn default_ego_rays() -> u32 {
    DEFAULT_EGO_RAYS
}
fn default_ego_range() -> f64 {
    DEFAULT_EGO_RANGE
}
fn default_goal_range() -> f64 {
    DEFAULT_GOAL_RANGE
}

fn positive(field: &'static str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a positive finite number, found {v}"),
        ))
    }
}

impl ObservationConfig {
    /// Checks the fields.
    pub fn validate(&self) -> Result<(), FieldError> {
        let rays = match self {
            ObservationConfig::RangeSensors {
                rays, max_range, ..
            } => {
                positive("observation.max_range", *max_range)?;
                Some(*rays)
            }
            ObservationConfig::Ego {
                rays,
                max_range,
                goal_range,
                ..
            } => {
                positive("observation.max_range", *max_range)?;
                positive("observation.goal_range", *goal_range)?;
                if let ObservationConfig::Ego {
                    visits: Some(v), ..
                } = self
                {
                    positive("observation.visits.range", v.range)?;
                    if let Some(far) = v.far_range {
                        if !(far.is_finite() && far > v.range) {
                            return Err(FieldError::new(
                                "observation.visits.far_range",
                                format!(
                                    "must be a finite number above range ({}), found {far}",
                                    v.range
                                ),
                            ));
                        }
                    }
                    if v.sectors == 0 || v.sectors > 360 {
                        return Err(FieldError::new(
                            "observation.visits.sectors",
                            format!("must be between 1 and 360, found {}", v.sectors),
                        ));
                    }
                }
                Some(*rays)
            }
            _ => None,
        };
        if let Some(rays) = rays {
            if rays == 0 || rays > 360 {
                return Err(FieldError::new(
                    "observation.rays",
                    format!("must be between 1 and 360, found {rays}"),
                ));
            }
        }
        // Fourier features are the point of the `fourier` kind; range sensors may go without.
        let min = match self {
            ObservationConfig::Position | ObservationConfig::Ego { .. } => return Ok(()),
            ObservationConfig::RangeSensors { .. } => 0,
            ObservationConfig::Fourier { .. } => 1,
        };
        let f = self.frequencies();
        if !(min..=16).contains(&f) {
            return Err(FieldError::new(
                "observation.frequencies",
                format!("must be between {min} and 16, found {f}"),
            ));
        }
        Ok(())
    }

    /// Length of the goal-free observation.
    pub fn dim(&self) -> usize {
        match self {
            ObservationConfig::Ego {
                rays,
                last_action,
                changes,
                visits,
                ..
            } => {
                let rays = *rays as usize;
                rays + if *last_action { 2 } else { 0 }
                    + visits.map_or(0, |v| v.dim())
                    + if *changes { rays } else { 0 }
            }
            _ => 2 + self.rays() + 4 * self.frequencies(),
        }
    }

    /// Whether the observation ends with each reading's change since the last step (the
    /// `ego` kind's `changes`).
    pub fn changes(&self) -> bool {
        matches!(self, ObservationConfig::Ego { changes: true, .. })
    }

    /// Whether inputs of this observation can be turned by the square's symmetries (what
    /// `replay.symmetry = "dihedral"` needs): the `ego` kind, with ray and visit sector
    /// counts that are multiples of 4 (a quarter turn then takes every ray and sector onto
    /// another). The error says what is missing.
    pub fn check_dihedral(&self) -> Result<(), String> {
        match self {
            ObservationConfig::Ego {
                visits: Some(v), ..
            } if v.sectors % 4 != 0 => Err(format!(
                "needs a sector count that is a multiple of 4 (observation.visits.sectors = {})",
                v.sectors
            )),
            ObservationConfig::Ego { rays, .. } if rays % 4 == 0 => Ok(()),
            ObservationConfig::Ego { rays, .. } => Err(format!(
                "needs a ray count that is a multiple of 4 (observation.rays = {rays})"
            )),
            _ => Err("needs the `ego` observation (the other kinds see absolute positions)".into()),
        }
    }

    /// The `ego` kind's memory of earlier positions, if it has one.
    pub fn visits(&self) -> Option<Visits> {
        match self {
            ObservationConfig::Ego { visits, .. } => *visits,
            _ => None,
        }
    }

    /// Whether the observation holds the previous action (the `ego` kind's option).
    pub fn last_action(&self) -> bool {
        matches!(
            self,
            ObservationConfig::Ego {
                last_action: true,
                ..
            }
        )
    }

    /// Whether nothing in the input depends on the world's size or absolute position
    /// (the `ego` kind), so the policy can be run on maps it was not trained on.
    pub fn is_transferable(&self) -> bool {
        matches!(self, ObservationConfig::Ego { .. })
    }

    /// Fourier octaves of the position and of the goal (0 without features).
    pub fn frequencies(&self) -> usize {
        match self {
            ObservationConfig::Position | ObservationConfig::Ego { .. } => 0,
            ObservationConfig::RangeSensors { frequencies, .. }
            | ObservationConfig::Fourier { frequencies, .. } => *frequencies as usize,
        }
    }

    /// Range readings in the observation (0 without sensors).
    pub fn rays(&self) -> usize {
        match self {
            ObservationConfig::RangeSensors { rays, .. } | ObservationConfig::Ego { rays, .. } => {
                *rays as usize
            }
            _ => 0,
        }
    }

    /// The range readings' cap (`None` without sensors).
    pub fn max_range(&self) -> Option<f64> {
        match self {
            ObservationConfig::RangeSensors { max_range, .. }
            | ObservationConfig::Ego { max_range, .. } => Some(*max_range),
            _ => None,
        }
    }

    /// Length of the goal as the agent sees it (`(gx, gy)`, plus its Fourier features).
    pub fn goal_dim(&self) -> usize {
        match self {
            ObservationConfig::Ego { .. } => 3,
            _ => 2 + 4 * self.frequencies(),
        }
    }

    /// The input columns an actor sees, when not all of them: Fourier features are the
    /// critics' privilege unless `actor_features`, so the actor gets the bare position,
    /// the range readings if any, and the bare goal.
    pub fn actor_columns(&self) -> Option<Vec<usize>> {
        let actor_features = match self {
            ObservationConfig::Position | ObservationConfig::Ego { .. } => return None,
            ObservationConfig::RangeSensors { actor_features, .. }
            | ObservationConfig::Fourier { actor_features, .. } => *actor_features,
        };
        if actor_features || self.frequencies() == 0 {
            return None;
        }
        let od = self.dim();
        let mut cols: Vec<usize> = (0..2 + self.rays()).collect();
        cols.extend([od, od + 1]);
        Some(cols)
    }

    /// Length of the agent's whole input: observation, then goal.
    pub fn input_dim(&self) -> usize {
        self.dim() + self.goal_dim()
    }
}
