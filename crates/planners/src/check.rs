//! Checks of planner configuration fields shared by the sampling and potential-field
//! planners: each failure is an [`InvalidConfig`](crate::ErrorKind::InvalidConfig) error
//! naming the field and the value.

use rand::Rng;
use rlpath_map::{Point, Rect};

use crate::error::Error;

/// `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid_config(
            field,
            format!("expected a finite positive number, found {value}"),
        ))
    }
}

/// `value` is at least 1.
pub(crate) fn nonzero(field: &'static str, value: usize) -> Result<(), Error> {
    if value > 0 {
        Ok(())
    } else {
        Err(Error::invalid_config(field, "expected at least 1, found 0"))
    }
}

/// `value` is a probability: finite and in `[0, 1]`.
pub(crate) fn probability(field: &'static str, value: f64) -> Result<(), Error> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(Error::invalid_config(
            field,
            format!("expected a probability in [0, 1], found {value}"),
        ))
    }
}

/// A point drawn uniformly from `bounds` (closed; a degenerate side gives its one value).
pub(crate) fn sample_in(rng: &mut impl Rng, bounds: &Rect) -> Point {
    let x = bounds.min.x + rng.random::<f64>() * bounds.width();
    let y = bounds.min.y + rng.random::<f64>() * bounds.height();
    Point::new(x.min(bounds.max.x), y.min(bounds.max.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_what_it_should() {
        assert!(positive("f", 1.0).is_ok());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = positive("f", bad).unwrap_err();
            assert!(e.to_string().contains("field `f`"), "{e}");
        }
        assert!(nonzero("n", 1).is_ok());
        assert!(nonzero("n", 0).is_err());
        assert!(probability("p", 0.0).is_ok() && probability("p", 1.0).is_ok());
        assert!(probability("p", 1.5).is_err() && probability("p", f64::NAN).is_err());
    }
}
