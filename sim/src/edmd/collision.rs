//! Pair kernels: contact prediction and the inelastic collision rule.

/// Time until two disks of diameter 1 at separation `r`, moving with relative
/// velocity `g` along straight lines, touch while approaching.
///
/// Round-off can leave a pair slightly overlapping: an approaching overlapping
/// pair collides at once (0), a receding one never (infinity), so overlaps
/// cannot grow and cannot trap a pair.
#[inline(always)]
pub fn contact_time(r: [f64; 2], g: [f64; 2]) -> f64 {
    let b = r[0] * g[0] + r[1] * g[1];
    let c = r[0] * r[0] + r[1] * r[1] - 1.0;
    let g2 = g[0] * g[0] + g[1] * g[1];
    let disc = b * b - g2 * c;
    // Smaller root of g2 t^2 + 2 b t + c = 0 without cancellation. Every
    // case is computed and one selected: whether a pair approaches is a coin
    // toss for the branch predictor, and mispredictions cost more than the
    // arithmetic (a meaningless root, even NaN, is never selected).
    let root = c / (disc.max(0.0).sqrt() - b);
    let t = select(disc > 0.0, root, f64::INFINITY);
    let t = select(c <= 0.0, 0.0, t);
    select(b >= 0.0, f64::INFINITY, t)
}

/// `if cond { a } else { b }` without a branch (a coin-toss condition).
#[inline(always)]
pub fn select<T>(cond: bool, a: T, b: T) -> T {
    std::hint::select_unpredictable(cond, a, b)
}

/// Velocity change of particle i (particle j gets the opposite), eq.
/// `collisionRule`: Delta V_i = -(1+alpha)/2 (sigma_hat . V_ij) sigma_hat, with
/// sigma_hat = r / |r| pointing from j to i at contact.
#[inline]
pub fn collision_impulse(r: [f64; 2], g: [f64; 2], alpha: f64) -> [f64; 2] {
    let r2 = r[0] * r[0] + r[1] * r[1];
    let gn = (r[0] * g[0] + r[1] * g[1]) / r2; // (sigma_hat . g) / |r|
    let k = -0.5 * (1.0 + alpha) * gn;
    [k * r[0], k * r[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_contact_and_restitution() {
        // distance 3 along x, closing speed 2: touch after (3-1)/2 = 1
        let t = contact_time([3.0, 0.0], [-2.0, 0.0]);
        assert!((t - 1.0).abs() < 1e-15);
        let dv = collision_impulse([1.0, 0.0], [-2.0, 0.0], 0.8);
        // normal relative velocity -2 -> +1.6 = -alpha * (-2)
        let g_after = -2.0 + 2.0 * dv[0];
        assert!((g_after - 1.6).abs() < 1e-15);
        assert_eq!(dv[1], 0.0);
    }

    #[test]
    fn grazing_and_receding_miss() {
        assert!(contact_time([3.0, 1.0], [-1.0, 0.0]).is_infinite());
        assert!(contact_time([3.0, 0.999], [-1.0, 0.0]).is_finite());
        assert!(contact_time([3.0, 0.0], [1.0, 0.0]).is_infinite());
    }

    /// The branch-free form against the plain textbook one, bit for bit.
    #[test]
    fn branch_free_contact_time_equals_the_plain_form() {
        fn plain(r: [f64; 2], g: [f64; 2]) -> f64 {
            let b = r[0] * g[0] + r[1] * g[1];
            if b >= 0.0 {
                return f64::INFINITY;
            }
            let c = r[0] * r[0] + r[1] * r[1] - 1.0;
            if c <= 0.0 {
                return 0.0;
            }
            let g2 = g[0] * g[0] + g[1] * g[1];
            let disc = b * b - g2 * c;
            if disc <= 0.0 {
                return f64::INFINITY;
            }
            c / (disc.sqrt() - b)
        }
        let mut rnd = crate::edmd::test_uniform(7);
        for k in 0..200_000 {
            let r = [(rnd() - 0.5) * 8.0, (rnd() - 0.5) * 8.0];
            let g = if k % 1000 == 0 { [0.0, 0.0] } else { [rnd() - 0.5, rnd() - 0.5] };
            assert_eq!(contact_time(r, g).to_bits(), plain(r, g).to_bits(), "{r:?} {g:?}");
        }
        // a disk against itself (zero separation and relative velocity) never collides
        assert!(contact_time([0.0, 0.0], [0.0, 0.0]).is_infinite());
        assert!(contact_time([-0.0, 0.0], [0.0, -0.0]).is_infinite());
    }

    #[test]
    fn overlap_approaching_now_receding_never() {
        assert_eq!(contact_time([0.999, 0.0], [-1.0, 0.0]), 0.0);
        assert!(contact_time([0.999, 0.0], [1.0, 0.0]).is_infinite());
    }

    #[test]
    fn impulse_conserves_tangential_velocity_and_energy_at_alpha_one() {
        let r = [0.6, 0.8];
        let g = [-1.3, 0.2];
        let dv = collision_impulse(r, g, 1.0);
        let g2 = [g[0] + 2.0 * dv[0], g[1] + 2.0 * dv[1]];
        let t = [-0.8, 0.6];
        let tan = |v: [f64; 2]| v[0] * t[0] + v[1] * t[1];
        assert!((tan(g) - tan(g2)).abs() < 1e-15);
        let e = |v: [f64; 2]| v[0] * v[0] + v[1] * v[1];
        assert!((e(g) - e(g2)).abs() < 1e-14);
    }
}
