//! Snapshots of the theory tables (8 significant digits), both derived routes.
//! Values were reviewed by hand against independent checks (see paper/errata.md).

use theory::{Conditions, Quantity, Route, Theory};

const ALPHAS: [f64; 7] = [0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99];
const S: [f64; 6] = [0.0, 0.5, 1.0, 2.0, 4.0, 8.0];

/// 8 significant digits; first rounded to 12 so that round-off never decides a tie
/// (several paper-route values are exact 9-digit decimals).
fn fmt(x: f64) -> String {
    let x: f64 = format!("{x:.11e}").parse().unwrap();
    format!("{x:.7e}")
}

fn table(route: Route) -> String {
    let th = Theory::new();
    let cond = Conditions::default();
    let mut out = String::from("alpha,quantity,s,value\n");
    for &a in &ALPHAS {
        let p = th.prediction(route, a).unwrap();
        for q in Quantity::ALL {
            if q.needs_time() {
                for &s in &S {
                    out += &format!("{a},{},{s},{}\n", q.name(), fmt(p.value(q, Some(s), &cond).unwrap()));
                }
            } else {
                out += &format!("{a},{},,{}\n", q.name(), fmt(p.value(q, None, &cond).unwrap()));
            }
        }
    }
    out
}

#[test]
fn exact_route_table() {
    insta::assert_snapshot!(table(Route::Exact));
}

#[test]
fn paper_route_table() {
    insta::assert_snapshot!(table(Route::Paper));
}
