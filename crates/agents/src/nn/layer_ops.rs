//! The passes of one dense layer: the product with its weight (forward, backward to the
//! input, backward to the weight) on the narrow-shape kernels or `gemm`, and the bias and
//! activation with their backward, in one pass each.

use super::kernels::{self, multiversion, Dims, View, ViewMut};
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

/// `z = x W^T` for `x` `[batch, in]`, `W` `[out, in]`.
pub(super) fn linear_forward<T: Scalar>(
    batch: usize,
    l: Layer,
    x: &[T],
    w: &[T],
    wt: &mut [T],
    z: &mut [T],
) {
    let d = Dims {
        m: batch,
        n: l.out,
        k: l.inp,
    };
    let x = View::rows(x, l.inp);
    let z = ViewMut::rows(z, l.out);
    if l.inp <= NARROW {
        let wt = &mut wt[..l.inp * l.out];
        transpose(w, l.out, l.inp, wt);
        kernels::bcast(d, x, View::rows(wt, l.out), z, false);
    } else if l.out <= NARROW || batch <= NARROW {
        kernels::dot(d, x, View::rows(w, l.inp), z, false);
    } else {
        kernels::gemm_general(d, x, View::cols(w, l.inp), z, false);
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

multiversion! {
    /// `g = g * act'(.)` given the activation output `a` (ReLU: `a > 0`, tanh: `1 - a^2`),
    /// then `db += column sums of g`, in one pass (rows of `db.len()`).
    pub(super) fn activation_backward<T: Scalar>(g: &mut [T], a: &[T], act: Activation, db: Option<&mut [T]>) {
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
