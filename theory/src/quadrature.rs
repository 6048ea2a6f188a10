//! Gauss rules by Golub-Welsch (eigen-decomposition of the Jacobi matrix).

use nalgebra::{DMatrix, SymmetricEigen};

fn golub_welsch(n: usize, offdiag: impl Fn(usize) -> f64, mu0: f64) -> (Vec<f64>, Vec<f64>) {
    let mut j = DMatrix::<f64>::zeros(n, n);
    for k in 1..n {
        let b = offdiag(k);
        j[(k, k - 1)] = b;
        j[(k - 1, k)] = b;
    }
    let e = SymmetricEigen::new(j);
    let mut nw: Vec<(f64, f64)> = (0..n).map(|i| (e.eigenvalues[i], mu0 * e.eigenvectors[(0, i)].powi(2))).collect();
    nw.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    nw.into_iter().unzip()
}

/// Nodes and weights for int_R f(x) e^{-x^2} dx (exact for degree < 2n).
pub fn gauss_hermite(n: usize) -> (Vec<f64>, Vec<f64>) {
    golub_welsch(n, |k| (k as f64 / 2.0).sqrt(), std::f64::consts::PI.sqrt())
}

/// Nodes and weights for int_a^b f(x) dx.
pub fn gauss_legendre(n: usize, a: f64, b: f64) -> (Vec<f64>, Vec<f64>) {
    let (x, w) = golub_welsch(n, |k| k as f64 / ((4 * k * k - 1) as f64).sqrt(), 2.0);
    let (h, m) = ((b - a) / 2.0, (b + a) / 2.0);
    (x.iter().map(|t| m + h * t).collect(), w.iter().map(|t| h * t).collect())
}

/// Rule for int_R f(x) e^{-x^2/(2 s2)} dx (Gauss-Hermite rescaled).
pub fn gauss_normal(n: usize, s2: f64) -> (Vec<f64>, Vec<f64>) {
    let (x, w) = gauss_hermite(n);
    let s = (2.0 * s2).sqrt();
    (x.iter().map(|t| t * s).collect(), w.iter().map(|t| t * s).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn moments() {
        let (x, w) = gauss_hermite(10);
        let m4: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(4)).sum();
        assert!((m4 - 0.75 * std::f64::consts::PI.sqrt()).abs() < 1e-13);
        let (x, w) = gauss_legendre(12, 0.0, 2.0);
        let m: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(7)).sum();
        assert!((m - 2f64.powi(8) / 8.0).abs() < 1e-11);
        // an interval off the origin: int_1^3 x^7 dx = (3^8 - 1)/8 = 820
        let (x, w) = gauss_legendre(6, 1.0, 3.0);
        let m: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(7)).sum();
        assert!((m - 820.0).abs() < 1e-10, "{m}");
    }
}
