//! Robustness of the EDMD engine: overlaps from round-off, inelastic collapse,
//! impossible placement, reproducibility, the run() contract.

mod edmd_common;
use edmd_common::*;
use sim::edmd::{Config, Event, System};
use sim::{Engine, RunSpec, SampleEvery, SimError};

/// Two disks overlapping by 1e-9 and approaching collide at once; receding,
/// they separate without a collision.
#[test]
fn overlapping_pairs_collide_only_when_approaching() {
    let l = 20.0;
    let pos = [(10.0, 10.0), (11.0 - 1e-9, 10.0)];
    let mut s: System = System::from_state(l, 1.0, 0.0, &pos, &[[0.5, 0.0], [-0.5, 0.0]], Config::default()).unwrap();
    loop {
        match s.step().unwrap() {
            Event::Collision => break,
            _ => assert_eq!(s.time(), 0.0, "something before the collision"),
        }
    }
    assert_eq!(s.time(), 0.0);
    let st = s.state();
    assert!((st[0].2 + 0.5).abs() < 1e-15 && (st[1].2 - 0.5).abs() < 1e-15, "velocities swapped");

    let mut s: System = System::from_state(l, 1.0, 0.0, &pos, &[[-0.5, 0.0], [0.5, 0.0]], Config::default()).unwrap();
    s.advance_to(30.0).unwrap();
    // periodic box of 20: they meet again head-on at distance 20 - 1 after 19 time units
    assert_eq!(s.collisions(), 1);
    assert!((s.time() - 30.0).abs() < 1e-12);
}

/// Three disks on a line at alpha = 0.05 (< 7 - 4 sqrt 3, the 1D three-body
/// collapse threshold) collapse: reported as an error naming a pair, no hang.
#[test]
fn inelastic_collapse_is_reported() {
    let pos = [(5.0, 10.0), (7.0, 10.0), (9.0, 10.0)];
    let vel = [[1.0, 0.0], [0.1, 0.0], [-0.7, 0.0]];
    let mut s: System = System::from_state(20.0, 0.05, 0.0, &pos, &vel, Config::default()).unwrap();
    let r = s.advance_collisions(1_000_000);
    println!("{} collisions, t = {}, {:?}", s.collisions(), s.time(), s.state());
    let err = r.unwrap_err();
    println!("{err}");
    match err {
        SimError::InelasticCollapse { i, j, count, window, time } => {
            assert!(i < 3 && j < 3 && i != j);
            assert!(count >= sim::edmd::tuning::RAPID_COUNT);
            // the span of `count` intervals, each shorter than RAPID_DT
            assert!(window > 0.0 && window < count as f64 * sim::edmd::tuning::RAPID_DT, "{window}");
            assert!(time > 1.0 && time < 20.0, "{time}");
        }
        e => panic!("unexpected {e}"),
    }
    // the same chain just above threshold is harmless
    let mut s: System = System::from_state(20.0, 0.2, 0.0, &pos, &vel, Config::default()).unwrap();
    s.advance_to(1000.0).unwrap();
    assert!(s.collisions() > 3);
}

#[test]
fn impossible_density_is_refused_before_placement() {
    let p = params(100, 1.2, 0.9, 0.0, 1.0);
    match System::new(&p, 1) {
        Err(SimError::InvalidParameter { name, .. }) => assert_eq!(name, "density"),
        other => panic!("expected the density refused, got {:?}", other.err()),
    }
    // dense but possible: falls back to a jittered lattice, no overlaps
    let s = System::new(&params(400, 0.6, 0.9, 0.0, 1.0), 1).unwrap();
    assert!(s.current_max_overlap() <= 0.0);
}

fn spec() -> RunSpec {
    RunSpec {
        engine: Engine::Edmd,
        system: params(300, 0.02, 0.9, 6.32e-3, 0.07),
        transient_collisions_per_particle: 5.0,
        measure_collisions_per_particle: 10.0,
        sample_every: SampleEvery::CollisionsPerParticle(2.0),
        collision_rate_factor: 1.0,
    }
}

/// Same seed, same trajectory, whichever thread runs it; other seed differs.
#[test]
fn run_is_reproducible_across_threads() {
    let a = sim::run_trajectory(&spec(), 9, &|_| {}).unwrap();
    let b = std::thread::spawn(|| sim::run_trajectory(&spec(), 9, &|_| {}).unwrap()).join().unwrap();
    assert_eq!(a, b);
    let c = sim::run_trajectory(&spec(), 10, &|_| {}).unwrap();
    assert_ne!(a.samples[1].moments, c.samples[1].moments);
    // sampling contract: window start plus every 2 collisions per particle
    assert_eq!(a.samples.len(), 6);
    assert_eq!(a.samples[0].collisions, 0);
    assert_eq!(a.samples[5].collisions, 1500);
    assert_eq!(a.samples[0].virial, [0.0; 3]);
    assert!(a.samples.iter().all(|s| s.moments.count == 300.0));
    // peculiar momentum stays ~0 under Lees-Edwards
    let m = &a.samples[5];
    assert!(m.homogeneity.density_mode_x < 0.3 && m.homogeneity.velocity_profile_mode < 1.0);
    assert!(a.stats.max_overlap < 1e-10);
    assert_eq!(a.stats.collisions, 750 + 1500);
}

#[test]
fn time_sampling_hits_the_requested_times() {
    let mut sp = spec();
    sp.sample_every = SampleEvery::Time(20.0);
    let t = sim::run_trajectory(&sp, 2, &|_| {}).unwrap();
    for (k, s) in t.samples.iter().enumerate() {
        assert!((s.time - 20.0 * k as f64).abs() < 1e-9);
    }
    assert!(t.samples.last().unwrap().collisions >= 1500);
}

/// The AVX-512 build of the event loop (`sim::wide`) follows the portable
/// build bit for bit: same positions, velocities, time, collision count and
/// virial, on a sheared inelastic run through several strain remaps. Ignored where
/// the CPU lacks AVX-512 (`cfg(host_avx512)`, set by `build.rs`).
#[test]
#[cfg_attr(not(host_avx512), ignore = "this CPU lacks the AVX-512 features of sim::wide: nothing to compare")]
fn wide_and_portable_builds_agree_bit_for_bit() {
    assert!(sim::wide::available(), "built on a CPU with AVX-512, run on one without: rebuild");
    let params = sim::SystemParams {
        n_particles: 400,
        density: 0.05,
        alpha: 0.85,
        shear_rate: 0.05,
        initial_temperature: 1.0,
        initial_stress: None,
    };
    let run = |wide: bool| {
        let mut s: System = System::with_config(&params, 5, Config { wide, ..Config::default() }).unwrap();
        s.advance_collisions(40_000).unwrap();
        s.advance_to(s.time() + 3.0).unwrap();
        let bits: Vec<[u64; 4]> =
            s.state().iter().map(|&(a, b, c, d)| [a.to_bits(), b.to_bits(), c.to_bits(), d.to_bits()]).collect();
        (s.wide(), bits, s.time().to_bits(), s.collisions(), s.take_virial().map(f64::to_bits))
    };
    let (wide_ran, a, ta, ca, va) = run(true);
    let (portable_ran, b, tb, cb, vb) = run(false);
    assert!(!portable_ran);
    assert!(wide_ran);
    // a remap every unit strain: the run spans several
    assert!(f64::from_bits(ta) * params.shear_rate > 2.0, "strain {}", f64::from_bits(ta) * params.shear_rate);
    assert_eq!((ta, ca, va), (tb, cb, vb));
    assert!(a == b, "states differ");
}

/// One oblique collision worked out by hand: disk 1 at speed 1 along x hits disk 2 at rest with
/// impact parameter b. At contact r = r_1 - r_2 = -(sqrt(1 - b^2), b) (sigma = 1) and the
/// impulse on 1 is (1 + alpha)/2 (-g.r) r, so the collisional transfer r (x) Delta v_1 is the
/// rank-one tensor c r (x) r with c = (1 + alpha)/2 sqrt(1 - b^2): xx = c (1 - b^2),
/// xy = c b sqrt(1 - b^2), yy = c b^2. Every component is checked on its own (a yy that summed
/// r_x dv_x would give c (1 - b^2)).
#[test]
fn one_oblique_collision_has_the_hand_computed_velocities_and_virial() {
    for (b, alpha) in [(0.5, 0.8), (0.8, 1.0), (0.3, 0.6)] {
        let pos = [(5.0, 5.0), (8.0, 5.0 + b)];
        let mut s: System = System::from_state(20.0, alpha, 0.0, &pos, &[[1.0, 0.0], [0.0, 0.0]], Config::default()).unwrap();
        s.advance_to(2.9).unwrap();
        assert_eq!(s.collisions(), 1, "b = {b}");
        let w = s.take_virial();
        let k = (1.0f64 - b * b).sqrt();
        let c = 0.5 * (1.0 + alpha) * k;
        let want = [c * k * k, c * b * k, c * b * b];
        for (i, name) in ["xx", "xy", "yy"].iter().enumerate() {
            assert!((w[i] - want[i]).abs() < 1e-12, "b = {b}, alpha = {alpha}: virial {name} = {} vs {}", w[i], want[i]);
        }
        // velocities: Delta v_1 = c (k, b) pointing from 2 to 1, i.e. -c (k, b) with r = -(k, b)
        let st = s.state();
        let dv = [-c * k, -c * b];
        assert!((st[0].2 - (1.0 + dv[0])).abs() < 1e-12 && (st[0].3 - dv[1]).abs() < 1e-12, "b = {b}: {:?}", st[0]);
        assert!((st[1].2 + dv[0]).abs() < 1e-12 && (st[1].3 + dv[1]).abs() < 1e-12, "b = {b}: {:?}", st[1]);
    }
}
