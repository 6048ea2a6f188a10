//! Direct simulation Monte Carlo of the spatially homogeneous inelastic
//! Boltzmann equation for the uniform shear flow, in the Lagrangian frame
//! (eq. `sbe`): N peculiar velocities, no positions.
//!
//! Dynamics (exact, no time step):
//! - every pair (i, j) collides as a Poisson process of rate
//!   `chi * (sigma / A) * int dsigma Theta(g.sigma)(g.sigma) = 2 chi sigma |g_ij| / A`,
//!   A = L^2 the box area and chi = `collision_rate_factor`; this is the
//!   dilute N-particle dynamics of the MD (each particle sees N - 1 others in
//!   A, so its Boltzmann density is (N - 1)/A, a 1/N effect), with the
//!   collision rule eq. `collisionRule` and the cos-weighted impact direction;
//! - between collisions the shear drift `dV_x/dt = -a V_y` acts exactly.
//!
//! Algorithm: thinning of a majorant Poisson process. Candidate events arrive
//! at rate `R = N(N-1) chi sigma G / A`, where G bounds every |g_ij| for as
//! long as R is used; a uniformly chosen pair is accepted with probability
//! |g_ij| / G. The drift is free: each particle stores `W_x = V_x + a tau V_y`
//! (constant between its collisions, tau = time since the last rebase), so
//! `V_x(tau) = W_x - a tau V_y` costs one multiply-add and no time stamp.
//! G is a rigorous bound: `2 S s(a tau_end)`, S the largest speed at any
//! particle's last update and `s` the largest stretch of a velocity by the
//! drift ([`kernel::shear_stretch`]); S is raised by each collision and
//! recomputed exactly at rebases, so the majorant tracks heating and cooling.
//! Poisson processes are memoryless, so the pending candidate can be dropped
//! whenever R changes or a sampling time is reached.
//!
//! Output: the same [`Trajectory`] as the MD; `virial` and `homogeneity` are
//! identically zero (no positions, no collisional transfer: the Boltzmann
//! limit). `stats.events` counts candidate pairs (accepted or not).

pub mod kernel;

use crate::{MomentSums, Homogeneity, RunSpec, Sample, SampleEvery, SimError, Trajectory, TrajectoryStats};
use kernel::{collision_impulse, lemire_index, lemire_threshold, shear_stretch, unit_f64};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Exp1, StandardNormal};

pub use kernel::enskog_chi_2d;

/// Drift allowed between exact recomputations of the majorant's speed bound
/// (a tau); the bound is inflated by at most `shear_stretch(REBASE_SHEAR)`.
const REBASE_SHEAR: f64 = 0.1;
/// Length (in a tau) of the pieces over which G is held constant.
const BOUND_SHEAR: f64 = 0.01;
/// Progress callback period, in collisions.
const PROGRESS_EVERY: u64 = 1 << 16;

/// Runs one DSMC trajectory. Same contract as [`crate::edmd::run`].
pub fn run(spec: &RunSpec, seed: u64, progress: &(dyn Fn(u64) + Sync)) -> Result<Trajectory, SimError> {
    spec.validate()?;
    if spec.system.n_particles > u32::MAX as usize {
        return Err(SimError::InvalidParameter {
            name: "n_particles",
            value: spec.system.n_particles.to_string(),
            allowed: "at most 2^32 - 1 for the dsmc engine",
        });
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut gas = Gas::maxwellian(spec, &mut rng);
    // Two streams (clock; pair and acceptance) so that the serial state
    // updates of the generator overlap in the hot loop.
    let mut streams = Streams { clock: Xoshiro256PlusPlus::seed_from_u64(rng.next_u64()), pair: rng };
    gas.run(spec, &mut streams, progress)
}

/// Independent random streams, all derived from the trajectory's seed.
struct Streams {
    clock: Xoshiro256PlusPlus,
    pair: Xoshiro256PlusPlus,
}

/// The N velocities and the clocks of the majorant.
struct Gas {
    /// [W_x, V_y] per particle (array of pairs: one cache line per particle).
    w: Vec<[f64; 2]>,
    shear: f64,
    q: f64,
    /// Absolute time of the last rebase and time since it.
    t0: f64,
    tau: f64,
    /// Squared speed bound S^2 (see module doc).
    s2: f64,
    /// Rate per unit majorant speed: N(N-1) chi sigma / A.
    rate_per_speed: f64,
    /// Current majorant G^2 and candidate rate R.
    g2max: f64,
    rate: f64,
    /// End (in tau) of the piece over which G is constant.
    tau_bound_end: f64,
    collisions_at_rebase: u64,
}

impl Gas {
    /// Maxwellian at the initial temperature, zero total momentum, rescaled so
    /// that the kinetic temperature is exactly `initial_temperature`.
    fn maxwellian(spec: &RunSpec, rng: &mut Xoshiro256PlusPlus) -> Gas {
        let s = &spec.system;
        let n = s.n_particles;
        let mut w: Vec<[f64; 2]> = (0..n)
            .map(|_| [StandardNormal.sample(rng), StandardNormal.sample(rng)])
            .collect();
        let (mx, my) = w.iter().fold((0.0, 0.0), |(a, b), v| (a + v[0], b + v[1]));
        let (mx, my) = (mx / n as f64, my / n as f64);
        for v in &mut w {
            v[0] -= mx;
            v[1] -= my;
        }
        let v2: f64 = w.iter().map(|v| v[0] * v[0] + v[1] * v[1]).sum();
        let scale = (2.0 * n as f64 * s.initial_temperature / v2).sqrt();
        for v in &mut w {
            v[0] *= scale;
            v[1] *= scale;
        }
        let area = n as f64 / s.density;
        let mut gas = Gas {
            w,
            shear: s.shear_rate,
            q: 0.5 * (1.0 + s.alpha),
            t0: 0.0,
            tau: 0.0,
            s2: 0.0,
            rate_per_speed: n as f64 * (n as f64 - 1.0) * spec.collision_rate_factor / area,
            g2max: 0.0,
            rate: 0.0,
            tau_bound_end: 0.0,
            collisions_at_rebase: 0,
        };
        gas.rebase(0, None);
        gas
    }

    #[inline(always)]
    fn time(&self) -> f64 {
        self.t0 + self.tau
    }

    /// Brings W_x to the current time (tau = 0), recomputes S exactly and,
    /// if asked, the moment totals in the same pass.
    fn rebase(&mut self, collisions: u64, moments: Option<&mut MomentSums>) {
        let at = self.shear * self.tau;
        let mut s2: f64 = 0.0;
        match moments {
            Some(m) => {
                for v in &mut self.w {
                    v[0] -= at * v[1];
                    m.add(v[0], v[1]);
                    s2 = s2.max(v[0] * v[0] + v[1] * v[1]);
                }
            }
            None => {
                // Four independent maxima so the loop is not one long dependency chain.
                let mut m = [0.0f64; 4];
                let mut chunks = self.w.chunks_exact_mut(4);
                for c in &mut chunks {
                    for (v, mk) in c.iter_mut().zip(m.iter_mut()) {
                        v[0] -= at * v[1];
                        let x = v[0] * v[0] + v[1] * v[1];
                        if x > *mk {
                            *mk = x;
                        }
                    }
                }
                for v in chunks.into_remainder() {
                    v[0] -= at * v[1];
                    s2 = s2.max(v[0] * v[0] + v[1] * v[1]);
                }
                s2 = m.iter().fold(s2, |a, &b| a.max(b));
            }
        }
        self.t0 += self.tau;
        self.tau = 0.0;
        self.s2 = s2;
        self.collisions_at_rebase = collisions;
        self.new_bound_piece();
    }

    /// Starts a piece of constant majorant G = 2 S s(a tau_end).
    fn new_bound_piece(&mut self) {
        self.tau_bound_end = if self.shear > 0.0 { self.tau + BOUND_SHEAR / self.shear } else { f64::INFINITY };
        self.update_majorant();
    }

    #[inline]
    fn update_majorant(&mut self) {
        // The largest tau this piece can reach: its end or the next rebase.
        let stretch = if self.shear > 0.0 {
            shear_stretch((self.shear * self.tau_bound_end).min(REBASE_SHEAR))
        } else {
            1.0
        };
        // Tiny relative safety margin against rounding in |g| <= 2 S s.
        let g = 2.0 * self.s2.sqrt() * stretch * (1.0 + 1e-12);
        self.g2max = g * g;
        self.rate = self.rate_per_speed * g;
    }

    fn run(
        &mut self,
        spec: &RunSpec,
        rng: &mut Streams,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Trajectory, SimError> {
        let n = self.w.len();
        let half_n = 0.5 * n as f64;
        let transient_end = (spec.transient_collisions_per_particle * half_n).round() as u64;
        let window_len = (spec.measure_collisions_per_particle * half_n).round().max(1.0) as u64;
        let window_end = transient_end + window_len;
        let rebase_every = (n as u64 / 2).max(1);
        let tau_rebase = if self.shear > 0.0 { REBASE_SHEAR / self.shear } else { f64::INFINITY };


        let mut samples: Vec<Sample> = Vec::new();
        let mut collisions: u64 = 0;
        let mut events: u64 = 0;
        let mut next_progress = PROGRESS_EVERY;
        let mut in_window = false;
        let mut window_t0 = 0.0;
        // Sampling schedule: index of the next sample.
        let mut k_sample: u64 = 0;
        let sample_count = |k: u64, x: f64| transient_end + (k as f64 * x * half_n).round() as u64;
        let mut next_sample_count = u64::MAX;
        let mut next_sample_time = f64::INFINITY; // absolute time

        // Measurement window opening (possibly at t = 0).
        let open_window = |gas: &mut Gas,
                               collisions: u64,
                               samples: &mut Vec<Sample>,
                               in_window: &mut bool,
                               window_t0: &mut f64,
                               k_sample: &mut u64,
                               next_sample_count: &mut u64,
                               next_sample_time: &mut f64| {
            *in_window = true;
            *window_t0 = gas.time();
            samples.push(gas.sample(collisions, transient_end, *window_t0));
            *k_sample = 1;
            match spec.sample_every {
                SampleEvery::CollisionsPerParticle(x) => {
                    let mut c = sample_count(1, x);
                    while c <= collisions {
                        *k_sample += 1;
                        c = sample_count(*k_sample, x);
                    }
                    *next_sample_count = if c <= window_end { c } else { u64::MAX };
                }
                SampleEvery::Time(dt) => *next_sample_time = *window_t0 + dt,
            }
        };
        if transient_end == 0 {
            open_window(self, 0, &mut samples, &mut in_window, &mut window_t0, &mut k_sample,
                &mut next_sample_count, &mut next_sample_time);
        }

        let next_count_stop = |in_window: bool, next_sample_count: u64, collisions_at_rebase: u64, next_progress: u64| {
            let phase_end = if in_window { window_end } else { transient_end };
            phase_end.min(next_sample_count).min(collisions_at_rebase + rebase_every).min(next_progress)
        };
        let mut count_stop = next_count_stop(in_window, next_sample_count, self.collisions_at_rebase, next_progress);

        loop {
            // The three clocks, in tau: majorant piece, rebase, sampling time.
            let stops = [self.tau_bound_end, tau_rebase, next_sample_time - self.t0];
            let (which, tau_stop) = stops
                .iter()
                .copied()
                .enumerate()
                .fold((0, f64::INFINITY), |b, (k, t)| if t < b.1 { (k, t) } else { b });
            if count_stop <= collisions {
                return Err(SimError::Internal(format!("dsmc bookkeeping: count stop {count_stop} <= {collisions}")));
            }
            let (done, cand, hit_time) = self.collide_until(rng, tau_stop, count_stop - collisions)?;
            collisions += done;
            events += cand;
            if hit_time {
                match which {
                    2 => {
                        let s = self.sample(collisions, transient_end, window_t0);
                        samples.push(s);
                        k_sample += 1;
                        if let SampleEvery::Time(dts) = spec.sample_every {
                            next_sample_time = window_t0 + k_sample as f64 * dts;
                        }
                    }
                    1 => self.rebase(collisions, None),
                    _ => self.new_bound_piece(),
                }
                continue;
            }
            // Reached count_stop.
            if collisions >= next_progress {
                progress(collisions);
                next_progress += PROGRESS_EVERY;
            }
            if !in_window && collisions >= transient_end {
                open_window(self, collisions, &mut samples, &mut in_window, &mut window_t0,
                    &mut k_sample, &mut next_sample_count, &mut next_sample_time);
            } else if in_window && collisions >= next_sample_count {
                let s = self.sample(collisions, transient_end, window_t0);
                samples.push(s);
                k_sample += 1;
                if let SampleEvery::CollisionsPerParticle(x) = spec.sample_every {
                    let c = sample_count(k_sample, x);
                    next_sample_count = if c <= window_end { c.max(collisions + 1) } else { u64::MAX };
                }
            }
            if in_window && collisions >= window_end {
                break;
            }
            if collisions >= self.collisions_at_rebase + rebase_every {
                self.rebase(collisions, None);
            }
            count_stop = next_count_stop(in_window, next_sample_count, self.collisions_at_rebase, next_progress);
        }
        progress(collisions);
        let stats = TrajectoryStats {
            collisions,
            events,
            max_overlap: 0.0,
            total_time: self.time(),
            transient_time: window_t0,
        };
        Ok(Trajectory { samples, stats })
    }

    /// The hot loop: candidates and collisions until the time `tau_stop`
    /// (returns `hit_time = true`, with tau = tau_stop) or until `max_collisions`
    /// collisions. Returns (collisions, candidates, hit_time).
    #[inline(never)]
    fn collide_until(
        &mut self,
        rng: &mut Streams,
        tau_stop: f64,
        max_collisions: u64,
    ) -> Result<(u64, u64, bool), SimError> {
        let n = self.w.len() as u32;
        let (thr_i, thr_j) = (lemire_threshold(n), lemire_threshold(n - 1));
        let (shear, q) = (self.shear, self.q);
        let mut tau = self.tau;
        let mut done = 0u64;
        let mut cand = 0u64;
        loop {
            if !(self.rate > 0.0 && self.rate.is_finite()) {
                return Err(SimError::Internal(format!(
                    "dsmc majorant rate {} (speed bound^2 {}) at t = {}: the gas has no thermal motion",
                    self.rate, self.s2, self.t0 + tau
                )));
            }
            let inv_rate = 1.0 / self.rate;
            let g2max = self.g2max;
            // Inner loop: G fixed until a collision raises S.
            loop {
                let dt = <Exp1 as Distribution<f64>>::sample(&Exp1, &mut rng.clock) * inv_rate;
                tau += dt;
                if tau >= tau_stop {
                    // No candidate before the stop; memorylessness lets us restart there.
                    self.tau = tau_stop;
                    return Ok((done, cand, true));
                }
                cand += 1;
                let bits = rng.pair.next_u64();
                let (Some(i), Some(mut j)) =
                    (lemire_index((bits >> 32) as u32, n, thr_i), lemire_index(bits as u32, n - 1, thr_j))
                else {
                    continue; // rejected index draw (prob ~ 1e-6): a fresh candidate
                };
                if j >= i {
                    j += 1;
                }
                let at = shear * tau;
                let (wi, wj) = (self.w[i], self.w[j]);
                let vxi = wi[0] - at * wi[1];
                let vxj = wj[0] - at * wj[1];
                let gx = vxi - vxj;
                let gy = wi[1] - wj[1];
                let g2 = gx * gx + gy * gy;
                let u = unit_f64(rng.pair.next_u64());
                if u * u * g2max >= g2 {
                    continue;
                }
                if g2 > g2max {
                    return Err(SimError::Internal(format!(
                        "dsmc majorant violated: |g|^2 = {g2} > G^2 = {g2max} at t = {}",
                        self.t0 + tau
                    )));
                }
                // Accepted: collide with a cos-weighted impact direction.
                let us = 2.0 * unit_f64(rng.pair.next_u64()) - 1.0;
                let (dx, dy) = collision_impulse(gx, gy, us, q);
                let (vxi, vyi) = (vxi - dx, wi[1] - dy);
                let (vxj, vyj) = (vxj + dx, wj[1] + dy);
                self.w[i] = [vxi + at * vyi, vyi];
                self.w[j] = [vxj + at * vyj, vyj];
                done += 1;
                let s2 = (vxi * vxi + vyi * vyi).max(vxj * vxj + vyj * vyj);
                let raised = s2 > self.s2;
                if raised {
                    self.s2 = s2;
                    self.update_majorant();
                }
                if done == max_collisions {
                    self.tau = tau;
                    return Ok((done, cand, false));
                }
                if raised {
                    break;
                }
            }
        }
    }

    /// Moment totals at the current time (rebases in the same pass).
    fn sample(&mut self, collisions: u64, transient_end: u64, window_t0: f64) -> Sample {
        let mut m = MomentSums::default();
        self.rebase(collisions, Some(&mut m));
        Sample {
            time: self.time() - window_t0,
            collisions: collisions - transient_end.min(collisions),
            moments: m,
            virial: [0.0; 3],
            homogeneity: Homogeneity::default(),
        }
    }
}
