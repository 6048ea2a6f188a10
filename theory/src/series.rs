//! Truncated Laurent series in eps with complex coefficients and precision
//! tracking: `val` is the order of the first stored coefficient and the
//! series is known up to `O(eps^(val + len))`. Products and quotients keep the
//! smaller relative precision, sums the smaller absolute precision, so a
//! division by `2 lambda_2 ~ eps^2` visibly costs two orders.

use crate::field::{C64, Field};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Relative precision given to exact inputs.
pub const LEN: usize = 18;

#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub val: i32,
    pub c: Vec<C64>,
}

impl Series {
    /// Exact polynomial sum_k coef[k] eps^(val+k).
    pub fn exact(val: i32, coef: &[C64]) -> Series {
        let mut c = vec![C64::new(0.0, 0.0); LEN];
        for (k, x) in coef.iter().enumerate().take(LEN) {
            c[k] = *x;
        }
        Series { val, c }
    }
    pub fn real_poly(coef: &[(i32, f64)]) -> Series {
        let v0 = coef.iter().map(|p| p.0).min().unwrap_or(0);
        let mut c = vec![C64::new(0.0, 0.0); LEN];
        for &(k, x) in coef {
            c[(k - v0) as usize] += C64::new(x, 0.0);
        }
        Series { val: v0, c }
    }
    pub fn eps() -> Series {
        Series::exact(1, &[C64::new(1.0, 0.0)])
    }
    /// Absolute precision: the series is known up to O(eps^prec()).
    pub fn prec(&self) -> i32 {
        self.val + self.c.len() as i32
    }
    /// Coefficient of eps^k (None if beyond the known precision).
    pub fn coeff(&self, k: i32) -> Option<C64> {
        if k >= self.prec() {
            None
        } else if k < self.val {
            Some(C64::new(0.0, 0.0))
        } else {
            Some(self.c[(k - self.val) as usize])
        }
    }
    /// Sum of the terms up to and including eps^order, evaluated at eps.
    pub fn eval_to(&self, eps: f64, order: i32) -> C64 {
        let mut s = C64::new(0.0, 0.0);
        for (k, x) in self.c.iter().enumerate() {
            let p = self.val + k as i32;
            if p > order {
                break;
            }
            s += x * eps.powi(p);
        }
        s
    }
    /// Terms up to eps^order, as an exact polynomial.
    pub fn truncate(&self, order: i32) -> Series {
        assert!(order < self.prec(), "series known only to O(eps^{})", self.prec());
        let mut coef = Vec::new();
        for k in self.val.min(order + 1)..=order {
            coef.push(self.coeff(k).unwrap());
        }
        Series::exact(self.val.min(order + 1), &coef)
    }
    fn tol(&self) -> f64 {
        let m = self.c.iter().take(4).map(|x| x.norm()).fold(0.0, f64::max);
        1e-10 * m.max(1e-300)
    }
    /// Drops leading coefficients that are round-off of an exact cancellation.
    pub fn normalized(&self) -> Series {
        let t = self.tol();
        let k = self.c.iter().position(|x| x.norm() > t).unwrap_or(self.c.len());
        Series { val: self.val + k as i32, c: self.c[k..].to_vec() }
    }
    fn map(&self, f: impl Fn(C64) -> C64) -> Series {
        Series { val: self.val, c: self.c.iter().map(|&x| f(x)).collect() }
    }
}

impl Add for Series {
    type Output = Series;
    fn add(self, b: Series) -> Series {
        let start = self.val.min(b.val);
        let end = self.prec().min(b.prec()).min(start + LEN as i32);
        let n = (end - start).max(0) as usize;
        let c = (0..n)
            .map(|k| {
                let p = start + k as i32;
                self.coeff(p).unwrap() + b.coeff(p).unwrap()
            })
            .collect();
        Series { val: start, c }
    }
}
impl Neg for Series {
    type Output = Series;
    fn neg(self) -> Series {
        self.map(|x| -x)
    }
}
impl Sub for Series {
    type Output = Series;
    fn sub(self, b: Series) -> Series {
        self + (-b)
    }
}
impl Mul for Series {
    type Output = Series;
    fn mul(self, b: Series) -> Series {
        // strip round-off leading terms so the relative precision is not wasted
        let (a, b) = (self.normalized(), b.normalized());
        if a.c.is_empty() || b.c.is_empty() {
            // zero known to O(eps^prec): the product is zero to O(eps^(prec + other order))
            return Series { val: a.val + b.val, c: vec![] };
        }
        let n = a.c.len().min(b.c.len());
        let mut c = vec![C64::new(0.0, 0.0); n];
        for i in 0..n {
            for j in 0..n - i {
                c[i + j] += a.c[i] * b.c[j];
            }
        }
        Series { val: a.val + b.val, c }
    }
}
impl Div for Series {
    type Output = Series;
    fn div(self, b: Series) -> Series {
        let b = b.normalized();
        assert!(!b.c.is_empty(), "division by a series with no known non-zero term");
        let a = self.normalized();
        if a.c.is_empty() {
            return Series { val: a.val - b.val, c: vec![] };
        }
        let n = a.c.len().min(b.c.len());
        let mut inv = vec![C64::new(0.0, 0.0); n];
        inv[0] = C64::new(1.0, 0.0) / b.c[0];
        for k in 1..n {
            let mut s = C64::new(0.0, 0.0);
            for j in 1..=k {
                s += b.c[j] * inv[k - j];
            }
            inv[k] = -s * inv[0];
        }
        let a = Series { val: a.val, c: a.c[..n].to_vec() };
        a * Series { val: -b.val, c: inv }
    }
}

impl Field for Series {
    const IS_NUMBER: bool = false;
    fn as_number(&self) -> Option<C64> {
        None
    }
    fn from_c(c: C64) -> Self {
        Series::exact(0, &[c])
    }
    fn sqrt(&self) -> Self {
        let a = self.normalized();
        assert!(a.val % 2 == 0, "sqrt of a series of odd order {}", a.val);
        let n = a.c.len();
        let mut s = vec![C64::new(0.0, 0.0); n];
        s[0] = a.c[0].sqrt();
        for k in 1..n {
            let mut acc = a.c[k];
            for i in 1..k {
                acc -= s[i] * s[k - i];
            }
            s[k] = acc / (s[0] * 2.0);
        }
        Series { val: a.val / 2, c: s }
    }
    fn conj(&self) -> Self {
        self.map(|x| x.conj())
    }
    fn re(&self) -> Self {
        self.map(|x| C64::new(x.re, 0.0))
    }
    fn im(&self) -> Self {
        self.map(|x| C64::new(x.im, 0.0))
    }
    fn lead(&self) -> (i32, C64) {
        let a = self.normalized();
        if a.c.is_empty() { (i32::MAX, C64::new(0.0, 0.0)) } else { (a.val, a.c[0]) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A zero known to O(eps^5), divided by eps^2, is a zero known to O(eps^3); times eps^2 to
    /// O(eps^7) (precision tracking of exact cancellations).
    #[test]
    fn a_known_zero_keeps_its_precision_through_products_and_quotients() {
        let zero = Series { val: 5, c: vec![] };
        let e2 = Series::eps() * Series::eps();
        assert_eq!((zero.clone() / e2.clone()).prec(), 3);
        assert_eq!((zero * e2).prec(), 7);
    }

    /// The round-off threshold of `normalized` is relative to the series' own size: a series of
    /// small numbers keeps its leading coefficient, and a leading residue 1e-12 of the next
    /// coefficient's size is dropped whatever that size.
    #[test]
    fn normalized_drops_relative_round_off_only() {
        let c = |x: f64| C64::new(x, 0.0);
        for scale in [1e-8, 1.0, 1e6] {
            let small = Series::exact(0, &[c(scale), c(2.0 * scale)]).normalized();
            assert_eq!((small.val, small.c[0]), (0, c(scale)), "scale {scale}");
            let residue = Series::exact(0, &[c(1e-12 * scale), c(scale)]).normalized();
            assert_eq!((residue.val, residue.c[0]), (1, c(scale)), "scale {scale}");
        }
    }
    #[test]
    fn inverse_sqrt_and_precision() {
        let e = Series::eps();
        let one = Series::from_f(1.0);
        // 1/(1-eps) = sum eps^k
        let g = one.clone() / (one.clone() - e.clone());
        for k in 0..10 {
            assert!((g.coeff(k).unwrap().re - 1.0).abs() < 1e-14);
        }
        // sqrt(1-eps^2) = 1 - eps^2/2 - eps^4/8 - eps^6/16
        let a = (one.clone() - e.clone() * e.clone()).sqrt();
        let want = [1.0, 0.0, -0.5, 0.0, -0.125, 0.0, -0.0625];
        for (k, w) in want.iter().enumerate() {
            assert!((a.coeff(k as i32).unwrap().re - w).abs() < 1e-14);
        }
        // dividing by eps^2 costs two orders of absolute precision
        let x = a.clone() / (e.clone() * e.clone());
        assert_eq!(x.prec(), a.prec() - 2);
        assert_eq!(x.val, -2);
    }
}
