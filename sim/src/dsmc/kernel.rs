//! Pure kernels of the DSMC engine: the binary collision rule (eq.
//! `collisionRule`) with the hard-disk weighting of the impact direction,
//! the majorant of the relative speed under the shear drift, and unbiased
//! index sampling. No state, no allocation; each piece is tested below.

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
    let cos2 = 1.0 - u * u;
    let sincos = u * cos2.sqrt();
    // (g.sigma) sigma = cos^2 g + sin cos g_perp, with g_perp = (-gy, gx).
    (
        half_one_plus_alpha * (cos2 * gx - sincos * gy),
        half_one_plus_alpha * (cos2 * gy + sincos * gx),
    )
}

/// Largest factor by which the drift `dV_x/dt = -a V_y` can stretch any
/// velocity in a time tau: the largest singular value of [[1, -a tau], [0, 1]].
#[inline]
pub fn shear_stretch(a_tau: f64) -> f64 {
    let h = 0.5 * a_tau.abs();
    h + (1.0 + h * h).sqrt()
}

/// Unbiased uniform integer in [0, n) from 32 random bits (Lemire's method).
/// Returns `None` for the rare rejected draws (probability < n / 2^32);
/// `threshold` must be `lemire_threshold(n)`.
#[inline(always)]
pub fn lemire_index(bits: u32, n: u32, threshold: u32) -> Option<usize> {
    let m = bits as u64 * n as u64;
    if (m as u32) < threshold {
        None
    } else {
        Some((m >> 32) as usize)
    }
}

/// `2^32 mod n`: draws whose low product word falls below it are rejected.
pub fn lemire_threshold(n: u32) -> u32 {
    n.wrapping_neg() % n
}

/// Uniform f64 in [0, 1) from the 53 high bits of a u64.
#[inline(always)]
pub fn unit_f64(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Enskog contact value of the pair correlation for hard disks (Henderson):
/// chi(phi) = (1 - 7 phi / 16) / (1 - phi)^2. Used as `collision_rate_factor`
/// it gives the DSMC the collision frequency of a dense gas at packing
/// fraction phi (about 2.5% more collisions at n = 0.02).
pub fn enskog_chi_2d(packing_fraction: f64) -> f64 {
    let phi = packing_fraction;
    (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi))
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
    fn shear_stretch_bounds_every_direction() {
        for &at in &[0.0, 0.01, 0.2, 1.0, 3.0] {
            let s = shear_stretch(at);
            let mut best: f64 = 0.0;
            for k in 0..20000 {
                let th = k as f64 * std::f64::consts::TAU / 20000.0;
                let (vx, vy) = (th.cos(), th.sin());
                best = best.max(((vx - at * vy).powi(2) + vy * vy).sqrt());
            }
            assert!(best <= s * (1.0 + 1e-12) && best > s * (1.0 - 1e-6), "{at}: {best} vs {s}");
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
        assert_eq!(lemire_index(u32::MAX, 10, lemire_threshold(10)), Some(9));
        assert_eq!(lemire_index(0, 10, lemire_threshold(10)), None);
    }

    #[test]
    fn enskog_factor_at_the_paper_density() {
        let phi = 0.02 * std::f64::consts::PI / 4.0;
        let chi = enskog_chi_2d(phi);
        // Series chi = 1 + 25/16 phi + O(phi^2); the house note quotes ~2.5%.
        assert!((chi - 1.0 - 25.0 / 16.0 * phi).abs() < 3.0 * phi * phi);
        assert!((chi - 1.025).abs() < 0.001);
    }
}
