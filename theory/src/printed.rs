//! Every closed form exactly as printed in the paper (Secs. IV-V, App. C),
//! typed in for comparison with the derivation. Nothing here feeds the
//! `paper` or `exact` routes.

use crate::field::C64;
use crate::series::Series;
use std::f64::consts::PI;

fn r(c: &[(i32, f64)]) -> Series {
    Series::real_poly(c)
}
fn cplx(re: &[(i32, f64)], im: &[(i32, f64)]) -> Series {
    let v0 = re.iter().chain(im).map(|p| p.0).min().unwrap_or(0);
    let mut c = vec![C64::new(0.0, 0.0); 8];
    for &(k, x) in re {
        c[(k - v0) as usize].re += x;
    }
    for &(k, x) in im {
        c[(k - v0) as usize].im += x;
    }
    Series::exact(v0, &c)
}

pub fn sq(x: f64) -> f64 {
    x.sqrt()
}

/// lambda_2, lambda_3 to eps^4 (after `eqTC`).
pub fn lambda() -> [Series; 4] {
    let h = sq(PI / 2.0);
    let l3 = cplx(&[(0, sq(2.0 * PI)), (2, 0.5 * h), (4, 0.25 * h)], &[(1, -sq(PI)), (3, -19.0 / 64.0)]);
    [r(&[(0, 0.0)]), r(&[(2, h), (4, -0.75 * h)]), l3.clone(), conj(&l3)]
}
pub fn conj(s: &Series) -> Series {
    Series { val: s.val, c: s.c.iter().map(|x| x.conj()).collect() }
}

/// v_2 and v_3 to eps^4.
pub fn v2() -> [Series; 4] {
    let s2 = sq(2.0);
    [
        r(&[(0, 4.0), (2, -3.5), (4, 17.0 / 4.0)]),
        r(&[(0, 2.0), (2, -11.0 / 4.0), (4, 23.0 / 8.0)]),
        r(&[(1, -s2), (3, 11.0 / (8.0 * s2))]),
        r(&[(2, 1.0)]),
    ]
}
pub fn v3() -> [Series; 4] {
    let s2 = sq(2.0);
    [
        cplx(&[(0, -1.0), (2, -0.5), (4, 1.0)], &[(3, -3.0 / (2.0 * s2))]),
        cplx(&[(0, -1.0), (2, 1.0 / 16.0), (4, 67.0 / 128.0)], &[(1, -1.0 / (2.0 * s2)), (3, -75.0 / (128.0 * s2))]),
        cplx(&[(1, 1.0 / (4.0 * s2)), (3, 19.0 / (64.0 * s2))], &[(0, -1.0), (2, 1.0 / 64.0), (4, 1841.0 / 8192.0)]),
        r(&[(0, 1.0)]),
    ]
}

/// Q to eps^2 (after `aiajt`).
pub fn q() -> [[Series; 4]; 4] {
    let s2 = sq(2.0);
    let z = || r(&[(0, 0.0)]);
    let q3 = [
        r(&[(2, -9.0 / 16.0)]),
        cplx(&[(0, -1.0), (2, 1.0 / 16.0)], &[(1, -1.0 / (2.0 * s2))]),
        cplx(&[(1, 1.0 / (2.0 * s2))], &[(0, -2.0), (2, 2.0 / 64.0)]),
        r(&[(0, 2.0)]),
    ];
    [
        [r(&[(0, 1.0)]), z(), z(), z()],
        [r(&[(0, 2.0), (2, -0.75)]), r(&[(0, 2.0), (2, -11.0 / 4.0)]), r(&[(1, -2.0 * s2)]), r(&[(2, 2.0)])],
        q3.clone(),
        q3.map(|x| conj(&x)),
    ]
}

/// T_22..T_44 of App. C, as (i, j, series), 0-based indices.
pub fn t() -> Vec<(usize, usize, Series)> {
    let h = sq(PI / 2.0);
    let p = sq(PI);
    vec![
        (1, 1, r(&[(2, -1.5 * h)])),
        (1, 2, r(&[(1, 5.0 / 8.0 * p)])),
        (1, 3, r(&[(2, -h / 8.0)])),
        (2, 2, r(&[(2, -19.0 / 64.0 * h)])),
        (2, 3, r(&[(1, 5.0 / 16.0 * p)])),
        (3, 3, r(&[(2, 11.0 / 64.0 * h)])),
    ]
}

/// C_ij, eq. `cij`.
pub fn c() -> Vec<(usize, usize, Series)> {
    let s2 = sq(2.0);
    vec![
        (1, 1, r(&[(0, -1.0), (2, 27.0 / 32.0)])),
        (1, 2, r(&[(1, 5.0 / (8.0 * s2))])),
        (1, 3, r(&[(0, -0.5), (2, 51.0 / 64.0)])),
        (2, 2, r(&[(2, -23.0 / 256.0)])),
        (2, 3, r(&[(1, 5.0 / (16.0 * s2))])),
        (3, 3, r(&[(0, -0.25), (2, 145.0 / 256.0)])),
    ]
}

/// One-particle moments, eq. `momentos`: c4, c2cxcy, c2cy2, cx2cy2, cxcy3, cy4.
pub fn moments() -> Vec<(usize, usize, Series)> {
    let s2 = sq(2.0);
    vec![
        (1, 1, r(&[(0, 2.0), (2, 0.5)])),
        (1, 2, r(&[(1, -3.0 / (2.0 * s2))])),
        (1, 3, r(&[(0, 1.0), (2, -0.5)])),
        (2, 2, r(&[(0, 0.25), (2, 0.25)])),
        (2, 3, r(&[(1, -3.0 / (4.0 * s2))])),
        (3, 3, r(&[(0, 0.75), (2, -0.75)])),
    ]
}

/// BGK moments (Sec. VI): <c^4>, <c^2 c_y^2>.
pub fn moments_bgk() -> Vec<(usize, usize, Series)> {
    vec![(1, 1, r(&[(0, 2.0), (2, 1.0)])), (1, 3, r(&[(0, 1.0), (2, -0.25)]))]
}

/// B(0), eq. `predictionB`.
pub fn b0() -> Vec<(usize, usize, Series)> {
    let s2 = sq(2.0);
    vec![
        (1, 1, r(&[(0, 1.0), (2, 199.0 / 64.0)])),
        (1, 2, r(&[(1, -7.0 / (8.0 * s2))])),
        (1, 3, r(&[(0, 0.5), (2, 19.0 / 64.0)])),
        (2, 2, r(&[(0, 0.25), (2, 41.0 / 256.0)])),
        (2, 3, r(&[(1, -7.0 / (16.0 * s2))])),
        (3, 3, r(&[(0, 0.5), (2, -47.0 / 256.0)])),
    ]
}

/// Eq. `b22s` as (hydrodynamic amplitude, cos amplitude, sin amplitude) series,
/// B = A2 e^{-l2 s} + [Ac cos(l3I s) + As sin(l3I s)] e^{-l3R s}.
pub fn b22s() -> (Series, Series, Series) {
    (r(&[(0, 1.0), (2, 225.0 / 128.0)]), r(&[(2, -5.0 / 8.0)]), r(&[(0, 0.0)]))
}
/// Eq. `b33s`.
pub fn b33s() -> (Series, Series, Series) {
    (r(&[(2, 11.0 / 64.0)]), r(&[(0, 0.25), (2, -3.0 / 256.0)]), r(&[(1, sq(2.0) / 32.0)]))
}

/// Eq. `i2`: <xi2 xi2|T chi chi> ~ -16 sqrt(2 pi) eps^2.
pub fn i2() -> Series {
    r(&[(2, -16.0 * sq(2.0 * PI))])
}
