//! Pure kernels of the DSMC engine: the binary collision rule (eq.
//! `collisionRule`) with the hard-disk weighting of the impact direction,
//! the bound on a speed under the shear drift, and unbiased index sampling.
//! No state, no allocation; each piece is tested below.

/// Velocity change of particle i in a collision with particle j (particle j
/// gets the opposite change), eq. `collisionRule`:
/// `V_i' = V_i - (1+alpha)/2 (sigma.g) sigma`, with `g = V_i - V_j`.
///
/// `u` in (-1, 1) is the sine of the angle between the impact direction
/// sigma and g. For hard disks the kernel `Theta(g.sigma)(g.sigma)` of the
/// Boltzmann operator weights that angle theta in (-pi/2, pi/2) by
/// cos(theta), so sin(theta) is uniform: no trigonometry is needed. Since
/// the rule is even in sigma, the sign convention of sigma is irrelevant.
#[inline(always)]
pub fn collision_impulse(gx: f64, gy: f64, u: f64, half_one_plus_alpha: f64) -> (f64, f64) {
    impulse_along(gx, gy, impact_direction(u), half_one_plus_alpha)
}

/// `(cos^2, sin cos)` of the impact angle whose sine is `u` (see
/// [`collision_impulse`]); it depends on no velocity, so it can be drawn ahead.
#[inline(always)]
pub fn impact_direction(u: f64) -> (f64, f64) {
    let cos2 = 1.0 - u * u;
    (cos2, u * cos2.sqrt())
}

/// [`collision_impulse`] for an impact direction from [`impact_direction`].
#[inline(always)]
pub fn impulse_along(gx: f64, gy: f64, (cos2, sincos): (f64, f64), half_one_plus_alpha: f64) -> (f64, f64) {
    // (g.sigma) sigma = cos^2 g + sin cos g_perp, with g_perp = (-gy, gx).
    (half_one_plus_alpha * (cos2 * gx - sincos * gy), half_one_plus_alpha * (cos2 * gy + sincos * gx))
}

/// Largest squared speed of a velocity `(vx, vy)` over a stretch `d_at`
/// (= a times the elapsed time) of the drift `dV_x/dt = -a V_y`:
/// `|V|^2 = (vx - a t vy)^2 + vy^2` is convex in t, so its maximum over
/// [0, d_at / a] is at an endpoint.
#[inline(always)]
pub fn speed2_bound(vx: f64, vy: f64, d_at: f64) -> f64 {
    let vy2 = vy * vy;
    let ve = vx - d_at * vy;
    // f64::max compiles to a branchless maxsd (plus a NaN blend); a plain
    // comparison can become an unpredictable branch.
    (vx * vx + vy2).max(ve * ve + vy2)
}

/// Unbiased uniform integer in [0, n) from 32 random bits (Lemire's method).
/// Returns `None` for the rare rejected draws (probability < n / 2^32);
/// `threshold` must be `lemire_threshold(n)`.
#[inline(always)]
pub fn lemire_index(bits: u32, n: u32, threshold: u32) -> Option<usize> {
    let m = bits as u64 * n as u64;
    if (m as u32) < threshold { None } else { Some((m >> 32) as usize) }
}

/// `2^32 mod n`: draws whose low product word falls below it are rejected.
pub fn lemire_threshold(n: u32) -> u32 {
    n.wrapping_neg() % n
}

/// Unbiased uniform integer in [0, n) from 64 random bits (Lemire's method
/// with a 128-bit product). Returns `None` for the rare rejected draws
/// (probability < n / 2^64); `threshold` must be `lemire_threshold64(n)`.
#[inline(always)]
pub fn lemire_index64(bits: u64, n: u64, threshold: u64) -> Option<u64> {
    let m = bits as u128 * n as u128;
    if (m as u64) < threshold { None } else { Some((m >> 64) as u64) }
}

/// `2^64 mod n`: draws whose low product word falls below it are rejected.
pub fn lemire_threshold64(n: u64) -> u64 {
    n.wrapping_neg() % n
}

/// Uniform f64 in [0, 1) from 32 random bits: a multiple of 2^-32, so an
/// acceptance test `unit_f64_32(bits) < p` holds with probability
/// `ceil(2^32 p) / 2^32`, within 2^-32 of p (from a u32 through i64: one
/// conversion instruction, where a u64 `as f64` is a multi-instruction
/// sequence on plain x86-64).
#[inline(always)]
pub fn unit_f64_32(bits: u32) -> f64 {
    bits as i64 as f64 * (1.0 / (1u64 << 32) as f64)
}

/// Uniform f64 in [0, 1) from the 53 high bits of a u64.
#[inline(always)]
pub fn unit_f64(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn impulse_conserves_momentum_and_loses_the_right_energy() {
        let (vi, vj) = ((0.3, -1.2), (-0.7, 0.4));
        let alpha: f64 = 0.8;
        for &u in &[-0.9, -0.2, 0.0, 0.5, 0.99] {
            let (gx, gy) = (vi.0 - vj.0, vi.1 - vj.1);
            let (dx, dy) = collision_impulse(gx, gy, u, 0.5 * (1.0 + alpha));
            let vi2 = (vi.0 - dx, vi.1 - dy);
            let vj2 = (vj.0 + dx, vj.1 + dy);
            // Normal component of g reverses and shrinks by alpha; tangential kept.
            let c = (1.0 - u * u).sqrt();
            let g = (gx * gx + gy * gy).sqrt();
            let (sx, sy) = ((c * gx - u * gy) / g, (c * gy + u * gx) / g);
            let gn = gx * sx + gy * sy;
            let (gx2, gy2) = (vi2.0 - vj2.0, vi2.1 - vj2.1);
            assert!((gx2 * sx + gy2 * sy + alpha * gn).abs() < 1e-14);
            assert!(((gx2 * -sy + gy2 * sx) - (gx * -sy + gy * sx)).abs() < 1e-14);
            let e0 = vi.0 * vi.0 + vi.1 * vi.1 + vj.0 * vj.0 + vj.1 * vj.1;
            let e1 = vi2.0 * vi2.0 + vi2.1 * vi2.1 + vj2.0 * vj2.0 + vj2.1 * vj2.1;
            // Energy loss (m = 1): (1 - alpha^2)/4 (g.sigma)^2 per pair, times 2 for sum of v^2.
            assert!((e0 - e1 - 0.5 * (1.0 - alpha * alpha) * gn * gn).abs() < 1e-13);
            assert!(((vi2.0 + vj2.0) - (vi.0 + vj.0)).abs() < 1e-15);
        }
    }

    #[test]
    fn speed2_bound_covers_the_whole_drift() {
        for &d_at in &[0.0, 0.01, 0.1, 1.0, 3.0] {
            for k in 0..360 {
                let th = k as f64 * std::f64::consts::TAU / 360.0;
                let (vx, vy) = (1.3 * th.cos(), 1.3 * th.sin());
                let b = speed2_bound(vx, vy, d_at);
                let mut best: f64 = 0.0;
                for m in 0..=200 {
                    let t = d_at * m as f64 / 200.0;
                    best = best.max((vx - t * vy).powi(2) + vy * vy);
                }
                // Attained at an endpoint, so the bound is the exact maximum.
                assert!(best <= b * (1.0 + 1e-14) && best >= b * (1.0 - 1e-14), "{d_at} {th}: {best} vs {b}");
            }
        }
    }

    #[test]
    fn lemire_indices_are_uniform() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
        for &n in &[3u32, 7, 1999] {
            let t = lemire_threshold(n);
            assert_eq!(t as u64, (1u64 << 32) % n as u64);
            let mut counts = vec![0u64; n as usize];
            let draws = 2000 * n as u64;
            let mut got = 0;
            while got < draws {
                if let Some(k) = lemire_index(rng.next_u32(), n, t) {
                    counts[k] += 1;
                    got += 1;
                }
            }
            // Pearson chi-square with n-1 dof: mean n-1, sd sqrt(2(n-1)).
            let e = draws as f64 / n as f64;
            let chi2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
            let dof = (n - 1) as f64;
            assert!((chi2 - dof).abs() < 5.0 * (2.0 * dof).sqrt() + 5.0, "n={n} chi2={chi2}");
        }
        for &n in &[3u64, 1999] {
            let t = lemire_threshold64(n);
            assert_eq!(t as u128, (1u128 << 64) % n as u128);
            let mut counts = vec![0u64; n as usize];
            let draws = 2000 * n;
            let mut got = 0;
            while got < draws {
                if let Some(k) = lemire_index64(rng.next_u64(), n, t) {
                    counts[k as usize] += 1;
                    got += 1;
                }
            }
            let e = draws as f64 / n as f64;
            let chi2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
            let dof = (n - 1) as f64;
            assert!((chi2 - dof).abs() < 5.0 * (2.0 * dof).sqrt() + 5.0, "n={n} chi2={chi2}");
        }
        assert_eq!(lemire_index64(u64::MAX, 10, lemire_threshold64(10)), Some(9));
        assert_eq!(lemire_index64(0, 10, lemire_threshold64(10)), None);
        assert_eq!(lemire_index(u32::MAX, 10, lemire_threshold(10)), Some(9));
        assert_eq!(lemire_index(0, 10, lemire_threshold(10)), None);
        // the boundary: a low product word equal to the threshold is kept (2^32 mod 3 = 1, and
        // 0xAAAAAAAB is the inverse of 3 mod 2^32: 3 x 0xAAAAAAAB = 2 x 2^32 + 1)
        assert_eq!(lemire_threshold(3), 1);
        assert_eq!(lemire_index(0xAAAA_AAAB, 3, 1), Some(2));
        assert_eq!(lemire_threshold64(3), 1);
        assert_eq!(lemire_index64(0xAAAA_AAAA_AAAA_AAAB, 3, 1), Some(2));
    }

    #[test]
    fn unit_f64_32_is_on_the_2_pow_32_lattice() {
        assert_eq!(unit_f64_32(0), 0.0);
        assert_eq!(unit_f64_32(1), 1.0 / 4_294_967_296.0);
        assert_eq!(unit_f64_32(u32::MAX), 1.0 - 1.0 / 4_294_967_296.0);
        assert_eq!(unit_f64_32(1 << 31), 0.5);
    }

    /// j from the high 32 bits (Lemire) and the acceptance uniform from the
    /// low 32 bits of the same u64: j stays uniform, the acceptance frequency
    /// is p, and the two are independent (acceptance frequency per j).
    #[test]
    fn shared_index_and_acceptance_draw() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(11);
        let n = 13u32;
        let t = lemire_threshold(n);
        let p = 0.3;
        let (mut counts, mut acc) = (vec![0u64; n as usize], vec![0u64; n as usize]);
        let draws = 260_000u64;
        let mut got = 0;
        while got < draws {
            let bits = rng.next_u64();
            if let Some(j) = lemire_index((bits >> 32) as u32, n, t) {
                counts[j] += 1;
                acc[j] += (unit_f64_32(bits as u32) < p) as u64;
                got += 1;
            }
        }
        let e = draws as f64 / n as f64;
        let chi2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
        let dof = (n - 1) as f64;
        assert!((chi2 - dof).abs() < 5.0 * (2.0 * dof).sqrt() + 5.0, "chi2={chi2}");
        let total: u64 = acc.iter().sum();
        let sd = (draws as f64 * p * (1.0 - p)).sqrt();
        assert!((total as f64 - draws as f64 * p).abs() < 5.0 * sd, "accepted {total}");
        for (&a, &c) in acc.iter().zip(&counts) {
            let sd = (c as f64 * p * (1.0 - p)).sqrt();
            assert!((a as f64 - c as f64 * p).abs() < 5.0 * sd, "accepted {a} of {c}");
        }
    }
}
