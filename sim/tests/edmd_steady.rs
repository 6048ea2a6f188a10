//! Test 4: the steady uniform shear flow of MD at n = 0.02 against the Boltzmann equation solved by
//! DSMC, at the Boltzmann collision rate and at the Enskog rate chi times it, and against the
//! Grad-type theory of the paper's Sec. IV C (`theory`, the exact route).
//!
//! DSMC has no closure error, so it separates what the Grad theory cannot: MD's T_s lies between
//! that of the Boltzmann rate and that of the Enskog rate (T_s scales as 1/rate^2: 5 % apart at
//! n = 0.02), above the latter by what the collisional transfer of momentum adds to the shear
//! heating (MD about 3 % above DSMC(chi), 2 % below DSMC(1) at alpha = 0.9 and 0.8).

mod edmd_common;
use edmd_common::*;
use sim::{Engine, RunSpec, SampleEvery};

const DENSITY: f64 = 0.02;
const SHEAR: f64 = 6.32e-3;

/// Mean and standard error over independent trajectories of (T, P~xy, P~yy, <c^4>) from the
/// kinetic moments: P~ij = sum v_i v_j / (N T), c = v / sqrt(2T).
fn steady(engine: Engine, alpha: f64, rate: f64, t0: f64) -> [(f64, f64); 5] {
    let per: Vec<[f64; 5]> = (0..6)
        .map(|seed| {
            let spec = RunSpec {
                engine,
                system: params(1000, DENSITY, alpha, SHEAR, t0),
                transient_collisions_per_particle: 50.0,
                measure_collisions_per_particle: 200.0,
                sample_every: SampleEvery::CollisionsPerParticle(1.0),
                collision_rate_factor: rate,
            };
            let tr = sim::run_trajectory(&spec, 40 + seed, &|_| {}).unwrap();
            let mut acc = [0.0; 5];
            // collisional transfer over the window: its xy part against the kinetic one
            let l2 = 1000.0 / DENSITY;
            let window = tr.samples.last().unwrap().time - tr.samples[0].time;
            let transfer_xy: f64 = tr.samples[1..].iter().map(|s| s.virial[1]).sum::<f64>() / (l2 * window);
            for s in &tr.samples {
                let m = &s.moments;
                let t = m.temperature();
                acc[0] += t;
                acc[1] += m.vxvy / (m.count * t);
                acc[2] += m.vy2 / (m.count * t);
                acc[3] += m.v4 / (m.count * 4.0 * t * t);
            }
            let n = tr.samples.len() as f64;
            let kinetic_xy = tr.samples.iter().map(|s| s.moments.vxvy).sum::<f64>() / (n * l2);
            acc[4] = transfer_xy / kinetic_xy * n;
            acc.map(|x| x / n)
        })
        .collect();
    std::array::from_fn(|k| {
        let n = per.len() as f64;
        let mean = per.iter().map(|p| p[k]).sum::<f64>() / n;
        let var = per.iter().map(|p| (p[k] - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean, (var / n).sqrt())
    })
}

#[test]
fn md_steady_state_is_the_enskog_rates_plus_the_collisional_transfer() {
    let chi = chi(DENSITY);
    let cond = theory::Conditions { density: DENSITY, shear_rate: SHEAR };
    let th = theory::Theory::new();
    for alpha in [0.9, 0.8] {
        let t_boltzmann = theory::steady_temperature(alpha, &cond).unwrap();
        let t_enskog = t_boltzmann / (chi * chi);
        let md = steady(Engine::Edmd, alpha, 1.0, t_enskog);
        let ds_chi = steady(Engine::Dsmc, alpha, chi, t_enskog);
        let ds_one = steady(Engine::Dsmc, alpha, 1.0, t_boltzmann);
        let (_, pxy_grad, pyy_grad) = th.prediction(theory::Route::Exact, alpha).unwrap().steady();
        println!(
            "alpha {alpha}: T_s MD {:.5} +- {:.1e}, DSMC(chi) {:.5} +- {:.1e}, DSMC(1) {:.5}; P~xy MD {:.4} DSMC(chi) {:.4} \
            Grad {:.4}; \
             P~yy MD {:.4} DSMC(chi) {:.4} Grad {:.4}; <c^4> MD {:.4} +- {:.1e} DSMC(chi) {:.4} +- {:.1e}",
            md[0].0,
            md[0].1,
            ds_chi[0].0,
            ds_chi[0].1,
            ds_one[0].0,
            md[1].0,
            ds_chi[1].0,
            pxy_grad,
            md[2].0,
            ds_chi[2].0,
            pyy_grad,
            md[3].0,
            md[3].1,
            ds_chi[3].0,
            ds_chi[3].1
        );
        println!(
            "  transfer/kinetic xy MD {:?} DSMC {:?}; T_md/T_dsmc(chi) - 1 = {:+.4}",
            md[4],
            ds_chi[4],
            md[0].0 / ds_chi[0].0 - 1.0
        );
        let z = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0) / (a.1 * a.1 + b.1 * b.1).sqrt();
        // DSMC: T_s scales as 1/rate^2 (the rate factor rescales time only)
        assert!((ds_one[0].0 / ds_chi[0].0 / (chi * chi) - 1.0).abs() < 0.015, "DSMC T_s against chi^2");
        // MD's T_s lies between the two rates' (resolved from both) ...
        assert!(z(md[0], ds_chi[0]) > 2.0 && z(ds_one[0], md[0]) > 2.0, "T_s: MD between DSMC(chi) and DSMC(1)");
        // ... above the Enskog rate's by the collisional transfer: with it, the shear work
        // a |P_xy| is (1 + delta) times the kinetic one, so the reduced shear rate a* solving
        // a* P~xy(a*) (1 + delta) = zeta* falls by delta / (d ln(a* P~xy)/d ln a*), a slope in
        // (2/3, 2], and T_s ~ 1/a*^2 rises by a factor in [1 + delta, 1 + 3 delta)
        let (rise, delta) = (md[0].0 / ds_chi[0].0 - 1.0, md[4].0);
        assert!(delta > 0.005 && rise > delta && rise < 3.0 * delta, "T_s rise {rise:+.4} for a transfer {delta:.4}");
        // the reduced kinetic pressure tensor and <c^4> do not depend on the rate; MD's differ from
        // the Boltzmann equation's only by the small finite-density transfer (about 1 % here)
        for (k, name) in [(1, "P~xy"), (2, "P~yy"), (3, "<c^4>")] {
            assert!((md[k].0 / ds_chi[k].0 - 1.0).abs() < 0.02, "{name}: MD {:?} DSMC {:?}", md[k], ds_chi[k]);
        }
        // and the Grad closure is close to the Boltzmann equation's: within 5 %
        assert!((ds_chi[1].0 / pxy_grad - 1.0).abs() < 0.05 && (ds_chi[2].0 / pyy_grad - 1.0).abs() < 0.05);
    }
}
