//! Validation of the DSMC engine against exact results of the homogeneous
//! Boltzmann dynamics (elastic equilibrium, energy identity, scaling laws)
//! and against the kinetic-theory approximations the paper uses (Haff's law
//! with the Sonine cooling rate; the Grad steady shear flow of Sec. IV C).
//!
//! Statistical tolerances are a few standard errors estimated from
//! independent trajectories; the theory tolerances bound the known accuracy
//! of the approximations and the printed deviations are the measurement.

use sim::{Engine, RunSpec, SampleEvery, SystemParams, Trajectory};

fn spec(n: usize, alpha: f64, shear: f64, t0: f64, transient: f64, measure: f64, every: SampleEvery) -> RunSpec {
    RunSpec {
        engine: Engine::Dsmc,
        system: SystemParams {
            n_particles: n,
            density: 0.02,
            alpha,
            shear_rate: shear,
            initial_temperature: t0,
            initial_stress: None,
        },
        transient_collisions_per_particle: transient,
        measure_collisions_per_particle: measure,
        sample_every: every,
        collision_rate_factor: 1.0,
    }
}

fn run(s: &RunSpec, seed: u64) -> Trajectory {
    sim::run_trajectory(s, seed, &|_| {}).expect("dsmc run")
}

/// Density seen by one particle: N - 1 partners in the area N / n.
fn n_eff(s: &RunSpec) -> f64 {
    let n = s.system.n_particles as f64;
    s.system.density * (n - 1.0) / n
}

fn mean_sem(x: &[f64]) -> (f64, f64) {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let v = x.iter().map(|y| (y - m).powi(2)).sum::<f64>() / (x.len() as f64 - 1.0);
    (m, (v / x.len() as f64).sqrt())
}

/// Steady USF of the paper's Sec. IV C (d = 2), written from its
/// ingredients: zeta_s, z, Grad's beta, a_s, P_xy, P_yy and T_s = v_s^2/2.
struct GradSteadyState {
    temperature: f64,
    pxy: f64,
    pyy: f64,
}

fn grad_steady_state(alpha: f64, density: f64, shear: f64) -> GradSteadyState {
    let d = 2.0;
    let pi = std::f64::consts::PI;
    let gamma_half_d = 1.0; // Gamma(d/2) = Gamma(1)
    let zeta = 2f64.sqrt() * pi.sqrt() * (1.0 - alpha * alpha) / (d * gamma_half_d);
    let z = 8.0 * pi.sqrt() / (2f64.sqrt() * (d + 2.0) * gamma_half_d);
    let beta = 0.5 * (1.0 + alpha) * (1.0 - (d - 1.0) * (1.0 - alpha) / (2.0 * d));
    let a_s = z * (d * zeta / (2.0 * z * beta)).sqrt() * (beta + zeta / z);
    let lambda = 1.0 / density;
    let v_s = lambda * shear / a_s;
    GradSteadyState { temperature: 0.5 * v_s * v_s, pxy: -d * zeta / (2.0 * a_s), pyy: beta / (beta + zeta / z) }
}

#[test]
fn grad_steady_state_satisfies_its_balance_equations() {
    // Stationary eqs. ceq1-ceq3 in reduced units (time in lambda/v_s):
    // zeta + (2/d) a Pxy = 0; (beta z + zeta) Pxy + a Pyy = 0; (beta z + zeta) Pyy = beta z.
    for &alpha in &[0.6, 0.8, 0.9, 0.99] {
        let pi = std::f64::consts::PI;
        let zeta = (2.0 * pi).sqrt() * (1.0 - alpha * alpha) / 2.0;
        let z = (2.0 * pi).sqrt();
        let beta = 0.5 * (1.0 + alpha) * (1.0 - (1.0 - alpha) / 4.0);
        let ss = grad_steady_state(alpha, 0.02, 6.32e-3);
        let a = 0.02f64.recip() * 6.32e-3 / (2.0 * ss.temperature).sqrt();
        // yy, then xy, then energy with the xy balance's P_xy (P_xy = -zeta/a by definition
        // would make the energy balance hold whatever a is)
        assert!(((beta * z + zeta) * ss.pyy - beta * z).abs() < 1e-12);
        let pxy_from_xy = -a * ss.pyy / (beta * z + zeta);
        assert!((zeta + a * pxy_from_xy).abs() < 1e-12, "a_s closes the energy balance");
        assert!((ss.pxy - pxy_from_xy).abs() < 1e-12);
    }
}

#[test]
fn reproducible_from_seed() {
    let s = spec(300, 0.9, 6.32e-3, 0.07, 5.0, 10.0, SampleEvery::CollisionsPerParticle(1.0));
    let (a, b, c) = (run(&s, 11), run(&s, 11), run(&s, 12));
    assert_eq!(a, b);
    assert_ne!(a.samples.last(), c.samples.last());
}

#[test]
fn sampling_schedules() {
    let n = 400;
    let s = spec(n, 0.9, 6.32e-3, 0.07, 3.0, 20.0, SampleEvery::CollisionsPerParticle(0.5));
    let t = run(&s, 1);
    assert_eq!(t.samples.len(), 41);
    for (k, x) in t.samples.iter().enumerate() {
        assert_eq!(x.collisions, (k as u64) * (n as u64) / 4);
        assert_eq!(x.moments.count, n as f64);
        assert_eq!(x.virial, [0.0; 3]);
    }
    assert_eq!(t.stats.collisions, 23 * n as u64 / 2);
    assert!(t.stats.events > t.stats.collisions);
    let dt = 7.5;
    let s = spec(n, 0.9, 6.32e-3, 0.07, 3.0, 20.0, SampleEvery::Time(dt));
    let t = run(&s, 2);
    for (k, x) in t.samples.iter().enumerate() {
        assert!((x.time - k as f64 * dt).abs() < 1e-9 * (1.0 + x.time), "{} vs {}", x.time, k as f64 * dt);
    }
    let last = t.samples.last().unwrap();
    assert!(last.time <= t.stats.total_time - t.stats.transient_time);
    assert!(last.time + dt > t.stats.total_time - t.stats.transient_time);
}

#[test]
fn invalid_parameters_are_rejected() {
    let mut s = spec(100, 0.9, 0.0, 1.0, 0.0, 1.0, SampleEvery::Time(1.0));
    s.system.alpha = 1.5;
    assert!(sim::dsmc::run(&s, 0, &|_| {}).is_err());
}

/// Elastic equilibrium: the Maxwellian is exact, so the collision frequency
/// per particle is 2 n sigma sqrt(pi T / m) and <V^4>/<V^2>^2 = 2 (d = 2);
/// energy is conserved to rounding.
#[test]
fn elastic_equilibrium_collision_frequency() {
    let s = spec(2000, 1.0, 0.0, 1.0, 0.0, 400.0, SampleEvery::CollisionsPerParticle(2.0));
    let mut nus = Vec::new();
    let mut kurt = Vec::new();
    for seed in 0..8 {
        let t = run(&s, seed);
        for x in &t.samples {
            assert!((x.moments.temperature() - 1.0).abs() < 1e-10);
        }
        let last = t.samples.last().unwrap();
        nus.push(2.0 * last.collisions as f64 / (2000.0 * last.time));
        let (v4, v2, c) =
            t.samples.iter().fold((0.0, 0.0, 0.0), |a, x| (a.0 + x.moments.v4, a.1 + x.moments.v2, a.2 + x.moments.count));
        kurt.push((v4 / c) / (v2 / c).powi(2));
    }
    let expect = 2.0 * n_eff(&s) * std::f64::consts::PI.sqrt();
    let (nu, se) = mean_sem(&nus);
    println!("elastic collision frequency {nu:.6} +- {se:.6}, Boltzmann {expect:.6}");
    // Poisson counting alone gives 1/sqrt(3.2e6) = 0.06%; allow 0.3%.
    assert!((nu / expect - 1.0).abs() < 0.003, "nu = {nu} vs {expect}");
    let (k, kse) = mean_sem(&kurt);
    // Fixed energy and momentum make it 2 D/(D + 2), D = 2(N - 1), i.e. 1.999.
    // One sample has sd sqrt(320/N)/4 = 0.1; 8 x 200 nearly independent
    // samples give 0.0025, so 0.01 is 4 sd.
    let d = 2.0 * (2000.0 - 1.0);
    println!("<V^4>/<V^2>^2 = {k:.5} +- {kse:.5} (microcanonical Maxwell: {:.5})", 2.0 * d / (d + 2.0));
    assert!((k - 2.0 * d / (d + 2.0)).abs() < 0.01);
}

/// Exact energy identity of the shear drift: with alpha = 1,
/// dT/dt = -(a/N) sum_k V_x V_y. Integrated by the trapezoidal rule on a
/// fine time grid, its error is O(dt^2) and far below the tolerance.
#[test]
fn elastic_viscous_heating_identity() {
    let a = 0.02;
    let s = spec(1000, 1.0, a, 1.0, 0.0, 40.0, SampleEvery::Time(0.05));
    let t = run(&s, 3);
    let xs = &t.samples;
    let mut heat = 0.0;
    for w in xs.windows(2) {
        let f0 = w[0].moments.vxvy / w[0].moments.count;
        let f1 = w[1].moments.vxvy / w[1].moments.count;
        heat += -a * 0.5 * (f0 + f1) * (w[1].time - w[0].time);
    }
    let dtemp = xs.last().unwrap().moments.temperature() - xs[0].moments.temperature();
    println!("elastic shear heating: dT = {dtemp:.6}, -a int <VxVy> dt = {heat:.6}");
    assert!(dtemp > 0.05, "the gas must heat up");
    assert!((dtemp - heat).abs() < 2e-3 * dtemp, "{dtemp} vs {heat}");
}

/// Haff's law for the homogeneous cooling state: T^{-1/2} grows linearly,
/// with slope zeta(T)/(2 sqrt T) = (1 - alpha^2) sqrt(pi) n sigma (1 + 3 a2 / 16) / 2,
/// a2 the Sonine (van Noije-Ernst) kurtosis coefficient of the HCS.
#[test]
fn haff_law() {
    let alpha: f64 = 0.9;
    let s = spec(4000, alpha, 0.0, 1.0, 0.0, 80.0, SampleEvery::CollisionsPerParticle(1.0));
    let a2 = 16.0 * (1.0 - alpha) * (1.0 - 2.0 * alpha * alpha)
        / (9.0 + 24.0 * 2.0 - alpha * (41.0 - 8.0 * 2.0) + 30.0 * alpha * alpha * (1.0 - alpha));
    let k_maxwell = (1.0 - alpha * alpha) * std::f64::consts::PI.sqrt() * n_eff(&s) / 2.0;
    let k_sonine = k_maxwell * (1.0 + 3.0 * a2 / 16.0);
    let mut slopes = Vec::new();
    for seed in 0..12 {
        let t = run(&s, 100 + seed);
        // Skip 10 collisions per particle: the Maxwellian start relaxes to the HCS.
        let pts: Vec<(f64, f64)> = t.samples.iter().skip(10).map(|x| (x.time, x.moments.temperature().powf(-0.5))).collect();
        let m = pts.len() as f64;
        let (mx, my) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0 / m, a.1 + p.1 / m));
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        slopes.push(sxy / sxx);
    }
    let (k, se) = mean_sem(&slopes);
    println!(
        "Haff slope {k:.7} +- {se:.7}; Sonine {k_sonine:.7} (a2 = {a2:.5}, dev {:+.3}%); Maxwellian {k_maxwell:.7} (dev {:+.3}%)",
        100.0 * (k / k_sonine - 1.0),
        100.0 * (k / k_maxwell - 1.0)
    );
    // Sonine a2 is accurate to ~20% at alpha = 0.9, i.e. 0.1% in the rate.
    assert!((k / k_sonine - 1.0).abs() < 0.002 + 4.0 * se / k, "slope {k} vs {k_sonine}");
    // The Maxwellian rate misses the 3 a2/16 = -0.5% correction: the data must see it.
    assert!(k < k_maxwell * (1.0 - 0.002), "slope {k} not below the Maxwellian {k_maxwell}");
}

struct Steady {
    temperature: (f64, f64),
    pxy: (f64, f64),
    pyy: (f64, f64),
}

fn steady_usf(alpha: f64, rate_factor: f64, trajectories: u64) -> Steady {
    let shear = 6.32e-3;
    let mut s = spec(2000, alpha, shear, 0.0, 60.0, 300.0, SampleEvery::CollisionsPerParticle(1.0));
    s.system.initial_temperature = grad_steady_state(alpha, s.system.density, shear).temperature;
    s.collision_rate_factor = rate_factor;
    let (mut ts, mut pxy, mut pyy) = (Vec::new(), Vec::new(), Vec::new());
    for seed in 0..trajectories {
        let t = run(&s, 1000 + seed);
        let (v2, vxvy, vy2, c) = t.samples.iter().fold((0.0, 0.0, 0.0, 0.0), |a, x| {
            (a.0 + x.moments.v2, a.1 + x.moments.vxvy, a.2 + x.moments.vy2, a.3 + x.moments.count)
        });
        let temp = v2 / (2.0 * c);
        ts.push(temp);
        pxy.push(vxvy / c / temp);
        pyy.push(vy2 / c / temp);
    }
    Steady { temperature: mean_sem(&ts), pxy: mean_sem(&pxy), pyy: mean_sem(&pyy) }
}

/// Steady USF against the Grad steady state of Sec. IV C. Grad's solution is
/// an approximation; DSMC solves the Boltzmann equation exactly, so the
/// bounds below are the expected accuracy of Grad's moment method at these
/// alpha (a few percent), not statistical tolerances.
#[test]
fn steady_shear_flow_against_grad() {
    for &(alpha, tol_t, tol_xy, tol_yy) in &[(0.9, 0.06, 0.05, 0.03), (0.8, 0.08, 0.06, 0.04)] {
        let st = steady_usf(alpha, 1.0, 6);
        let mut s = spec(2000, alpha, 6.32e-3, 1.0, 0.0, 1.0, SampleEvery::Time(1.0));
        s.system.density = n_eff(&s);
        let g = grad_steady_state(alpha, s.system.density, 6.32e-3);
        let rel = |x: (f64, f64), y: f64| (x.0 / y - 1.0, x.1 / y.abs());
        let (dt, et) = rel(st.temperature, g.temperature);
        let (dxy, exy) = rel(st.pxy, g.pxy);
        let (dyy, eyy) = rel(st.pyy, g.pyy);
        println!(
            "alpha={alpha}: T_s = {:.6} +- {:.6} (Grad {:.6}, {:+.2}% +- {:.2}%); Pxy = {:.5} +- {:.5} (Grad {:.5}, {:+.2}% +- \
            {:.2}%); Pyy = {:.5} +- {:.5} (Grad {:.5}, {:+.2}% +- {:.2}%)",
            st.temperature.0,
            st.temperature.1,
            g.temperature,
            100.0 * dt,
            100.0 * et,
            st.pxy.0,
            st.pxy.1,
            g.pxy,
            100.0 * dxy,
            100.0 * exy,
            st.pyy.0,
            st.pyy.1,
            g.pyy,
            100.0 * dyy,
            100.0 * eyy
        );
        assert!(dt.abs() < tol_t && dxy.abs() < tol_xy && dyy.abs() < tol_yy);
        // The stationary energy balance (2a/dn) P_xy = -zeta T and Pyy < 1 < Pxx: anisotropy sign.
        assert!(st.pxy.0 < 0.0 && st.pyy.0 < 1.0);
    }
}

/// Exact scaling: multiplying every collision rate by chi rescales time by
/// 1/chi, so at fixed shear rate the steady temperature scales as 1/chi^2 and
/// the reduced pressure tensor is unchanged.
#[test]
fn collision_rate_factor_scaling() {
    let chi = 1.5;
    let base = steady_usf(0.9, 1.0, 5);
    let fast = steady_usf(0.9, chi, 5);
    let r = fast.temperature.0 * chi * chi / base.temperature.0;
    let er = ((fast.temperature.1 / fast.temperature.0).powi(2) + (base.temperature.1 / base.temperature.0).powi(2)).sqrt();
    println!("T_s(chi) chi^2 / T_s(1) = {r:.5} +- {er:.5}");
    assert!((r - 1.0).abs() < 4.0 * er + 1e-3);
    assert!((fast.pxy.0 - base.pxy.0).abs() < 4.0 * (fast.pxy.1.powi(2) + base.pxy.1.powi(2)).sqrt() + 1e-3);
}

/// The AVX-512 build of the hot loop (`sim::wide`) gives the portable
/// build's trajectory bit for bit (every sample's moments, the times, the
/// counts), over a sheared run with rebases and rescalings. Ignored where the
/// CPU building and running the tests lacks AVX-512 (`cfg(host_avx512)`, set by `build.rs`).
#[test]
#[cfg_attr(not(host_avx512), ignore = "this CPU lacks the AVX-512 features of sim::wide: nothing to compare")]
fn wide_and_portable_builds_agree_bit_for_bit() {
    assert!(sim::wide::available(), "built on a CPU with AVX-512, run on one without: rebuild");
    let s = spec(500, 0.8, 0.02, 1.0, 40.0, 40.0, SampleEvery::CollisionsPerParticle(2.0));
    let wide = sim::dsmc::run(&s, 17, &|_| {}).unwrap();
    let portable = sim::dsmc::run_portable(&s, 17, &|_| {}).unwrap();
    assert_eq!(wide.samples.len(), portable.samples.len());
    assert!(wide.samples.len() > 10);
    assert_eq!(format!("{:?}", wide.stats), format!("{:?}", portable.stats));
    for (a, b) in wide.samples.iter().zip(&portable.samples) {
        // Debug prints every f64 exactly (shortest round-trip form)
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
    }
}
