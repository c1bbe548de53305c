//! [`FamilySpec::validate`]: the common fields, then that only the family's own
//! parameters are given, then the family's checks (each family module has its own).
//! Cheap impossibilities (a door narrower than the robot, rooms that do not fit, a
//! `min_distance` beyond the world's diagonal) are found here, before any map is drawn.

use rlpath_core::FieldError;

use crate::checks::{above, within};
use crate::families;
use crate::spec::FamilySpec;

/// The smallest and largest world side.
pub const MIN_SIDE: f64 = 2.0;
pub const MAX_SIDE: f64 = 1000.0;

/// A family parameter's full key.
fn key(name: &str) -> &'static str {
    match name {
        "obstacles" => "maps.obstacles",
        "density" => "maps.density",
        "size" => "maps.size",
        "rows" => "maps.rows",
        "columns" => "maps.columns",
        "door_width" => "maps.door_width",
        "wall_thickness" => "maps.wall_thickness",
        "wall_jitter" => "maps.wall_jitter",
        "extra_doors" => "maps.extra_doors",
        "corridor_width" => "maps.corridor_width",
        "algorithm" => "maps.algorithm",
        "loops" => "maps.loops",
        "walls" => "maps.walls",
        "doors" => "maps.doors",
        "door_offset" => "maps.door_offset",
        "orientation" => "maps.orientation",
        "circle_radius" => "maps.circle_radius",
        _ => "maps",
    }
}

impl FamilySpec {
    /// Checks every field; the error names the first bad one by its full key
    /// (`maps.door_width`).
    pub fn validate(&self) -> Result<(), FieldError> {
        within("maps.width", self.width, MIN_SIDE, MAX_SIDE)?;
        within("maps.height", self.height, MIN_SIDE, MAX_SIDE)?;
        let side = self.width.min(self.height);
        let r = self.robot_radius;
        if !(r.is_finite() && r >= 0.0 && r < side / 4.0) {
            return Err(FieldError::new(
                "maps.robot_radius",
                format!(
                    "must be a number in [0, {}) (a quarter of the world's smaller side), \
                     found {r}",
                    side / 4.0
                ),
            ));
        }
        above("maps.goal_tolerance", self.goal_tolerance, 0.0, side / 2.0)?;
        let diagonal = (self.width - 2.0 * r).hypot(self.height - 2.0 * r);
        let d = self.min_distance;
        if !(d.is_finite() && d >= 0.0 && d < diagonal) {
            return Err(FieldError::new(
                "maps.min_distance",
                format!(
                    "must be a number in [0, {diagonal:.3}) (the diagonal of the {} x {} world \
                     shrunk by the robot's clearance), found {d}",
                    self.width, self.height
                ),
            ));
        }
        if let Some(m) = &self.movers {
            m.validate(side)?;
        }
        let own = self.family.parameters();
        if let Some(p) = self
            .given_parameters()
            .into_iter()
            .find(|p| !own.contains(p))
        {
            return Err(FieldError::new(
                key(p),
                format!(
                    "is not a parameter of family `{}` (its parameters: {})",
                    self.family,
                    own.join(", ")
                ),
            ));
        }
        families::validate(self)
    }
}

#[cfg(test)]
mod tests {
    use crate::spec::{Family, FamilySpec};

    #[test]
    fn defaults_are_valid() {
        for f in Family::ALL {
            FamilySpec::new(f).validate().unwrap();
            for (w, h) in [(10.0, 10.0), (40.0, 25.0), (60.0, 10.0)] {
                let s = FamilySpec {
                    width: w,
                    height: h,
                    ..FamilySpec::new(f)
                };
                s.validate()
                    .unwrap_or_else(|e| panic!("{f} {w} x {h}: {e}"));
            }
        }
    }

    #[test]
    fn common_fields_and_foreign_parameters_are_named() {
        let base = FamilySpec::new(Family::Maze);
        let cases = [
            (
                FamilySpec {
                    width: 0.5,
                    ..base.clone()
                },
                "maps.width",
            ),
            (
                FamilySpec {
                    height: f64::NAN,
                    ..base.clone()
                },
                "maps.height",
            ),
            (
                FamilySpec {
                    robot_radius: -1.0,
                    ..base.clone()
                },
                "maps.robot_radius",
            ),
            (
                FamilySpec {
                    goal_tolerance: 0.0,
                    ..base.clone()
                },
                "maps.goal_tolerance",
            ),
            (
                FamilySpec {
                    min_distance: 28.0,
                    ..base.clone()
                },
                "maps.min_distance",
            ),
            (
                FamilySpec {
                    door_width: Some([1.0, 2.0]),
                    ..base.clone()
                },
                "maps.door_width",
            ),
        ];
        for (spec, field) in cases {
            let e = spec.validate().unwrap_err();
            assert_eq!(e.field, field, "{e}");
        }
        let e = FamilySpec {
            min_distance: 28.0,
            ..base.clone()
        }
        .validate()
        .unwrap_err();
        assert!(e.reason.contains("diagonal"), "{e}");
        let e = FamilySpec {
            size: Some([1.0, 2.0]),
            ..base
        }
        .validate()
        .unwrap_err();
        assert!(e.reason.contains("not a parameter of family `maze`"), "{e}");
    }
}
