//! Typographic names of the tables' quantities and routes.

use maud::{Markup, html};

/// The quantities with a name of their own: (table name, text, LaTeX).
const NAMED: [(&str, &str, &str); 11] = [
    ("c4", "⟨c⁴⟩", r"\langle c^4 \rangle"),
    ("c2cy2", "⟨c²c_y²⟩", r"\langle c^2 c_y^2 \rangle"),
    ("c2cxcy", "⟨c²c_xc_y⟩", r"\langle c^2 c_x c_y \rangle"),
    ("cx2cy2", "⟨c_x²c_y²⟩", r"\langle c_x^2 c_y^2 \rangle"),
    ("cxcy3", "⟨c_xc_y³⟩", r"\langle c_x c_y^3 \rangle"),
    ("cy4", "⟨c_y⁴⟩", r"\langle c_y^4 \rangle"),
    ("lambda2", "λ₂", r"\lambda_2"),
    ("lambda3_re", "Re λ₃", r"\mathrm{Re}\,\lambda_3"),
    ("lambda3_im", "Im λ₃", r"\mathrm{Im}\,\lambda_3"),
    ("T_s", "T_s", "T_s"),
    ("v_s", "v_s", "v_s"),
];

/// The three forms of a correlation `B<ij>`: normalised two-time, two-time, one-time.
enum BForm {
    Norm,
    TwoTime,
    OneTime,
}

/// `B22_s_norm` -> ("22", Norm), `B24_s` -> ("24", TwoTime), `B33_0` -> ("33", OneTime).
fn b_form(base: &str) -> Option<(&str, BForm)> {
    let rest = base.strip_prefix('B')?;
    if let Some(ij) = rest.strip_suffix("_s_norm") {
        Some((ij, BForm::Norm))
    } else if let Some(ij) = rest.strip_suffix("_s") {
        Some((ij, BForm::TwoTime))
    } else {
        rest.strip_suffix("_0").map(|ij| (ij, BForm::OneTime))
    }
}

/// The name of a form, given how `B<ij>` is written (`B₂₂` or `B_{22}`): `B₂₂(s)/B₂₂(0)`, ….
fn b_name(b: &str, form: BForm) -> String {
    match form {
        BForm::Norm => format!("{b}(s)/{b}(0)"),
        BForm::TwoTime => format!("{b}(s)"),
        BForm::OneTime => format!("{b}(0)"),
    }
}

/// `B22_0` -> `B₂₂(0)`, `B33_s_norm` -> `B₃₃(s)/B₃₃(0)`, `c2cy2` -> `⟨c²c_y²⟩`, …; unknown names verbatim.
pub fn quantity(q: &str) -> String {
    let sub = |d: char| match d {
        '2' => '₂',
        '3' => '₃',
        '4' => '₄',
        _ => d,
    };
    let (base, bgk) = match q.strip_suffix("_bgk") {
        Some(b) => (b, " (BGK)"),
        None => (q, ""),
    };
    let name = match b_form(base) {
        Some((ij, form)) => b_name(&format!("B{}", ij.chars().map(sub).collect::<String>()), form),
        None => NAMED.iter().find(|n| n.0 == base).map_or(base, |n| n.1).to_string(),
    };
    format!("{name}{bgk}")
}

/// [`quantity`] in LaTeX (`B22_s_norm` -> `B_{22}(s)/B_{22}(0)`), without the " (BGK)" suffix;
/// None for a name that is not a formula.
pub fn quantity_latex(q: &str) -> Option<String> {
    let base = q.strip_suffix("_bgk").unwrap_or(q);
    match b_form(base) {
        Some((ij, form)) => {
            (ij.len() == 2 && ij.chars().all(|c| c.is_ascii_digit())).then(|| b_name(&format!("B_{{{ij}}}"), form))
        }
        None => NAMED.iter().find(|n| n.0 == base).map(|n| n.2.to_string()),
    }
}

/// [`quantity`] for an HTML page: typeset (MathML) where it is a formula, escaped text otherwise.
pub fn quantity_html(q: &str) -> Markup {
    match quantity_latex(q) {
        Some(t) => html! { (super::math::inline(&t)) @if q.ends_with("_bgk") { " (BGK)" } },
        None => html! { (quantity(q)) },
    }
}

/// " at α = 0.80" for an HTML page, α typeset.
pub fn at_alpha_html(alpha: f64) -> Markup {
    html! { " at " (super::math::inline(&format!(r"\alpha = {}", super::numbers::fixed(alpha, 2)))) }
}

/// Route order in tables: the paper's series, the exact route, the printed expressions, others.
pub fn route_rank(r: &str) -> (usize, String) {
    let k = match r {
        "paper" => 0,
        "exact" => 1,
        "printed" => 2,
        _ => 3,
    };
    (k, r.to_string())
}

pub fn figure_number(name: &str) -> String {
    name.strip_prefix("fig").filter(|n| n.chars().all(|c| c.is_ascii_digit()) && !n.is_empty()).unwrap_or(name).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The typeset names say what the plain ones say: the same subscripts and moments.
    #[test]
    fn latex_names_match_the_plain_names() {
        assert_eq!(quantity_latex("B22_s_norm").as_deref(), Some("B_{22}(s)/B_{22}(0)"));
        assert_eq!(quantity_latex("B33_0_bgk").as_deref(), Some("B_{33}(0)"));
        assert_eq!(quantity_latex("cx2cy2").as_deref(), Some(r"\langle c_x^2 c_y^2 \rangle"));
        assert_eq!(quantity_latex("n_traj"), None);
        assert_eq!(quantity_latex("Bxy_0"), None);
        for q in ["B22_0", "B24_s", "B33_s_norm", "c4", "c2cy2", "c2cxcy", "cx2cy2", "cxcy3", "cy4", "lambda2", "T_s"] {
            let html = quantity_html(q).into_string();
            assert!(html.starts_with("<math") && super::super::math::errors(&html) == 0, "{q}: {html}");
        }
        assert!(quantity_html("B22_0_bgk").into_string().ends_with("</math> (BGK)"));
        assert_eq!(quantity_html("n_traj").into_string(), "n_traj");
    }
    #[test]
    fn names() {
        assert_eq!(quantity("B22_0"), "B₂₂(0)");
        assert_eq!(quantity("B24_0_bgk"), "B₂₄(0) (BGK)");
        assert_eq!(quantity("B33_s_norm"), "B₃₃(s)/B₃₃(0)");
        assert_eq!(quantity("B22_s"), "B₂₂(s)");
        assert_eq!(quantity("c2cy2"), "⟨c²c_y²⟩");
        assert_eq!(quantity("weird"), "weird");
        assert_eq!(figure_number("fig7"), "7");
        assert!(route_rank("paper") < route_rank("exact") && route_rank("printed") < route_rank("dsmc"));
    }
}
