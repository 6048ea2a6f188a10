//! How a number reaches the page: formatted at a stated number of decimals and wrapped in a
//! `<span class="num" data-kind=… data-dp=…>` whose attributes say where it came from, so that
//! [`super::check`] can read it back and compare it with the tables.

use super::html::attr;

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
pub fn span(kind: &str, attrs: &[(&str, String)], value: f64, dp: usize) -> String {
    let mut s = format!("<span class=\"num\" data-kind=\"{kind}\" data-dp=\"{dp}\"");
    for (k, v) in attrs {
        s.push_str(&format!(" data-{k}=\"{}\"", attr(v)));
    }
    s.push('>');
    s.push_str(&fixed(value, dp));
    s.push_str("</span>");
    s
}

/// A p-value as text: three decimals down to 0.001, then "2.3 × 10⁻⁸", and "< 10⁻³⁰⁰" where it
/// underflows.
pub fn fmt_p(p: f64) -> String {
    if p >= 0.001 {
        return format!("{p:.3}");
    }
    if p < 1e-300 {
        return "< 10⁻³⁰⁰".into();
    }
    let e = p.log10().floor() as i32;
    let (mut m, mut e) = (p / 10f64.powi(e), e);
    if format!("{m:.1}") == "10.0" {
        m /= 10.0;
        e += 1;
    }
    format!("{m:.1} × 10{}", crate::plot::ticks::superscript(e))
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
        assert_eq!(fmt_p(0.41234), "0.412");
        assert_eq!(fmt_p(0.001), "0.001");
        assert_eq!(fmt_p(2.34e-8), "2.3 × 10⁻⁸");
        assert_eq!(fmt_p(9.97e-5), "1.0 × 10⁻⁴");
        assert_eq!(fmt_p(0.0), "< 10⁻³⁰⁰");
        assert_eq!(pct(0.0234), "2.3 %");
        assert_eq!(pct(-0.5), "\u{2212}50.0 %");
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
