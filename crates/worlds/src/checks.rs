//! Range checks shared by the validation of the common fields and of each family's
//! parameters; each error names the field by its full key.

use rlpath_core::FieldError;

/// `v` is finite and in `[lo, hi]`.
pub(crate) fn within(field: &'static str, v: f64, lo: f64, hi: f64) -> Result<(), FieldError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a number in [{lo}, {hi}], found {v}"),
        ))
    }
}

/// `v` is finite, above `lo` (strictly) and at most `hi`.
pub(crate) fn above(field: &'static str, v: f64, lo: f64, hi: f64) -> Result<(), FieldError> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a number above {lo} and at most {hi}, found {v}"),
        ))
    }
}

/// An inclusive count range `[min, max]` with `lo <= min <= max <= hi`.
pub(crate) fn count_range(
    field: &'static str,
    r: [u32; 2],
    lo: u32,
    hi: u32,
) -> Result<(), FieldError> {
    if r[0] > r[1] {
        return Err(FieldError::new(
            field,
            format!(
                "must be a range [min, max] with min <= max, found [{}, {}]",
                r[0], r[1]
            ),
        ));
    }
    if r[0] < lo || r[1] > hi {
        return Err(FieldError::new(
            field,
            format!("must lie within [{lo}, {hi}], found [{}, {}]", r[0], r[1]),
        ));
    }
    Ok(())
}

/// A range of lengths `[min, max]`, finite, `lo < min <= max <= hi`.
pub(crate) fn length_range(
    field: &'static str,
    r: [f64; 2],
    lo: f64,
    hi: f64,
) -> Result<(), FieldError> {
    if !(r[0].is_finite() && r[1].is_finite()) || r[0] > r[1] {
        return Err(FieldError::new(
            field,
            format!("must be a range [min, max] of numbers with min <= max, found {r:?}"),
        ));
    }
    if r[0] <= lo || r[1] > hi {
        return Err(FieldError::new(
            field,
            format!("must lie above {lo} and at most {hi}, found {r:?}"),
        ));
    }
    Ok(())
}

/// A door range whose narrowest door is wider than the robot (`2 * robot_radius`).
pub(crate) fn door_range(
    field: &'static str,
    r: [f64; 2],
    robot_radius: f64,
    hi: f64,
) -> Result<(), FieldError> {
    length_range(field, r, 0.0, hi)?;
    if r[0] <= 2.0 * robot_radius {
        return Err(FieldError::new(
            field,
            format!(
                "must be wider than the robot (2 x robot_radius = {}): a door of free width \
                 {} does not let it through",
                2.0 * robot_radius,
                r[0]
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_refuse_reversed_and_out_of_bounds() {
        assert!(count_range("maps.obstacles", [3, 8], 0, 10).is_ok());
        let e = count_range("maps.obstacles", [8, 3], 0, 10).unwrap_err();
        assert_eq!(e.field, "maps.obstacles");
        assert!(e.reason.contains("min <= max"), "{e}");
        assert!(count_range("maps.obstacles", [3, 80], 0, 10).is_err());
        assert!(length_range("maps.size", [0.0, 1.0], 0.0, 5.0).is_err());
        assert!(length_range("maps.size", [f64::NAN, 1.0], 0.0, 5.0).is_err());
        assert!(within("maps.loops", 1.5, 0.0, 1.0).is_err());
        assert!(above("maps.corridor_width", 0.5, 0.5, 9.0).is_err());
        let e = door_range("maps.door_width", [0.4, 1.0], 0.25, 10.0).unwrap_err();
        assert!(e.reason.contains("wider than the robot"), "{e}");
    }
}
