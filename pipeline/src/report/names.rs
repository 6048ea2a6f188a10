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
