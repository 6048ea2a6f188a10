//! Kinetic-theory predictions for the fluctuations of the total internal
//! energy and the total pressure tensor of a dilute gas of inelastic hard
//! disks in the stationary uniform shear flow (García de Soria, Maynar, Brey).
//!
//! PUBLIC API CONTRACT (used by `pipeline`; keep these signatures):
//! - [`Route`], [`Quantity`], [`Conditions`], [`TheoryError`], [`evaluate`],
//!   [`steady_temperature`], [`time_scale`]; richer: [`Theory`] (build once) and
//!   [`Prediction`] (B(0), C, moments, eigen-decomposition, Q, B(s) for every pair).
//!
//! Modules, in the order of the paper: [`steady`] (Sec. IV C, M), [`modes`]
//! (eigenvalues, left eigenvectors, xi, Q), [`collision`] (T_ij, App. C),
//! [`moments`] (`momentos`, BGK), [`correlations`] (`ec:124`, `defB`, `aiajt`),
//! [`printed`] (the paper's expressions as printed, for comparison only), [`measured`] (the
//! correlation system fed by a simulated steady state: T_ij from pairs of sampled velocities).
//! [`series`] and [`field`] make the same derivation run on numbers (`exact`)
//! and on eps-series (`paper`).

// The linear algebra indexes matrices by row and column, as the paper writes them.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is meant: it rejects NaN along with the non-positive values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use thiserror::Error;

mod api;
pub mod collision;
pub mod correlations;
pub mod field;
pub mod measured;
pub mod modes;
pub mod moments;
pub mod printed;
pub mod quadrature;
pub mod series;
pub mod steady;

pub use api::*;
pub use field::C64;

/// How a prediction is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Route {
    /// The paper's eps^2 closed forms, as derived in code from their ingredients.
    Paper,
    /// Exact-in-alpha eigen-decomposition and steady state; C system solved
    /// numerically; only T_ij and one-particle moments are eps^2 inputs.
    Exact,
    /// Each expression exactly as printed, defined only where it differs from `Paper`.
    Printed,
}

impl Route {
    pub const ALL: [Route; 3] = [Route::Paper, Route::Exact, Route::Printed];
    pub fn name(self) -> &'static str {
        match self {
            Route::Paper => "paper",
            Route::Exact => "exact",
            Route::Printed => "printed",
        }
    }
    pub fn from_name(name: &str) -> Option<Route> {
        Route::ALL.into_iter().find(|r| r.name() == name)
    }
}

/// Physical conditions of the MD runs, needed only for `T_over_T0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    /// Number density n sigma^2.
    pub density: f64,
    /// Shear rate a in units sqrt(T(0)/m)/sigma.
    pub shear_rate: f64,
}

impl Default for Conditions {
    /// The paper's MD parameters (Section VI): n = 0.02, a = 6.32e-3.
    fn default() -> Self {
        Conditions { density: 0.02, shear_rate: 6.32e-3 }
    }
}

#[derive(Debug, Error, Clone, PartialEq)]
pub enum TheoryError {
    #[error("alpha = {0} is outside (0, 1]")]
    AlphaOutOfRange(f64),
    #[error("quantity `{0}` needs a time s >= 0")]
    MissingTime(&'static str),
    #[error("quantity `{0}` is a one-time quantity and takes no s")]
    UnexpectedTime(&'static str),
    #[error("numerical failure: {0}")]
    Numerical(String),
}
