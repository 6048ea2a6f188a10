//! How a number reaches the page: formatted at a stated number of decimals and wrapped in a
//! `<span class="num" data-kind=… data-dp=…>` whose attributes say where it came from, so that
//! [`super::check`] can read it back and compare it with the tables.

use super::html::element;
use maud::{Markup, html};

/// Decimals that show two significant digits of a standard error (0.0123 -> 3, 0.4 -> 2, 3.1 -> 1).
pub fn decimals_for_stderr(err: f64) -> usize {
    if !(err.is_finite() && err > 0.0) {
        return 4;
    }
    (1 - err.log10().floor() as i64).clamp(0, 10) as usize
}

/// Fixed-point text with a typographic minus sign.
pub fn fixed(x: f64, dp: usize) -> String {
    let s = format!("{x:.dp$}");
    // "-0.000" is shown as "0.000": the sign of a number that rounds to zero carries no information.
    let s = if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') { s[1..].to_string() } else { s };
    s.replacen('-', "\u{2212}", 1)
}

/// Inverse of [`fixed`] (also accepts a leading `+`): the checker's parser, written separately.
pub fn parse_shown(text: &str) -> Option<f64> {
    let t = text.trim().replace('\u{2212}', "-");
    let t = t.strip_prefix('+').unwrap_or(&t);
    t.parse().ok()
}

/// Shortest text that parses back to exactly `x` (for attributes).
pub fn repr(x: f64) -> String {
    format!("{x}")
}

/// One checked number. `attrs` are the provenance attributes (`data-` prefix added here).
pub fn span(kind: &str, attrs: &[(&str, String)], value: f64, dp: usize) -> Markup {
    let mut all = vec![("dp", dp.to_string())];
    all.extend(attrs.iter().cloned());
    element("span", Some("num"), kind, &all, html! { (fixed(value, dp)) })
}

/// A p-value as a LaTeX formula: `p = 0.412`, `p = 2.3 \times 10^{-8}`, and `p < 10^{-300}`
/// where it underflows (a mantissa that rounds to 10 moves to the next power).
pub fn p_formula(p: f64) -> String {
    if p >= 0.001 {
        return format!("p = {p:.3}");
    }
    if p < 1e-300 {
        return "p < 10^{-300}".into();
    }
    let e = p.log10().floor() as i32;
    let (mut m, mut e) = (p / 10f64.powi(e), e);
    if format!("{m:.1}") == "10.0" {
        m /= 10.0;
        e += 1;
    }
    format!("p = {m:.1} \\times 10^{{{e}}}")
}

/// A fraction as a percentage with one decimal: 0.0234 -> "2.3 %".
pub fn pct(x: f64) -> String {
    format!("{} %", fixed(100.0 * x, 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_show_two_significant_digits_of_the_error() {
        assert_eq!(decimals_for_stderr(0.0123), 3);
        assert_eq!(decimals_for_stderr(0.01), 3);
        assert_eq!(decimals_for_stderr(0.0099), 4);
        assert_eq!(decimals_for_stderr(0.4), 2);
        assert_eq!(decimals_for_stderr(3.1), 1);
        assert_eq!(decimals_for_stderr(31.0), 0);
        assert_eq!(decimals_for_stderr(0.0), 4);
    }

    #[test]
    fn p_values_and_percentages() {
        assert_eq!(pct(0.0234), "2.3 %");
        assert_eq!(p_formula(0.41234), "p = 0.412");
        assert_eq!(p_formula(2.34e-8), r"p = 2.3 \times 10^{-8}");
        assert_eq!(p_formula(9.97e-5), r"p = 1.0 \times 10^{-4}");
        assert_eq!(p_formula(0.0), "p < 10^{-300}");
        assert_eq!(p_formula(0.001), "p = 0.001");
        assert_eq!(p_formula(9.99e-4), r"p = 1.0 \times 10^{-3}");
    }

    #[test]
    fn fixed_and_parse_are_inverse_at_the_shown_precision() {
        assert_eq!(fixed(-1.23456, 3), "\u{2212}1.235");
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(parse_shown("\u{2212}1.235"), Some(-1.235));
        assert_eq!(parse_shown("+2.5"), Some(2.5));
        for &x in &[0.0, 1.0 / 3.0, -7.25e-3, 123.456, -2.119375] {
            for dp in 0..6 {
                let back = parse_shown(&fixed(x, dp)).unwrap();
                assert!((back - x).abs() <= 0.5 * 10f64.powi(-(dp as i32)) * (1.0 + 1e-12), "{x} {dp}");
            }
        }
        assert_eq!(repr(0.8).parse::<f64>().unwrap(), 0.8);
    }
}
