//! The initial velocities, shared by both engines.

use crate::params::InitialStress;
use rand::RngExt;
use rand_distr::StandardNormal;

/// N peculiar velocities with zero total momentum and, exactly, the temperature `temperature`
/// (T = sum V^2 / (2N), m = 1): an isotropic Maxwellian, or with `stress` a Gaussian whose
/// sample covariance is exactly `temperature` times [`InitialStress::covariance`]. Both draw
/// the same normal deviates, (x, y) per particle.
pub fn velocities<R: rand::Rng>(n: usize, temperature: f64, stress: Option<InitialStress>, rng: &mut R) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> =
        (0..n).map(|_| [rng.sample::<f64, _>(StandardNormal), rng.sample::<f64, _>(StandardNormal)]).collect();
    let (mx, my) = v.iter().fold((0.0, 0.0), |(a, b), u| (a + u[0], b + u[1]));
    let (mx, my) = (mx / n as f64, my / n as f64);
    let mut e = 0.0;
    for u in &mut v {
        u[0] -= mx;
        u[1] -= my;
        e += u[0] * u[0] + u[1] * u[1];
    }
    let isotropic = |v: &mut Vec<[f64; 2]>| {
        let scale = if e > 0.0 { (2.0 * n as f64 * temperature / e).sqrt() } else { 0.0 };
        for u in v {
            u[0] *= scale;
            u[1] *= scale;
        }
    };
    match stress {
        None => isotropic(&mut v),
        Some(st) => {
            // v -> L_target L_sample^-1 v: the sample covariance becomes the target's exactly
            let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
            for u in &v {
                sxx += u[0] * u[0];
                sxy += u[0] * u[1];
                syy += u[1] * u[1];
            }
            let nf = n as f64;
            let sample = cholesky([sxx / nf, sxy / nf, syy / nf]);
            let [cxx, cxy, cyy] = st.covariance();
            let target = cholesky([temperature * cxx, temperature * cxy, temperature * cyy]);
            let (Some([a, b, c]), Some([p, q, r])) = (sample, target) else {
                // the centred velocities span one direction only (N = 2): isotropic instead
                isotropic(&mut v);
                return v;
            };
            for u in &mut v {
                // z = L_sample^-1 u (lower triangular [[a, 0], [b, c]]), then L_target z
                let z0 = u[0] / a;
                let z1 = (u[1] - b * z0) / c;
                u[0] = p * z0;
                u[1] = q * z0 + r * z1;
            }
        }
    }
    v
}

/// The Cholesky factor [l00, l10, l11] of the symmetric 2x2 matrix [xx, xy, yy]; None unless
/// positive definite beyond round-off (the centred velocities of N = 2 span one direction, and
/// their covariance is singular up to a rounding error of either sign).
fn cholesky([xx, xy, yy]: [f64; 3]) -> Option<[f64; 3]> {
    let a = xx.sqrt();
    let b = xy / a;
    let c2 = yy - b * b;
    (xx > 0.0 && c2 > 1e-12 * yy).then(|| [a, b, c2.sqrt()])
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn moments(v: &[[f64; 2]]) -> ([f64; 2], [f64; 3]) {
        let n = v.len() as f64;
        let m = v.iter().fold([0.0, 0.0], |a, u| [a[0] + u[0], a[1] + u[1]]);
        let c = v.iter().fold([0.0; 3], |a, u| [a[0] + u[0] * u[0], a[1] + u[0] * u[1], a[2] + u[1] * u[1]]);
        ([m[0] / n, m[1] / n], [c[0] / n, c[1] / n, c[2] / n])
    }

    #[test]
    fn an_isotropic_start_has_the_temperature_exactly() {
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
        let v = velocities(500, 0.3, None, &mut rng);
        let (m, c) = moments(&v);
        assert!(m[0].abs() < 1e-15 && m[1].abs() < 1e-15);
        assert!(((c[0] + c[2]) / 2.0 / 0.3 - 1.0).abs() < 1e-13);
    }

    #[test]
    fn a_stressed_start_has_the_pressure_tensor_exactly() {
        let st = InitialStress { xy: -0.46, yy: 0.66 };
        // the paper's scale, and a temperature far below it (the singularity test is relative)
        for t in [1e-9, 0.014] {
            let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
            let v = velocities(2000, t, Some(st), &mut rng);
            let (m, c) = moments(&v);
            assert!(m[0].abs() < 1e-15 && m[1].abs() < 1e-15, "zero momentum: {m:?}");
            let want = st.covariance().map(|x| t * x);
            for k in 0..3 {
                assert!((c[k] / want[k] - 1.0).abs() < 1e-12, "T = {t}, element {k}: {} against {}", c[k], want[k]);
            }
        }
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
        let v = velocities(2000, 0.014, Some(st), &mut rng);
        let want = st.covariance().map(|x| 0.014 * x);
        // the same normal deviates as the isotropic start, mapped by lower-triangular factors with
        // positive diagonals: x keeps its sign, and y keeps the part not explained by x
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
        let iso = velocities(2000, 0.014, None, &mut rng);
        assert!(iso.iter().zip(&v).all(|(a, b)| (a[0] > 0.0) == (b[0] > 0.0)), "x keeps its sign (L00 > 0)");
        let (m, c) = moments(&iso);
        let slope = c[1] / c[0];
        let resid = |u: &[f64; 2], k: f64| u[1] - m[1] - k * (u[0] - m[0]);
        let k_new = want[1] / want[0];
        let agree = iso.iter().zip(&v).filter(|(a, b)| (resid(a, slope) > 0.0) == (resid(b, k_new) > 0.0)).count();
        assert_eq!(agree, v.len(), "y's own part keeps its sign (L11 > 0)");
    }

    /// Two disks have centred velocities along one line: no covariance to reshape, so the start
    /// is isotropic, finite and at the temperature asked for.
    #[test]
    fn two_disks_fall_back_to_an_isotropic_start() {
        for seed in 0..200 {
            let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
            let v = velocities(2, 0.5, Some(InitialStress { xy: -0.3, yy: 0.8 }), &mut rng);
            let (_, c) = moments(&v);
            assert!(v.iter().flatten().all(|x| x.is_finite()), "seed {seed}: {v:?}");
            assert!(((c[0] + c[2]) / 2.0 / 0.5 - 1.0).abs() < 1e-12, "seed {seed}: {c:?}");
        }
    }
}
