//! Actions in: NumPy float arrays (float32 or float64) or sequences of numbers, checked
//! for shape with errors that name the argument, its shape and its dtype.

use numpy::{PyReadonlyArray2, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors;

/// The values of `obj` in row-major order with its shape: a float array, or a (nested)
/// sequence of numbers.
fn floats(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, Vec<usize>)> {
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, f64>>() {
        let shape = a.shape().to_vec();
        return Ok((a.as_array().iter().copied().collect(), shape));
    }
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, f32>>() {
        let shape = a.shape().to_vec();
        return Ok((a.as_array().iter().map(|&v| f64::from(v)).collect(), shape));
    }
    if let (Ok(dtype), Ok(shape)) = (obj.getattr("dtype"), obj.getattr("shape")) {
        return Err(errors::action(format!(
            "{name}: expected an array of floats (float32 or float64), found dtype {} of \
             shape {}",
            dtype.str()?,
            shape.str()?
        )));
    }
    if let Ok(v) = obj.extract::<Vec<f64>>() {
        let n = v.len();
        return Ok((v, vec![n]));
    }
    if let Ok(rows) = obj.extract::<Vec<Vec<f64>>>() {
        let width = rows.first().map_or(0, Vec::len);
        if rows.iter().any(|r| r.len() != width) {
            return Err(errors::action(format!("{name}: rows of different lengths")));
        }
        let n = rows.len();
        return Ok((rows.concat(), vec![n, width]));
    }
    Err(errors::action(format!(
        "{name}: expected a float array or a sequence of numbers, found {}",
        obj.get_type().name()?
    )))
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// One action of shape `(2,)`.
pub fn action(obj: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    let (v, shape) = floats("action", obj)?;
    if shape != [2] {
        return Err(errors::action(format!(
            "action: expected shape (2,), found {}",
            shape_text(&shape)
        )));
    }
    Ok([v[0], v[1]])
}

/// `n` actions of shape `(n, 2)`, row-major, into `buf` (reused between steps): a
/// contiguous float array is read as one slice.
pub fn actions_into(obj: &Bound<'_, PyAny>, n: usize, buf: &mut Vec<f64>) -> PyResult<()> {
    buf.clear();
    if let Ok(a) = obj.extract::<PyReadonlyArray2<'_, f32>>() {
        if a.shape() == [n, 2] {
            if let Ok(s) = a.as_slice() {
                buf.extend(s.iter().map(|&v| f64::from(v)));
                return Ok(());
            }
        }
    } else if let Ok(a) = obj.extract::<PyReadonlyArray2<'_, f64>>() {
        if a.shape() == [n, 2] {
            if let Ok(s) = a.as_slice() {
                buf.extend_from_slice(s);
                return Ok(());
            }
        }
    }
    *buf = actions(obj, n)?;
    Ok(())
}

/// `n` actions of shape `(n, 2)`, row-major.
pub fn actions(obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<f64>> {
    let (v, shape) = floats("actions", obj)?;
    if shape != [n, 2] {
        return Err(errors::action(format!(
            "actions: expected shape ({n}, 2), found {}",
            shape_text(&shape)
        )));
    }
    Ok(v)
}

/// Observations of shape `(dim,)` or `(n, dim)` as `f32` rows, with `n` (1 for a single one).
pub fn observations(obj: &Bound<'_, PyAny>, dim: usize) -> PyResult<(Vec<f32>, usize, bool)> {
    let (v, shape) = floats("obs", obj)?;
    let (n, single) = match shape.as_slice() {
        [d] if *d == dim => (1, true),
        [n, d] if *d == dim => (*n, false),
        _ => {
            return Err(errors::action(format!(
                "obs: expected shape ({dim},) or (n, {dim}), found {}",
                shape_text(&shape)
            )))
        }
    };
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(errors::action(format!(
            "obs: row {}, column {} is {} (observations must be finite)",
            k / dim,
            k % dim,
            v[k]
        )));
    }
    Ok((v.iter().map(|&x| x as f32).collect(), n, single))
}
