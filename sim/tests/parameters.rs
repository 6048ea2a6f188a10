//! The engines and the bench binaries against bad parameters: a typed error before anything is
//! allocated, or a valid run; never a panic, an abort, a hang or an "internal engine error".

use proptest::prelude::*;
use sim::{Engine, InitialStress, RunSpec, SampleEvery, SimError, SystemParams};
use std::time::{Duration, Instant};

fn spec(engine: Engine, system: SystemParams) -> RunSpec {
    RunSpec {
        engine,
        system,
        transient_collisions_per_particle: 0.2,
        measure_collisions_per_particle: 0.3,
        sample_every: SampleEvery::CollisionsPerParticle(0.1),
        collision_rate_factor: 1.0,
    }
}

/// Numbers a hostile or careless user gives: specials, signs, zero, and ordinary magnitudes.
fn any_number(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-1.0),
        Just(1e300),
        Just(hi),
        lo..hi,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn a_bad_parameter_is_a_typed_error_and_a_good_one_runs(
        n in prop_oneof![2usize..120, Just(0usize), Just(1usize), Just(100_000_000_000usize)],
        density in any_number(1e-3, 0.6),
        alpha in any_number(0.3, 1.0),
        shear_rate in any_number(0.0, 0.05),
        t0 in any_number(0.1, 2.0),
        edmd in any::<bool>(),
    ) {
        let system = SystemParams { n_particles: n, density, alpha, shear_rate, initial_temperature: t0, initial_stress: None };
        let engine = if edmd { Engine::Edmd } else { Engine::Dsmc };
        let valid = spec(engine, system.clone()).validate().is_ok();
        // what validate accepts is physically meaningful
        if valid {
            prop_assert!((2..=sim::params::MAX_PARTICLES).contains(&n));
            prop_assert!(density > 0.0 && system.packing_fraction() <= sim::params::MAX_PACKING_FRACTION);
            prop_assert!(
                alpha > 0.0 && alpha <= 1.0 && shear_rate.is_finite() && shear_rate >= 0.0 && t0.is_finite() && t0 > 0.0
            );
            // the EDMD cell grid: 4 cells of width sqrt(5)/2 (touching pairs at strain 1/2) per side
            prop_assert!(!edmd || system.box_side() >= 4.0 * 5f64.sqrt() / 2.0);
        }
        let start = Instant::now();
        let result = sim::run_trajectory(&spec(engine, system.clone()), 7, &|_| {});
        prop_assert!(start.elapsed() < Duration::from_secs(20), "took {:?}", start.elapsed());
        match result {
            Ok(t) => {
                prop_assert!(valid);
                prop_assert!(t.samples.iter().all(|s| s.moments.temperature().is_finite()));
            }
            Err(SimError::InvalidParameter { .. }) => prop_assert!(!valid),
            // small boxes may not be placeable, strong dissipation may collapse: physics, typed
            Err(SimError::Placement { .. } | SimError::InelasticCollapse { .. }) => prop_assert!(valid),
            Err(e @ SimError::Internal(_)) => prop_assert!(false, "{system:?}: {e}"),
        }
    }
}

#[test]
fn the_limits_are_enforced_before_allocation() {
    let ok = SystemParams {
        n_particles: 200,
        density: 0.02,
        alpha: 0.9,
        shear_rate: 6.32e-3,
        initial_temperature: 1.0,
        initial_stress: None,
    };
    assert!(ok.validate().is_ok());
    assert!(SystemParams { initial_stress: Some(InitialStress { xy: -0.99, yy: 1.0 }), ..ok.clone() }.validate().is_ok());
    for (bad, name) in [
        (SystemParams { density: 0.0, ..ok.clone() }, "density"),
        (SystemParams { density: 0.64, ..ok.clone() }, "density"),
        (SystemParams { n_particles: 100_000_000_000, ..ok.clone() }, "n_particles"),
        (SystemParams { alpha: 1.5, ..ok.clone() }, "alpha"),
        (SystemParams { alpha: f64::NAN, ..ok.clone() }, "alpha"),
        (SystemParams { shear_rate: 1e300, ..ok.clone() }, "shear_rate"),
        (SystemParams { initial_temperature: f64::INFINITY, ..ok.clone() }, "initial_temperature"),
        // a pressure tensor that is not positive definite cannot be a covariance
        (SystemParams { initial_stress: Some(InitialStress { xy: 0.0, yy: 2.0 }), ..ok.clone() }, "initial_stress.yy"),
        (SystemParams { initial_stress: Some(InitialStress { xy: 0.0, yy: f64::NAN }), ..ok.clone() }, "initial_stress.yy"),
        (SystemParams { initial_stress: Some(InitialStress { xy: 1.0, yy: 1.0 }), ..ok.clone() }, "initial_stress.xy"),
        (SystemParams { initial_stress: Some(InitialStress { xy: f64::NAN, yy: 1.0 }), ..ok.clone() }, "initial_stress.xy"),
    ] {
        // an allocation of 1e11 disks would abort the test process: reaching the assertion is the test
        let e = sim::edmd::System::new(&bad, 1).err().expect("refused");
        assert!(matches!(&e, SimError::InvalidParameter { name: n, .. } if *n == name), "{bad:?}: {e}");
    }
    let cfg = sim::edmd::Config { cell_width: f64::NAN, ..Default::default() };
    assert!(matches!(sim::edmd::System::with_config(&ok, 1, cfg), Err(SimError::InvalidParameter { name: "cell_width", .. })));
}

/// The EDMD box minimum is checked with the parameters, at its edge: the smallest box the cell
/// grid accepts passes `validate` and runs, a box one part in 1e9 smaller is refused by both,
/// and DSMC (no positions) runs in it.
#[test]
fn the_edmd_box_minimum_is_a_parameter_check_at_its_edge() {
    let side = sim::params::EDMD_MIN_BOX_SIDE;
    let system = |side: f64| SystemParams {
        n_particles: 4,
        density: 4.0 / (side * side),
        alpha: 0.9,
        shear_rate: 0.0,
        initial_temperature: 1.0,
        initial_stress: None,
    };
    let fits = spec(Engine::Edmd, system(side * (1.0 + 1e-9)));
    assert!(fits.validate().is_ok());
    assert!(sim::run_trajectory(&fits, 1, &|_| {}).is_ok());
    let small = spec(Engine::Edmd, system(side * (1.0 - 1e-9)));
    for e in [small.validate().err(), sim::run_trajectory(&small, 1, &|_| {}).err()] {
        assert!(matches!(&e, Some(SimError::InvalidParameter { name: "n_particles / density", .. })), "{e:?}");
    }
    assert!(sim::run_trajectory(&spec(Engine::Dsmc, system(side * (1.0 - 1e-9))), 1, &|_| {}).is_ok());
}
