//! Validation of the EDMD engine (issue 3, tests 1-5), small sizes.

mod edmd_common;
use edmd_common::*;
use sim::edmd::System;

/// Test 1: alpha = 1, a = 0 conserves energy and momentum to 1e-12 over 1e6
/// collisions, and collides at the Enskog rate chi * 2 n sigma sqrt(pi T).
#[test]
fn elastic_conservation_and_enskog_collision_frequency() {
    let n = 400;
    let mut s = System::new(&params(n, 0.02, 1.0, 0.0, 1.0), 11).unwrap();
    let (p0, e0) = s.momentum_energy();
    s.advance_collisions(1_000_000).unwrap();
    let (p1, e1) = s.momentum_energy();
    let de = (e1 - e0).abs() / e0;
    let scale = (2.0 * e0).sqrt() * (n as f64).sqrt(); // typical |sum of momenta|
    let dp = ((p1[0] - p0[0]).hypot(p1[1] - p0[1])) / scale;
    let nu = 2.0 * s.collisions() as f64 / (n as f64 * s.time());
    let enskog = chi(0.02) * boltzmann_frequency(0.02, 1.0);
    println!(
        "n=0.02: dE/E = {de:e}, dP = {dp:e}, nu = {nu:.6} vs Enskog {enskog:.6} ({:+.3}%), Boltzmann {:.6}",
        100.0 * (nu / enskog - 1.0),
        boltzmann_frequency(0.02, 1.0)
    );
    assert!(de < 1e-12, "energy drift {de:e}");
    assert!(dp < 1e-12, "momentum drift {dp:e}");
    assert!((nu / enskog - 1.0).abs() < 0.02);

    // at n = 0.1 the Enskog factor is 1.137, so the 2% window separates it
    // from the Boltzmann rate
    let mut s = System::new(&params(400, 0.1, 1.0, 0.0, 1.0), 12).unwrap();
    s.advance_collisions(300_000).unwrap();
    let nu = 2.0 * s.collisions() as f64 / (400.0 * s.time());
    let enskog = chi(0.1) * boltzmann_frequency(0.1, 1.0);
    println!("n=0.1: nu = {nu:.6} vs Enskog {enskog:.6} ({:+.3}%), chi = {:.4}", 100.0 * (nu / enskog - 1.0), chi(0.1));
    assert!((nu / enskog - 1.0).abs() < 0.02);
    assert!((nu / boltzmann_frequency(0.1, 1.0) - 1.0).abs() > 0.08);
}

/// Test 2: homogeneous cooling follows Haff's law, T^{-1/2} = T0^{-1/2} +
/// zeta0 t / 2 with zeta = chi sqrt(pi) (1 - alpha^2) n sigma sqrt(T/m)
/// (the paper's zeta_s = sqrt(2) pi^{1/2} (1 - alpha^2)/(d Gamma(d/2)) in units
/// of v/lambda = sqrt(2T) n sigma, times chi).
#[test]
fn homogeneous_cooling_follows_haff() {
    let (alpha, dens) = (0.9, 0.02);
    // the dimensionless rate from the paper's expression, d = 2, Gamma(1) = 1
    let zeta_tilde = 2f64.sqrt() * PI.sqrt() * (1.0 - alpha * alpha) / 2.0;
    let zeta0 = chi(dens) * zeta_tilde * 2f64.sqrt() * dens; // T = 1
    let zeta_boltzmann = zeta0 / chi(dens);
    let t_end = 6.0 / zeta0; // T falls to ~1/16
    let (mut sxy, mut sxx, mut sx, mut sy, mut m) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for seed in 0..4 {
        let mut s = System::new(&params(2000, dens, alpha, 0.0, 1.0), 100 + seed).unwrap();
        for k in 1..=30 {
            let t = t_end * k as f64 / 30.0;
            s.advance_to(t).unwrap();
            if k >= 3 {
                let y = s.moments().temperature().powf(-0.5) - 1.0;
                sxy += t * y;
                sxx += t * t;
                sx += t;
                sy += y;
                m += 1.0;
            }
        }
    }
    let slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    let measured = 2.0 * slope;
    println!(
        "Haff: zeta0 measured {measured:.6}, Enskog-Maxwell {zeta0:.6} ({:+.2}%), Boltzmann {:.6}",
        100.0 * (measured / zeta0 - 1.0),
        zeta_boltzmann
    );
    // the two hypotheses are 2.5 % apart (chi - 1 at n = 0.02): within half of that of Enskog, and
    // so at least that far from Boltzmann (the Sonine correction 1 + 3 a2/16, a2 ~ -0.027 at
    // alpha = 0.9 in d = 2, lowers the rate by about 0.5 %)
    let half_gap = 0.5 * (chi(dens) - 1.0);
    assert!((measured / zeta0 - 1.0).abs() < half_gap, "{measured} vs Enskog {zeta0}");
    assert!((measured / zeta_boltzmann - 1.0).abs() > half_gap, "{measured} vs Boltzmann {zeta_boltzmann}");
}

/// Test 3: at alpha = 1 under shear, dE/dt = -a L^2 (P_xy^kin + P_xy^coll):
/// E(t1) - E(t0) = -a [int sum V_x V_y dt + sum r_x Delta p_y].
#[test]
fn shear_energy_balance_checks_lees_edwards() {
    let (n, dens, a) = (500, 0.1, 0.05);
    let mut s = System::new(&params(n, dens, 1.0, a, 1.0), 7).unwrap();
    s.advance_collisions(5_000).unwrap();
    let dt = 0.02;
    let e0 = s.moments().v2 / 2.0;
    s.take_virial();
    let (mut kin, mut coll) = (0.0, 0.0);
    let mut prev = s.moments().vxvy;
    let t0 = s.time();
    for k in 1..=10_000 {
        s.advance_to(t0 + k as f64 * dt).unwrap();
        let cur = s.moments().vxvy;
        kin += 0.5 * (prev + cur) * dt;
        prev = cur;
        coll += s.take_virial()[1];
    }
    let e1 = s.moments().v2 / 2.0;
    let predicted = -a * (kin + coll);
    println!(
        "energy balance: dE = {:.6}, -a(kin+coll) = {predicted:.6} (kin {:.6}, coll {:.6}), rel. residual {:.2e}",
        e1 - e0,
        -a * kin,
        -a * coll,
        ((e1 - e0) - predicted).abs() / (e1 - e0).abs()
    );
    assert!(((e1 - e0) - predicted).abs() < 0.01 * (e1 - e0).abs());
    // the collisional part matters here (~10% of dE at n = 0.1): without it
    // the balance fails by far more than the 1% tolerance above
    assert!(((e1 - e0) + a * kin).abs() > 0.05 * (e1 - e0).abs());
}

// Test 4 lives in edmd_steady.rs.

/// Test 5: alpha = 1, forward under shear, then V -> -V and a -> -a, back for
/// the same time: the positions return (across several strain remaps).
#[test]
fn time_reversal_returns_to_the_initial_positions() {
    let (n, dens, a) = (100, 0.2, 0.4);
    let mut s = System::new(&params(n, dens, 1.0, a, 1.0), 3).unwrap();
    let start = s.state();
    let l = s.box_side();
    let t_run = 4.0; // remaps at strains 1/2, 3/2
    s.advance_to(t_run).unwrap();
    let forward = s.collisions();
    s.reverse();
    s.advance_to(2.0 * t_run).unwrap();
    let end = s.state();
    let mut worst: f64 = 0.0;
    for (p, q) in start.iter().zip(&end) {
        for (u, v) in [(p.0, q.0), (p.1, q.1)] {
            let mut d = (u - v).abs();
            d = d.min(l - d);
            worst = worst.max(d);
        }
    }
    println!("reversal: {forward} collisions forward, {} back, max position error {worst:e}", s.collisions() - forward);
    assert!(forward > 150, "{forward}");
    assert!(worst < 1e-8, "{worst:e}");
}
