//! The stationary USF state of the pressure-tensor model, eqs. `ceq1`-`ceq3`
//! (Sec. IV C), with Grad's beta. Generic over the scalar so that the same
//! formulas give the exact-in-alpha numbers and the eps-series.

use crate::field::{C64, Field};

/// Gamma(n/2) for a positive integer n (exact recursion).
pub fn gamma_half(n: u32) -> f64 {
    assert!(n > 0);
    let mut g = if n.is_multiple_of(2) { 1.0 } else { std::f64::consts::PI.sqrt() };
    let mut k = if n.is_multiple_of(2) { 2 } else { 1 };
    while k < n {
        g *= k as f64 / 2.0;
        k += 2;
    }
    g
}

/// Steady state in reduced units (time s = v_s t / lambda, lambda = 1/(n sigma^(d-1))).
#[derive(Clone, Debug)]
pub struct Steady<F> {
    pub d: usize,
    pub alpha: F,
    /// eps = (1 - alpha^2)^(1/2)
    pub eps: F,
    /// Reduced cooling rate zeta_s (eq. after `ceq3`).
    pub zeta: F,
    /// Reduced collision frequency z.
    pub z: F,
    /// Grad's beta.
    pub beta: F,
    /// Reduced shear rate a_s = lambda a / v_s.
    pub a: F,
    /// P_xy,s / (n_s T_s) (eq. `defPijadimen`).
    pub pxy: F,
    /// P_yy,s / (n_s T_s).
    pub pyy: F,
}

impl<F: Field> Steady<F> {
    /// zeta_s = sqrt2 pi^((d-1)/2) (1-alpha^2) / (d Gamma(d/2));
    /// z = 8 pi^((d-1)/2) / (sqrt2 (d+2) Gamma(d/2));
    /// beta = (1+alpha)/2 [1 - (d-1)(1-alpha)/(2d)];
    /// a_s = z sqrt(d zeta/(2 z beta)) (beta + zeta/z), P_xy = -d zeta/(2 a_s),
    /// P_yy = beta/(beta + zeta/z).
    pub fn new(alpha: F, eps: F, d: usize) -> Self {
        let df = d as f64;
        let pi = std::f64::consts::PI;
        let g = gamma_half(d as u32);
        let pref = pi.powf((df - 1.0) / 2.0);
        let zeta = (eps.clone() * eps.clone()).scale(2f64.sqrt() * pref / (df * g));
        let z = F::from_f(8.0 * pref / (2f64.sqrt() * (df + 2.0) * g));
        let one = F::from_f(1.0);
        let beta = (one.clone() + alpha.clone()).scale(0.5)
            * (one.clone() - (one.clone() - alpha.clone()).scale((df - 1.0) / (2.0 * df)));
        let zr = zeta.clone() / z.clone();
        let a = z.clone() * (zeta.scale(df) / (z.clone() * beta.clone()).scale(2.0)).sqrt() * (beta.clone() + zr.clone());
        let pxy = -(zeta.scale(df) / a.scale(2.0));
        let pyy = beta.clone() / (beta.clone() + zr);
        Steady { d, alpha, eps, zeta, z, beta, a, pxy, pyy }
    }
}

/// The mode matrix M of eq. `eqy` (d y/ds + M y = 0, y = (rho, theta, Pi_xy, Pi_yy)),
/// obtained here by linearising eqs. `ceq1`-`ceq3` around the steady state
/// (zeta_H, nu_H ∝ n T^(1/2); lambda ∝ 1/n fixed at n_s in the time unit).
pub fn mode_matrix<F: Field>(st: &Steady<F>) -> [[F; 4]; 4] {
    let o = || F::from_f(0.0);
    let df = st.d as f64;
    let k = st.beta.clone() * st.z.clone() + st.zeta.clone();
    let bz = st.beta.clone() * st.z.clone();
    [
        [o(), o(), o(), o()],
        [st.zeta.clone() - (st.a.clone() * st.pxy.clone()).scale(2.0 / df), st.zeta.scale(1.5), st.a.scale(2.0 / df), o()],
        [k.clone() * st.pxy.clone(), (k.clone() * st.pxy.clone()).scale(0.5), k.clone(), st.a.clone()],
        [k.clone() * st.pyy.clone() - bz.scale(2.0), (k.clone() * st.pyy.clone()).scale(0.5) - bz.scale(1.5), o(), k],
    ]
}

/// M exactly as printed after eq. `eqTC`, in terms of zeta_s and beta.
pub fn mode_matrix_printed<F: Field>(st: &Steady<F>) -> [[F; 4]; 4] {
    let o = || F::from_f(0.0);
    let df = st.d as f64;
    let (zt, bz) = (st.zeta.clone(), st.beta.clone() * st.z.clone());
    let k = bz.clone() + zt.clone();
    let r1 = (zt.scale(df) * bz.clone()).scale(0.5).sqrt();
    [
        [o(), o(), o(), o()],
        [zt.scale(2.0), zt.scale(1.5), k.clone() * (zt.scale(2.0) / bz.scale(df)).sqrt(), o()],
        [-r1.clone(), -r1.scale(0.5), k.clone(), k.clone() * (zt.scale(df) / bz.scale(2.0)).sqrt()],
        [-bz.clone(), -bz.clone(), o(), k],
    ]
}

/// Slopes dP_xy/da, dP_yy/da of the *time-dependent* (normal) USF solution at
/// a = a_s, and the resulting lambda_2 of eq. after the eigenvectors
/// (`defg` without the dzeta/da term, which the model neglects).
///
/// In the time-dependent state P~(a~) is not the steady formula at another a~
/// (that would give lambda_2 = 0): writing eqs. `ceq2`-`ceq3` for the scaled
/// P~_ij(a~) with d a~/ds = a~ Gamma/2, Gamma = zeta + (2a~/d) P~_xy, and
/// differentiating at a~_s (Gamma = 0) gives, with g = Gamma'(a~_s), D = K + a g/2,
/// K = beta z + zeta:  D P_yy' = g P_yy,  D P_xy' = g P_xy - P_yy - a P_yy',
/// and g = (2/d)(P_xy + a P_xy'). Eliminating: a cubic in g whose roots are
/// g = -2 lambda/a for the three non-trivial eigenvalues; the slow manifold is
/// the root with the smallest |g|, found by Newton from g = 0.
pub fn normal_solution_slopes(st: &Steady<C64>) -> (f64, f64, f64) {
    let (a, p, r, d) = (st.a.re, st.pxy.re, st.pyy.re, st.d as f64);
    let k = st.beta.re * st.z.re + st.zeta.re;
    // residual of the g-equation given g: P_xy' from the two linear equations
    let f = |g: f64| {
        let dd = k + a * g / 2.0;
        let pyy1 = g * r / dd;
        let pxy1 = (g * p - r - a * pyy1) / dd;
        (g - 2.0 / d * (p + a * pxy1), pxy1, pyy1)
    };
    let mut g: f64 = 0.0;
    for _ in 0..60 {
        let h = 1e-7 * (1.0 + g.abs());
        let (r0, _, _) = f(g);
        let (r1, _, _) = f(g + h);
        let step = r0 * h / (r1 - r0);
        g -= step;
        if step.abs() < 1e-16 * (1.0 + g.abs()) {
            break;
        }
    }
    let (_, pxy1, pyy1) = f(g);
    let lambda2 = st.zeta.re / 2.0 - a * a / d * pxy1;
    (pxy1, pyy1, lambda2)
}
