//! The checked numbers of the page: every value, error bar and z-score is a tagged `<span>`
//! ([`super::numbers::span`]) whose attributes name the table row it came from.

use super::compare::Pairing;
use super::numbers::{decimals_for_stderr, repr, span};
use super::render::FigureInputs;
use crate::table::ReducedRow;
use maud::{Markup, html};
use std::path::Path;

/// A reduced (MD or DSMC) row's `field` (`value`, `stderr` or `n_traj`).
pub fn md_span(path: &Path, r: &ReducedRow, field: &str, dp: usize) -> Markup {
    let mut a = vec![
        ("t", "reduced".to_string()),
        ("table", path.display().to_string()),
        ("src", r.source.clone()),
        ("q", r.quantity.clone()),
        ("alpha", repr(r.alpha)),
        ("field", field.to_string()),
    ];
    if let Some(s) = r.s {
        a.push(("s", repr(s)));
    }
    let v = match field {
        "stderr" => r.stderr.unwrap_or(f64::NAN),
        "n_traj" => r.n_traj as f64,
        _ => r.value,
    };
    span("value", &a, v, dp)
}

/// Where a theory value sits in its table: route, quantity, alpha and (two-time curves) s.
#[derive(Debug, Clone, Copy)]
pub struct ThAt<'a> {
    pub route: &'a str,
    pub q: &'a str,
    pub alpha: f64,
    pub s: Option<f64>,
}

/// A theory value; `on_grid` false: interpolated in s between the table's rows.
pub fn th_span(path: &Path, at: ThAt, on_grid: bool, v: f64, dp: usize) -> Markup {
    let ThAt { route, q, alpha, s } = at;
    let mut a = vec![
        ("t", "theory".to_string()),
        ("table", path.display().to_string()),
        ("src", route.to_string()),
        ("q", q.to_string()),
        ("alpha", repr(alpha)),
        ("field", "value".to_string()),
    ];
    if let Some(s) = s {
        a.push(("s", repr(s)));
        if !on_grid {
            a.push(("interp", "lagrange4".to_string()));
        }
    }
    span("value", &a, v, dp)
}

/// The data attributes naming a pairing's tables and series, shared by every checkable number
/// that compares simulation with theory.
pub fn pairing_attrs(fig: &FigureInputs, p: &Pairing) -> Vec<(&'static str, String)> {
    vec![
        ("table", fig.reduced_path.display().to_string()),
        ("thtable", fig.theory_path.display().to_string()),
        ("src", p.source.clone()),
        ("q", p.quantity.clone()),
        ("tq", p.th_quantity.clone()),
        ("route", p.route.clone()),
    ]
}

/// z = (simulation − theory)/stderr of a pairing at one α (and s).
pub fn z_span(fig: &FigureInputs, p: &Pairing, alpha: f64, s: Option<f64>, z: f64) -> Markup {
    z_span_with(fig, p, alpha, s, z, &[])
}

/// [`z_span`] with more attributes (`abs`: the text shows |z|).
pub fn z_span_with(fig: &FigureInputs, p: &Pairing, alpha: f64, s: Option<f64>, z: f64, more: &[(&str, String)]) -> Markup {
    let mut a = pairing_attrs(fig, p);
    a.push(("alpha", repr(alpha)));
    if let Some(s) = s {
        a.push(("s", repr(s)));
    }
    a.extend(more.iter().cloned());
    span("z", &a, z, 1)
}

/// A key of a table row (`alpha` or `s`), shown at `dp` decimals.
pub fn key_span(kind: &str, x: f64, dp: usize) -> Markup {
    span(kind, &[("value", repr(x))], x, dp)
}

/// A reduced row as one cell: `mean ± stderr`, both at the decimals of two digits of the error.
pub fn md_cells(fig: &FigureInputs, r: &ReducedRow) -> Markup {
    let dp = decimals_for_stderr(r.stderr.unwrap_or(0.0));
    html! {
        td {
            (md_span(&fig.reduced_path, r, "value", dp))
            @if r.stderr.is_some() { " " span.pm { "±" } " " (md_span(&fig.reduced_path, r, "stderr", dp)) }
        }
    }
}

/// 100 (a/b − 1) of two reduced rows, tagged so that the checker recomputes it.
pub fn md_reldiff_span(path: &str, a: &ReducedRow, b: &ReducedRow) -> Markup {
    let attrs = vec![
        ("table", path.to_string()),
        ("q", a.quantity.clone()),
        ("src", a.source.clone()),
        ("ref", b.source.clone()),
        ("alpha", repr(a.alpha)),
    ];
    let rel = 100.0 * (a.value / b.value - 1.0);
    html! { @if rel > 0.0 { "+" } (span("mdrel", &attrs, rel, 1)) " %" }
}

/// Where a relative difference of two theory values comes from: each value's table, the
/// quantity, the two routes, alpha and (two-time curves) each value's s.
pub struct RelAt<'a> {
    pub table: &'a Path,
    pub reftable: &'a Path,
    pub q: &'a str,
    pub src: &'a str,
    pub reference: &'a str,
    pub alpha: f64,
    pub s: Option<(f64, f64)>,
}

/// 100 (a/b − 1) of two theory values, tagged so that the checker recomputes it from the tables.
pub fn reldiff_span(at: RelAt, rel: f64, dp: usize) -> Markup {
    let mut a = vec![
        ("table", at.table.display().to_string()),
        ("reftable", at.reftable.display().to_string()),
        ("q", at.q.to_string()),
        ("src", at.src.to_string()),
        ("ref", at.reference.to_string()),
        ("alpha", repr(at.alpha)),
    ];
    if let Some((s, refs)) = at.s {
        a.push(("s", repr(s)));
        a.push(("refs", repr(refs)));
    }
    span("reldiff", &a, rel, dp)
}

/// A table cell of a z-score, coloured by whether |z| reaches [`super::compare::Z_MARK`]; a dash without one.
pub fn z_cell(z: Option<Markup>, value: Option<f64>) -> Markup {
    match (z, value) {
        (Some(m), Some(z)) => html! { td class=(if z.abs() < super::compare::Z_MARK { "z-ok" } else { "z-bad" }) { (m) } },
        _ => html! { td { "—" } },
    }
}
