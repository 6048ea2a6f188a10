//! Public API: quantities, the three routes, [`Theory`] / [`Prediction`].

use crate::collision::t_closed_form;
use crate::correlations::{Derived, TOneRow, b_of_s, derive, mode_amplitudes};
use crate::field::{C64, Field, Mat4};
use crate::moments::{bgk_moments, jr_moments};
use crate::printed;
use crate::series::Series;
use crate::steady::Steady;
use crate::{Conditions, Route, TheoryError};
use nalgebra::{Complex, Matrix4};

macro_rules! quantities {
    ($($q:ident => $time:expr, $desc:expr;)*) => {
        /// Output quantities; the names are the column values used by `predict`.
        #[allow(non_camel_case_types)]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Quantity { $($q),* }
        impl Quantity {
            pub const ALL: [Quantity; 35] = [$(Quantity::$q),*];
            pub fn name(self) -> &'static str { match self { $(Quantity::$q => stringify!($q)),* } }
            pub fn from_name(n: &str) -> Option<Quantity> { Quantity::ALL.into_iter().find(|q| q.name() == n) }
            /// Whether the quantity is a two-time function of s.
            pub fn needs_time(self) -> bool { match self { $(Quantity::$q => $time),* } }
            pub fn description(self) -> &'static str { match self { $(Quantity::$q => $desc),* } }
        }
    };
}

quantities! {
    B22_0 => false, "B_22(0), energy variance (JR moments), eq. predictionB";
    B23_0 => false, "B_23(0), energy - P_xy (JR moments)";
    B24_0 => false, "B_24(0), energy - P_yy (JR moments)";
    B33_0 => false, "B_33(0), P_xy variance (JR moments)";
    B34_0 => false, "B_34(0), P_xy - P_yy (JR moments)";
    B44_0 => false, "B_44(0), P_yy variance (JR moments)";
    B22_0_bgk => false, "B_22(0) with BGK one-particle moments (Fig. 4)";
    B24_0_bgk => false, "B_24(0) with BGK one-particle moments (Fig. 4)";
    C22 => false, "C_22 = <c1^2 c2^2|phi>, eq. cij";
    C23 => false, "C_23, eq. cij";
    C24 => false, "C_24, eq. cij";
    C33 => false, "C_33, eq. cij";
    C34 => false, "C_34, eq. cij";
    C44 => false, "C_44, eq. cij";
    c4 => false, "<c^4|chi> (JR), eq. momentos";
    c2cxcy => false, "<c^2 c_x c_y|chi> (JR)";
    c2cy2 => false, "<c^2 c_y^2|chi> (JR)";
    cx2cy2 => false, "<c_x^2 c_y^2|chi> (JR)";
    cxcy3 => false, "<c_x c_y^3|chi> (JR)";
    cy4 => false, "<c_y^4|chi> (JR)";
    c4_bgk => false, "<c^4> of the BGK model (Sec. VI)";
    c2cy2_bgk => false, "<c^2 c_y^2> of the BGK model (Sec. VI)";
    lambda2 => false, "hydrodynamic eigenvalue lambda_2";
    lambda3_re => false, "Re lambda_3 (kinetic pair)";
    lambda3_im => false, "Im lambda_3 (negative by convention)";
    a_s => false, "reduced steady shear rate a_s = lambda a / v_s";
    Pxy_s => false, "P_xy,s/(n_s T_s)";
    Pyy_s => false, "P_yy,s/(n_s T_s)";
    T_over_T0 => false, "steady temperature T_s/T(0) for the given density and shear rate";
    B22_s => true, "B_22(s), eq. b22s";
    B33_s => true, "B_33(s), eq. b33s";
    B22_s_norm => true, "B_22(s)/B_22(0), the ratio of the O(eps^2) forms (eqs. b22s, predictionB)";
    B33_s_norm => true, "B_33(s)/B_33(0), the ratio of the O(eps^2) forms (eqs. b33s, predictionB)";
    B22_s_norm_eps2 => true, "B_22(s)/B_22(0) with the ratio itself expanded to O(eps^2)";
    B33_s_norm_eps2 => true, "B_33(s)/B_33(0) with the ratio itself expanded to O(eps^2)";
}

fn check_alpha(alpha: f64) -> Result<(), TheoryError> {
    if alpha.is_finite() && alpha > 0.0 && alpha <= 1.0 { Ok(()) } else { Err(TheoryError::AlphaOutOfRange(alpha)) }
}

fn eps_of(alpha: f64) -> f64 {
    ((1.0 - alpha) * (1.0 + alpha)).max(0.0).sqrt()
}

/// Truncation orders of the `paper` route: B, C, moments and mode amplitudes to
/// eps^2 (as printed), eigenvalues to eps^4 (as printed), steady-state
/// quantities to relative order eps^2.
pub const PAPER_ORDER: i32 = 2;
pub const PAPER_LAMBDA_ORDER: i32 = 4;

/// The alpha-independent ingredients: derived closed forms (T_ij, moments) and
/// the whole `paper` derivation as eps-series. Build once and reuse.
#[derive(Clone, Debug)]
pub struct Theory {
    /// eps^0..2 coefficients of T_ij (closed form, JR).
    pub t_jr: [[[f64; 4]; 4]; 3],
    pub moments_jr: [[[f64; 4]; 4]; 3],
    pub moments_bgk: [[[f64; 4]; 4]; 3],
    /// The paper route's series derivation.
    pub series: Derived<Series>,
    /// Mode amplitudes A^(k) of B(s), series truncated to eps^2.
    pub amplitudes: [Mat4<Series>; 4],
}

impl Default for Theory {
    fn default() -> Self {
        Theory::new()
    }
}

impl Theory {
    pub fn new() -> Theory {
        Theory::with_t_one_row(TOneRow::Identities)
    }
    pub fn with_t_one_row(t1: TOneRow) -> Theory {
        let t_jr = t_closed_form();
        let moments_jr = jr_moments();
        let moments_bgk = bgk_moments();
        let eps = Series::eps();
        let one = Series::from_f(1.0);
        let alpha = (one - eps.clone() * eps.clone()).sqrt();
        let series = derive(alpha, eps, &t_jr, &moments_jr, &moments_bgk, t1, |s: Series| s.truncate(PAPER_ORDER));
        let b0t: Mat4<Series> = std::array::from_fn(|i| std::array::from_fn(|j| series.b0[i][j].truncate(PAPER_ORDER)));
        let amp = mode_amplitudes(&series.q, &series.q_inv, &b0t);
        let amplitudes = amp.map(|a| a.map(|row| row.map(|x| x.truncate(PAPER_ORDER))));
        Theory { t_jr, moments_jr, moments_bgk, series, amplitudes }
    }

    /// Exact-in-alpha derivation (alpha in (0,1); alpha = 1 is the eps -> 0 limit,
    /// handled by the caller).
    pub fn exact(&self, alpha: f64) -> Derived<C64> {
        let eps = eps_of(alpha);
        derive(
            C64::new(alpha, 0.0),
            C64::new(eps, 0.0),
            &self.t_jr,
            &self.moments_jr,
            &self.moments_bgk,
            TOneRow::Identities,
            |x| x,
        )
    }

    pub fn prediction(&self, route: Route, alpha: f64) -> Result<Prediction<'_>, TheoryError> {
        check_alpha(alpha)?;
        let eps = eps_of(alpha);
        // below this eps the exact route is the eps -> 0 limit of the paper series
        let exact = if route == Route::Exact && eps > 1e-6 {
            let d = self.exact(alpha);
            let resid = (0..4).flat_map(|i| (0..4).map(move |j| (i, j))).map(|(i, j)| d.c[i][j].norm()).fold(0.0, f64::max);
            if !resid.is_finite() {
                return Err(TheoryError::Numerical(format!("exact route failed at alpha = {alpha}")));
            }
            Some(d)
        } else {
            None
        };
        Ok(Prediction { theory: self, route, alpha, eps, exact })
    }
}

/// Predictions at one alpha along one route.
#[derive(Clone, Debug)]
pub struct Prediction<'a> {
    pub theory: &'a Theory,
    pub route: Route,
    pub alpha: f64,
    pub eps: f64,
    /// The exact-route derivation (None for `paper`/`printed`, and at alpha = 1).
    pub exact: Option<Derived<C64>>,
}

fn re4(m: &Mat4<C64>) -> Matrix4<f64> {
    Matrix4::from_fn(|i, j| m[i][j].re)
}
fn c4(m: &Mat4<C64>) -> Matrix4<Complex<f64>> {
    Matrix4::from_fn(|i, j| m[i][j])
}

impl Prediction<'_> {
    fn ser(&self, s: &Series, order: i32) -> C64 {
        s.eval_to(self.eps, order)
    }
    fn ser_mat(&self, m: &Mat4<Series>, order: i32) -> Mat4<C64> {
        std::array::from_fn(|i| std::array::from_fn(|j| self.ser(&m[i][j], order)))
    }
    /// Derived quantities at this alpha along `paper` (or exact at alpha = 1).
    fn paper_mat(&self, f: impl Fn(&Derived<Series>) -> &Mat4<Series>) -> Mat4<C64> {
        self.ser_mat(f(&self.theory.series), PAPER_ORDER)
    }
    fn steady_rel(&self, s: &Series) -> f64 {
        let v = s.normalized().val;
        self.ser(s, v + PAPER_ORDER).re
    }

    /// B(0) (JR moments); `printed` uses eq. `predictionB`.
    pub fn b0(&self) -> Matrix4<f64> {
        match (&self.exact, self.route) {
            (Some(d), _) => re4(&d.b0),
            (None, Route::Printed) => self.printed_mat(printed::b0()),
            _ => re4(&self.paper_mat(|d| &d.b0)),
        }
    }
    pub fn b0_bgk(&self) -> Matrix4<f64> {
        match (&self.exact, self.route) {
            (Some(d), _) => re4(&d.b0_bgk),
            (None, Route::Printed) => {
                let mut m = self.c() + self.moments();
                for (i, j, s) in printed::moments_bgk() {
                    m[(i, j)] += self.ser(&s, 9).re - self.moments()[(i, j)];
                    if i != j {
                        m[(j, i)] = m[(i, j)];
                    }
                }
                m
            }
            _ => re4(&self.paper_mat(|d| &d.b0_bgk)),
        }
    }
    pub fn c(&self) -> Matrix4<f64> {
        match (&self.exact, self.route) {
            (Some(d), _) => re4(&d.c),
            (None, Route::Printed) => {
                let mut m = self.printed_mat(printed::c());
                let d = re4(&self.paper_mat(|d| &d.c));
                for j in 0..4 {
                    m[(0, j)] = d[(0, j)];
                    m[(j, 0)] = d[(j, 0)];
                }
                m
            }
            _ => re4(&self.paper_mat(|d| &d.c)),
        }
    }
    /// <b_i b_j|chi> (JR; row 1 from the model steady state).
    pub fn moments(&self) -> Matrix4<f64> {
        match (&self.exact, self.route) {
            (Some(d), _) => re4(&d.moments),
            (None, Route::Printed) => {
                let mut m = self.printed_mat(printed::moments());
                let d = re4(&self.paper_mat(|d| &d.moments));
                for j in 0..4 {
                    m[(0, j)] = d[(0, j)];
                    m[(j, 0)] = d[(j, 0)];
                }
                m
            }
            _ => re4(&self.paper_mat(|d| &d.moments)),
        }
    }
    pub fn moments_bgk(&self) -> Matrix4<f64> {
        match &self.exact {
            Some(d) => re4(&d.moments_bgk),
            None => re4(&self.paper_mat(|d| &d.moments_bgk)),
        }
    }
    fn printed_mat(&self, entries: Vec<(usize, usize, Series)>) -> Matrix4<f64> {
        let mut m = Matrix4::zeros();
        for (i, j, s) in entries {
            let v = self.ser(&s, 9).re;
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
        m
    }
    /// Eigenvalues lambda_1..4 (paper: series to eps^4; printed: as printed).
    pub fn lambda(&self) -> [C64; 4] {
        match (&self.exact, self.route) {
            (Some(d), _) => d.lambda,
            (None, Route::Printed) => printed::lambda().map(|s| self.ser(&s, 9)),
            _ => self.theory.series.lambda.clone().map(|s| self.ser(&s, PAPER_LAMBDA_ORDER)),
        }
    }
    /// Left eigenvectors as rows (paper: series to eps^2).
    pub fn eigenvectors(&self) -> Matrix4<Complex<f64>> {
        match &self.exact {
            Some(d) => c4(&d.v),
            None => c4(&self.paper_mat(|d| &d.v)),
        }
    }
    pub fn q(&self) -> Matrix4<Complex<f64>> {
        match &self.exact {
            Some(d) => c4(&d.q),
            None => c4(&self.paper_mat(|d| &d.q)),
        }
    }
    pub fn q_inv(&self) -> Matrix4<Complex<f64>> {
        match &self.exact {
            Some(d) => c4(&d.q_inv),
            None => c4(&self.paper_mat(|d| &d.q_inv)),
        }
    }
    /// Steady state (a_s, P_xy,s, P_yy,s): exact in alpha, or the series to relative eps^2.
    pub fn steady(&self) -> (f64, f64, f64) {
        match &self.exact {
            Some(d) => (d.steady.a.re, d.steady.pxy.re, d.steady.pyy.re),
            None => {
                let s = &self.theory.series.steady;
                (self.steady_rel(&s.a), self.steady_rel(&s.pxy), self.steady_rel(&s.pyy))
            }
        }
    }
    /// B(s) for every pair (s >= 0).
    pub fn b_s(&self, s: f64) -> Matrix4<f64> {
        match (&self.exact, self.route) {
            (Some(d), _) => re4(&b_of_s(d, s)),
            _ => {
                let l = self.lambda();
                let amp = &self.theory.amplitudes;
                let mut m = Matrix4::zeros();
                for k in 0..4 {
                    let a = self.ser_mat(&amp[k], PAPER_ORDER);
                    let e = (-l[k] * s).exp();
                    for i in 0..4 {
                        for j in 0..4 {
                            m[(i, j)] += (a[i][j] * e).re;
                        }
                    }
                }
                if self.route == Route::Printed {
                    m[(1, 1)] = self.printed_bs(printed::b22s(), s);
                    m[(2, 2)] = self.printed_bs(printed::b33s(), s);
                }
                m
            }
        }
    }
    /// B_ii(s)/B_ii(0) with the ratio expanded to O(eps^2): each mode amplitude of `aiajt`
    /// divided by B_ii(0) as a series and truncated, the other reading of the paper's O(eps^2)
    /// (the ratio of the truncated forms is [`Quantity::B22_s_norm`]). It is 1 at s = 0 and
    /// differs from that ratio at O(eps^4). `exact` truncates nothing, so there it is the plain
    /// ratio. The paper prints no expanded ratio, so `printed` has none ([`Prediction::printed_differs`]).
    pub fn b_s_norm_expanded(&self, i: usize, s: f64) -> f64 {
        if self.exact.is_some() {
            return self.b_s(s)[(i, i)] / self.b_s(0.0)[(i, i)];
        }
        let l = self.lambda();
        let amp = &self.theory.amplitudes;
        let b0 = (1..4).fold(amp[0][i][i].clone(), |acc, k| acc + amp[k][i][i].clone());
        (0..4)
            .map(|k| {
                let r = (amp[k][i][i].clone() / b0.clone()).truncate(PAPER_ORDER);
                (self.ser(&r, PAPER_ORDER) * (-l[k] * s).exp()).re
            })
            .sum()
    }
    fn printed_bs(&self, (h, c, sn): (Series, Series, Series), s: f64) -> f64 {
        let l = self.lambda();
        let (l2, lr, li) = (l[1].re, l[2].re, l[2].im);
        self.ser(&h, 9).re * (-l2 * s).exp()
            + (self.ser(&c, 9).re * (li * s).cos() + self.ser(&sn, 9).re * (li * s).sin()) * (-lr * s).exp()
    }

    /// Value of one quantity (no `printed` filtering; see [`evaluate`]).
    pub fn value(&self, q: Quantity, s: Option<f64>, cond: &Conditions) -> Result<f64, TheoryError> {
        use Quantity::*;
        match (q.needs_time(), s) {
            (true, None) => return Err(TheoryError::MissingTime(q.name())),
            (true, Some(t)) if !(t >= 0.0 && t.is_finite()) => return Err(TheoryError::MissingTime(q.name())),
            (false, Some(_)) => return Err(TheoryError::UnexpectedTime(q.name())),
            _ => {}
        }
        let b = || self.b0();
        let bb = || self.b0_bgk();
        let c = || self.c();
        let m = || self.moments();
        let l = || self.lambda();
        let st = || self.steady();
        Ok(match q {
            B22_0 => b()[(1, 1)],
            B23_0 => b()[(1, 2)],
            B24_0 => b()[(1, 3)],
            B33_0 => b()[(2, 2)],
            B34_0 => b()[(2, 3)],
            B44_0 => b()[(3, 3)],
            B22_0_bgk => bb()[(1, 1)],
            B24_0_bgk => bb()[(1, 3)],
            C22 => c()[(1, 1)],
            C23 => c()[(1, 2)],
            C24 => c()[(1, 3)],
            C33 => c()[(2, 2)],
            C34 => c()[(2, 3)],
            C44 => c()[(3, 3)],
            c4 => m()[(1, 1)],
            c2cxcy => m()[(1, 2)],
            c2cy2 => m()[(1, 3)],
            cx2cy2 => m()[(2, 2)],
            cxcy3 => m()[(2, 3)],
            cy4 => m()[(3, 3)],
            c4_bgk => self.moments_bgk()[(1, 1)],
            c2cy2_bgk => self.moments_bgk()[(1, 3)],
            lambda2 => l()[1].re,
            lambda3_re => l()[2].re,
            lambda3_im => l()[2].im,
            a_s => st().0,
            Pxy_s => st().1,
            Pyy_s => st().2,
            T_over_T0 => temperature_from_a(st().0, cond)?,
            B22_s => self.b_s(s.unwrap_or(0.0))[(1, 1)],
            B33_s => self.b_s(s.unwrap_or(0.0))[(2, 2)],
            B22_s_norm => self.b_s(s.unwrap_or(0.0))[(1, 1)] / self.b_s(0.0)[(1, 1)],
            B33_s_norm => self.b_s(s.unwrap_or(0.0))[(2, 2)] / self.b_s(0.0)[(2, 2)],
            B22_s_norm_eps2 => self.b_s_norm_expanded(1, s.unwrap_or(0.0)),
            B33_s_norm_eps2 => self.b_s_norm_expanded(2, s.unwrap_or(0.0)),
        })
    }

    /// Whether the printed expression of `q` differs from the derived one.
    pub fn printed_differs(&self, q: Quantity) -> bool {
        if matches!(q, Quantity::B22_s_norm_eps2 | Quantity::B33_s_norm_eps2) {
            return false;
        }
        let paper = Prediction { route: Route::Paper, exact: None, ..self.clone() };
        let printed = Prediction { route: Route::Printed, exact: None, ..self.clone() };
        // compare at a few eps: the expressions are polynomials of low degree in eps
        [0.3_f64, 0.55, 0.8].iter().any(|&e| {
            let alpha = (1.0 - e * e).sqrt();
            let (p, r) = (Prediction { alpha, eps: e, ..paper.clone() }, Prediction { alpha, eps: e, ..printed.clone() });
            let s = if q.needs_time() { Some(1.3) } else { None };
            match (p.value(q, s, &Conditions::default()), r.value(q, s, &Conditions::default())) {
                (Ok(a), Ok(b)) => (a - b).abs() > 1e-9 * (1.0 + a.abs()),
                _ => false,
            }
        })
    }
}

fn temperature_from_a(a_s: f64, cond: &Conditions) -> Result<f64, TheoryError> {
    let v = velocity_scale(a_s, cond)?;
    Ok(v * v / 2.0)
}

/// v_s = lambda a / a_s with lambda = 1/(n sigma) (d = 2), in units sqrt(T(0)/m).
fn velocity_scale(a_s: f64, cond: &Conditions) -> Result<f64, TheoryError> {
    if !(cond.density > 0.0 && cond.shear_rate > 0.0) {
        return Err(TheoryError::Numerical(format!("need density > 0 and shear rate > 0, got {cond:?}")));
    }
    if !(a_s > 0.0) {
        return Err(TheoryError::Numerical("no steady state: the reduced shear rate vanishes (alpha = 1)".into()));
    }
    Ok(cond.shear_rate / (cond.density * a_s))
}

/// Evaluate one quantity. `Ok(None)` only for `Route::Printed` when the printed
/// expression equals the derived one or the paper prints none (nothing to show).
/// Builds a [`Theory`] each call; reuse [`Theory::prediction`] for many values.
pub fn evaluate(route: Route, alpha: f64, q: Quantity, s: Option<f64>, cond: &Conditions) -> Result<Option<f64>, TheoryError> {
    check_alpha(alpha)?;
    let th = Theory::new();
    let p = th.prediction(route, alpha)?;
    if route == Route::Printed && !p.printed_differs(q) {
        // still validate s
        p.value(q, s, cond)?;
        return Ok(None);
    }
    p.value(q, s, cond).map(Some)
}

/// Steady temperature T_s/T(0) = v_s^2/2 (units m = sigma = 1, T(0) = 1) from the
/// exact-in-alpha steady state: v_s = a/(n sigma a_s).
pub fn steady_temperature(alpha: f64, cond: &Conditions) -> Result<f64, TheoryError> {
    check_alpha(alpha)?;
    let st = Steady::new(C64::new(alpha, 0.0), C64::new(eps_of(alpha), 0.0), 2);
    temperature_from_a(st.a.re, cond)
}

/// v_s n: s = t v_s n sigma (lambda = 1/(n sigma)), so MD time t converts as s = t * time_scale.
pub fn time_scale(alpha: f64, cond: &Conditions) -> Result<f64, TheoryError> {
    check_alpha(alpha)?;
    let st = Steady::new(C64::new(alpha, 0.0), C64::new(eps_of(alpha), 0.0), 2);
    Ok(velocity_scale(st.a.re, cond)? * cond.density)
}
