//! Lees-Edwards geometry in the Lagrangian (sheared) frame.
//!
//! Lab positions (x, y) with y in [-L/2, L/2) are stored as sheared
//! coordinates xi = x - gamma(t) y, eta = y + L/2, together with the peculiar
//! velocity V = v - a y e_x. The strain gamma(t) = gamma0 + a t is kept in
//! [-1/2, 1/2] by remapping gamma -> gamma -/+ 1 (a deforming box returns to
//! itself after unit strain). Because the Lees-Edwards image offset a L t is
//! congruent to gamma L modulo L, the sheared frame is a plain torus: crossing
//! the y boundary changes neither xi nor V (the lab velocity jump a L is
//! implicit), and every disk moves with its peculiar velocity only, so cell
//! crossings are driven by the thermal speed, not by the flow.

use super::collision::select;

/// One disk: sheared-frame position and peculiar velocity at its own time `t`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Particle {
    pub xi: f64,
    pub eta: f64,
    pub vx: f64,
    pub vy: f64,
    pub t: f64,
}

/// Strain clock and box of the sheared frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShearFrame {
    /// Box side L.
    pub l: f64,
    /// Shear rate a (negative for the time-reversed flow).
    pub a: f64,
    /// Strain at local time 0.
    pub gamma0: f64,
}

impl ShearFrame {
    #[inline]
    pub fn gamma(&self, t: f64) -> f64 {
        self.gamma0 + self.a * t
    }

    /// Free streaming in the lab frame (straight lines), written in the sheared
    /// frame: with B = V_x - gamma v_y and A = a v_y,
    /// xi(t + tau) = xi + B tau - A tau^2, eta += v_y tau, V_x -= A tau.
    #[inline]
    pub fn stream(&self, p: &Particle, t: f64) -> Particle {
        let tau = t - p.t;
        let ay = self.a * p.vy;
        let b = p.vx - self.gamma(p.t) * p.vy;
        Particle { xi: p.xi + (b - ay * tau) * tau, eta: p.eta + p.vy * tau, vx: p.vx - ay * tau, vy: p.vy, t }
    }

    /// Lab-frame separation r_i - r_j and relative lab velocity
    /// v_i - v_j = V_i - V_j + a (y_i - y_j) e_x, both particles at the same time.
    ///
    /// The image is the minimum image on the sheared-frame torus (d eta, then
    /// d xi), so that it is the image the cell stencil refers to: with at
    /// least 4 cells per side, two disks in adjacent cells are less than L/2
    /// apart in xi and in eta while they stay in their cells, and the image
    /// cannot switch between a prediction and the collision.
    #[inline]
    pub fn relative(&self, pi: &Particle, pj: &Particle, gamma: f64) -> ([f64; 2], [f64; 2]) {
        let l = self.l;
        let half = 0.5 * l;
        let mut dy = pi.eta - pj.eta;
        if dy > half {
            dy -= l;
        } else if dy < -half {
            dy += l;
        }
        let mut dxi = pi.xi - pj.xi;
        if dxi > half {
            dxi -= l;
        } else if dxi < -half {
            dxi += l;
        }
        ([dxi + gamma * dy, dy], [pi.vx - pj.vx + self.a * dy, pi.vy - pj.vy])
    }
}

/// Wraps a coordinate into [0, L).
#[inline]
pub fn wrap(v: f64, l: f64) -> f64 {
    let w = v - l * (v / l).floor();
    if w >= l { w - l } else { w }
}

/// First time tau >= 0 at which p(tau) = p0 + B tau - A tau^2 reaches the
/// upper wall `hi` while moving outwards, given c = p0 - hi. A position
/// slightly beyond the wall (c > 0, from round-off) is treated as on it, so a
/// disk that has just entered a cell never bounces straight back out.
///
/// Cases (all computed, one selected: the engine meets them in random order,
/// and a mispredicted branch costs more than the arithmetic):
/// B > 0: the outward root, in the cancellation-free form -2c / (B + sqrt D);
/// B <= 0 and A < 0: moving inwards but accelerating outwards (convex path);
/// otherwise never (D < 0: the path turns back before the wall).
#[inline]
pub fn exit_time_upper(c: f64, b: f64, a: f64) -> f64 {
    let c = c.min(0.0);
    let d = b * b + 4.0 * a * c;
    let root_d = d.max(0.0).sqrt();
    let outward = select(d < 0.0, f64::INFINITY, -2.0 * c / (b + root_d));
    let convex = select(a < 0.0, (root_d - b) / (-2.0 * a), f64::INFINITY);
    select(b > 0.0, outward, convex)
}

/// First exit time from the slab [lo, hi) and the side: +1 upper, -1 lower.
///
/// A wall reached while still moving in the initial direction is reached
/// before the turning point, hence before the opposite wall: the wall ahead
/// is tried first (chosen without a branch, it is a coin toss), and the wall
/// behind only when the path turns back before the wall ahead, which the
/// weak shear acceleration makes rare.
#[inline]
pub fn exit_time(p0: f64, b: f64, a: f64, lo: f64, hi: f64) -> (f64, i8) {
    let ahead_up = b > 0.0;
    let (c_up, c_down) = (p0 - hi, lo - p0);
    // the outward root of exit_time_upper for the wall ahead (speed |b| > 0)
    let c = select(ahead_up, c_up, c_down).min(0.0);
    let speed = select(ahead_up, b, -b);
    let d = b * b + 4.0 * select(ahead_up, a, -a) * c;
    let ahead = -2.0 * c / (speed + d.max(0.0).sqrt());
    if (b != 0.0) & (d >= 0.0) {
        return (ahead, select(ahead_up, 1, -1));
    }
    let up = exit_time_upper(c_up, b, a);
    let down = exit_time_upper(c_down, -b, -a);
    if up <= down { (up, 1) } else { (down, -1) }
}

/// [`exit_time`] without acceleration: p(tau) = p0 + b tau. Equal to
/// `exit_time(p0, b, 0.0, lo, hi)` in floating point, not just in exact
/// arithmetic: sqrt(b^2) = |b| exactly in IEEE arithmetic (b^2 normal), and
/// (p0 - lo) / -b = (lo - p0) / b exactly (up to the sign of a zero).
#[inline]
pub fn exit_time_linear(p0: f64, b: f64, lo: f64, hi: f64) -> (f64, i8) {
    let upper = b > 0.0;
    let t = ((select(upper, hi, lo) - p0) / b).max(0.0);
    (select(b == 0.0, f64::INFINITY, t), select(b < 0.0, -1, 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force first exit by fine time stepping and bisection.
    fn brute(p0: f64, b: f64, a: f64, lo: f64, hi: f64, tmax: f64) -> f64 {
        let p = |t: f64| p0 + b * t - a * t * t;
        let n = 200_000;
        let dt = tmax / n as f64;
        for k in 0..n {
            let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
            if p(t1) >= hi || p(t1) < lo {
                let (mut x, mut y) = (t0, t1);
                for _ in 0..100 {
                    let m = 0.5 * (x + y);
                    if p(m) >= hi || p(m) < lo { y = m } else { x = m }
                }
                return y;
            }
        }
        f64::INFINITY
    }

    #[test]
    fn exit_time_matches_brute_force() {
        let cases = [
            (0.5, 0.3, 0.0),
            (0.5, -0.3, 0.0),
            (0.2, 0.1, 0.05),
            (0.2, 0.1, -0.05),
            (0.8, -0.2, -0.3),
            (0.8, -0.2, 0.3),
            (0.5, 1e-3, 1e-4),
            (0.1, 0.0, 0.01),
            (0.9, 0.0, -0.01),
        ];
        for (p0, b, a) in cases {
            let (t, _) = exit_time(p0, b, a, 0.0, 1.0);
            let tb = brute(p0, b, a, 0.0, 1.0, 200.0);
            if tb.is_finite() {
                assert!((t - tb).abs() < 1e-6 * (1.0 + tb), "{p0} {b} {a}: {t} vs {tb}");
            } else {
                assert!(t > 200.0, "{p0} {b} {a}: {t}");
            }
        }
    }

    /// The one-wall exit on its own, each of its cases against the brute-force first crossing of
    /// `hi` (no lower wall): moving out (b > 0; decelerating, accelerating, or turning back
    /// before the wall), moving in but accelerated out (b <= 0, a < 0), never (b <= 0, a >= 0),
    /// and a start past the wall from round-off, which counts as on it.
    #[test]
    fn one_wall_exit_matches_brute_force_in_every_case() {
        for (p0, b, a) in [
            (0.5, 0.3, 0.01),
            (0.5, 0.3, -0.2),
            (0.2, 1.0, 0.05),
            (0.5, 0.1, 0.2),
            (0.8, -0.2, -0.3),
            (0.3, 0.0, -0.1),
            (0.5, -0.3, 0.0),
            (0.5, 0.0, 0.2),
            (0.9, -0.1, 0.05),
        ] {
            let t = exit_time_upper(p0 - 1.0, b, a);
            let tb = brute(p0, b, a, f64::NEG_INFINITY, 1.0, 200.0);
            if tb.is_finite() {
                assert!((t - tb).abs() < 1e-6 * (1.0 + tb), "{p0} {b} {a}: {t} vs {tb}");
            } else {
                assert_eq!(t, f64::INFINITY, "{p0} {b} {a}");
            }
        }
        assert_eq!(exit_time_upper(1e-15, 0.3, 0.0), 0.0);
    }

    /// `wrap` maps onto [0, L) by a whole number of box sides, for coordinates a few boxes out on
    /// either side, on the walls, and just below L (where the floor rounds up).
    #[test]
    fn wrap_moves_by_whole_boxes_into_the_box() {
        let l = 7.25;
        for v in [0.0, 3.0, l, -l, 2.5 * l, -3.7 * l, 11.0 * l + 0.1, -1e-17, l - 1e-15, 1e-300] {
            let w = wrap(v, l);
            assert!((0.0..l).contains(&w), "{v} -> {w}");
            let boxes = (v - w) / l;
            assert!((boxes - boxes.round()).abs() < 1e-12, "{v} -> {w}: {boxes} boxes");
        }
        assert_eq!(wrap(2.5 * l, l), 0.5 * l);
        assert_eq!(wrap(-0.25 * l, l), 0.75 * l);
    }

    #[test]
    fn linear_exit_is_the_zero_acceleration_case_bit_for_bit() {
        let mut rnd = crate::edmd::test_uniform(99u64);
        for k in 0..100_000 {
            let p0 = rnd() * 1.2 - 0.1;
            let b = if k % 101 == 0 { 0.0 } else { (rnd() - 0.5) * 10f64.powi((rnd() * 8.0) as i32 - 4) };
            let full = exit_time(p0, b, 0.0, 0.0, 1.0);
            let lin = exit_time_linear(p0, b, 0.0, 1.0);
            // equal as numbers (the full form gives -0 for a disk already on the wall)
            assert!(full.0 == lin.0 || (full.0.is_infinite() && lin.0.is_infinite()), "{p0} {b}");
            assert_eq!(full.1, lin.1);
        }
    }

    #[test]
    fn on_the_wall_just_entered_does_not_bounce_back() {
        // just crossed the lower wall upwards (round-off put it 1e-16 below)
        let (t, side) = exit_time(-1e-16, 0.3, 0.0, 0.0, 1.0);
        assert_eq!(side, 1);
        assert!((t - 1.0 / 0.3).abs() < 1e-12);
        // beyond the upper wall and moving out: cross now
        assert_eq!(exit_time(1.0 + 1e-15, 0.3, 0.0, 0.0, 1.0), (0.0, 1));
    }

    #[test]
    fn streaming_is_a_straight_lab_line() {
        let f = ShearFrame { l: 10.0, a: 0.3, gamma0: -0.2 };
        let p = Particle { xi: 1.0, eta: 2.0, vx: 0.4, vy: -0.7, t: 0.5 };
        // lab: x = xi + gamma y, v_x = V_x + a y, with y measured from any origin
        let lab = |q: &Particle| {
            let g = f.gamma(q.t);
            (q.xi + g * q.eta, q.eta, q.vx + f.a * q.eta)
        };
        let (x0, y0, vx0) = lab(&p);
        let q = f.stream(&p, 3.0);
        let (x1, y1, vx1) = lab(&q);
        assert!((vx1 - vx0).abs() < 1e-14, "lab velocity is constant");
        assert!((x1 - (x0 + vx0 * 2.5)).abs() < 1e-13);
        assert!((y1 - (y0 - 0.7 * 2.5)).abs() < 1e-13);
    }
}
