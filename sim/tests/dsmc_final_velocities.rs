//! The DSMC's final velocities (the snapshot the `measured` theory route is fed with): the run is
//! the same as without them, and they are the state the last sample was taken from.

use sim::{Engine, MomentSums, RunSpec, SampleEvery, SystemParams};

#[test]
fn final_velocities_are_the_last_samples_state_and_leave_the_run_unchanged() {
    let spec = RunSpec {
        engine: Engine::Dsmc,
        system: SystemParams {
            n_particles: 400,
            density: 0.02,
            alpha: 0.8,
            shear_rate: 6.32e-3,
            initial_temperature: 0.05,
            initial_stress: None,
        },
        transient_collisions_per_particle: 20.0,
        // a whole number of sampling intervals: the last sample is at the end of the window
        measure_collisions_per_particle: 10.0,
        sample_every: SampleEvery::CollisionsPerParticle(2.0),
        collision_rate_factor: 1.0,
    };
    let plain = sim::dsmc::run(&spec, 11, &|_| {}).unwrap();
    let (tr, v) = sim::dsmc::run_with_final_velocities(&spec, 11, &|_| {}).unwrap();
    assert_eq!(plain.samples.len(), tr.samples.len());
    for (a, b) in plain.samples.iter().zip(&tr.samples) {
        assert_eq!(a.moments.to_array(), b.moments.to_array());
    }
    assert_eq!(v.len(), 400);
    let last = tr.samples.last().unwrap().moments.to_array();
    let from_v = MomentSums::from_velocities(v.iter().map(|x| (x[0], x[1]))).to_array();
    for (k, (a, b)) in last.iter().zip(&from_v).enumerate() {
        assert!((a - b).abs() <= 1e-9 * a.abs().max(1e-300), "moment {}: {a} vs {b}", MomentSums::NAMES[k]);
    }
    // momentum: conserved by collisions and (with sum V_y = 0) by the shear drift
    let (px, py) = v.iter().fold((0.0, 0.0), |(x, y), u| (x + u[0], y + u[1]));
    let scale = from_v[1].sqrt();
    assert!(px.abs() < 1e-9 * scale && py.abs() < 1e-9 * scale, "total momentum {px} {py}");
}
