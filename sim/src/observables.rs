//! What a trajectory records: totals of velocity moments built from peculiar
//! velocities V = v - a y e_x, the collision count, the collisional (virial)
//! transfer, and a homogeneity diagnostic.

use serde::{Deserialize, Serialize};

/// Totals over all particles of the monomials of the peculiar velocity that
/// the paper's B_ij(0) and one-particle moments need.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MomentSums {
    /// sum 1 = N
    pub count: f64,
    pub v2: f64,
    pub vxvy: f64,
    pub vy2: f64,
    pub vx2: f64,
    pub v4: f64,
    pub v2vy2: f64,
    pub vx2vy2: f64,
    pub vxvy3: f64,
    pub vy4: f64,
    pub v2vxvy: f64,
}

impl MomentSums {
    /// Adds one particle's peculiar velocity (vx, vy).
    #[inline]
    pub fn add(&mut self, vx: f64, vy: f64) {
        let vx2 = vx * vx;
        let vy2 = vy * vy;
        let v2 = vx2 + vy2;
        let vxvy = vx * vy;
        self.count += 1.0;
        self.v2 += v2;
        self.vxvy += vxvy;
        self.vy2 += vy2;
        self.vx2 += vx2;
        self.v4 += v2 * v2;
        self.v2vy2 += v2 * vy2;
        self.vx2vy2 += vx2 * vy2;
        self.vxvy3 += vxvy * vy2;
        self.vy4 += vy2 * vy2;
        self.v2vxvy += v2 * vxvy;
    }

    /// Totals of a set of peculiar velocities.
    pub fn from_velocities(velocities: impl IntoIterator<Item = (f64, f64)>) -> Self {
        let mut m = Self::default();
        for (vx, vy) in velocities {
            m.add(vx, vy);
        }
        m
    }

    /// Column names, in the order of [`MomentSums::to_array`].
    pub const NAMES: [&'static str; 11] =
        ["count", "v2", "vxvy", "vy2", "vx2", "v4", "v2vy2", "vx2vy2", "vxvy3", "vy4", "v2vxvy"];

    pub fn to_array(&self) -> [f64; 11] {
        [self.count, self.v2, self.vxvy, self.vy2, self.vx2, self.v4, self.v2vy2, self.vx2vy2, self.vxvy3, self.vy4, self.v2vxvy]
    }

    pub fn from_array(a: [f64; 11]) -> Self {
        Self {
            count: a[0],
            v2: a[1],
            vxvy: a[2],
            vy2: a[3],
            vx2: a[4],
            v4: a[5],
            v2vy2: a[6],
            vx2vy2: a[7],
            vxvy3: a[8],
            vy4: a[9],
            v2vxvy: a[10],
        }
    }

    /// Granular temperature T = m <V^2> / d with d = 2.
    pub fn temperature(&self) -> f64 {
        self.v2 / (2.0 * self.count)
    }
}

/// Homogeneity diagnostic at one sample, in the Lagrangian (sheared) frame.
///
/// The USF is unstable in large boxes; a trajectory that forms shear bands or
/// clusters shows large values here and must be flagged, not averaged.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Homogeneity {
    /// |(1/N) sum_k exp(2 pi i x_k / L)|: lowest density mode along x.
    pub density_mode_x: f64,
    /// |(1/N) sum_k exp(2 pi i y_k / L)|: lowest density mode along y.
    pub density_mode_y: f64,
    /// |(2/N) sum_k V_x,k exp(2 pi i y_k / L)| / sqrt(T): amplitude of the
    /// lowest Fourier mode of the deviation of the x-velocity profile from the
    /// linear one, relative to the thermal speed.
    pub velocity_profile_mode: f64,
}

/// One sample of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time since the start of the measurement window.
    pub time: f64,
    /// Collisions since the start of the measurement window.
    pub collisions: u64,
    /// Totals of the peculiar-velocity monomials at `time`.
    pub moments: MomentSums,
    /// Collisional momentum transfer sum over collisions of sigma_i * dp_j
    /// (sigma = r_i - r_j at contact, dp = momentum change of particle i),
    /// accumulated since the previous sample: [xx, xy, yy]. The collisional
    /// part of the pressure tensor over the interval is this divided by
    /// (L^2 * interval). Zero for DSMC.
    pub virial: [f64; 3],
    pub homogeneity: Homogeneity,
}

/// Totals over a whole trajectory, for throughput and diagnostics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryStats {
    /// All collisions, transient included.
    pub collisions: u64,
    /// All processed events (collisions, cell crossings, ...), stale ones excluded.
    pub events: u64,
    /// Largest overlap (sigma - distance) seen at any collision.
    pub max_overlap: f64,
    /// Simulated time, transient included.
    pub total_time: f64,
    /// Time at which the measurement window started.
    pub transient_time: f64,
}

/// What one run of an engine returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    pub samples: Vec<Sample>,
    pub stats: TrajectoryStats,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every total is the sum of its monomial, each written out here from the velocity
    /// components directly; and the totals obey the identities between them.
    #[test]
    fn the_totals_are_the_sums_of_their_monomials() {
        let v: Vec<(f64, f64)> =
            (0..37).map(|k| (((k * 7919) % 97) as f64 / 31.0 - 1.5, ((k * 104_729) % 89) as f64 / 23.0 - 1.9)).collect();
        let m = MomentSums::from_velocities(v.iter().copied());
        let sum = |f: &dyn Fn(f64, f64) -> f64| v.iter().map(|&(x, y)| f(x, y)).sum::<f64>();
        let want = [
            v.len() as f64,
            sum(&|x, y| x.powi(2) + y.powi(2)),
            sum(&|x, y| x * y),
            sum(&|_, y| y.powi(2)),
            sum(&|x, _| x.powi(2)),
            sum(&|x, y| x.powi(4) + 2.0 * x.powi(2) * y.powi(2) + y.powi(4)),
            sum(&|x, y| x.powi(2) * y.powi(2) + y.powi(4)),
            sum(&|x, y| x.powi(2) * y.powi(2)),
            sum(&|x, y| x * y.powi(3)),
            sum(&|_, y| y.powi(4)),
            sum(&|x, y| x.powi(3) * y + x * y.powi(3)),
        ];
        for (k, (got, want)) in m.to_array().iter().zip(want).enumerate() {
            assert!((got - want).abs() <= 1e-12 * want.abs().max(1.0), "{}: {got} against {want}", MomentSums::NAMES[k]);
        }
        assert!((m.v2 - m.vx2 - m.vy2).abs() < 1e-12 && (m.v2vy2 - m.vx2vy2 - m.vy4).abs() < 1e-12);
        assert_eq!(MomentSums::from_array(m.to_array()), m);
    }
}
