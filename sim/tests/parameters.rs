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

/// The EDMD box minimum is checked with the parameters, at its edge: `validate` and the engine's
/// cell grid agree on each side of 4 sqrt(5)/2 (4 cells of the width a touching pair needs at
/// strain 1/2), within and beyond the grid's 1e-12 margin, and DSMC (no positions) runs below it.
#[test]
fn the_edmd_box_minimum_is_a_parameter_check_at_its_edge() {
    let side = 2.0 * 5f64.sqrt();
    let system = |side: f64| SystemParams {
        n_particles: 4,
        density: 4.0 / (side * side),
        alpha: 0.9,
        shear_rate: 0.0,
        initial_temperature: 1.0,
        initial_stress: None,
    };
    for (relative, fits) in [(-1e-9, false), (-5e-13, false), (5e-13, false), (2e-12, true), (1e-9, true)] {
        let s = spec(Engine::Edmd, system(side * (1.0 + relative)));
        assert_eq!(s.validate().is_ok(), fits, "{relative}");
        match sim::run_trajectory(&s, 1, &|_| {}) {
            Ok(_) => assert!(fits, "{relative}"),
            Err(e) => assert!(!fits && matches!(e, SimError::InvalidParameter { name: "n_particles / density", .. }), "{e}"),
        }
    }
    assert!((sim::params::EDMD_MIN_BOX_SIDE / side - 1.0 - 1e-12).abs() < 1e-15);
    assert!(sim::run_trajectory(&spec(Engine::Dsmc, system(side * (1.0 - 1e-9))), 1, &|_| {}).is_ok());
}

/// Each range of `SystemParams` and `RunSpec` at its edge: the last value allowed passes, the
/// first one refused is refused with the parameter's name.
#[test]
fn every_range_is_enforced_at_its_edge() {
    let ok = spec(
        Engine::Dsmc,
        SystemParams {
            n_particles: 50,
            density: 0.02,
            alpha: 0.9,
            shear_rate: 0.0,
            initial_temperature: 1.0,
            initial_stress: None,
        },
    );
    assert!(ok.validate().is_ok());
    let with_system = |edit: &dyn Fn(&mut SystemParams)| {
        let mut s = ok.clone();
        edit(&mut s.system);
        s
    };
    let stress = |xy: f64, yy: f64| with_system(&move |s| s.initial_stress = Some(InitialStress { xy, yy }));
    // xx yy = 1.5 x 0.5 = 0.75: |xy| = 0.86 is inside (0.7396), 0.87 outside (0.7569)
    let allowed = [
        with_system(&|s| s.alpha = 1.0),
        with_system(&|s| s.alpha = 1e-300),
        with_system(&|s| s.initial_temperature = 1e-300),
        stress(0.86, 0.5),
        stress(-0.86, 0.5),
        stress(0.0, 1e-300),
        RunSpec { transient_collisions_per_particle: 0.0, ..ok.clone() },
        RunSpec { measure_collisions_per_particle: 1e-300, ..ok.clone() },
        RunSpec { sample_every: SampleEvery::Time(1e-300), ..ok.clone() },
        RunSpec { collision_rate_factor: 1e-300, ..ok.clone() },
    ];
    for s in &allowed {
        assert!(s.validate().is_ok(), "{s:?}");
    }
    let refused = [
        (with_system(&|s| s.alpha = 0.0), "alpha"),
        (with_system(&|s| s.initial_temperature = 0.0), "initial_temperature"),
        (stress(0.0, 0.0), "initial_stress.yy"),
        (stress(0.87, 0.5), "initial_stress.xy"),
        (stress(-0.87, 0.5), "initial_stress.xy"),
        (RunSpec { transient_collisions_per_particle: -1e-300, ..ok.clone() }, "transient_collisions_per_particle"),
        (RunSpec { transient_collisions_per_particle: f64::INFINITY, ..ok.clone() }, "transient_collisions_per_particle"),
        (RunSpec { measure_collisions_per_particle: 0.0, ..ok.clone() }, "measure_collisions_per_particle"),
        (RunSpec { measure_collisions_per_particle: f64::INFINITY, ..ok.clone() }, "measure_collisions_per_particle"),
        (RunSpec { sample_every: SampleEvery::Time(0.0), ..ok.clone() }, "sample_every"),
        (RunSpec { sample_every: SampleEvery::CollisionsPerParticle(f64::INFINITY), ..ok.clone() }, "sample_every"),
        (RunSpec { collision_rate_factor: 0.0, ..ok.clone() }, "collision_rate_factor"),
        (RunSpec { collision_rate_factor: f64::INFINITY, ..ok.clone() }, "collision_rate_factor"),
    ];
    for (s, name) in &refused {
        let e = s.validate().err();
        assert!(matches!(&e, Some(SimError::InvalidParameter { name: n, .. }) if n == name), "{s:?}: {e:?}");
    }
}

/// The start's covariance against its definition: <V_x^2> + <V_y^2> = 2T (the trace of P/(nT)
/// is d = 2), so <V_x^2>/T = 2 - P_yy/(nT); typed in for one tensor.
#[test]
fn the_start_covariance_has_the_trace_of_the_temperature() {
    assert_eq!(InitialStress { xy: -0.25, yy: 0.75 }.covariance(), [1.25, -0.25, 0.75]);
}
