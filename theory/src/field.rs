//! Scalars the derivation is generic over: `C64` (the `exact` route, numbers at one
//! alpha) and [`Series`](crate::series::Series) (the `paper` route, truncated
//! Laurent series in eps). Writing each formula once keeps both routes the same
//! derivation; only the arithmetic differs.

use nalgebra::Complex;
use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

pub type C64 = Complex<f64>;

pub trait Field:
    Clone + Debug + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    fn from_c(c: C64) -> Self;
    fn from_f(x: f64) -> Self {
        Self::from_c(C64::new(x, 0.0))
    }
    /// Principal square root (the caller fixes branches).
    fn sqrt(&self) -> Self;
    fn conj(&self) -> Self;
    /// Real part (for series: coefficient-wise, eps being real).
    fn re(&self) -> Self;
    fn im(&self) -> Self;
    /// (order, leading coefficient): eps-valuation and first non-negligible
    /// coefficient; `(0, x)` for plain numbers. Used for pivots and root branches.
    fn lead(&self) -> (i32, C64);
    /// True for plain numbers (Newton polishing of roots is then worthwhile).
    const IS_NUMBER: bool;
    /// The value for plain numbers, None for series.
    fn as_number(&self) -> Option<C64>;
    fn scale(&self, x: f64) -> Self {
        self.clone() * Self::from_f(x)
    }
}

impl Field for C64 {
    const IS_NUMBER: bool = true;
    fn as_number(&self) -> Option<C64> {
        Some(*self)
    }
    fn from_c(c: C64) -> Self {
        c
    }
    fn sqrt(&self) -> Self {
        Complex::sqrt(*self)
    }
    fn conj(&self) -> Self {
        Complex::conj(self)
    }
    fn re(&self) -> Self {
        C64::new(self.re, 0.0)
    }
    fn im(&self) -> Self {
        C64::new(self.im, 0.0)
    }
    fn lead(&self) -> (i32, C64) {
        if self.norm() == 0.0 { (i32::MAX, *self) } else { (0, *self) }
    }
}

pub type Mat4<F> = [[F; 4]; 4];

pub fn mat_from_fn<F, G: FnMut(usize, usize) -> F>(mut g: G) -> Mat4<F> {
    std::array::from_fn(|i| std::array::from_fn(|j| g(i, j)))
}

pub fn mat_mul<F: Field>(a: &Mat4<F>, b: &Mat4<F>) -> Mat4<F> {
    mat_from_fn(|i, j| {
        let mut s = a[i][0].clone() * b[0][j].clone();
        for k in 1..4 {
            s = s + a[i][k].clone() * b[k][j].clone();
        }
        s
    })
}

pub fn transpose<F: Field>(a: &Mat4<F>) -> Mat4<F> {
    mat_from_fn(|i, j| a[j][i].clone())
}

/// Gauss-Jordan inverse; pivots chosen by lowest eps-order, then largest
/// modulus, so that series pivots never have a vanishing leading term.
pub fn mat_inv<F: Field>(a: &Mat4<F>) -> Option<Mat4<F>> {
    let mut m = a.clone();
    let mut inv: Mat4<F> = mat_from_fn(|i, j| F::from_f(if i == j { 1.0 } else { 0.0 }));
    for col in 0..4 {
        let mut best: Option<(usize, i32, f64)> = None;
        for r in col..4 {
            let (o, c) = m[r][col].lead();
            if c.norm() == 0.0 || o == i32::MAX {
                continue;
            }
            let better = match best {
                None => true,
                Some((_, bo, bm)) => o < bo || (o == bo && c.norm() > bm),
            };
            if better {
                best = Some((r, o, c.norm()));
            }
        }
        let (p, _, _) = best?;
        m.swap(col, p);
        inv.swap(col, p);
        let piv = m[col][col].clone();
        for j in 0..4 {
            m[col][j] = m[col][j].clone() / piv.clone();
            inv[col][j] = inv[col][j].clone() / piv.clone();
        }
        for r in 0..4 {
            if r != col {
                let f = m[r][col].clone();
                for j in 0..4 {
                    m[r][j] = m[r][j].clone() - f.clone() * m[col][j].clone();
                    inv[r][j] = inv[r][j].clone() - f.clone() * inv[col][j].clone();
                }
            }
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parts of a complex number, by definition.
    #[test]
    fn the_parts_of_a_number() {
        let z = C64::new(1.5, -2.0);
        assert_eq!(
            (Field::re(&z), Field::im(&z), Field::conj(&z)),
            (C64::new(1.5, 0.0), C64::new(-2.0, 0.0), C64::new(1.5, 2.0))
        );
        assert_eq!(z.lead(), (0, z));
        assert_eq!(C64::new(0.0, 0.0).lead().0, i32::MAX);
    }

    /// The inverse of a matrix whose first pivot is zero (a row swap is needed) times the matrix
    /// is the identity; a singular matrix has none.
    #[test]
    fn the_inverse_pivots_past_a_zero_and_refuses_a_singular_matrix() {
        let rows = [[0.0, 2.0, 1.0, 0.5], [1.0, 1.0, 0.0, 2.0], [3.0, 0.0, 1.0, 1.0], [0.5, 1.0, 2.0, 0.0]];
        let a: Mat4<C64> = mat_from_fn(|i, j| C64::new(rows[i][j], 0.0));
        let p = mat_mul(&mat_inv(&a).expect("invertible"), &a);
        for (i, row) in p.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                assert!((x - C64::new(if i == j { 1.0 } else { 0.0 }, 0.0)).norm() < 1e-14, "{i} {j}: {x}");
            }
        }
        let singular: Mat4<C64> = mat_from_fn(|i, j| C64::new(rows[i][j] * (i != 3) as u8 as f64, 0.0));
        assert!(mat_inv(&singular).is_none());
        assert_eq!(transpose(&a)[0][2], a[2][0]);
        // partial pivoting: the largest entry of the column is the pivot, not the first or the
        // last nonzero one; an elimination by the tiny one leaves an error of order 1 (the
        // classic 2 x 2 example, embedded)
        for (tiny_row, tiny) in [
            (0, [[1e-20, 1.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]),
            (1, [[1.0, 1.0, 0.0, 0.0], [1e-20, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]),
        ] {
            let t: Mat4<C64> = mat_from_fn(|i, j| C64::new(tiny[i][j], 0.0));
            let inv = mat_inv(&t).unwrap();
            // exact inverses: of [[d, 1], [1, 1]], [[1, -1], [-1, d]] / (d - 1); of [[1, 1], [d, 1]],
            // [[1, -1], [-d, 1]] / (1 - d)
            let want = if tiny_row == 0 { [-1.0, 1.0, 1.0, -1e-20] } else { [1.0, -1.0, -1e-20, 1.0] };
            for (k, (i, j)) in [(0, 0), (0, 1), (1, 0), (1, 1)].into_iter().enumerate() {
                assert!((inv[i][j].re - want[k]).abs() < 1e-15, "({i}, {j}): {} vs {}", inv[i][j], want[k]);
            }
        }
    }

    /// Series pivots by lowest eps-order: for [[eps, 1], [1, 1]] (embedded) the pivot is the 1, so
    /// the inverse [[1, -1], [-1, eps]] / (eps - 1) keeps the full precision of its inputs. An
    /// eps pivot would cancel the leading terms of 1 - 1/eps and lose an order.
    #[test]
    fn series_pivots_by_lowest_order() {
        use crate::series::{LEN, Series};
        let (zero, one, eps) = (Series::from_f(0.0), Series::from_f(1.0), Series::eps());
        let a: Mat4<Series> = mat_from_fn(|i, j| match (i, j) {
            (0, 0) => eps.clone(),
            (0, 1) | (1, 0) | (1, 1) | (2, 2) | (3, 3) => one.clone(),
            _ => zero.clone(),
        });
        let inv = mat_inv(&a).unwrap();
        // -1 / (1 - eps) = -(1 + eps + eps^2 + ...), known to O(eps^LEN)
        assert!(inv[0][0].prec() >= LEN as i32, "precision {}", inv[0][0].prec());
        for k in 0..LEN as i32 {
            assert!((inv[0][0].coeff(k).unwrap() + C64::new(1.0, 0.0)).norm() < 1e-12, "eps^{k}");
        }
    }
}
