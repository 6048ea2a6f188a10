//! Typographic names of the tables' quantities and routes.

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
    let b = |ij: &str| format!("B{}", ij.chars().map(sub).collect::<String>());
    let name = if let Some(ij) = base.strip_prefix('B').and_then(|r| r.strip_suffix("_s_norm")) {
        format!("{0}(s)/{0}(0)", b(ij))
    } else if let Some(ij) = base.strip_prefix('B').and_then(|r| r.strip_suffix("_s")) {
        format!("{}(s)", b(ij))
    } else if let Some(ij) = base.strip_prefix('B').and_then(|r| r.strip_suffix("_0")) {
        format!("{}(0)", b(ij))
    } else {
        match base {
            "c4" => "⟨c⁴⟩".into(),
            "c2cy2" => "⟨c²c_y²⟩".into(),
            "c2cxcy" => "⟨c²c_xc_y⟩".into(),
            "cx2cy2" => "⟨c_x²c_y²⟩".into(),
            "cxcy3" => "⟨c_xc_y³⟩".into(),
            "cy4" => "⟨c_y⁴⟩".into(),
            "lambda2" => "λ₂".into(),
            "lambda3_re" => "Re λ₃".into(),
            "lambda3_im" => "Im λ₃".into(),
            "T_s" => "T_s".into(),
            "v_s" => "v_s".into(),
            other => other.into(),
        }
    };
    format!("{name}{bgk}")
}

/// [`quantity`] in LaTeX (`B22_s_norm` -> `B_{22}(s)/B_{22}(0)`), without the " (BGK)" suffix;
/// None for a name that is not a formula.
pub fn quantity_latex(q: &str) -> Option<String> {
    let base = q.strip_suffix("_bgk").unwrap_or(q);
    let b = |ij: &str| (ij.len() == 2 && ij.chars().all(|c| c.is_ascii_digit())).then(|| format!("B_{{{ij}}}"));
    if let Some(ij) = base.strip_prefix('B').and_then(|r| r.strip_suffix("_s_norm")) {
        return b(ij).map(|b| format!("{b}(s)/{b}(0)"));
    }
    if let Some(ij) = base.strip_prefix('B').and_then(|r| r.strip_suffix("_s")) {
        return b(ij).map(|b| format!("{b}(s)"));
    }
    if let Some(ij) = base.strip_prefix('B').and_then(|r| r.strip_suffix("_0")) {
        return b(ij).map(|b| format!("{b}(0)"));
    }
    let t = match base {
        "c4" => r"\langle c^4 \rangle",
        "c2cy2" => r"\langle c^2 c_y^2 \rangle",
        "c2cxcy" => r"\langle c^2 c_x c_y \rangle",
        "cx2cy2" => r"\langle c_x^2 c_y^2 \rangle",
        "cxcy3" => r"\langle c_x c_y^3 \rangle",
        "cy4" => r"\langle c_y^4 \rangle",
        "lambda2" => r"\lambda_2",
        "lambda3_re" => r"\mathrm{Re}\,\lambda_3",
        "lambda3_im" => r"\mathrm{Im}\,\lambda_3",
        "T_s" => "T_s",
        "v_s" => "v_s",
        _ => return None,
    };
    Some(t.to_string())
}

/// [`quantity`] for an HTML page: typeset (MathML) where it is a formula, escaped text otherwise.
pub fn quantity_html(q: &str) -> String {
    let bgk = if q.ends_with("_bgk") { " (BGK)" } else { "" };
    match quantity_latex(q) {
        Some(t) => format!("{}{bgk}", super::math::mathml(&t, false)),
        None => super::html::text(&quantity(q)),
    }
}

/// " at α = 0.80" for an HTML page, α typeset.
pub fn at_alpha_html(alpha: f64) -> String {
    format!(" at {}", super::math::mathml(&format!(r"\alpha = {}", super::numbers::fixed(alpha, 2)), false))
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
            let html = quantity_html(q);
            assert!(html.starts_with("<math") && super::super::math::errors(&html) == 0, "{q}: {html}");
        }
        assert!(quantity_html("B22_0_bgk").ends_with("</math> (BGK)"));
        assert_eq!(quantity_html("n_traj"), "n_traj");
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
