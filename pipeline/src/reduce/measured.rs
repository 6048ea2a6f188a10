//! The `measured` theory route from a run's final velocities ([`theory::measured`]): per
//! trajectory, totals of the one-particle moments and of the pair estimate of T_ij in the raw
//! velocities; over the ensemble, the scaling to c = V/v_s with the measured v_s, and B_ij(0) of
//! eq. `defB` from the correlation system. [`estimate`] is a function of summed totals, so the
//! jackknife over trajectories gives its errors.

use theory::collision::b_fn;
use theory::measured::{MeasuredInputs, measured_b0, neighbour_pairs, t_estimate};

/// Pair partners per particle in the T_ij estimate: its statistical error is then well below the
/// snapshot-to-snapshot spread, at a cost linear in N.
pub const PAIRS_PER_PARTICLE: usize = 8;

/// Degree of b_i = (1, c², c_x c_y, c_y²) in the velocity.
const DEGREE: [i32; 4] = [0, 2, 2, 2];

/// Output names of [`estimate`], in order: the six B_ij(0), then the six C_ij.
pub const NAMES: [&str; 12] = ["B22_0", "B23_0", "B24_0", "B33_0", "B34_0", "B44_0", "C22", "C23", "C24", "C33", "C34", "C44"];
const PAIRS: [(usize, usize); 6] = [(1, 1), (1, 2), (1, 3), (2, 2), (2, 3), (3, 3)];

/// Number of totals per trajectory: particles, snapshots, Σ b_i b_j (16), Σ T_ij (16).
pub const TOTALS: usize = 34;

/// One snapshot's totals, velocities in simulation units (the scaling to v_s is in [`estimate`]).
pub fn snapshot_totals(v: &[[f64; 2]], alpha: f64) -> Vec<f64> {
    let mut out = vec![0.0; TOTALS];
    out[0] = v.len() as f64;
    out[1] = 1.0;
    for x in v {
        let b: [f64; 4] = std::array::from_fn(|i| b_fn(i, x[0], x[1]));
        for i in 0..4 {
            for j in 0..4 {
                out[2 + 4 * i + j] += b[i] * b[j];
            }
        }
    }
    let pairs = neighbour_pairs(v.len(), PAIRS_PER_PARTICLE);
    let c: Vec<(f64, f64)> = v.iter().map(|x| (x[0], x[1])).collect();
    let t = t_estimate(&c, &pairs, alpha);
    for i in 0..4 {
        for j in 0..4 {
            out[18 + 4 * i + j] = t[i][j];
        }
    }
    out
}

/// The inputs in units of v_s (⟨c²⟩ = 1) from summed totals.
pub fn inputs(totals: &[f64]) -> MeasuredInputs {
    let (n, snapshots) = (totals[0], totals[1]);
    let v2 = totals[2 + 1] / n; // Σ b_1 b_2 = Σ V²
    let scale = |k: i32| v2.powf(-0.5 * k as f64);
    let moments: [[f64; 4]; 4] =
        std::array::from_fn(|i| std::array::from_fn(|j| totals[2 + 4 * i + j] / n * scale(DEGREE[i] + DEGREE[j])));
    let t =
        std::array::from_fn(|i| std::array::from_fn(|j| totals[18 + 4 * i + j] / snapshots * scale(1 + DEGREE[i] + DEGREE[j])));
    MeasuredInputs { t, pxy: 2.0 * moments[0][2], pyy: 2.0 * moments[0][3], moments }
}

/// B_ij(0) and C_ij ([`NAMES`]) of the `measured` route; NaN where the system has no solution.
pub fn estimate(alpha: f64, totals: &[f64]) -> Vec<f64> {
    let inp = inputs(totals);
    match measured_b0(alpha, &inp) {
        Ok(b) => PAIRS.iter().map(|&(i, j)| b[i][j]).chain(PAIRS.iter().map(|&(i, j)| b[i][j] - inp.moments[i][j])).collect(),
        Err(_) => vec![f64::NAN; NAMES.len()],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_is_scale_free_and_sums_like_totals() {
        // velocities in any unit give the same route: c = V / v_s
        // a sheared cloud (P_xy < 0), so the measured steady state has a_s > 0
        let v: Vec<[f64; 2]> = (0..300)
            .map(|k| {
                let vy = (k * 53 % 97) as f64 / 48.0 - 1.0;
                [((k * 37 % 101) as f64 / 50.0 - 1.0) * 1.3 - 0.4 * vy, vy]
            })
            .collect();
        let w: Vec<[f64; 2]> = v.iter().map(|x| [3.0 * x[0], 3.0 * x[1]]).collect();
        let (a, b) = (estimate(0.8, &snapshot_totals(&v, 0.8)), estimate(0.8, &snapshot_totals(&w, 0.8)));
        for (x, y) in a.iter().zip(&b) {
            assert!(x.is_finite() && (x - y).abs() < 1e-9 * (1.0 + x.abs()), "{x} vs {y}");
        }
        let inp = inputs(&snapshot_totals(&w, 0.8));
        assert!((inp.moments[1][0] - 1.0).abs() < 1e-12, "<c^2> = 1");
        // B_ij(0) = moment + C_ij, element by element
        for (k, &(i, j)) in PAIRS.iter().enumerate() {
            assert!((a[k] - a[6 + k] - inp.moments[i][j]).abs() < 1e-12);
        }
    }
}
