//! The passes of one dense layer: the product with its weight (forward, backward to the
//! input, backward to the weight) on the narrow-shape kernels or `gemm`, and the bias and
//! activation with their backward, in one pass each.

use super::kernels::{self, multiversion, Dims, View, ViewMut, Write};
use super::scalar::Scalar;
use super::spec::{Activation, Layer};

/// A layer side (input width, output width or batch) at most this wide goes to the
/// hand-written kernels instead of `gemm` (measured: see `benches/nn_update.rs`).
pub(super) const NARROW: usize = 8;

/// `wt[c, r] = w[r, c]` for a row-major `rows x cols` matrix `w`.
fn transpose<T: Scalar>(w: &[T], rows: usize, cols: usize, wt: &mut [T]) {
    for (r, row) in w.chunks_exact(cols).take(rows).enumerate() {
        for (c, &x) in row.iter().enumerate() {
            wt[c * rows + r] = x;
        }
    }
}

/// `z = x W^T` for `x` `[batch, in]`, `W` `[out, in]`; with the bias `b` and the
/// activation `act` too where the product's kernel can apply them as it stores `z` (the
/// hand-written kernels, for the identity and ReLU: the same bits as
/// [`bias_activation`] after the product). Returns whether it did; if not, the caller
/// runs [`bias_activation`].
#[allow(clippy::too_many_arguments)]
pub(super) fn linear_forward<T: Scalar>(
    batch: usize,
    l: Layer,
    x: &[T],
    w: &[T],
    b: &[T],
    act: Activation,
    wt: &mut [T],
    z: &mut [T],
) -> bool {
    let d = Dims {
        m: batch,
        n: l.out,
        k: l.inp,
    };
    let x = View::rows(x, l.inp);
    let z = ViewMut::rows(z, l.out);
    let (write, fused) = match act {
        Activation::Identity => (Write::Bias(b), true),
        Activation::Relu => (Write::BiasRelu(b), true),
        Activation::Tanh => (Write::Store, false),
    };
    let isa = kernels::Isa::detect();
    if l.inp <= NARROW {
        let wt = &mut wt[..l.inp * l.out];
        transpose(w, l.out, l.inp, wt);
        kernels::bcast_with(isa, d, x, View::rows(wt, l.out), z, write);
        fused
    } else if l.out <= NARROW || batch <= NARROW {
        kernels::dot_with(isa, d, x, View::rows(w, l.inp), z, write);
        fused
    } else {
        kernels::gemm_general(d, x, View::cols(w, l.inp), z, false);
        false
    }
}

/// `dx = dz W` for `dz` `[batch, out]`, `W` `[out, in]`; overwrites `dx` `[batch, in]`.
pub(super) fn linear_backward_input<T: Scalar>(
    batch: usize,
    l: Layer,
    dz: &[T],
    w: &[T],
    wt: &mut [T],
    dx: &mut [T],
) {
    let d = Dims {
        m: batch,
        n: l.inp,
        k: l.out,
    };
    let dz = View::rows(dz, l.out);
    let dx = ViewMut::rows(dx, l.inp);
    if l.out <= NARROW || batch <= NARROW {
        kernels::bcast(d, dz, View::rows(w, l.inp), dx, false);
    } else if l.inp <= NARROW {
        let wt = &mut wt[..l.inp * l.out];
        transpose(w, l.out, l.inp, wt);
        kernels::dot(d, dz, View::rows(wt, l.out), dx, false);
    } else {
        kernels::gemm_general(d, dz, View::rows(w, l.inp), dx, false);
    }
}

/// `dW += dz^T x` for `dz` `[batch, out]`, `x` `[batch, in]`, `dW` `[out, in]`.
pub(super) fn linear_backward_weight<T: Scalar>(
    batch: usize,
    l: Layer,
    dz: &[T],
    x: &[T],
    dw: &mut [T],
) {
    if l.out <= NARROW || batch <= NARROW {
        let d = Dims {
            m: l.out,
            n: l.inp,
            k: batch,
        };
        kernels::bcast(
            d,
            View::cols(dz, l.out),
            View::rows(x, l.inp),
            ViewMut::rows(dw, l.inp),
            true,
        );
    } else if l.inp <= NARROW {
        // dW^T = x^T dz, written through a transposed view of dW.
        let d = Dims {
            m: l.inp,
            n: l.out,
            k: batch,
        };
        kernels::bcast(
            d,
            View::cols(x, l.inp),
            View::rows(dz, l.out),
            ViewMut::cols(dw, l.inp),
            true,
        );
    } else {
        let d = Dims {
            m: l.out,
            n: l.inp,
            k: batch,
        };
        kernels::gemm_general(
            d,
            View::cols(dz, l.out),
            View::rows(x, l.inp),
            ViewMut::rows(dw, l.inp),
            true,
        );
    }
}

multiversion! {
    /// `z[r, :] = act(z[r, :] + bias)` for every row `r`.
    pub(super) fn bias_activation<T: Scalar>(z: &mut [T], bias: &[T], act: Activation) {
        let rows = z.chunks_exact_mut(bias.len());
        match act {
            Activation::Identity => {
                for row in rows {
                    for (v, &b) in row.iter_mut().zip(bias) {
                        *v += b;
                    }
                }
            }
            Activation::Relu => {
                for row in rows {
                    for (v, &b) in row.iter_mut().zip(bias) {
                        let s = *v + b;
                        *v = if s < T::ZERO { T::ZERO } else { s };
                    }
                }
            }
            Activation::Tanh => {
                for row in rows {
                    for (v, &b) in row.iter_mut().zip(bias) {
                        *v = (*v + b).tanh();
                    }
                }
            }
        }
    }
}

/// `g = g * act'(.)` given the activation output `a` (ReLU: `a > 0`, tanh: `1 - a^2`),
/// then `db += column sums of g`, in one pass (rows of `db.len()`).
///
/// ReLU in `f32` on an AVX2 processor goes to [`relu_backward_avx2`]: compiled from the
/// generic loop, `g = if a > 0 { g } else { 0 }` becomes a masked store of the zeros
/// (`vmaskmovps`), which AMD's processors run in microcode; this pass was 6.5 % of a
/// paper-protocol run's samples there. The same values, bit for bit (tested).
pub(super) fn activation_backward<T: Scalar>(
    g: &mut [T],
    a: &[T],
    act: Activation,
    db: Option<&mut [T]>,
) {
    #[cfg(target_arch = "x86_64")]
    if act == Activation::Relu
        && std::any::TypeId::of::<T>() == std::any::TypeId::of::<f32>()
        && matches!(kernels::Isa::detect(), kernels::Isa::Avx2)
    {
        assert_eq!(
            g.len(),
            a.len(),
            "activation_backward: g and a differ in length"
        );
        // SAFETY: T is f32 (its TypeId), so the casts only rename the element type; the
        // CPU has AVX2 (detected).
        unsafe {
            let g = std::slice::from_raw_parts_mut(g.as_mut_ptr().cast::<f32>(), g.len());
            let a = std::slice::from_raw_parts(a.as_ptr().cast::<f32>(), a.len());
            let db =
                db.map(|d| std::slice::from_raw_parts_mut(d.as_mut_ptr().cast::<f32>(), d.len()));
            relu_backward_avx2(g, a, db);
        }
        return;
    }
    activation_backward_any(g, a, act, db);
}

/// ReLU's backward in `f32` with AVX2: `g = g AND (a > 0)`, a plain store, then `db += g`
/// row by row (the generic loop's order).
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn relu_backward_avx2(g: &mut [f32], a: &[f32], db: Option<&mut [f32]>) {
    match db {
        Some(db) => {
            let width = db.len();
            for (grow, arow) in g.chunks_exact_mut(width).zip(a.chunks_exact(width)) {
                // SAFETY: the caller's contract (AVX2).
                unsafe { relu_row_avx2(grow, arow, Some(&mut *db)) };
            }
        }
        // SAFETY: as above.
        None => unsafe { relu_row_avx2(g, a, None) },
    }
}

/// [`relu_backward_avx2`] over one row: `g` and `a` (and `db`, if given) of one length.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn relu_row_avx2(g: &mut [f32], a: &[f32], mut db: Option<&mut [f32]>) {
    use std::arch::x86_64::*;
    let n = g.len().min(a.len());
    let n = db.as_deref().map_or(n, |d| n.min(d.len()));
    let zero = _mm256_setzero_ps();
    let mut j = 0;
    while j + 8 <= n {
        // SAFETY: j + 8 <= n, the shortest slice's length: in bounds.
        unsafe {
            let gv = _mm256_loadu_ps(g.as_ptr().add(j));
            let av = _mm256_loadu_ps(a.as_ptr().add(j));
            let v = _mm256_and_ps(gv, _mm256_cmp_ps::<_CMP_GT_OQ>(av, zero));
            _mm256_storeu_ps(g.as_mut_ptr().add(j), v);
            if let Some(d) = db.as_deref_mut() {
                let dv = _mm256_loadu_ps(d.as_ptr().add(j));
                _mm256_storeu_ps(d.as_mut_ptr().add(j), _mm256_add_ps(dv, v));
            }
        }
        j += 8;
    }
    for k in j..n {
        let v = if a[k] > 0.0 { g[k] } else { 0.0 };
        g[k] = v;
        if let Some(d) = db.as_deref_mut() {
            d[k] += v;
        }
    }
}

multiversion! {
    /// [`activation_backward`] for any scalar, activation and instruction set.
    pub(super) fn activation_backward_any<T: Scalar>(g: &mut [T], a: &[T], act: Activation, db: Option<&mut [T]>) {
        #[inline(always)]
        fn derivative<T: Scalar>(act: Activation, g: T, a: T) -> T {
            match act {
                Activation::Identity => g,
                // Select, then store unconditionally: a masked store would stall the loads
                // that follow it.
                Activation::Relu => if a > T::ZERO { g } else { T::ZERO },
                Activation::Tanh => g * (T::ONE - a * a),
            }
        }
        macro_rules! pass {
            ($act:expr) => {
                match db {
                    Some(db) => {
                        let width = db.len();
                        for (grow, arow) in g.chunks_exact_mut(width).zip(a.chunks_exact(width)) {
                            for ((gv, &av), d) in grow.iter_mut().zip(arow).zip(db.iter_mut()) {
                                let v = derivative($act, *gv, av);
                                *gv = v;
                                *d += v;
                            }
                        }
                    }
                    None => {
                        for (gv, &av) in g.iter_mut().zip(a) {
                            *gv = derivative($act, *gv, av);
                        }
                    }
                }
            };
        }
        match act {
            Activation::Identity => pass!(Activation::Identity),
            Activation::Relu => pass!(Activation::Relu),
            Activation::Tanh => pass!(Activation::Tanh),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// ReLU's backward, one value at a time: the definition.
    fn relu_reference(g: &mut [f32], a: &[f32], db: Option<&mut [f32]>) {
        for (v, &x) in g.iter_mut().zip(a) {
            *v = if x > 0.0 { *v } else { 0.0 };
        }
        if let Some(db) = db {
            let width = db.len();
            for row in g.chunks_exact(width) {
                for (d, &v) in db.iter_mut().zip(row) {
                    *d += v;
                }
            }
        }
    }

    #[test]
    fn relu_backward_is_the_definition_bit_for_bit_on_any_processor() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        // Widths with and without a tail past the last 8 lanes; activations that are
        // positive, zero of either sign, negative and NaN.
        for (rows, width) in [(256, 128), (7, 13), (3, 5), (1, 8)] {
            let n = rows * width;
            let g: Vec<f32> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
            let a: Vec<f32> = (0..n)
                .map(|i| match i % 7 {
                    0 => 0.0,
                    1 => -0.0,
                    2 => f32::NAN,
                    3 => -rng.random_range(0.0..1.0f32),
                    _ => rng.random_range(0.0..1.0f32),
                })
                .collect();
            let db0: Vec<f32> = (0..width).map(|_| rng.random_range(-1.0..1.0)).collect();
            let (mut want, mut want_db) = (g.clone(), db0.clone());
            relu_reference(&mut want, &a, Some(&mut want_db));
            let (mut got, mut got_db) = (g.clone(), db0.clone());
            activation_backward(&mut got, &a, Activation::Relu, Some(&mut got_db));
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&want), "{rows} x {width}");
            assert_eq!(
                bits(&got_db),
                bits(&want_db),
                "{rows} x {width}: bias gradient"
            );
            let mut alone = g.clone();
            activation_backward(&mut alone, &a, Activation::Relu, None);
            assert_eq!(bits(&alone), bits(&want), "{rows} x {width}, no bias");
            // The generic pass agrees too.
            let mut any = g.clone();
            activation_backward_any(&mut any, &a, Activation::Relu, None);
            assert_eq!(bits(&any), bits(&want));
        }
    }
}
