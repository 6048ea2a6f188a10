//! The `measured` theory route from a run's final velocities ([`theory::measured`]): per
//! trajectory, totals of the one-particle moments and of the pair estimate of T_ij in the raw
//! velocities; over the ensemble, the scaling to c = V/v_s with the measured v_s, and B_ij(0) of
//! eq. `defB` from the correlation system. [`estimate`] is a function of summed totals, so the
//! jackknife over trajectories gives its errors.

use theory::collision::b_fn;
use theory::measured::{MeasuredInputs, measured_b0, measured_steady, neighbour_pairs, steady_residuals, t_estimate};

/// Pair partners per particle in the T_ij estimate: its statistical error is then well below the
/// snapshot-to-snapshot spread, at a cost linear in N.
pub const PAIRS_PER_PARTICLE: usize = 8;

/// Degree of b_i = (1, c², c_x c_y, c_y²) in the velocity.
const DEGREE: [i32; 4] = [0, 2, 2, 2];

/// Output names of [`estimate`], in order: the six B_ij(0), the six C_ij, then the diagnostics of
/// the measured steady state: ζ_s = −T_12; a_s from the energy balance and as imposed by the run
/// (a / (n_eff v_s), an independent check of the T_ij normalisation against the simulation); the
/// xy and yy balances of the Grad model ([`theory::measured::steady_residuals`]); and T_13 over
/// its steady-state identity a_s P_yy / 2.
pub const NAMES: [&str; 18] = [
    "B22_0",
    "B23_0",
    "B24_0",
    "B33_0",
    "B34_0",
    "B44_0",
    "C22",
    "C23",
    "C24",
    "C33",
    "C34",
    "C44",
    "zeta_s",
    "a_s",
    "a_s_imposed",
    "grad_residual_xy",
    "grad_residual_yy",
    "T13_over_identity",
];
/// The B_ij(0) and C_ij among [`NAMES`].
pub const ROUTE_OUTPUTS: usize = 12;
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

/// [`NAMES`] of the `measured` route; NaN where the system has no solution. `shear_per_density`
/// is a / n_eff of the run (n_eff = n (N − 1)/N, the density a DSMC particle's partners have).
pub fn estimate(alpha: f64, totals: &[f64], shear_per_density: f64) -> Vec<f64> {
    let inp = inputs(totals);
    let st = measured_steady(alpha, &inp);
    let (rxy, ryy) = steady_residuals(&st);
    let v_s = (totals[3] / totals[0]).sqrt();
    let diagnostics = [st.zeta.re, st.a.re, shear_per_density / v_s, rxy, ryy, inp.t[0][2] / (0.5 * st.a.re * inp.pyy)];
    let route: Vec<f64> = match measured_b0(alpha, &inp) {
        Ok(b) => PAIRS.iter().map(|&(i, j)| b[i][j]).chain(PAIRS.iter().map(|&(i, j)| b[i][j] - inp.moments[i][j])).collect(),
        Err(_) => vec![f64::NAN; ROUTE_OUTPUTS],
    };
    route.into_iter().chain(diagnostics).collect()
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
        let (a, b) = (estimate(0.8, &snapshot_totals(&v, 0.8), 1.0), estimate(0.8, &snapshot_totals(&w, 0.8), 3.0));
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

    /// Two identities of the Boltzmann steady state that the route does not impose, on real DSMC
    /// snapshots: the shear rate from the energy balance (ζ_s = −T_12 over −P_xy) equals the
    /// imposed a / (n_eff v_s), and T_13 equals a_s P_yy / 2. A wrong normalisation of the
    /// kernel or of the scaling to v_s breaks both.
    #[test]
    fn dsmc_snapshots_satisfy_the_steady_state_identities() {
        use sim::{Engine, RunSpec, SampleEvery, SystemParams};
        let (alpha, n, density, shear) = (0.8, 1000, 0.02, 6.32e-3);
        let cond = theory::Conditions { density, shear_rate: shear };
        let spec = RunSpec {
            engine: Engine::Dsmc,
            system: SystemParams {
                n_particles: n,
                density,
                alpha,
                shear_rate: shear,
                initial_temperature: theory::steady_temperature(alpha, &cond).unwrap(),
                initial_stress: None,
            },
            transient_collisions_per_particle: 40.0,
            measure_collisions_per_particle: 2.0,
            sample_every: SampleEvery::CollisionsPerParticle(1.0),
            collision_rate_factor: 1.0,
        };
        let totals: Vec<Vec<f64>> = (0..12)
            .map(|seed| snapshot_totals(&sim::dsmc::run_with_final_velocities(&spec, seed, &|_| {}).unwrap().1, alpha))
            .collect();
        let per_density = shear / (density * (n as f64 - 1.0) / n as f64);
        let jk = stats::jackknife(&totals, None, &|t: &[f64]| estimate(alpha, t, per_density)).unwrap();
        let at = |name: &str| NAMES.iter().position(|x| *x == name).unwrap();
        let (a, ai, t13) = (at("a_s"), at("a_s_imposed"), at("T13_over_identity"));
        let se = (jk.stderr[a].powi(2) + jk.stderr[ai].powi(2)).sqrt();
        assert!((jk.value[a] - jk.value[ai]).abs() < 4.0 * se, "a_s {} vs {} (+- {se})", jk.value[a], jk.value[ai]);
        assert!(se < 0.02 * jk.value[ai], "resolved to 2 %: {se}");
        assert!(
            (jk.value[t13] - 1.0).abs() < 4.0 * jk.stderr[t13] && jk.stderr[t13] < 0.05,
            "T_13 identity {} +- {}",
            jk.value[t13],
            jk.stderr[t13]
        );
        assert!(jk.value[..ROUTE_OUTPUTS].iter().all(|x| x.is_finite()));
    }
}
