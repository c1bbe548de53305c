//! Polyak (exponential moving) averaging of target-network parameters.

use super::kernels::multiversion;
use super::scalar::Scalar;

/// `target = (1 - tau) * target + tau * online`, element-wise (Lillicrap et al. 2016's soft
/// target update; `tau = 1` copies). Never allocates.
///
/// # Panics
/// If the slices differ in length.
pub fn polyak<T: Scalar>(target: &mut [T], online: &[T], tau: T) {
    assert_eq!(
        target.len(),
        online.len(),
        "polyak: target and online lengths differ"
    );
    polyak_impl(target, online, tau);
}

multiversion! {
    fn polyak_impl<T: Scalar>(target: &mut [T], online: &[T], tau: T) {
        let keep = T::ONE - tau;
        for (t, &o) in target.iter_mut().zip(online) {
            *t = keep * *t + tau * o;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polyak_mixes() {
        let mut t = [1.0f64, 2.0, -4.0];
        polyak(&mut t, &[3.0, 2.0, 0.0], 0.25);
        assert_eq!(t, [1.5, 2.0, -3.0]);
    }

    #[test]
    fn polyak_tau_one_copies_tau_zero_keeps() {
        let mut t = [1.0f32; 37];
        let o: Vec<f32> = (0..37).map(|i| i as f32).collect();
        polyak(&mut t, &o, 0.0);
        assert_eq!(t, [1.0f32; 37]);
        polyak(&mut t, &o, 1.0);
        assert_eq!(t.to_vec(), o);
    }

    #[test]
    fn polyak_converges_geometrically() {
        let mut t = [0.0f64];
        for _ in 0..100 {
            polyak(&mut t, &[1.0], 0.005);
        }
        let want = 1.0 - 0.995f64.powi(100);
        assert!((t[0] - want).abs() < 1e-12);
    }

    #[test]
    #[should_panic(expected = "lengths differ")]
    fn polyak_length_mismatch_panics() {
        polyak(&mut [0.0f32; 2], &[0.0; 3], 0.5);
    }
}
