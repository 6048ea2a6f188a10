//! Long stress tests of the EDMD engine, outside CI: `make stress`
//! (`cargo test --release -p sim --test stress -- --ignored`). Each test
//! prints what it verified. `STRESS_SCALE` (default 1) scales the number of
//! collisions and the simulated times, e.g. `STRESS_SCALE=0.01` for a quick
//! pass; the checks are the same at any scale.

use sim::edmd::System;
use sim::{SimError, SystemParams};
use std::time::Instant;

fn p(n: usize, density: f64, alpha: f64, a: f64, t0: f64) -> SystemParams {
    SystemParams { n_particles: n, density, alpha, shear_rate: a, initial_temperature: t0, initial_stress: None }
}

/// The scale of the run lengths (`STRESS_SCALE`, a number in (0, 1e3]).
fn scale() -> f64 {
    let Ok(text) = std::env::var("STRESS_SCALE") else { return 1.0 };
    match text.parse::<f64>() {
        Ok(x) if x > 0.0 && x <= 1e3 => x,
        _ => panic!("STRESS_SCALE={text}: allowed: a number in (0, 1000]"),
    }
}

/// Near the steady temperature at alpha = 0.9 and the paper's n and a.
const T_S: f64 = 0.0707;

/// 1e8 collisions of the paper's system: no overlap at any collision or at the end.
#[test]
#[ignore = "long: make stress"]
fn paper_system_long_run() {
    let k = (1e8 * scale()) as u64;
    let start = Instant::now();
    let mut s = System::new(&p(2000, 0.02, 0.9, 6.32e-3, T_S), 1).unwrap();
    s.advance_collisions(k).unwrap();
    println!(
        "{} collisions at alpha 0.9 in {:.0} s: largest overlap at any collision {:e}, now {:e}, T = {:.5}, strain {:.3}, time \
        {:.4e}",
        s.collisions(),
        start.elapsed().as_secs_f64(),
        s.max_overlap(),
        s.current_max_overlap(),
        s.moments().temperature(),
        s.strain(),
        s.time()
    );
    assert!(s.max_overlap() < 1e-10 && s.current_max_overlap() < 1e-10);
}

/// alpha from 0.3 to 0.99 under shear: finite positive T and no overlap, or
/// an inelastic collapse reported (not a hang or another error).
#[test]
#[ignore = "long: make stress"]
fn alpha_range_under_shear() {
    for alpha in [0.3, 0.5, 0.7, 0.9, 0.99] {
        let mut s = System::new(&p(2000, 0.02, alpha, 6.32e-3, 0.05), 2).unwrap();
        let r = s.advance_collisions((2e6 * scale()) as u64);
        let t = s.moments().temperature();
        println!(
            "alpha {alpha}: {} collisions, result {:?}, T = {t:.5}, max overlap {:e}, density mode x {:.3}",
            s.collisions(),
            r.as_ref().err(),
            s.max_overlap(),
            s.homogeneity().density_mode_x
        );
        match r {
            Ok(()) => assert!(s.max_overlap() < 1e-10 && t.is_finite() && t > 0.0, "alpha {alpha}"),
            Err(SimError::InelasticCollapse { .. }) => {}
            Err(e) => panic!("alpha {alpha}: {e}"),
        }
    }
}

/// N from 2 to 1e5: no overlap.
#[test]
#[ignore = "long: make stress"]
fn system_sizes_from_two_to_a_hundred_thousand() {
    let scale = scale();
    for n in [2usize, 3, 10, 100, 10_000, 100_000] {
        let mut s = System::new(&p(n, 0.02, 0.9, 6.32e-3, T_S), 3).unwrap();
        let k = ((20.0 * scale).max(1.0) * n as f64 / 2.0).max(50.0) as u64;
        let r = if n <= 3 { s.advance_to(1e5 * scale.max(0.1)) } else { s.advance_collisions(k) };
        println!(
            "N = {n}: {} collisions, time {:.3e}, cells {:?}, {:?}, max overlap {:e}",
            s.collisions(),
            s.time(),
            s.cells(),
            r.as_ref().err(),
            s.max_overlap()
        );
        r.unwrap();
        assert!(s.max_overlap() < 1e-10 && s.current_max_overlap() < 1e-10, "N = {n}");
    }
}

/// Packing fractions up to 0.5: no overlap, or an inelastic collapse reported.
#[test]
#[ignore = "long: make stress"]
fn packing_fractions_up_to_one_half() {
    for phi in [0.05, 0.2, 0.35, 0.5] {
        let n_dens = 4.0 * phi / std::f64::consts::PI;
        let mut s = System::new(&p(1000, n_dens, 0.95, 0.1, 1.0), 4).unwrap();
        let r = s.advance_collisions((1e6 * scale()) as u64);
        println!(
            "phi {phi}: {} collisions, {:?}, T = {:.4}, max overlap {:e}, now {:e}",
            s.collisions(),
            r.as_ref().err(),
            s.moments().temperature(),
            s.max_overlap(),
            s.current_max_overlap()
        );
        match r {
            Ok(()) => assert!(s.max_overlap() < 1e-10 && s.current_max_overlap() < 1e-10, "phi {phi}"),
            Err(SimError::InelasticCollapse { .. }) => {}
            Err(e) => panic!("phi {phi}: {e}"),
        }
    }
}

/// An elastic gas run to t = 3e8: the rebased clock keeps the energy to 1e-10.
#[test]
#[ignore = "long: make stress"]
fn long_time_elastic_energy_is_kept() {
    let mut s = System::new(&p(20, 0.001, 1.0, 0.0, 1.0), 5).unwrap();
    let (_, e0) = s.momentum_energy();
    let t_end = 3e8 * scale();
    s.advance_to(t_end).unwrap();
    let (m, e1) = s.momentum_energy();
    let de = (e1 / e0 - 1.0).abs();
    println!(
        "t = {:.3e}, {} collisions, |dE/E| = {de:e}, P = {m:?}, max overlap {:e}",
        s.time(),
        s.collisions(),
        s.max_overlap()
    );
    assert!(de < 1e-10 && s.max_overlap() < 1e-10 && (s.time() - t_end).abs() <= 1e-6 * t_end);
}

/// A total strain a t of about 1e5, ending at a non-integer strain (at an
/// integer one the strain is 0 whatever the remap count and the Lees-Edwards
/// offset vanishes, so little would be checked): the strain kept in
/// [-1/2, 1/2] must equal a t mod 1, and the sliding geometry at that strain
/// must hold no overlap.
#[test]
#[ignore = "long: make stress"]
fn long_time_sheared_strain_is_a_t_mod_one() {
    let a = 0.01;
    let mut s = System::new(&p(50, 0.005, 0.9, a, 0.5), 6).unwrap();
    // a fractional part far from 0 and 1/2 (1/pi, any such number would do)
    let fraction = std::f64::consts::FRAC_1_PI;
    let total_strain = (1e5 * scale()).round() + fraction;
    let t_end = total_strain / a;
    s.advance_to(t_end).unwrap();
    let g = a * s.time();
    let expected_strain = g - g.round();
    let dev = (s.strain() - expected_strain).abs();
    let overlap = s.current_max_overlap();
    let t = s.moments().temperature();
    println!(
        "t = {:.6e}, total strain {g:.6}, strain now {:.12} vs (a t mod 1) {expected_strain:.12} (|diff| {dev:.1e}), {} \
        collisions, T = {t:.4}, overlap now {overlap:e}",
        s.time(),
        s.strain(),
        s.collisions()
    );
    assert!(s.max_overlap() < 1e-10 && overlap < 1e-10 && dev < 1e-6);
    assert!((expected_strain - fraction).abs() < 1e-6 && (s.time() - t_end).abs() <= 1e-9 * t_end);
    assert!(t.is_finite() && t > 0.0);
}
