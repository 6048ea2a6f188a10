//! The `measured` route: the correlation system of Sec. V (`ec:124`, solved as on the `exact`
//! route) with its one-particle inputs taken from a simulated steady state instead of the
//! Jenkins–Richman distribution: the collision integrals T_ij of eq. `tij`, estimated over pairs
//! of sampled velocities ([`t_estimate`]), the moments ⟨b_i b_j|χ⟩ of eq. `defB`, P_xy,s and
//! P_yy,s in C_13 = −P_xy,s/2, C_14 = −P_yy,s/2, and the steady state the modes are linearised
//! about ([`measured_steady`]: the cooling rate ζ_s = −T_12, the reduced shear rate from the
//! energy balance, the measured pressure tensor). What stays the theory's is the Grad model
//! itself (its collision frequency and β, eq. `eqy`) and the closure `aprox2`, so the route tells
//! how much of a gap the one-particle distribution explains. Velocities are in units of v_s
//! (c = V/v_s), times in units of s.

use crate::TheoryError;
use crate::collision::{b_fn, collide};
use crate::correlations::solve_c;
use crate::field::{C64, Mat4};
use crate::modes::{eigenvalues, left_eigenvectors, q_matrix};
use crate::quadrature::gauss_legendre;
use crate::steady::{Steady, mode_matrix};

/// Gauss–Legendre nodes over the half circle of impact directions: the integrand is an entire
/// function (a trigonometric polynomial of degree at most 9 on [−π/2, π/2]), for which the rule
/// converges geometrically; 24 nodes reach round-off (the bgmr04 closed form to 1e-10, tested).
const ANGLE_NODES: usize = 24;

/// The one-particle inputs of the route, measured (velocities in units of v_s).
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredInputs {
    /// T_ij of eq. `tij` for i, j over b = (1, c², c_x c_y, c_y²).
    pub t: [[f64; 4]; 4],
    /// ⟨b_i b_j|χ⟩.
    pub moments: [[f64; 4]; 4],
    /// P_xy,s/(n T_s) and P_yy,s/(n T_s) (kinetic).
    pub pxy: f64,
    pub pyy: f64,
}

/// The σ-integrated collision kernel of eq. `tij`,
/// K_ij(c1, c2) = ∫dσ Θ(σ·g)(σ·g)[b_i(c1') b_j(c2') − b_i(c1) b_j(c2)], g = c1 − c2, with the
/// post-collisional velocities of eq. `collisionRule`; T_ij is its mean over χ(c1)χ(c2).
/// Computes the angle rule on every call: for many calls, build one [`AngleRule`].
pub fn collision_kernel(c1: (f64, f64), c2: (f64, f64), alpha: f64) -> [[f64; 4]; 4] {
    AngleRule::new().kernel(c1, c2, alpha)
}

/// The Gauss–Legendre rule over the impact angles (an eigenproblem: build it once per estimate
/// or quadrature, not per pair).
pub struct AngleRule {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl AngleRule {
    pub fn new() -> AngleRule {
        let (nodes, weights) = gauss_legendre(ANGLE_NODES, -std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2);
        AngleRule { nodes, weights }
    }

    /// [`collision_kernel`] on this rule.
    pub fn kernel(&self, c1: (f64, f64), c2: (f64, f64), alpha: f64) -> [[f64; 4]; 4] {
        kernel_on(self, c1, c2, alpha)
    }
}

impl Default for AngleRule {
    fn default() -> Self {
        AngleRule::new()
    }
}

fn kernel_on(rule: &AngleRule, c1: (f64, f64), c2: (f64, f64), alpha: f64) -> [[f64; 4]; 4] {
    let g = (c1.0 - c2.0, c1.1 - c2.1);
    let gn = (g.0 * g.0 + g.1 * g.1).sqrt();
    let mut k = [[0.0; 4]; 4];
    if gn == 0.0 {
        return k;
    }
    let phi = g.1.atan2(g.0);
    let (us, ws) = (&rule.nodes, &rule.weights);
    let before: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| b_fn(i, c1.0, c1.1) * b_fn(j, c2.0, c2.1)));
    for (u, w) in us.iter().zip(ws) {
        let s = ((phi + u).cos(), (phi + u).sin());
        let sg = gn * u.cos();
        let (p1, p2) = collide(c1, c2, s, alpha);
        for i in 0..4 {
            let bi = b_fn(i, p1.0, p1.1);
            for j in 0..4 {
                k[i][j] += w * sg * (bi * b_fn(j, p2.0, p2.1) - before[i][j]);
            }
        }
    }
    k
}

/// T_ij estimated from one set of velocities drawn from χ (one snapshot of a simulated steady
/// state, units of v_s): the mean of K_ij over the given pairs of distinct particles, each pair
/// taken in both roles (c1, c2) and (c2, c1), so that the estimate is symmetric like T_ij itself.
pub fn t_estimate(velocities: &[(f64, f64)], pairs: &[(usize, usize)], alpha: f64) -> [[f64; 4]; 4] {
    let rule = AngleRule::new();
    let mut t = [[0.0; 4]; 4];
    for &(a, b) in pairs {
        let (kab, kba) =
            (kernel_on(&rule, velocities[a], velocities[b], alpha), kernel_on(&rule, velocities[b], velocities[a], alpha));
        for i in 0..4 {
            for j in 0..4 {
                t[i][j] += 0.5 * (kab[i][j] + kba[i][j]);
            }
        }
    }
    let n = pairs.len().max(1) as f64;
    t.map(|row| row.map(|x| x / n))
}

/// Pairs (k, k + d mod n) for d = 1..=per_particle: n·per_particle distinct unordered pairs.
pub fn neighbour_pairs(n: usize, per_particle: usize) -> Vec<(usize, usize)> {
    (1..=per_particle.min(n.saturating_sub(1) / 2)).flat_map(|d| (0..n).map(move |k| (k, (k + d) % n))).collect()
}

/// The steady state of the Grad model (Sec. IV C) with the measured values in place of the
/// model's: ζ_s = −T_12 (the collisional energy loss, eq. `tij` with b_1 = 1, b_2 = c²), P_xy,s
/// and P_yy,s, and a_s = −ζ_s/P_xy,s from the energy balance (d = 2); z and β stay the model's.
/// Fed with the Jenkins–Richman inputs it is the model's own steady state.
pub fn measured_steady(alpha: f64, inputs: &MeasuredInputs) -> Steady<C64> {
    let c = |x: f64| C64::new(x, 0.0);
    let mut st = Steady::new(c(alpha), c((1.0 - alpha * alpha).sqrt()), 2);
    let zeta = -inputs.t[0][1];
    st.zeta = c(zeta);
    st.pxy = c(inputs.pxy);
    st.pyy = c(inputs.pyy);
    st.a = c(-zeta / inputs.pxy);
    st
}

/// How far [`measured_steady`] is from a fixed point of the Grad model, in units of βz: the
/// xy balance K P_xy + a_s P_yy and the yy balance βz (1 − P_yy) − ζ P_yy (K = βz + ζ; eqs.
/// `ceq2`–`ceq3`; the energy balance holds by construction). Both vanish for the model's own
/// steady state; for a measured one they say how far the modes' linearisation point is from the
/// model's stationary manifold.
pub fn steady_residuals(st: &Steady<C64>) -> (f64, f64) {
    let bz = st.beta.re * st.z.re;
    let k = bz + st.zeta.re;
    ((k * st.pxy.re + st.a.re * st.pyy.re) / bz, (bz * (1.0 - st.pyy.re) - st.zeta.re * st.pyy.re) / bz)
}

/// B(0) of eq. `defB` on the `measured` route: C from `ec:124` with the measured T_ij,
/// C_1j = (−1, −1, −P_xy/2, −P_yy/2) and the modes of M (eq. `eqy`) about [`measured_steady`],
/// plus the measured moments.
pub fn measured_b0(alpha: f64, inputs: &MeasuredInputs) -> Result<[[f64; 4]; 4], TheoryError> {
    if !(alpha > 0.0 && alpha < 1.0) {
        return Err(TheoryError::AlphaOutOfRange(alpha));
    }
    let st = measured_steady(alpha, inputs);
    if !(st.a.re.is_finite() && st.a.re > 0.0) {
        return Err(TheoryError::Numerical(format!(
            "measured route: no steady shear rate (zeta = {}, P_xy = {})",
            st.zeta.re, inputs.pxy
        )));
    }
    let m = mode_matrix(&st);
    let lambda = eigenvalues(&m);
    // the solution of ec:124 assumes the kinetic pair lambda_3, lambda_4 complex and Q invertible
    if !(lambda[2].im.abs() > 1e-9 * lambda[2].norm()) {
        return Err(TheoryError::Numerical(format!(
            "measured route: the kinetic modes are not a complex pair (lambda_3 = {})",
            lambda[2]
        )));
    }
    let q = q_matrix(&left_eigenvectors(&m, &lambda, &st.eps), 2);
    if crate::field::mat_inv(&q).is_none() {
        return Err(TheoryError::Numerical("measured route: the left eigenvectors are not independent".into()));
    }
    let c = |x: f64| C64::new(x, 0.0);
    let t: Mat4<C64> = std::array::from_fn(|i| std::array::from_fn(|j| c(inputs.t[i][j])));
    let c1 = [c(-1.0), c(-1.0), c(-0.5 * inputs.pxy), c(-0.5 * inputs.pyy)];
    let cm = solve_c(&q, &lambda, &t, &c1);
    let mut b = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            if !cm[i][j].re.is_finite() {
                return Err(TheoryError::Numerical(format!("measured route: C_{}{} is not finite", i + 1, j + 1)));
            }
            b[i][j] = inputs.moments[i][j] + cm[i][j].re;
        }
    }
    Ok(b)
}
