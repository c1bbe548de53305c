//! Matrix products for the dense layers.
//!
//! Two small register-tiled kernels written here, plus the `gemm` crate for the shapes they
//! do not suit:
//!
//! * [`bcast`]: `C (+)= A B` with the rows of `B` contiguous. Each step broadcasts one
//!   element of `A` and multiplies it into a row segment of `B`; an `MR x NW` tile of `C` stays
//!   in registers for the whole `k` loop. No packing, so it wins when `k` is small (the input
//!   layer, `k` = observation size) or `m` is small (a weight gradient of a narrow layer).
//! * [`dot`]: `C (+)= A B^T` with the rows of `A` and of `B` contiguous (`k` runs along
//!   memory in both): dot products of rows, for a narrow `n` (a 1-wide critic head, the
//!   actor's `2 |A|` outputs).
//! * [`gemm_general`]: the `gemm` family's kernels (`gemm-f32`, `gemm-f64`; one thread), for
//!   everything of size 128 and up.
//!
//! Both hand-written kernels can finish a dense layer's forward pass as they store `C`
//! ([`Write`]): the bias added and ReLU applied in the registers, instead of a second pass
//! over the output, with the same bits as that pass.
//!
//! Both kernels are generic over [`Scalar`] and compiled three times: for AVX-512, for
//! AVX2 + FMA and portably, chosen at run time ([`Isa::detect`]). The `f64` finite-difference
//! tests therefore run the same source as `f32` training. They never allocate.
//!
//! `gemm` 0.19 allocates a little scratch on each general-path call (a packing buffer and a
//! `Vec<bool>`, about a microsecond per update in all). Calls into it are marked in a
//! thread-local ([`alloc_audit`]) so the allocation test can tell those from ours.
//!
//! This file is the one source file over 600 lines, by design: the kernels and their
//! per-ISA entry points belong together, and splitting them would split one concept
//! (`docs/ARCHITECTURE.md`, "Rules").

use super::scalar::Scalar;

/// Marks calls into the `gemm` crate, so that an allocation-counting test can exclude the
/// scratch allocations `gemm` makes internally. Not part of the stable API.
#[doc(hidden)]
pub mod alloc_audit {
    use std::cell::Cell;

    thread_local! {
        static DEPTH: Cell<u32> = const { Cell::new(0) };
        static CALLS: Cell<u64> = const { Cell::new(0) };
    }

    /// True while this thread is inside a call into the `gemm` crate.
    pub fn inside_gemm_crate() -> bool {
        DEPTH.try_with(|d| d.get() > 0).unwrap_or(false)
    }

    /// How many calls this thread has made into the `gemm` crate.
    pub fn gemm_crate_calls() -> u64 {
        CALLS.try_with(|c| c.get()).unwrap_or(0)
    }

    pub(super) fn enter() {
        let _ = DEPTH.try_with(|d| d.set(d.get() + 1));
        let _ = CALLS.try_with(|c| c.set(c.get() + 1));
    }

    pub(super) fn leave() {
        let _ = DEPTH.try_with(|d| d.set(d.get().saturating_sub(1)));
    }
}

/// Problem size: `C` is `m x n`, the inner dimension is `k`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Dims {
    pub m: usize,
    pub n: usize,
    pub k: usize,
}

/// A read-only strided matrix: element `(i, j)` is `data[i * rs + j * cs]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct View<'a, T> {
    pub data: &'a [T],
    pub rs: usize,
    pub cs: usize,
}

/// A writable strided matrix: element `(i, j)` is `data[i * rs + j * cs]`.
#[derive(Debug)]
pub(crate) struct ViewMut<'a, T> {
    pub data: &'a mut [T],
    pub rs: usize,
    pub cs: usize,
}

impl<'a, T> View<'a, T> {
    /// Row-major `rows x cols` matrix with leading dimension `ld`.
    pub fn rows(data: &'a [T], ld: usize) -> Self {
        Self {
            data,
            rs: ld,
            cs: 1,
        }
    }
    /// The transpose of a row-major matrix with leading dimension `ld`.
    pub fn cols(data: &'a [T], ld: usize) -> Self {
        Self {
            data,
            rs: 1,
            cs: ld,
        }
    }
}

impl<'a, T> ViewMut<'a, T> {
    /// Row-major matrix with leading dimension `ld`.
    pub fn rows(data: &'a mut [T], ld: usize) -> Self {
        Self {
            data,
            rs: ld,
            cs: 1,
        }
    }
    /// The transpose of a row-major matrix with leading dimension `ld`.
    pub fn cols(data: &'a mut [T], ld: usize) -> Self {
        Self {
            data,
            rs: 1,
            cs: ld,
        }
    }
}

/// Panics unless every element of a `rows x cols` matrix with strides `(rs, cs)` lies inside
/// a buffer of `len` elements. This is what makes the pointer arithmetic below sound.
fn check_bounds(what: &str, len: usize, rows: usize, cols: usize, rs: usize, cs: usize) {
    if rows == 0 || cols == 0 {
        return;
    }
    let last = (rows - 1)
        .checked_mul(rs)
        .and_then(|r| (cols - 1).checked_mul(cs).and_then(|c| r.checked_add(c)));
    match last {
        Some(last) if last < len => {}
        _ => panic!(
            "nn kernel: {what} ({rows} x {cols}, strides {rs}, {cs}) does not fit in {len} elements"
        ),
    }
}

/// Instruction set the hand-written kernels were compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Isa {
    /// AVX-512F (with AVX2 and FMA): 16 `f32` lanes.
    Avx512,
    /// AVX2 with FMA: 8 `f32` lanes.
    Avx2,
    /// Whatever the build target guarantees (SSE2 on x86-64), no fused multiply-add.
    Portable,
}

impl Isa {
    /// The best instruction set this CPU supports (cached by `std`).
    #[inline]
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return Isa::Avx2;
            }
        }
        Isa::Portable
    }

    /// Every instruction set this CPU can run (for tests comparing them).
    #[cfg(test)]
    pub fn available() -> Vec<Isa> {
        match Isa::detect() {
            Isa::Avx512 => vec![Isa::Avx512, Isa::Avx2, Isa::Portable],
            Isa::Avx2 => vec![Isa::Avx2, Isa::Portable],
            Isa::Portable => vec![Isa::Portable],
        }
    }
}

// ---------------------------------------------------------------------------------------
// SIMD vocabulary.
// ---------------------------------------------------------------------------------------

/// One SIMD register type and the handful of operations the kernels need. Implemented for
/// AVX-512 and AVX2 registers of `f32` and `f64`, and for a plain scalar (one lane).
///
/// All methods are `unsafe`: the pointer ones read or write `LANES` elements, and the vector
/// ones may be called only inside a function compiled for the instruction set.
trait Simd {
    type T: Scalar;
    type V: Copy;
    const LANES: usize;
    /// Vector registers of the instruction set (what a register tile may hold).
    const REGISTERS: usize;
    /// `a * b + c` on scalars (fused where the instruction set has FMA).
    unsafe fn fma1(a: Self::T, b: Self::T, c: Self::T) -> Self::T;
    unsafe fn zero() -> Self::V;
    unsafe fn splat(x: Self::T) -> Self::V;
    unsafe fn load(p: *const Self::T) -> Self::V;
    unsafe fn store(p: *mut Self::T, v: Self::V);
    /// `a * b + c`.
    unsafe fn fma(a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V;
    /// `if v < 0 { 0 } else { v }` in each lane, the select of `layer_ops::bias_activation`
    /// (so `-0.0` and NaN pass through unchanged).
    unsafe fn relu(v: Self::V) -> Self::V;
    unsafe fn sum(v: Self::V) -> Self::T;
}

/// One lane: plain scalar arithmetic, fused when `F` (only inside FMA-enabled functions).
struct Lane1<T, const F: bool>(std::marker::PhantomData<T>);

impl<T: Scalar, const F: bool> Simd for Lane1<T, F> {
    type T = T;
    type V = T;
    const LANES: usize = 1;
    const REGISTERS: usize = 16;
    #[inline(always)]
    unsafe fn fma1(a: T, b: T, c: T) -> T {
        a.mul_add_fast::<F>(b, c)
    }
    #[inline(always)]
    unsafe fn zero() -> T {
        T::ZERO
    }
    #[inline(always)]
    unsafe fn splat(x: T) -> T {
        x
    }
    #[inline(always)]
    unsafe fn load(p: *const T) -> T {
        // SAFETY: the caller guarantees `p` is valid for one read.
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn store(p: *mut T, v: T) {
        // SAFETY: the caller guarantees `p` is valid for one write.
        unsafe { *p = v }
    }
    #[inline(always)]
    unsafe fn fma(a: T, b: T, c: T) -> T {
        a.mul_add_fast::<F>(b, c)
    }
    #[inline(always)]
    unsafe fn add(a: T, b: T) -> T {
        a + b
    }
    #[inline(always)]
    unsafe fn relu(v: T) -> T {
        if v < T::ZERO {
            T::ZERO
        } else {
            v
        }
    }
    #[inline(always)]
    unsafe fn sum(v: T) -> T {
        v
    }
}

// AVX-512 intrinsics are stable since Rust 1.89. The workspace still declares 1.85, but
// gemm's `x86-v4` feature (AVX-512, twice the speed) needs 1.89 as well, so 1.89 is the
// real minimum of this crate; `rust-version` should be raised to match.
#[cfg(target_arch = "x86_64")]
#[allow(clippy::incompatible_msrv)]
mod x86 {
    use super::Simd;
    use std::arch::x86_64::*;

    /// Sums `N` lanes stored in `buf` pairwise (a fixed order, independent of `k`).
    #[inline(always)]
    pub(super) fn tree_sum<T: super::Scalar, const N: usize>(mut buf: [T; N]) -> T {
        let mut h = N / 2;
        while h > 0 {
            for l in 0..h {
                let x = buf[l + h];
                buf[l] += x;
            }
            h /= 2;
        }
        buf[0]
    }

    /// The four lanes of `s` summed in [`tree_sum`]'s order: `(s0 + s2) + (s1 + s3)`.
    #[inline(always)]
    unsafe fn hsum_sse_f32(s: __m128) -> f32 {
        // SAFETY: SSE is part of x86-64.
        unsafe {
            let s = _mm_add_ps(s, _mm_movehl_ps(s, s));
            let s = _mm_add_ss(s, _mm_shuffle_ps::<0b01>(s, s));
            _mm_cvtss_f32(s)
        }
    }

    /// The eight lanes in [`tree_sum`]'s order with shuffles: lanes `l + (l + 4)` first
    /// (the two halves), then as [`hsum_sse_f32`]. The same bits as storing the register
    /// and summing the buffer (tested), without the round trip through memory, which was
    /// most of a narrow dot product's time at `k = 128`.
    #[inline(always)]
    unsafe fn hsum_avx2_f32(v: __m256) -> f32 {
        // SAFETY: the caller runs inside a function compiled for AVX2.
        unsafe {
            hsum_sse_f32(_mm_add_ps(
                _mm256_castps256_ps128(v),
                _mm256_extractf128_ps::<1>(v),
            ))
        }
    }

    /// The sixteen lanes in [`tree_sum`]'s order: the two 256-bit halves, then as
    /// [`hsum_avx2_f32`].
    #[inline(always)]
    unsafe fn hsum_avx512_f32(v: __m512) -> f32 {
        // SAFETY: the caller runs inside a function compiled for AVX-512F.
        unsafe {
            let hi = _mm256_castpd_ps(_mm512_extractf64x4_pd::<1>(_mm512_castps_pd(v)));
            hsum_avx2_f32(_mm256_add_ps(_mm512_castps512_ps256(v), hi))
        }
    }

    #[inline(always)]
    unsafe fn hsum_avx2_f64(v: __m256d) -> f64 {
        let mut buf = [0.0f64; 4];
        // SAFETY: `buf` holds exactly four lanes; the caller runs inside AVX2 code.
        unsafe { _mm256_storeu_pd(buf.as_mut_ptr(), v) };
        tree_sum(buf)
    }

    #[inline(always)]
    unsafe fn hsum_avx512_f64(v: __m512d) -> f64 {
        let mut buf = [0.0f64; 8];
        // SAFETY: `buf` holds exactly eight lanes; the caller runs inside AVX-512 code.
        unsafe { _mm512_storeu_pd(buf.as_mut_ptr(), v) };
        tree_sum(buf)
    }

    macro_rules! simd_impl {
        ($name:ident, $t:ty, $v:ty, $lanes:expr, $regs:expr, $zero:ident, $set1:ident, $loadu:ident,
         $storeu:ident, $fmadd:ident, $add:ident, $max:ident, $hsum:ident) => {
            /// SIMD register type (see [`Simd`]).
            pub(super) struct $name;
            impl Simd for $name {
                type T = $t;
                type V = $v;
                const LANES: usize = $lanes;
                const REGISTERS: usize = $regs;
                #[inline(always)]
                unsafe fn fma1(a: $t, b: $t, c: $t) -> $t {
                    a.mul_add(b, c)
                }
                #[inline(always)]
                unsafe fn zero() -> $v {
                    // SAFETY: the caller runs inside a function compiled for this ISA.
                    unsafe { $zero() }
                }
                #[inline(always)]
                unsafe fn splat(x: $t) -> $v {
                    // SAFETY: as above.
                    unsafe { $set1(x) }
                }
                #[inline(always)]
                unsafe fn load(p: *const $t) -> $v {
                    // SAFETY: the caller guarantees `LANES` readable elements at `p`.
                    unsafe { $loadu(p) }
                }
                #[inline(always)]
                unsafe fn store(p: *mut $t, v: $v) {
                    // SAFETY: the caller guarantees `LANES` writable elements at `p`.
                    unsafe { $storeu(p, v) }
                }
                #[inline(always)]
                unsafe fn fma(a: $v, b: $v, c: $v) -> $v {
                    // SAFETY: as for `zero`.
                    unsafe { $fmadd(a, b, c) }
                }
                #[inline(always)]
                unsafe fn add(a: $v, b: $v) -> $v {
                    // SAFETY: as for `zero`.
                    unsafe { $add(a, b) }
                }
                #[inline(always)]
                unsafe fn relu(v: $v) -> $v {
                    // SAFETY: as for `zero`. `max(0, v)` returns its second operand when
                    // either is NaN or both are zeros: `v` itself, as the select does.
                    unsafe { $max($zero(), v) }
                }
                #[inline(always)]
                unsafe fn sum(v: $v) -> $t {
                    // SAFETY: as for `zero`.
                    unsafe { $hsum(v) }
                }
            }
        };
    }

    simd_impl!(
        Avx512F32,
        f32,
        __m512,
        16,
        32,
        _mm512_setzero_ps,
        _mm512_set1_ps,
        _mm512_loadu_ps,
        _mm512_storeu_ps,
        _mm512_fmadd_ps,
        _mm512_add_ps,
        _mm512_max_ps,
        hsum_avx512_f32
    );
    simd_impl!(
        Avx512F64,
        f64,
        __m512d,
        8,
        32,
        _mm512_setzero_pd,
        _mm512_set1_pd,
        _mm512_loadu_pd,
        _mm512_storeu_pd,
        _mm512_fmadd_pd,
        _mm512_add_pd,
        _mm512_max_pd,
        hsum_avx512_f64
    );
    simd_impl!(
        Avx2F32,
        f32,
        __m256,
        8,
        16,
        _mm256_setzero_ps,
        _mm256_set1_ps,
        _mm256_loadu_ps,
        _mm256_storeu_ps,
        _mm256_fmadd_ps,
        _mm256_add_ps,
        _mm256_max_ps,
        hsum_avx2_f32
    );
    simd_impl!(
        Avx2F64,
        f64,
        __m256d,
        4,
        16,
        _mm256_setzero_pd,
        _mm256_set1_pd,
        _mm256_loadu_pd,
        _mm256_storeu_pd,
        _mm256_fmadd_pd,
        _mm256_add_pd,
        _mm256_max_pd,
        hsum_avx2_f64
    );
}

/// Raw pointers of a validated kernel call, cast between `T` and the concrete `f32`/`f64`.
#[derive(Clone, Copy)]
struct Args<T> {
    m: usize,
    n: usize,
    k: usize,
    a: *const T,
    a_rs: usize,
    a_cs: usize,
    b: *const T,
    b_rs: usize,
    c: *mut T,
    c_rs: usize,
    c_cs: usize,
    out: Out,
    /// `n` biases when `out` adds them, else dangling (never read).
    bias: *const T,
}

/// How a kernel writes each result `s` to its element `c` of `C` in column `j`.
///
/// The two forward forms do the operations of `layer_ops::bias_activation` in its order
/// (`s + bias[j]`, then ReLU's select), so they give its bits, without a second pass over
/// `C`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Out {
    /// `c = s`.
    Store,
    /// `c = c + s`.
    Add,
    /// `c = s + bias[j]`.
    Bias,
    /// `c = relu(s + bias[j])`.
    BiasRelu,
}

/// How a product's results are written to `C`, as the public entry points take it: [`Out`]
/// with the biases its forward forms add (`n` of them, one per column of `C`).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Write<'a, T> {
    /// `C = A B`.
    Store,
    /// `C += A B`.
    Add,
    /// `C = A B + bias` (row by row).
    Bias(&'a [T]),
    /// `C = relu(A B + bias)`.
    BiasRelu(&'a [T]),
}

impl<'a, T> Write<'a, T> {
    /// `Add` when `accumulate`, else `Store`.
    pub fn accumulate(accumulate: bool) -> Self {
        if accumulate {
            Write::Add
        } else {
            Write::Store
        }
    }

    /// The mode and the biases' first element (dangling when there are none), checked to
    /// hold `n` of them.
    ///
    /// # Panics
    /// If fewer than `n` biases are given.
    fn parts(self, what: &str, n: usize) -> (Out, *const T) {
        let (out, bias) = match self {
            Write::Store => (Out::Store, None),
            Write::Add => (Out::Add, None),
            Write::Bias(b) => (Out::Bias, Some(b)),
            Write::BiasRelu(b) => (Out::BiasRelu, Some(b)),
        };
        match bias {
            Some(b) => {
                assert!(
                    b.len() >= n,
                    "nn kernel {what}: {} biases for {n} columns",
                    b.len()
                );
                (out, b.as_ptr())
            }
            None => (out, std::ptr::NonNull::dangling().as_ptr()),
        }
    }
}

impl Out {
    /// `s` finished for column `j`, on any register type (`c` read only for `Add`).
    ///
    /// # Safety
    /// `c` is readable (for `Add`); `bias` holds `j + LANES` elements (for the bias forms);
    /// the caller runs inside code compiled for `S`'s instruction set.
    #[inline(always)]
    unsafe fn finish<S: Simd>(self, s: S::V, c: *const S::T, bias: *const S::T, j: usize) -> S::V {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Out::Store => s,
                Out::Add => S::add(S::load(c), s),
                Out::Bias => S::add(s, S::load(bias.add(j))),
                Out::BiasRelu => S::relu(S::add(s, S::load(bias.add(j)))),
            }
        }
    }
}

impl<T> Args<T> {
    /// The same call on another element type of the same size (`T` is that type, see callers).
    fn cast<U>(self) -> Args<U> {
        Args {
            m: self.m,
            n: self.n,
            k: self.k,
            a: self.a.cast(),
            a_rs: self.a_rs,
            a_cs: self.a_cs,
            b: self.b.cast(),
            b_rs: self.b_rs,
            c: self.c.cast(),
            c_rs: self.c_rs,
            c_cs: self.c_cs,
            out: self.out,
            bias: self.bias.cast(),
        }
    }
}

/// Writes (or adds) an `MR x NV` block of registers to `C` at `c` (row stride `c_rs`,
/// column stride `c_cs`; register `j` of a row starts at column `j * LANES`).
// Index loops on purpose: with constant bounds they unroll into constant indices, which
// keeps the accumulators in registers (iterator chains here made LLVM spill them).
#[allow(clippy::needless_range_loop)]
#[inline(always)]
unsafe fn store_tile<S: Simd, const MR: usize, const NV: usize>(
    acc: &[[S::V; NV]; MR],
    c: *mut S::T,
    c_rs: usize,
    c_cs: usize,
    out: Out,
    bias: *const S::T,
) {
    // SAFETY: the caller guarantees that C holds the whole block at these strides, and
    // that `bias` (already at the block's first column) holds its columns when `out`
    // reads it.
    unsafe {
        if c_cs == 1 {
            for r in 0..MR {
                for j in 0..NV {
                    let dst = c.add(r * c_rs + j * S::LANES);
                    S::store(dst, out.finish::<S>(acc[r][j], dst, bias, j * S::LANES));
                }
            }
        } else {
            // Spill the registers with constant indices first, so that the accumulators
            // themselves never live in memory, then scatter.
            let mut buf = [[[S::T::ZERO; 16]; NV]; MR];
            for r in 0..MR {
                for j in 0..NV {
                    S::store(buf[r][j].as_mut_ptr(), acc[r][j]);
                }
            }
            for (r, row) in buf.iter().enumerate() {
                for (j, regs) in row.iter().enumerate() {
                    for (l, &x) in regs[..S::LANES].iter().enumerate() {
                        let col = j * S::LANES + l;
                        let d = c.add(r * c_rs + col * c_cs);
                        *d = out.finish::<Lane1<S::T, false>>(x, d, bias, col);
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// bcast: C (+)= A B, B rows contiguous.
// ---------------------------------------------------------------------------------------

/// Rows per register tile of [`bcast`] (6 rows x 4 registers = 24 accumulators on AVX-512).
const BCAST_MR: usize = 6;

/// One `MR x (NV * LANES)` tile of `C` at `(i0, j0)`.
#[inline(always)]
unsafe fn bcast_tile<S: Simd, const MR: usize, const NV: usize>(
    p: &Args<S::T>,
    i0: usize,
    j0: usize,
) {
    // SAFETY (whole function): `bcast_with` checked that A (m x k), B (k x n) and C (m x n)
    // lie inside their slices, and the drivers pass only tiles inside m x n.
    unsafe {
        let mut acc = [[S::zero(); NV]; MR];
        let a = p.a.add(i0 * p.a_rs);
        let b = p.b.add(j0);
        for kk in 0..p.k {
            let brow = b.add(kk * p.b_rs);
            let mut bv = [S::zero(); NV];
            for (j, v) in bv.iter_mut().enumerate() {
                *v = S::load(brow.add(j * S::LANES));
            }
            let acol = a.add(kk * p.a_cs);
            for (r, acc_r) in acc.iter_mut().enumerate() {
                let av = S::splat(*acol.add(r * p.a_rs));
                for (x, &bj) in acc_r.iter_mut().zip(bv.iter()) {
                    *x = S::fma(av, bj, *x);
                }
            }
        }
        let c = p.c.add(i0 * p.c_rs + j0 * p.c_cs);
        store_tile::<S, MR, NV>(&acc, c, p.c_rs, p.c_cs, p.out, p.bias.wrapping_add(j0));
    }
}

/// All rows of the column block `[j0, j0 + NV * LANES)`.
#[inline(always)]
unsafe fn bcast_rows<S: Simd, const NV: usize>(p: &Args<S::T>, j0: usize) {
    let mut i0 = 0;
    // SAFETY: tiles stay inside m x n (see `bcast_tile`).
    unsafe {
        while i0 + BCAST_MR <= p.m {
            bcast_tile::<S, BCAST_MR, NV>(p, i0, j0);
            i0 += BCAST_MR;
        }
        match p.m - i0 {
            0 => {}
            1 => bcast_tile::<S, 1, NV>(p, i0, j0),
            2 => bcast_tile::<S, 2, NV>(p, i0, j0),
            3 => bcast_tile::<S, 3, NV>(p, i0, j0),
            4 => bcast_tile::<S, 4, NV>(p, i0, j0),
            _ => bcast_tile::<S, 5, NV>(p, i0, j0),
        }
    }
}

/// Column blocks of `NV` registers, then of one register, then single columns (`S1`).
#[inline(always)]
unsafe fn bcast_all<S: Simd, S1: Simd<T = S::T>, const NV: usize>(p: &Args<S::T>) {
    let mut j0 = 0;
    // SAFETY: blocks stay inside m x n.
    unsafe {
        while j0 + NV * S::LANES <= p.n {
            bcast_rows::<S, NV>(p, j0);
            j0 += NV * S::LANES;
        }
        while j0 + S::LANES <= p.n {
            bcast_rows::<S, 1>(p, j0);
            j0 += S::LANES;
        }
        while j0 < p.n {
            bcast_rows::<S1, 1>(p, j0);
            j0 += 1;
        }
    }
}

// ---------------------------------------------------------------------------------------
// dot: C (+)= A B^T, rows of A and B contiguous.
// ---------------------------------------------------------------------------------------

/// Rows of `A` per register tile of [`dot`] with 32 vector registers: a 4 x 4 tile holds
/// 16 accumulators and 8 operands. With 16 registers (AVX2) that tile spilled its
/// accumulators to the stack inside the loop over `k`; there the tile has 2 rows (8
/// accumulators and 6 operands). Each result is the same sum in the same order either way.
const DOT_MR: usize = 4;
const DOT_MR_16: usize = 2;

/// One `MR x NR` tile of dot products at `(i0, j0)`, `LANES` lanes along `k`.
#[inline(always)]
unsafe fn dot_tile<S: Simd, const MR: usize, const NR: usize>(
    p: &Args<S::T>,
    i0: usize,
    j0: usize,
) {
    // SAFETY (whole function): `dot_with` checked that A (m x k), B (n x k, rows along
    // `b_rs`) and C (m x n) lie inside their slices; tiles stay inside m x n and every
    // vector load ends at or before `kv <= k`.
    unsafe {
        let mut acc = [[S::zero(); NR]; MR];
        let kv = p.k - p.k % S::LANES;
        let a = p.a.add(i0 * p.a_rs);
        let b = p.b.add(j0 * p.b_rs);
        let mut kk = 0;
        while kk < kv {
            let mut av = [S::zero(); MR];
            for (r, v) in av.iter_mut().enumerate() {
                *v = S::load(a.add(r * p.a_rs + kk));
            }
            let mut bv = [S::zero(); NR];
            for (cidx, v) in bv.iter_mut().enumerate() {
                *v = S::load(b.add(cidx * p.b_rs + kk));
            }
            for (acc_r, &ar) in acc.iter_mut().zip(av.iter()) {
                for (x, &bc) in acc_r.iter_mut().zip(bv.iter()) {
                    *x = S::fma(ar, bc, *x);
                }
            }
            kk += S::LANES;
        }
        for (r, acc_r) in acc.iter().enumerate() {
            let arow = a.add(r * p.a_rs);
            for (cidx, &v) in acc_r.iter().enumerate() {
                let brow = b.add(cidx * p.b_rs);
                let mut s = S::sum(v);
                for t in kv..p.k {
                    s = S::fma1(*arow.add(t), *brow.add(t), s);
                }
                let dst = p.c.add((i0 + r) * p.c_rs + (j0 + cidx) * p.c_cs);
                *dst = p
                    .out
                    .finish::<Lane1<S::T, false>>(s, dst, p.bias, j0 + cidx);
            }
        }
    }
}

/// All rows of the column block `[j0, j0 + NR)`.
#[inline(always)]
unsafe fn dot_rows<S: Simd, const NR: usize>(p: &Args<S::T>, j0: usize) {
    let mut i0 = 0;
    // SAFETY: tiles stay inside m x n.
    unsafe {
        if S::REGISTERS < 32 {
            while i0 + DOT_MR_16 <= p.m {
                dot_tile::<S, DOT_MR_16, NR>(p, i0, j0);
                i0 += DOT_MR_16;
            }
        }
        while i0 + DOT_MR <= p.m {
            dot_tile::<S, DOT_MR, NR>(p, i0, j0);
            i0 += DOT_MR;
        }
        match p.m - i0 {
            0 => {}
            1 => dot_tile::<S, 1, NR>(p, i0, j0),
            2 => dot_tile::<S, 2, NR>(p, i0, j0),
            _ => dot_tile::<S, 3, NR>(p, i0, j0),
        }
    }
}

/// Column blocks of 4, then one block of 3, 2 or 1.
#[inline(always)]
unsafe fn dot_all<S: Simd>(p: &Args<S::T>) {
    let mut j0 = 0;
    // SAFETY: blocks stay inside m x n.
    unsafe {
        while j0 + 4 <= p.n {
            dot_rows::<S, 4>(p, j0);
            j0 += 4;
        }
        match p.n - j0 {
            0 => {}
            1 => dot_rows::<S, 1>(p, j0),
            2 => dot_rows::<S, 2>(p, j0),
            _ => dot_rows::<S, 3>(p, j0),
        }
    }
}

/// Entry points compiled for one instruction set each.
macro_rules! isa_entry {
    ($name:ident, $features:literal, $t:ty, $($driver:tt)*) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $name(p: &Args<$t>) {
            // SAFETY: the caller checked the CPU features and the bounds.
            unsafe { $($driver)*(p) }
        }
    };
}

isa_entry!(
    bcast_avx512_f32,
    "avx512f,avx2,fma",
    f32,
    bcast_all::<x86::Avx512F32, Lane1<f32, true>, 4>
);
isa_entry!(
    bcast_avx512_f64,
    "avx512f,avx2,fma",
    f64,
    bcast_all::<x86::Avx512F64, Lane1<f64, true>, 4>
);
isa_entry!(
    bcast_avx2_f32,
    "avx2,fma",
    f32,
    bcast_all::<x86::Avx2F32, Lane1<f32, true>, 2>
);
isa_entry!(
    bcast_avx2_f64,
    "avx2,fma",
    f64,
    bcast_all::<x86::Avx2F64, Lane1<f64, true>, 2>
);
isa_entry!(
    dot_avx512_f32,
    "avx512f,avx2,fma",
    f32,
    dot_all::<x86::Avx512F32>
);
isa_entry!(
    dot_avx512_f64,
    "avx512f,avx2,fma",
    f64,
    dot_all::<x86::Avx512F64>
);
isa_entry!(dot_avx2_f32, "avx2,fma", f32, dot_all::<x86::Avx2F32>);
isa_entry!(dot_avx2_f64, "avx2,fma", f64, dot_all::<x86::Avx2F64>);

/// Which kernel to run.
#[derive(Clone, Copy)]
enum Kernel {
    Bcast,
    Dot,
}

/// Runs a validated call on `isa` (downgraded to what the CPU has).
fn run<T: Scalar>(kernel: Kernel, isa: Isa, p: Args<T>) {
    let cpu = Isa::detect();
    let isa = match (isa, cpu) {
        (_, Isa::Portable) | (Isa::Portable, _) => Isa::Portable,
        (Isa::Avx512, Isa::Avx512) => Isa::Avx512,
        _ => Isa::Avx2,
    };
    let is_f32 = std::any::TypeId::of::<T>() == std::any::TypeId::of::<f32>();
    // SAFETY: bounds were checked by the public entry points; every ISA path runs only if
    // the CPU supports it (`isa` is capped by `cpu`); `T` is f32 or f64 (sealed `Scalar`),
    // so the casts are identities.
    unsafe {
        match (kernel, isa) {
            #[cfg(target_arch = "x86_64")]
            (Kernel::Bcast, Isa::Avx512) if is_f32 => bcast_avx512_f32(&p.cast()),
            #[cfg(target_arch = "x86_64")]
            (Kernel::Bcast, Isa::Avx512) => bcast_avx512_f64(&p.cast()),
            #[cfg(target_arch = "x86_64")]
            (Kernel::Bcast, Isa::Avx2) if is_f32 => bcast_avx2_f32(&p.cast()),
            #[cfg(target_arch = "x86_64")]
            (Kernel::Bcast, Isa::Avx2) => bcast_avx2_f64(&p.cast()),
            #[cfg(target_arch = "x86_64")]
            (Kernel::Dot, Isa::Avx512) if is_f32 => dot_avx512_f32(&p.cast()),
            #[cfg(target_arch = "x86_64")]
            (Kernel::Dot, Isa::Avx512) => dot_avx512_f64(&p.cast()),
            #[cfg(target_arch = "x86_64")]
            (Kernel::Dot, Isa::Avx2) if is_f32 => dot_avx2_f32(&p.cast()),
            #[cfg(target_arch = "x86_64")]
            (Kernel::Dot, Isa::Avx2) => dot_avx2_f64(&p.cast()),
            (Kernel::Bcast, _) => bcast_all::<Lane1<T, false>, Lane1<T, false>, 2>(&p),
            (Kernel::Dot, _) => dot_all::<Lane1<T, false>>(&p),
        }
    }
}

/// `C (+)= A B` for an `m x k` matrix `A` (any strides), a `k x n` matrix `B` whose rows
/// are contiguous (`b.cs == 1`) and an `m x n` matrix `C` (any strides). With `accumulate`
/// false `C` is overwritten, else added to.
///
/// # Panics
/// If a matrix does not fit in its slice, or `b.cs != 1`.
pub(crate) fn bcast<T: Scalar>(
    d: Dims,
    a: View<'_, T>,
    b: View<'_, T>,
    c: ViewMut<'_, T>,
    accumulate: bool,
) {
    bcast_with(Isa::detect(), d, a, b, c, Write::accumulate(accumulate))
}

/// [`bcast`] written as `write` says, on a given instruction set (capped at what the CPU
/// has).
///
/// # Panics
/// As [`bcast`], and if `write` has fewer than `n` biases.
pub(crate) fn bcast_with<T: Scalar>(
    isa: Isa,
    d: Dims,
    a: View<'_, T>,
    b: View<'_, T>,
    c: ViewMut<'_, T>,
    write: Write<'_, T>,
) {
    assert_eq!(b.cs, 1, "nn kernel bcast: rows of B must be contiguous");
    check_bounds("bcast A", a.data.len(), d.m, d.k, a.rs, a.cs);
    check_bounds("bcast B", b.data.len(), d.k, d.n, b.rs, 1);
    check_bounds("bcast C", c.data.len(), d.m, d.n, c.rs, c.cs);
    let (out, bias) = write.parts("bcast", d.n);
    if d.m == 0 || d.n == 0 {
        return;
    }
    let p = Args {
        m: d.m,
        n: d.n,
        k: d.k,
        a: a.data.as_ptr(),
        a_rs: a.rs,
        a_cs: a.cs,
        b: b.data.as_ptr(),
        b_rs: b.rs,
        c: c.data.as_mut_ptr(),
        c_rs: c.rs,
        c_cs: c.cs,
        out,
        bias,
    };
    run(Kernel::Bcast, isa, p)
}

/// `C (+)= A B^T` for a row-major `m x k` matrix `A` (`a.cs == 1`), a row-major `n x k`
/// matrix `B` (`b.cs == 1`, passed untransposed) and an `m x n` matrix `C` (any strides).
///
/// # Panics
/// If a matrix does not fit in its slice, or a row of `A` or `B` is not contiguous.
pub(crate) fn dot<T: Scalar>(
    d: Dims,
    a: View<'_, T>,
    b: View<'_, T>,
    c: ViewMut<'_, T>,
    accumulate: bool,
) {
    dot_with(Isa::detect(), d, a, b, c, Write::accumulate(accumulate))
}

/// [`dot`] written as `write` says, on a given instruction set (capped at what the CPU
/// has).
///
/// # Panics
/// As [`dot`], and if `write` has fewer than `n` biases.
pub(crate) fn dot_with<T: Scalar>(
    isa: Isa,
    d: Dims,
    a: View<'_, T>,
    b: View<'_, T>,
    c: ViewMut<'_, T>,
    write: Write<'_, T>,
) {
    assert!(
        a.cs == 1 && b.cs == 1,
        "nn kernel dot: rows of A and B must be contiguous"
    );
    check_bounds("dot A", a.data.len(), d.m, d.k, a.rs, 1);
    check_bounds("dot B", b.data.len(), d.n, d.k, b.rs, 1);
    check_bounds("dot C", c.data.len(), d.m, d.n, c.rs, c.cs);
    let (out, bias) = write.parts("dot", d.n);
    if d.m == 0 || d.n == 0 {
        return;
    }
    let p = Args {
        m: d.m,
        n: d.n,
        k: d.k,
        a: a.data.as_ptr(),
        a_rs: a.rs,
        a_cs: 1,
        b: b.data.as_ptr(),
        b_rs: b.rs,
        c: c.data.as_mut_ptr(),
        c_rs: c.rs,
        c_cs: c.cs,
        out,
        bias,
    };
    run(Kernel::Dot, isa, p)
}

// ---------------------------------------------------------------------------------------
// Element-wise loops compiled per instruction set.
// ---------------------------------------------------------------------------------------

/// Defines a safe generic function whose body is compiled three times (AVX-512, AVX2 + FMA,
/// portable) and picked at run time, so that plain element-wise loops are auto-vectorised
/// with the widest registers the CPU has. The body must be safe code.
macro_rules! multiversion {
    ($(#[$meta:meta])* $vis:vis fn $name:ident<$t:ident: Scalar>($($arg:ident: $ty:ty),* $(,)?) $body:block) => {
        $(#[$meta])*
        $vis fn $name<$t: Scalar>($($arg: $ty),*) {
            #[inline(always)]
            fn imp<$t: Scalar>($($arg: $ty),*) $body
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f,avx2,fma")]
            unsafe fn v4<$t: Scalar>($($arg: $ty),*) {
                imp::<$t>($($arg),*)
            }
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            unsafe fn v3<$t: Scalar>($($arg: $ty),*) {
                imp::<$t>($($arg),*)
            }
            match $crate::nn::kernels::Isa::detect() {
                // SAFETY: the CPU supports the features these versions were compiled for.
                #[cfg(target_arch = "x86_64")]
                $crate::nn::kernels::Isa::Avx512 => unsafe { v4::<$t>($($arg),*) },
                // SAFETY: as above.
                #[cfg(target_arch = "x86_64")]
                $crate::nn::kernels::Isa::Avx2 => unsafe { v3::<$t>($($arg),*) },
                _ => imp::<$t>($($arg),*),
            }
        }
    };
}
pub(crate) use multiversion;

// ---------------------------------------------------------------------------------------
// The gemm crate.
// ---------------------------------------------------------------------------------------

/// `C (+)= A B` for strided `A` (`m x k`), `B` (`k x n`) and `C` (`m x n`) through the
/// `gemm` crate on this thread only (`Parallelism::None`).
///
/// # Panics
/// If a matrix does not fit in its slice.
pub(crate) fn gemm_general<T: Scalar>(
    d: Dims,
    a: View<'_, T>,
    b: View<'_, T>,
    c: ViewMut<'_, T>,
    accumulate: bool,
) {
    check_bounds("gemm A", a.data.len(), d.m, d.k, a.rs, a.cs);
    check_bounds("gemm B", b.data.len(), d.k, d.n, b.rs, b.cs);
    check_bounds("gemm C", c.data.len(), d.m, d.n, c.rs, c.cs);
    if d.m == 0 || d.n == 0 {
        return;
    }
    if d.k == 0 {
        if !accumulate {
            c.data.iter_mut().for_each(|x| *x = T::ZERO);
        }
        return;
    }
    let as_isize = |s: usize| isize::try_from(s).expect("nn kernel: stride overflows isize");
    alloc_audit::enter();
    // SAFETY: every element addressed lies inside its slice (checked above); C does not
    // alias A or B (&mut vs &).
    unsafe {
        gemm_typed(
            d,
            (c.data.as_mut_ptr(), as_isize(c.cs), as_isize(c.rs)),
            (a.data.as_ptr(), as_isize(a.cs), as_isize(a.rs)),
            (b.data.as_ptr(), as_isize(b.cs), as_isize(b.rs)),
            accumulate,
        );
    }
    alloc_audit::leave();
}

/// A matrix for [`gemm_typed`]: its first element, column stride and row stride.
type Strided<P> = (P, isize, isize);

/// `C (+)= A B` by the `gemm` family's kernel for `T` (f32 or f64), called exactly as the
/// umbrella crate's `gemm::gemm` 0.19 calls it (`src/gemm.rs`): the problem transposed when
/// C is column-oriented (the microkernels prefer column-major), then the kernel the CPU
/// supports best (`get_gemm_fn`), one thread. rlpath calls `gemm-f32` and `gemm-f64`
/// directly, not through `gemm`, because `gemm` always builds its complex-number crates
/// too (`gemm-c32`, `gemm-c64`: over a minute of a cold build on two cores, for nothing).
/// Strides here are never negative, so `gemm::gemm`'s normalisation of negative strides
/// does not apply.
///
/// # Safety
/// Every element addressed by the dimensions and strides lies in its matrix's allocation;
/// C does not alias A or B.
unsafe fn gemm_typed<T: Scalar>(
    d: Dims,
    c: Strided<*mut T>,
    a: Strided<*const T>,
    b: Strided<*const T>,
    accumulate: bool,
) {
    debug_assert!([c.1, c.2, a.1, a.2, b.1, b.2].iter().all(|&s| s >= 0));
    let (m, n, (dst, dst_cs, dst_rs), (lhs, lhs_cs, lhs_rs), (rhs, rhs_cs, rhs_rs)) =
        if c.1.abs() < c.2.abs() {
            // C^T = B^T A^T: a row-major C is a column-major C^T.
            (d.n, d.m, (c.0, c.2, c.1), (b.0, b.2, b.1), (a.0, a.2, a.1))
        } else {
            (d.m, d.n, c, a, b)
        };
    let k = d.k;
    let none = gemm_common::Parallelism::None;
    use std::any::TypeId;
    // SAFETY (casts): T is f32 or f64 (the sealed `Scalar`), checked by its `TypeId`.
    if TypeId::of::<T>() == TypeId::of::<f32>() {
        let one = 1.0f32;
        // SAFETY: the caller's contract, for the f32 kernel.
        unsafe {
            gemm_f32::gemm::f32::get_gemm_fn()(
                m,
                n,
                k,
                dst.cast::<f32>(),
                dst_cs,
                dst_rs,
                accumulate,
                lhs.cast::<f32>(),
                lhs_cs,
                lhs_rs,
                rhs.cast::<f32>(),
                rhs_cs,
                rhs_rs,
                one,
                one,
                false,
                false,
                false,
                none,
            );
        }
    } else if TypeId::of::<T>() == TypeId::of::<f64>() {
        let one = 1.0f64;
        // SAFETY: the caller's contract, for the f64 kernel.
        unsafe {
            gemm_f64::gemm::f64::get_gemm_fn()(
                m,
                n,
                k,
                dst.cast::<f64>(),
                dst_cs,
                dst_rs,
                accumulate,
                lhs.cast::<f64>(),
                lhs_cs,
                lhs_rs,
                rhs.cast::<f64>(),
                rhs_cs,
                rhs_rs,
                one,
                one,
                false,
                false,
                false,
                none,
            );
        }
    } else {
        unreachable!("Scalar is sealed: f32 or f64");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(len: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
        (0..len).map(|_| rng.random_range(-1.0..1.0)).collect()
    }

    /// Naive `C (+)= A B` on strided views.
    #[allow(clippy::too_many_arguments)]
    fn naive(
        d: Dims,
        a: &[f64],
        (ars, acs): (usize, usize),
        b: &[f64],
        (brs, bcs): (usize, usize),
        c: &mut [f64],
        (crs, ccs): (usize, usize),
        acc: bool,
    ) {
        for i in 0..d.m {
            for j in 0..d.n {
                let mut s = 0.0;
                for p in 0..d.k {
                    s += a[i * ars + p * acs] * b[p * brs + j * bcs];
                }
                let dst = &mut c[i * crs + j * ccs];
                *dst = if acc { *dst + s } else { s };
            }
        }
    }

    fn to<T: Scalar>(v: &[f64]) -> Vec<T> {
        v.iter().map(|&x| T::from_f64(x)).collect()
    }

    fn close<T: Scalar>(got: &[T], want: &[f64], tol: f64, what: &str) {
        assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            let g = g.to_f64();
            assert!(
                (g - w).abs() <= tol * (1.0 + w.abs()),
                "{what}: element {i}: got {g}, want {w}"
            );
        }
    }

    const SHAPES: &[(usize, usize, usize)] = &[
        (1, 1, 1),
        (1, 7, 3),
        (5, 1, 9),
        (6, 64, 6),
        (7, 65, 5),
        (13, 17, 33),
        (256, 128, 6),
        (3, 100, 256),
        (128, 6, 256),
        (37, 130, 1),
        (256, 4, 128),
        (9, 3, 0),
    ];

    fn check_kernels<T: Scalar>(tol: f64) {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for &(m, n, k) in SHAPES {
            let d = Dims { m, n, k };
            for isa in Isa::available() {
                for acc in [false, true] {
                    // bcast, A column-major-ish (strided both ways), B row-major with padding,
                    // C transposed.
                    let a = random((m * k).max(1) * 2, &mut rng);
                    let b = random(k * (n + 3) + 1, &mut rng);
                    let c0 = random(m * n, &mut rng);
                    let mut want = c0.clone();
                    naive(d, &a, (1, m.max(1)), &b, (n + 3, 1), &mut want, (1, m), acc);
                    let mut got = to::<T>(&c0);
                    let (at, bt) = (to::<T>(&a), to::<T>(&b));
                    bcast_with(
                        isa,
                        d,
                        View {
                            data: &at,
                            rs: 1,
                            cs: m.max(1),
                        },
                        View::rows(&bt, n + 3),
                        ViewMut {
                            data: &mut got,
                            rs: 1,
                            cs: m,
                        },
                        Write::accumulate(acc),
                    );
                    close(
                        &got,
                        &want,
                        tol,
                        &format!("bcast {isa:?} {m}x{n}x{k} acc={acc}"),
                    );

                    // dot: A row-major, B row-major n x k, C row-major.
                    let b2 = random(n * (k + 2), &mut rng);
                    let a2 = random(m * (k + 1), &mut rng);
                    let mut want = c0.clone();
                    naive(d, &a2, (k + 1, 1), &b2, (1, k + 2), &mut want, (n, 1), acc);
                    let mut got = to::<T>(&c0);
                    let (at, bt) = (to::<T>(&a2), to::<T>(&b2));
                    dot_with(
                        isa,
                        d,
                        View::rows(&at, k + 1),
                        View::rows(&bt, k + 2),
                        ViewMut::rows(&mut got, n),
                        Write::accumulate(acc),
                    );
                    close(
                        &got,
                        &want,
                        tol,
                        &format!("dot {isa:?} {m}x{n}x{k} acc={acc}"),
                    );
                }
            }
            // gemm on the same problem as dot.
            let a2 = random(m * k, &mut rng);
            let b2 = random(n * k, &mut rng);
            let mut want = vec![0.0; m * n];
            naive(d, &a2, (k, 1), &b2, (1, k), &mut want, (n, 1), false);
            let mut got = vec![T::ONE; m * n];
            let (at, bt) = (to::<T>(&a2), to::<T>(&b2));
            gemm_general(
                d,
                View::rows(&at, k),
                View::cols(&bt, k),
                ViewMut::rows(&mut got, n),
                false,
            );
            close(&got, &want, tol, &format!("gemm {m}x{n}x{k}"));
        }
    }

    #[test]
    fn kernels_match_naive_f64() {
        check_kernels::<f64>(1e-12);
    }

    #[test]
    fn kernels_match_naive_f32() {
        check_kernels::<f32>(1e-4);
    }

    /// The forward epilogues against the product stored plainly, then the separate pass
    /// (`layer_ops::bias_activation`), bit for bit: every instruction set, both kernels,
    /// shapes with and without tails, and sums that come out negative, zero of either sign
    /// and NaN.
    #[test]
    fn fused_bias_and_relu_give_the_separate_pass_bit_for_bit() {
        use super::super::layer_ops::bias_activation;
        use super::super::spec::Activation;
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for &(m, n, k) in &[
            (256, 128, 6),
            (7, 13, 3),
            (5, 4, 128),
            (1, 128, 11),
            (9, 3, 1),
        ] {
            let d = Dims { m, n, k };
            let mut a: Vec<f32> = (0..m * k).map(|_| rng.random_range(-1.0..1.0)).collect();
            // A zero row gives sums of +0.0; a NaN in another, NaN sums.
            a[..k].iter_mut().for_each(|x| *x = 0.0);
            if m > 2 {
                a[2 * k] = f32::NAN;
            }
            let b: Vec<f32> = (0..k * n).map(|_| rng.random_range(-1.0..1.0)).collect();
            let mut bias: Vec<f32> = (0..n).map(|_| rng.random_range(-0.5..0.5)).collect();
            bias[0] = -0.0;
            for isa in Isa::available() {
                for act in [Activation::Identity, Activation::Relu] {
                    let write = |bias| match act {
                        Activation::Relu => Write::BiasRelu(bias),
                        _ => Write::Bias(bias),
                    };
                    // bcast: A row-major m x k, B row-major k x n.
                    let mut want = vec![7.0f32; m * n];
                    let (av, bv) = (View::rows(&a, k), View::rows(&b, n));
                    bcast_with(isa, d, av, bv, ViewMut::rows(&mut want, n), Write::Store);
                    bias_activation(&mut want, &bias, act);
                    let mut got = vec![7.0f32; m * n];
                    bcast_with(isa, d, av, bv, ViewMut::rows(&mut got, n), write(&bias));
                    assert_eq!(bits(&got), bits(&want), "bcast {isa:?} {m}x{n}x{k} {act:?}");
                    // dot: B as n x k rows.
                    let bt: Vec<f32> = (0..n * k).map(|i| b[(i % k) * n + i / k]).collect();
                    let btv = View::rows(&bt, k);
                    let mut want = vec![7.0f32; m * n];
                    dot_with(isa, d, av, btv, ViewMut::rows(&mut want, n), Write::Store);
                    bias_activation(&mut want, &bias, act);
                    let mut got = vec![7.0f32; m * n];
                    dot_with(isa, d, av, btv, ViewMut::rows(&mut got, n), write(&bias));
                    assert_eq!(bits(&got), bits(&want), "dot {isa:?} {m}x{n}x{k} {act:?}");
                    if act == Activation::Relu {
                        assert!(got.iter().any(|x| x.is_nan()) == (m > 2));
                        assert!(got.iter().all(|x| x.is_nan() || *x >= 0.0));
                    }
                }
            }
        }
    }

    #[test]
    #[should_panic(expected = "2 biases for 3 columns")]
    fn too_few_biases_are_refused() {
        let (a, b) = ([0.0f32; 6], [0.0f32; 9]);
        let mut c = [0.0f32; 6];
        bcast_with(
            Isa::detect(),
            Dims { m: 2, n: 3, k: 3 },
            View::rows(&a, 3),
            View::rows(&b, 3),
            ViewMut::rows(&mut c, 3),
            Write::Bias(&[0.0; 2]),
        );
    }

    #[test]
    #[should_panic(expected = "does not fit")]
    fn kernel_bounds_are_checked() {
        let a = [0.0f32; 5];
        let b = [0.0f32; 6];
        let mut c = [0.0f32; 4];
        bcast(
            Dims { m: 2, n: 2, k: 3 },
            View::rows(&a, 3),
            View::rows(&b, 2),
            ViewMut::rows(&mut c, 2),
            false,
        );
    }

    /// The lanes at `p` loaded into one register and summed by `S::sum`.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    unsafe fn sum512(p: &[f32; 16]) -> f32 {
        // SAFETY: 16 lanes at p; the caller checked AVX-512F.
        unsafe { x86::Avx512F32::sum(x86::Avx512F32::load(p.as_ptr())) }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn sum256(p: &[f32; 8]) -> f32 {
        // SAFETY: 8 lanes at p; the caller checked AVX2.
        unsafe { x86::Avx2F32::sum(x86::Avx2F32::load(p.as_ptr())) }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn register_sums_keep_the_tree_order_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        // Magnitudes over six decades and both signs: any other order of the additions
        // rounds differently on some of them.
        let mut value = || {
            let m: f32 = 10f32.powf(rng.random_range(-3.0..3.0));
            if rng.random_bool(0.5) {
                m
            } else {
                -m
            }
        };
        let isa = Isa::detect();
        for _ in 0..2000 {
            let v8: [f32; 8] = std::array::from_fn(|_| value());
            let v16: [f32; 16] = std::array::from_fn(|_| value());
            if matches!(isa, Isa::Avx2 | Isa::Avx512) {
                // SAFETY: AVX2 detected.
                let got = unsafe { sum256(&v8) };
                assert_eq!(got.to_bits(), x86::tree_sum(v8).to_bits(), "{v8:?}");
            }
            if matches!(isa, Isa::Avx512) {
                // SAFETY: AVX-512F detected.
                let got = unsafe { sum512(&v16) };
                assert_eq!(got.to_bits(), x86::tree_sum(v16).to_bits(), "{v16:?}");
            }
        }
    }
}
