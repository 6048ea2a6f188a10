//! Every closed form exactly as printed in the paper (Secs. IV-V, App. C),
//! typed in for comparison with the derivation. Nothing here feeds the
//! `paper` or `exact` routes.

use crate::field::{C64, Field};
use crate::series::Series;
use crate::steady::Steady;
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

/// C_11..C_14 (Sec. V, before eq. `ec:124`): -1, -1, -P_xy,s/2, -P_yy,s/2 (C_12 = -1 is the
/// d = 2 value of -<c^2> = -d/2).
pub fn c1j<F: Field>(st: &Steady<F>) -> [F; 4] {
    [F::from_f(-1.0), F::from_f(-1.0), -st.pxy.scale(0.5), -st.pyy.scale(0.5)]
}

/// T_11..T_14 (App. C): 0, -(d/2) zeta_s, a_s P_yy,s/2, 0.
pub fn t1j<F: Field>(st: &Steady<F>) -> [F; 4] {
    [F::from_f(0.0), -st.zeta.scale(st.d as f64 / 2.0), (st.a.clone() * st.pyy.clone()).scale(0.5), F::from_f(0.0)]
}

/// The (i, j) (0-based indices into b = (1, c^2, c_x c_y, c_y^2)) of the five
/// `[b_sigma(1,2) - 1] b_i(c1) b_j(c2)` expansions printed in App. C, in the printed order:
/// c1^2 c2x c2y, c1^2 c2y^2, c1x c1y c2x c2y, c1x c1y c2y^2, c1y^2 c2y^2.
pub const B_SIGMA_PAIRS: [(usize, usize); 5] = [(1, 2), (1, 3), (2, 2), (2, 3), (3, 3)];

/// Expansion number `k` of [`B_SIGMA_PAIRS`] exactly as printed in App. C: the coefficients
/// of (1+alpha)^n, n = 1..4, at velocities c1, c2 and unit vector s (g = c1 - c2).
pub fn b_sigma_expansion(k: usize, c1: (f64, f64), c2: (f64, f64), s: (f64, f64)) -> [f64; 4] {
    let (c1x, c1y, c2x, c2y) = (c1.0, c1.1, c2.0, c2.1);
    let (sx, sy) = s;
    let (gx, gy) = (c1x - c2x, c1y - c2y);
    let u = sx * gx + sy * gy; // sigma . g
    let sc1 = sx * c1x + sy * c1y; // sigma . c1
    let c1sq = c1x * c1x + c1y * c1y;
    let (u2, u3, u4) = (u * u, u * u * u, u * u * u * u);
    match k {
        // [b - 1] c1^2 c2x c2y
        0 => [
            0.5 * u * (c1sq * (c2x * sy + c2y * sx) - 2.0 * sc1 * c2x * c2y),
            0.25 * u2 * (c1sq * sx * sy + c2x * c2y - 2.0 * sc1 * (c2x * sy + c2y * sx)),
            0.125 * u3 * (c2x * sy + c2y * sx - 2.0 * sc1 * sx * sy),
            u4 / 16.0 * sx * sy,
        ],
        // [b - 1] c1^2 c2y^2
        1 => [
            u * (c1sq * c2y * sy - c2y * c2y * sc1),
            0.25 * u2 * (c1sq * sy * sy + c2y * c2y - 4.0 * sc1 * c2y * sy),
            0.25 * u3 * (c2y * sy - sc1 * sy * sy),
            u4 / 16.0 * sy * sy,
        ],
        // [b - 1] c1x c1y c2x c2y
        2 => [
            0.5 * u * (sy * c1x * c2x * gy + sx * c1y * c2y * gx),
            0.25 * u2 * (sx * sy * gx * gy - sx * sx * c1y * c2y - sy * sy * c1x * c2x),
            -0.125 * u3 * (sx * sy * sy * gx + sx * sx * sy * gy),
            -u4 / 16.0 * sx * sx * sy * sy,
        ],
        // [b - 1] c1x c1y c2y^2
        3 => [
            0.5 * u * (sy * (2.0 * c1x * c1y * c2y - c1x * c2y * c2y) - sx * c1y * c2y * c2y),
            0.25 * u2 * (sy * sy * (c1x * c1y - 2.0 * c1x * c2y) + sx * sy * (c2y * c2y - 2.0 * c1y * c2y)),
            0.125 * u3 * (sx * sy * sy * (2.0 * c2y - c1y) - sy * sy * sy * c1x),
            u4 / 16.0 * sx * sy * sy * sy,
        ],
        // [b - 1] c1y^2 c2y^2
        4 => [
            u * sy * (c1y * c1y * c2y - c1y * c2y * c2y),
            0.25 * u2 * sy * sy * (c1y * c1y + c2y * c2y - 4.0 * c1y * c2y),
            -0.25 * u3 * sy * sy * sy * gy,
            u4 / 16.0 * sy.powi(4),
        ],
        _ => panic!("App. C prints five [b_sigma - 1] expansions, k = 0..4"),
    }
}

/// Ref. `bgmr04` as quoted in App. C: the sigma-integrated T_0(c1, c2) c1^2 c2^2 at d = 2,
/// -pi^{(d-1)/2}/Gamma((d+5)/2) [(1-a^2)(d+1+2a^2)/16 g^5 + (d+5-a^2(d+1)+4a)/4 g^3 G^2
/// - (1+a)/2 (2d+3-3a) g (g.G)^2], g = c1 - c2, G = (c1 + c2)/2.
pub fn t0_c1sq_c2sq_d2(c1: (f64, f64), c2: (f64, f64), alpha: f64) -> f64 {
    let d = 2.0;
    let g = (c1.0 - c2.0, c1.1 - c2.1);
    let gg = (0.5 * (c1.0 + c2.0), 0.5 * (c1.1 + c2.1));
    let gn = (g.0 * g.0 + g.1 * g.1).sqrt();
    let g2 = gg.0 * gg.0 + gg.1 * gg.1;
    let gdg = g.0 * gg.0 + g.1 * gg.1;
    let a = alpha;
    -(PI.sqrt()) / crate::steady::gamma_half(7)
        * ((1.0 - a * a) * (d + 1.0 + 2.0 * a * a) / 16.0 * gn.powi(5)
            + (d + 5.0 - a * a * (d + 1.0) + 4.0 * a) / 4.0 * gn.powi(3) * g2
            - (1.0 + a) / 2.0 * (2.0 * d + 3.0 - 3.0 * a) * gn * gdg * gdg)
}
