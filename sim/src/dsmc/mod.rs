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
//! Algorithm: thinning of a majorant Poisson process with per-particle
//! speed bounds. Each particle stores `W_x = V_x + a tau V_y` (constant
//! between its collisions, tau = time since the last rebase), so
//! `V_x(tau) = W_x - a tau V_y` costs one multiply-add and no time stamp.
//! `|V_i(tau)|^2` is a convex quadratic in tau, so its largest value up to the
//! end of the rebase interval (a drift of REBASE_SHEAR) is at an endpoint
//! ([`kernel::speed2_bound`]); this gives a bound `b_i = unit * bound[i]`
//! valid until the next rebase, stored as an integer and recomputed only when
//! particle i collides (and for all particles at rebases).
//! Since `|g_ij| <= b_i + b_j`, candidates arrive at the rate
//! `R = 2 chi sigma (N - 1) unit B' / A`, with `B'` an integer a little above
//! `B = sum_i bound[i]` (exact integer sums): a candidate is kept with the
//! exact integer probability `B / B'`, i is drawn with probability
//! `bound[i] / B` (uniform i accepted with probability `bound[i] / 2^32`), j
//! uniformly among the others, and the pair is accepted with probability
//! `|g_ij| / (b_i + b_j)`. Summed over the two orders this proposes pair
//! {i, j} at rate `2 chi sigma (b_i + b_j) / A`, so the accepted pairs collide
//! at exactly the Boltzmann rate. (The pair's acceptance uniform has 32 bits,
//! shared with the draw of j, so its probability is `|g_ij| / (b_i + b_j)`
//! rounded up to a multiple of 2^-32: a relative rate error below
//! 2^-32 / 0.001 even for a pair at a thousandth of its bound.) R changes
//! only when B exceeds B' or at a rebase, so the waiting times do not wait on
//! the arithmetic of the latest collision; Poisson processes are memoryless,
//! so a fresh waiting time is drawn after each change and at every stop.
//!
//! Output: the same [`Trajectory`] as the MD; `virial` and `homogeneity` are
//! identically zero (no positions, no collisional transfer: the Boltzmann
//! limit). `stats.events` counts candidate pairs (accepted or not); the
//! draws that select i are not counted.

pub mod kernel;

use crate::{Homogeneity, MomentSums, RunSpec, Sample, SampleEvery, SimError, Trajectory, TrajectoryStats};
use kernel::{
    impact_direction, impulse_along, lemire_index, lemire_index64, lemire_threshold, lemire_threshold64, speed2_bound, unit_f64,
    unit_f64_32,
};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Exp1};

/// Drift (a tau) per rebase interval: the speed bounds hold until its end, so
/// a longer interval loosens them and a shorter one rebases more often.
const REBASE_SHEAR: f64 = 0.3;
/// Largest integer speed bound: 32 bits, so that one u64 draw gives both the
/// index of i and its exact acceptance test.
const BOUND_CAP: u64 = u32::MAX as u64;
/// Clamp of a collision's bound in units (a plain number above BOUND_CAP).
const BOUND_CLAMP: f64 = (1u64 << 40) as f64;
/// Relative safety margin of every speed bound against rounding.
const BOUND_MARGIN: f64 = 1.0 + 1e-12;
/// `rate_total` exceeds the bounds' sum by 1/RATE_TOTAL_SLACK when set.
const RATE_TOTAL_SLACK: u64 = 64;
/// Progress callback period, in collisions.
const PROGRESS_EVERY: u64 = 1 << 16;

/// Runs one DSMC trajectory. Same contract as [`crate::edmd::run`].
pub fn run(spec: &RunSpec, seed: u64, progress: &(dyn Fn(u64) + Sync)) -> Result<Trajectory, SimError> {
    run_built(spec, seed, progress, crate::wide::available()).map(|(tr, _)| tr)
}

/// [`run`], also returning the N peculiar velocities [V_x, V_y] at the end of the window (a
/// snapshot of the steady state's one-particle distribution). The trajectory is the same bit for
/// bit as [`run`]'s.
pub fn run_with_final_velocities(
    spec: &RunSpec,
    seed: u64,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(Trajectory, Vec<[f64; 2]>), SimError> {
    run_built(spec, seed, progress, crate::wide::available())
}

/// [`run`] on the portable build of the hot loop even where the AVX-512
/// build could run (for comparisons: the trajectory is the same bit for bit).
pub fn run_portable(spec: &RunSpec, seed: u64, progress: &(dyn Fn(u64) + Sync)) -> Result<Trajectory, SimError> {
    run_built(spec, seed, progress, false).map(|(tr, _)| tr)
}

fn run_built(
    spec: &RunSpec,
    seed: u64,
    progress: &(dyn Fn(u64) + Sync),
    wide: bool,
) -> Result<(Trajectory, Vec<[f64; 2]>), SimError> {
    spec.validate()?;
    if spec.system.n_particles > u32::MAX as usize {
        return Err(SimError::InvalidParameter {
            name: "n_particles",
            value: spec.system.n_particles.to_string(),
            allowed: "at most 2^32 - 1 for the dsmc engine",
        });
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut gas = Gas::initial(spec, &mut rng);
    // Two streams (clock; pair and acceptance) so that the serial state
    // updates of the generator overlap in the hot loop.
    let mut streams = Streams { clock: Xoshiro256PlusPlus::seed_from_u64(rng.next_u64()), pair: rng };
    gas.next_impact = impact_direction(2.0 * unit_f64(streams.pair.next_u64()) - 1.0);
    gas.wide = wide;
    let tr = gas.run(spec, &mut streams, progress)?;
    Ok((tr, gas.peculiar_velocities()))
}

/// Independent random streams, all derived from the trajectory's seed.
struct Streams {
    clock: Xoshiro256PlusPlus,
    pair: Xoshiro256PlusPlus,
}

/// The N velocities and the speed bounds of the majorant.
struct Gas {
    /// [W_x, V_y] per particle (pairs: one particle's velocity in one load).
    w: Vec<[f64; 2]>,
    /// |V_i(tau)| <= unit * bound[i] until the end of the rebase interval.
    bound: Vec<u32>,
    /// Exact sum of `bound` (< 2^64 since N < 2^32).
    bound_total: u64,
    /// A rebase rescales the unit once the sum falls below this (cooling).
    rescale_below: u64,
    /// The candidate rate is built on `rate_total >= bound_total` (B' in the
    /// module doc), and a candidate is kept with probability
    /// `bound_total / rate_total`.
    rate_total: u64,
    /// `lemire_threshold64(rate_total)`.
    rate_total_threshold: u64,
    unit: f64,
    /// BOUND_MARGIN / unit: speed to (real-valued) bound units.
    to_units: f64,
    shear: f64,
    q: f64,
    /// Absolute time of the last rebase and time since it.
    t0: f64,
    tau: f64,
    /// a tau at the end of the rebase interval (0 without shear: no drift).
    at_end: f64,
    /// Candidate rate per unit of summed speed bound: 2 chi sigma (N - 1) / A.
    rate_per_speed: f64,
    /// Impact direction of the next collision, drawn ahead (see [`kernel::impact_direction`]).
    next_impact: (f64, f64),
    /// A collision produced a bound above BOUND_CAP, or the gas cooled
    /// enough to waste draws: rebase before drawing again.
    needs_rebase: bool,
    /// Run the AVX-512 build of the hot loop ([`crate::wide`]).
    wide: bool,
}

impl Gas {
    /// The initial velocities ([`crate::start::velocities`]): zero total momentum, the kinetic
    /// temperature exactly `initial_temperature`.
    fn initial(spec: &RunSpec, rng: &mut Xoshiro256PlusPlus) -> Gas {
        let s = &spec.system;
        let n = s.n_particles;
        let w = crate::start::velocities(n, s.initial_temperature, s.initial_stress, rng);
        let area = n as f64 / s.density;
        let mut gas = Gas {
            bound: vec![0; n],
            bound_total: 0,
            rescale_below: 0,
            rate_total: 0,
            rate_total_threshold: 0,
            unit: 0.0,
            to_units: 0.0,
            w,
            shear: s.shear_rate,
            q: 0.5 * (1.0 + s.alpha),
            t0: 0.0,
            tau: 0.0,
            at_end: if s.shear_rate > 0.0 { s.shear_rate * (REBASE_SHEAR / s.shear_rate) } else { 0.0 },
            rate_per_speed: 2.0 * (n as f64 - 1.0) * spec.collision_rate_factor / area,
            needs_rebase: false,
            wide: false,             // set in `run_built`
            next_impact: (1.0, 0.0), // drawn in `run`
        };
        gas.rebase();
        gas
    }

    #[inline(always)]
    fn time(&self) -> f64 {
        self.t0 + self.tau
    }

    /// Sets the candidate rate's total a little above the bounds' sum.
    fn raise_rate_total(&mut self) {
        let t = self.bound_total.saturating_add(self.bound_total / RATE_TOTAL_SLACK).max(1);
        self.rate_total = t;
        self.rate_total_threshold = lemire_threshold64(t);
    }

    /// Brings W_x to the current time (tau = 0), starts a rebase interval and
    /// recomputes every speed bound for it, with the unit set by the largest.
    fn rebase(&mut self) {
        let at = self.shear * self.tau;
        let at_end = self.at_end;
        // kernel::speed2_bound with a plain max (speeds are finite).
        let s2b = |v: [f64; 2]| {
            let vy2 = v[1] * v[1];
            let ve = v[0] - at_end * v[1];
            fmax(v[0] * v[0] + vy2, ve * ve + vy2)
        };
        // Four independent maxima so the loop is not one long dependency chain.
        let mut m = [0.0f64; 4];
        let mut chunks = self.w.chunks_exact_mut(4);
        for c in &mut chunks {
            for (v, mk) in c.iter_mut().zip(m.iter_mut()) {
                v[0] -= at * v[1];
                *mk = fmax(*mk, s2b(*v));
            }
        }
        for v in chunks.into_remainder() {
            v[0] -= at * v[1];
            m[0] = fmax(m[0], s2b(*v));
        }
        let s2 = fmax(fmax(m[0], m[1]), fmax(m[2], m[3]));
        // The largest bound maps to at most BOUND_CAP - 1 whatever the rounding.
        self.unit = s2.sqrt() * BOUND_MARGIN / (BOUND_CAP - 2) as f64;
        self.to_units = BOUND_MARGIN / self.unit;
        let to_units = self.to_units;
        let mut total = 0u64;
        for (b, &v) in self.bound.iter_mut().zip(&self.w) {
            // At most BOUND_CAP - 1 by the choice of unit; the clamp is for safety.
            let k = bound_units(s2b(v), to_units, (BOUND_CAP - 2) as f64);
            *b = k as u32;
            total += k;
        }
        self.bound_total = total;
        self.rescale_below = total - total / 4;
        self.raise_rate_total();
        self.needs_rebase = false;
        self.t0 += self.tau;
        self.tau = 0.0;
    }

    fn run(&mut self, spec: &RunSpec, rng: &mut Streams, progress: &(dyn Fn(u64) + Sync)) -> Result<Trajectory, SimError> {
        let n = self.w.len();
        let half_n = 0.5 * n as f64;
        let transient_end = (spec.transient_collisions_per_particle * half_n).round() as u64;
        let window_len = (spec.measure_collisions_per_particle * half_n).round().max(1.0) as u64;
        let window_end = transient_end + window_len;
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
            open_window(
                self,
                0,
                &mut samples,
                &mut in_window,
                &mut window_t0,
                &mut k_sample,
                &mut next_sample_count,
                &mut next_sample_time,
            );
        }

        let next_count_stop = |in_window: bool, next_sample_count: u64, next_progress: u64| {
            let phase_end = if in_window { window_end } else { transient_end };
            phase_end.min(next_sample_count).min(next_progress)
        };
        let mut count_stop = next_count_stop(in_window, next_sample_count, next_progress);

        loop {
            // The two clocks, in tau: end of the rebase interval, sampling time.
            let stops = [tau_rebase, next_sample_time - self.t0];
            let (which, tau_stop) =
                stops.iter().copied().enumerate().fold((0, f64::INFINITY), |b, (k, t)| if t < b.1 { (k, t) } else { b });
            if count_stop <= collisions {
                return Err(SimError::Internal(format!("dsmc bookkeeping: count stop {count_stop} <= {collisions}")));
            }
            let (done, cand, hit_time) = self.collide_until(rng, tau_stop, count_stop - collisions)?;
            collisions += done;
            events += cand;
            if self.needs_rebase {
                self.rebase();
            }
            if hit_time {
                match which {
                    1 => {
                        let s = self.sample(collisions, transient_end, window_t0);
                        samples.push(s);
                        k_sample += 1;
                        if let SampleEvery::Time(dts) = spec.sample_every {
                            next_sample_time = window_t0 + k_sample as f64 * dts;
                        }
                    }
                    _ => self.rebase(),
                }
                continue;
            }
            // Reached count_stop.
            if collisions >= next_progress {
                progress(collisions);
                next_progress += PROGRESS_EVERY;
            }
            if !in_window && collisions >= transient_end {
                open_window(
                    self,
                    collisions,
                    &mut samples,
                    &mut in_window,
                    &mut window_t0,
                    &mut k_sample,
                    &mut next_sample_count,
                    &mut next_sample_time,
                );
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
            count_stop = next_count_stop(in_window, next_sample_count, next_progress);
        }
        progress(collisions);
        let stats = TrajectoryStats { collisions, events, max_overlap: 0.0, total_time: self.time(), transient_time: window_t0 };
        Ok(Trajectory { samples, stats })
    }

    /// The hot loop: candidates and collisions until the time `tau_stop`
    /// (returns `hit_time = true`, with tau = tau_stop), until `max_collisions`
    /// collisions, or until a collision sets `needs_rebase`.
    /// Returns (collisions, candidates, hit_time).
    #[inline(never)]
    fn collide_until(&mut self, rng: &mut Streams, tau_stop: f64, max_collisions: u64) -> Result<(u64, u64, bool), SimError> {
        // Local copies of the generators: their states can live in registers
        // (through `rng` they are stored back after every draw, since the
        // exponential sampler may call `log`).
        let mut local = Streams { clock: rng.clock.clone(), pair: rng.pair.clone() };
        let out = self.collide_until_in_build(&mut local, tau_stop, max_collisions);
        *rng = local;
        out
    }

    crate::wide::wide_dispatch! {
        /// [`Gas::collide_until_with`] in the AVX-512 build where it runs ([`crate::wide`]).
        fn collide_until_in_build(&mut self, rng: &mut Streams, tau_stop: f64, max_collisions: u64)
            -> Result<(u64, u64, bool), SimError>
            = collide_until_with, wide build collide_until_wide if self.wide
    }

    /// [`Gas::collide_until`] on generators it owns.
    #[inline(always)]
    fn collide_until_with(
        &mut self,
        rng: &mut Streams,
        tau_stop: f64,
        max_collisions: u64,
    ) -> Result<(u64, u64, bool), SimError> {
        let n = self.w.len() as u32;
        let (thr_i, thr_j) = (lemire_threshold(n), lemire_threshold(n - 1));
        let (shear, q, at_end, unit, to_units) = (self.shear, self.q, self.at_end, self.unit, self.to_units);
        let mut tau = self.tau;
        let mut done = 0u64;
        let mut cand = 0u64;
        loop {
            let rate = self.rate_per_speed * unit * self.rate_total as f64;
            if !(rate > 0.0 && rate.is_finite()) {
                return Err(SimError::Internal(format!(
                    "dsmc majorant rate {rate} (speed unit {unit}) at t = {}: the gas has no thermal motion",
                    self.t0 + tau
                )));
            }
            let inv_rate = 1.0 / rate;
            let (rate_total, rate_thr) = (self.rate_total, self.rate_total_threshold);
            // Inner loop: R fixed until a collision raises the bounds' sum past rate_total.
            loop {
                let dt = <Exp1 as Distribution<f64>>::sample(&Exp1, &mut rng.clock) * inv_rate;
                tau += dt;
                if tau >= tau_stop {
                    // No candidate before the stop; memorylessness lets us restart there.
                    self.tau = tau_stop;
                    return Ok((done, cand, true));
                }
                // Kept with probability bound_total / rate_total (exact integers).
                let r = loop {
                    if let Some(r) = lemire_index64(rng.pair.next_u64(), rate_total, rate_thr) {
                        break r;
                    }
                };
                if r >= self.bound_total {
                    continue;
                }
                cand += 1;
                // i with probability bound[i] / B: uniform i (high 32 bits),
                // kept with probability bound[i] / 2^32 (low 32 bits).
                let i = loop {
                    let bits = rng.pair.next_u64();
                    if let Some(i) = lemire_index((bits >> 32) as u32, n, thr_i)
                        && (bits as u32) < self.bound[i]
                    {
                        break i;
                    }
                };
                // j uniform among the others. A rejected index draw (prob < N / 2^32)
                // is redrawn: dropping the candidate would thin the rate by that much.
                // The same draw's low 32 bits give the pair's acceptance uniform
                // (independent of j, which uses only the high bits): the
                // acceptance probability is exact to 2^-32 (see [`unit_f64_32`]).
                let (mut j, u) = loop {
                    let bits = rng.pair.next_u64();
                    if let Some(j) = lemire_index((bits >> 32) as u32, n - 1, thr_j) {
                        break (j, unit_f64_32(bits as u32));
                    }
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
                let (bi, bj) = (self.bound[i] as u64, self.bound[j] as u64);
                let gmax = (bi + bj) as f64 * unit;
                let g2max = gmax * gmax;
                if u * u * g2max >= g2 {
                    continue;
                }
                if g2 > g2max {
                    return Err(SimError::Internal(format!(
                        "dsmc majorant violated: |g|^2 = {g2} > G^2 = {g2max} at t = {}",
                        self.t0 + tau
                    )));
                }
                // Accepted: collide with a cos-weighted impact direction, drawn
                // ahead so that its square root is off the collision's critical path.
                let (dx, dy) = impulse_along(gx, gy, self.next_impact, q);
                self.next_impact = impact_direction(2.0 * unit_f64(rng.pair.next_u64()) - 1.0);
                let (vxi, vyi) = (vxi - dx, wi[1] - dy);
                let (vxj, vyj) = (vxj + dx, wj[1] + dy);
                let (wxi, wxj) = (vxi + at * vyi, vxj + at * vyj);
                self.w[i] = [wxi, vyi];
                self.w[j] = [wxj, vyj];
                // New bounds from now (V) to the end of the interval (W_x - a tau_end V_y).
                // Clamped far above BOUND_CAP: an overflow is detected below.
                let ki = bound_units(speed2_bound(vxi, vyi, at_end - at), to_units, BOUND_CLAMP);
                let kj = bound_units(speed2_bound(vxj, vyj, at_end - at), to_units, BOUND_CLAMP);
                self.bound[i] = ki.min(BOUND_CAP) as u32;
                self.bound[j] = kj.min(BOUND_CAP) as u32;
                self.bound_total = self.bound_total - bi - bj + ki.min(BOUND_CAP) + kj.min(BOUND_CAP);
                done += 1;
                if ki.max(kj) > BOUND_CAP || self.bound_total < self.rescale_below {
                    self.needs_rebase = true;
                }
                if done == max_collisions || self.needs_rebase {
                    self.tau = tau;
                    return Ok((done, cand, false));
                }
                if self.bound_total > rate_total {
                    self.raise_rate_total();
                    break;
                }
            }
        }
    }

    /// The peculiar velocities now: V_x = W_x - a tau V_y.
    fn peculiar_velocities(&self) -> Vec<[f64; 2]> {
        let at = self.shear * self.tau;
        self.w.iter().map(|v| [v[0] - at * v[1], v[1]]).collect()
    }

    /// Moment totals at the current time (the state is left as it is).
    fn sample(&self, collisions: u64, transient_end: u64, window_t0: f64) -> Sample {
        let at = self.shear * self.tau;
        let mut m = MomentSums::default();
        for v in &self.w {
            m.add(v[0] - at * v[1], v[1]);
        }
        Sample {
            time: self.time() - window_t0,
            collisions: collisions - transient_end.min(collisions),
            moments: m,
            virial: [0.0; 3],
            homogeneity: Homogeneity::default(),
        }
    }
}

/// max(a, b) as one instruction (no NaN special case: speeds are finite).
#[inline(always)]
fn fmax(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// Integer bound (in units of `1 / to_units`, margin included) on a speed
/// whose square is at most `s2`, clamped to `limit + 1`: `round(x + 1) >= x`,
/// rounded by adding 2^52 (exact integer arithmetic in f64, which SSE2
/// vectorizes; x86-64 has no packed f64-to-integer conversion).
#[inline(always)]
fn bound_units(s2: f64, to_units: f64, limit: f64) -> u64 {
    const TWO52: f64 = 4_503_599_627_370_496.0;
    let x = (s2.sqrt() * to_units).min(limit);
    (x + (TWO52 + 1.0)).to_bits() - TWO52.to_bits()
}
