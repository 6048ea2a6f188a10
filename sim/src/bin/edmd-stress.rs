//! Stress checks of the EDMD engine (outside CI): `cargo run --release -p sim
//! --bin edmd-stress [-- --quick]`. Each check prints what it verified; the
//! exit code is non-zero if any failed.

use sim::edmd::System;
use sim::{SimError, SystemParams};
use std::time::Instant;

/// Large arrays on transparent huge pages (faster for large systems; see `sim::huge_pages`).
#[global_allocator]
static ALLOC: sim::huge_pages::HugePageAlloc = sim::huge_pages::HugePageAlloc;

fn p(n: usize, density: f64, alpha: f64, a: f64, t0: f64) -> SystemParams {
    SystemParams { n_particles: n, density, alpha, shear_rate: a, initial_temperature: t0 }
}

fn report(name: &str, ok: bool, what: String, failures: &mut u32) {
    println!("[{}] {name}: {what}", if ok { "ok" } else { "FAIL" });
    if !ok {
        *failures += 1;
    }
}

fn main() {
    sim::sigpipe::restore_default();
    let mut quick = false;
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--quick" => quick = true,
            "-h" | "--help" => {
                println!("edmd-stress [--quick]: stress checks of the EDMD engine (--quick: a hundredth of the collisions)");
                return;
            }
            other => {
                eprintln!("edmd-stress: unknown argument `{other}` (allowed: --quick, --help)");
                std::process::exit(2);
            }
        }
    }
    let scale: f64 = if quick { 0.01 } else { 1.0 };
    let mut fails = 0;
    let t_s = 0.0707; // near the steady temperature at alpha 0.9 (edmd-bench)

    // 1. 1e8 collisions of the paper's system
    {
        let k = (1e8 * scale) as u64;
        let start = Instant::now();
        let mut s = System::new(&p(2000, 0.02, 0.9, 6.32e-3, t_s), 1).unwrap();
        let r = s.advance_collisions(k);
        let ok = r.is_ok() && s.max_overlap() < 1e-10 && s.current_max_overlap() < 1e-10;
        report(
            "paper system, long run",
            ok,
            format!(
                "{} collisions at alpha 0.9 in {:.0} s: {:?}, largest overlap at any collision {:e} (< 1e-10), now {:e}, T = {:.5}, strain {:.3}, time {:.4e}",
                s.collisions(),
                start.elapsed().as_secs_f64(),
                r.err(),
                s.max_overlap(),
                s.current_max_overlap(),
                s.moments().temperature(),
                s.strain(),
                s.time()
            ),
            &mut fails,
        );
    }

    // 2. alpha from 0.3 to 0.99 under shear
    for alpha in [0.3, 0.5, 0.7, 0.9, 0.99] {
        let mut s = System::new(&p(2000, 0.02, alpha, 6.32e-3, 0.05), 2).unwrap();
        let r = s.advance_collisions((2e6 * scale) as u64);
        let t = s.moments().temperature();
        let ok = match &r {
            Ok(()) => s.max_overlap() < 1e-10 && t.is_finite() && t > 0.0,
            Err(SimError::InelasticCollapse { .. }) => true, // reported, not hung
            Err(_) => false,
        };
        report(
            "alpha range",
            ok,
            format!(
                "alpha {alpha}: {} collisions, result {:?}, T = {t:.5}, max overlap {:e}, density mode x {:.3}",
                s.collisions(),
                r.err(),
                s.max_overlap(),
                s.homogeneity().density_mode_x
            ),
            &mut fails,
        );
    }

    // 3. N from 2 to 1e5
    for n in [2usize, 3, 10, 100, 10_000, 100_000] {
        let mut s = System::new(&p(n, 0.02, 0.9, 6.32e-3, t_s), 3).unwrap();
        let k = ((20.0 * scale).max(1.0) * n as f64 / 2.0).max(50.0) as u64;
        let r = if n <= 3 { s.advance_to(1e5 * scale.max(0.1)) } else { s.advance_collisions(k) };
        let ok = r.is_ok() && s.max_overlap() < 1e-10 && s.current_max_overlap() < 1e-10;
        report(
            "system size",
            ok,
            format!(
                "N = {n}: {} collisions, time {:.3e}, cells {:?}, {:?}, max overlap {:e}",
                s.collisions(),
                s.time(),
                s.cells(),
                r.err(),
                s.max_overlap()
            ),
            &mut fails,
        );
    }

    // 4. packing fractions up to 0.5
    for phi in [0.05, 0.2, 0.35, 0.5] {
        let n_dens = 4.0 * phi / std::f64::consts::PI;
        let mut s = System::new(&p(1000, n_dens, 0.95, 0.1, 1.0), 4).unwrap();
        let r = s.advance_collisions((1e6 * scale) as u64);
        let ok = match &r {
            Ok(()) => s.max_overlap() < 1e-10 && s.current_max_overlap() < 1e-10,
            Err(SimError::InelasticCollapse { .. }) => true,
            Err(_) => false,
        };
        report(
            "packing fraction",
            ok,
            format!(
                "phi {phi}: {} collisions, {:?}, T = {:.4}, max overlap {:e}, now {:e}",
                s.collisions(),
                r.err(),
                s.moments().temperature(),
                s.max_overlap(),
                s.current_max_overlap()
            ),
            &mut fails,
        );
    }

    // 5. long simulated times: rebasing keeps precision
    {
        let mut s = System::new(&p(20, 0.001, 1.0, 0.0, 1.0), 5).unwrap();
        let (_, e0) = s.momentum_energy();
        let t_end = 3e8 * scale;
        s.advance_to(t_end).unwrap();
        let (m, e1) = s.momentum_energy();
        let de = (e1 / e0 - 1.0).abs();
        let ok = de < 1e-10 && s.max_overlap() < 1e-10 && (s.time() - t_end).abs() <= 1e-6 * t_end;
        report(
            "long time, elastic",
            ok,
            format!(
                "t = {:.3e} (clock rebased; local clock < 20 collisions/particle), {} collisions, |dE/E| = {de:e} (< 1e-10), P = {m:?}, max overlap {:e}",
                s.time(),
                s.collisions(),
                s.max_overlap()
            ),
            &mut fails,
        );
    }
    {
        // total strain a t ~ 1e5 (1e3 with --quick), ending at a non-integer
        // strain (at an integer one the strain is 0 whatever the remap count
        // and the Lees-Edwards offset vanishes, so little would be checked):
        // the strain kept in [-1/2, 1/2] must equal a t mod 1 for the total
        // time, and the sliding geometry at that strain must hold no overlap
        let a = 0.01;
        let mut s = System::new(&p(50, 0.005, 0.9, a, 0.5), 6).unwrap();
        // a fractional part far from 0 and 1/2 (1/pi, any such number would do)
        let fraction = std::f64::consts::FRAC_1_PI;
        let total_strain = (1e5 * scale).round() + fraction;
        let t_end = total_strain / a;
        s.advance_to(t_end).unwrap();
        let g = a * s.time();
        let expected_strain = g - g.round();
        let dev = (s.strain() - expected_strain).abs();
        let overlap = s.current_max_overlap();
        let t = s.moments().temperature();
        let ok = s.max_overlap() < 1e-10
            && overlap < 1e-10
            && dev < 1e-6
            && (expected_strain - fraction).abs() < 1e-6
            && (s.time() - t_end).abs() <= 1e-9 * t_end
            && t.is_finite()
            && t > 0.0;
        report(
            "long time, sheared",
            ok,
            format!(
                "t = {:.6e}, total strain {:.6}, strain now {:.12} vs (a t mod 1) {:.12} (|diff| {dev:.1e} < 1e-6), {} collisions, T = {t:.4}, max overlap at collisions {:e}, now at strain {:.3} {overlap:e}",
                s.time(),
                g,
                s.strain(),
                expected_strain,
                s.collisions(),
                s.max_overlap(),
                s.strain()
            ),
            &mut fails,
        );
    }

    println!("edmd-stress: {fails} failure(s)");
    if fails > 0 {
        std::process::exit(1);
    }
}
