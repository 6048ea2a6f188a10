//! Eigenvalues and left eigenvectors of M (v_i . M = lambda_i v_i), the
//! functions xi_i (eqs. `barxiv1`-`barxiv4`) and the matrix Q (b -> xi).

use crate::field::{C64, Field, Mat4, mat_from_fn, mat_inv};

/// Characteristic cubic of the lower-right 3x3 block M' (the first row of M
/// vanishes, so det(M - l) = -l det(M' - l)): det(M' - l) = -l^3 + c2 l^2 - c1 l + c0.
fn cubic<F: Field>(m: &Mat4<F>) -> (F, F, F) {
    let e = |i: usize, j: usize| m[i][j].clone();
    let c2 = e(1, 1) + e(2, 2) + e(3, 3);
    let c1 = (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1))
        + (e(1, 1) * e(3, 3) - e(1, 3) * e(3, 1))
        + (e(2, 2) * e(3, 3) - e(2, 3) * e(3, 2));
    let c0 = e(1, 1) * (e(2, 2) * e(3, 3) - e(2, 3) * e(3, 2)) - e(1, 2) * (e(2, 1) * e(3, 3) - e(2, 3) * e(3, 1))
        + e(1, 3) * (e(2, 1) * e(3, 2) - e(2, 2) * e(3, 1));
    (c2, c1, c0)
}

/// lambda_1 = 0; lambda_2 the root of the cubic that vanishes in the elastic
/// limit (Newton from 0: simple root, works on series too); lambda_3,4 from the
/// deflated quadratic. Their eps=0 limits coincide (both beta z = sqrt(2 pi));
/// the pair splits as -/+ i sqrt(pi) eps and lambda_3 is the one with negative
/// imaginary part, as printed.
pub fn eigenvalues<F: Field>(m: &Mat4<F>) -> [F; 4] {
    let (c2, c1, c0) = cubic(m);
    let f = |l: &F| {
        let l2 = l.clone() * l.clone();
        (
            -(l2.clone() * l.clone()) + c2.clone() * l2.clone() - c1.clone() * l.clone() + c0.clone(),
            -(l2.scale(3.0)) + (c2.clone() * l.clone()).scale(2.0) - c1.clone(),
        )
    };
    let mut l2 = F::from_f(0.0);
    for _ in 0..12 {
        let (v, d) = f(&l2);
        l2 = l2 - v / d;
    }
    // -(l - l2)(l^2 + p l + q) = -l^3 + c2 l^2 - c1 l + c0
    let p = l2.clone() - c2.clone();
    let q = c1.clone() + l2.clone() * p.clone();
    let mut r = (p.clone() * p.clone() - q.scale(4.0)).sqrt();
    if r.lead().1.im < 0.0 {
        r = -r;
    }
    let mut l3 = (-p.clone() - r.clone()).scale(0.5);
    if F::IS_NUMBER {
        // the quadratic formula loses ~1/eps digits near the elastic limit
        for _ in 0..3 {
            let (v, d) = f(&l3);
            l3 = l3 - v / d;
        }
    }
    let l4 = l3.conj();
    [F::from_f(0.0), l2, l3, l4]
}

/// Left eigenvectors by back-substitution in v (M - lambda) = 0, whose columns
/// 3 and 4 give v_3 and v_2 from v_4, column 1 gives v_1, column 2 is the
/// characteristic equation. Normalisation as in the paper: v_2 with last
/// component eps^2, v_3 with last component 1, v_4 = v_3^*.
/// For plain numbers the kinetic pair is taken from a pivoted null-vector
/// solve instead (back-substitution divides by M_34, M_23 ~ eps and loses
/// digits near the elastic limit).
pub fn left_eigenvectors<F: Field>(m: &Mat4<F>, lambda: &[F; 4], eps: &F) -> Mat4<F> {
    let mut v = left_eigenvectors_backsub(m, lambda, eps);
    if let Some(l) = lambda[1].as_number() {
        let mm = nalgebra::Matrix4::from_fn(|i, j| m[i][j].as_number().map_or(f64::NAN, |x| x.re));
        let e2 = (eps.clone() * eps.clone()).as_number().unwrap_or_default();
        let v2 = null_vector(&mm, l, 3, e2);
        let v3 = null_vector(&mm, lambda[2].as_number().unwrap_or_default(), 3, C64::new(1.0, 0.0));
        v[1] = v2.map(F::from_c);
        v[2] = v3.map(F::from_c);
        v[3] = v3.map(|x| F::from_c(x.conj()));
    }
    v
}

/// Left eigenvectors by back-substitution (works on series).
pub fn left_eigenvectors_backsub<F: Field>(m: &Mat4<F>, lambda: &[F; 4], eps: &F) -> Mat4<F> {
    let o = || F::from_f(0.0);
    let vec_for = |l: &F, v4: F| {
        let v3 = (l.clone() - m[3][3].clone()) * v4.clone() / m[2][3].clone();
        let v2 = (l.clone() - m[2][2].clone()) * v3.clone() / m[1][2].clone();
        let v1 = (v2.clone() * m[1][0].clone() + v3.clone() * m[2][0].clone() + v4.clone() * m[3][0].clone()) / l.clone();
        [v1, v2, v3, v4]
    };
    let v2 = vec_for(&lambda[1], eps.clone() * eps.clone());
    let v3 = vec_for(&lambda[2], F::from_f(1.0));
    let v4 = std::array::from_fn(|k| v3[k].conj());
    [[F::from_f(1.0), o(), o(), o()], v2, v3, v4]
}

/// Q with xi_i = sum_j Q_ij b_j, b = (1, c^2, c_x c_y, c_y^2): from
/// xi_j = sum_i v_ji h_i, h = (1, 2c^2/d - 1, 2 c_x c_y, 2 c_y^2) (App. B), i.e.
/// eqs. `barxiv1`-`barxiv4`. The modes are Xi_j = <xi_j | delta chi> WITHOUT
/// complex conjugation of xi_j (see errata).
pub fn q_matrix<F: Field>(v: &Mat4<F>, d: usize) -> Mat4<F> {
    mat_from_fn(|i, j| {
        let r = &v[i];
        match j {
            0 => r[0].clone() - r[1].clone(),
            1 => r[1].scale(2.0 / d as f64),
            2 => r[2].scale(2.0),
            _ => r[3].scale(2.0),
        }
    })
}

pub fn q_inverse<F: Field>(q: &Mat4<F>) -> Mat4<F> {
    mat_inv(q).expect("Q is invertible for alpha in (0,1)")
}

/// Generic complex null vector of (M^T - lambda) by Gaussian elimination with
/// full pivoting, normalised so that component `norm_idx` equals `norm_val`.
/// Independent of [`left_eigenvectors`]; used to cross-check it.
pub fn null_vector(m: &nalgebra::Matrix4<f64>, lambda: C64, norm_idx: usize, norm_val: C64) -> [C64; 4] {
    let mut a: [[C64; 4]; 4] = std::array::from_fn(|i| {
        std::array::from_fn(|j| C64::new(m[(j, i)], 0.0) - if i == j { lambda } else { C64::new(0.0, 0.0) })
    });
    let mut perm = [0usize, 1, 2, 3];
    for col_step in 0..4 {
        let mut best = (0.0, 0, 0);
        for r in col_step..4 {
            for c in col_step..4 {
                if a[r][c].norm() > best.0 {
                    best = (a[r][c].norm(), r, c);
                }
            }
        }
        if col_step == 3 {
            break;
        }
        let (_, r, c) = best;
        a.swap(col_step, r);
        for row in a.iter_mut() {
            row.swap(col_step, c);
        }
        perm.swap(col_step, c);
        let piv = a[col_step][col_step];
        for rr in col_step + 1..4 {
            let f = a[rr][col_step] / piv;
            for cc in col_step..4 {
                let t = a[col_step][cc];
                a[rr][cc] -= f * t;
            }
        }
    }
    // the last pivot is ~0: set the permuted last unknown to 1 and back-substitute
    let mut x = [C64::new(0.0, 0.0); 4];
    x[3] = C64::new(1.0, 0.0);
    for r in (0..3).rev() {
        let mut s = C64::new(0.0, 0.0);
        for c in r + 1..4 {
            s += a[r][c] * x[c];
        }
        x[r] = -s / a[r][r];
    }
    let mut v = [C64::new(0.0, 0.0); 4];
    for k in 0..4 {
        v[perm[k]] = x[k];
    }
    let s = norm_val / v[norm_idx];
    v.map(|z| z * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a dense matrix with a vanishing first row (no entry of the block zero, unlike the
    /// USF's M, where several products of the cubic drop out) and, like M, one real root and a
    /// complex pair (0.4621 and 0.9189 -+ 0.8344 i), each eigenvalue is a root of det(M' - l)
    /// computed by nalgebra's LU determinant, an independent route.
    #[test]
    fn eigenvalues_are_roots_of_the_block_determinant() {
        let rows = [[0.0, 0.0, 0.0, 0.0], [0.3, 0.9, 0.8, 0.1], [-0.2, -0.9, 1.0, 0.3], [0.6, 0.2, -0.1, 0.4]];
        let m: Mat4<C64> = mat_from_fn(|i, j| C64::new(rows[i][j], 0.0));
        let lambda = eigenvalues(&m);
        assert_eq!(lambda[0], C64::new(0.0, 0.0));
        for l in &lambda[1..] {
            let block = nalgebra::Matrix3::from_fn(|i, j| m[i + 1][j + 1] - if i == j { *l } else { C64::new(0.0, 0.0) });
            assert!(block.determinant().norm() < 1e-12, "l = {l}: det {}", block.determinant());
        }
        // the three roots are the block's: their sum is its trace, their product its determinant
        let block = nalgebra::Matrix3::from_fn(|i, j| m[i + 1][j + 1]);
        assert!((lambda[1] + lambda[2] + lambda[3] - block.trace()).norm() < 1e-12);
        assert!((lambda[1] * lambda[2] * lambda[3] - block.determinant()).norm() < 1e-12);
    }
}
