//! LaTeX mathematics in the report's Markdown (`$...$` inline, `$$...$$` display)
//! typeset as MathML Core by `pulldown-latex`, and the stylesheet and fonts it
//! needs, embedded in the page (`assets/`, see its README).

use super::base64;
use maud::{Markup, PreEscaped};
use pulldown_latex::config::DisplayMode;
use pulldown_latex::{Parser, RenderConfig, Storage, push_mathml};

/// The MathML of one formula, with its LaTeX source (escaped) as an
/// annotation. A formula that does not parse is rendered as an `<merror>`
/// naming the problem, which [`errors`] finds: `render` then fails, naming the
/// formula, and the browser check fails too.
pub fn mathml(latex: &str, display: bool) -> String {
    let storage = Storage::new();
    let parser = Parser::new(latex, &storage);
    // pulldown-latex writes the annotation as it is given
    let source = super::html::text(latex);
    let config = RenderConfig {
        display_mode: if display { DisplayMode::Block } else { DisplayMode::Inline },
        annotation: Some(&source),
        ..RenderConfig::default()
    };
    let mut out = String::new();
    if let Err(e) = push_mathml(&mut out, parser, config) {
        // writing to a String cannot fail; keep the source visible if it ever does
        return format!("<merror><mtext>{}: {e}</mtext></merror>", super::html::text(latex));
    }
    out
}

/// [`mathml`] of an inline formula, for a template.
pub fn inline(latex: &str) -> Markup {
    PreEscaped(mathml(latex, false))
}

/// Every inline formula of some HTML kept on one line with the punctuation that touches it
/// (`(`, `[` before; `,` `.` `;` `:` `)` `]` `%` after), in a `<span class="nobr">`: a browser may
/// otherwise break the line between a formula and its comma, as it may around an image.
pub fn bind_punctuation(html: &str) -> String {
    const BEFORE: &[char] = &['(', '['];
    const AFTER: &[char] = &[',', '.', ';', ':', ')', ']', '%'];
    let mut out = String::with_capacity(html.len() + html.len() / 50);
    let mut rest = html;
    while let Some(i) = rest.find("<math") {
        let Some(len) = rest[i..].find("</math>").map(|e| e + "</math>".len()) else { break };
        let m = &rest[i..i + len];
        if m[..m.find('>').unwrap_or(0)].contains("display=\"block\"") {
            out.push_str(&rest[..i + len]);
            rest = &rest[i + len..];
            continue;
        }
        let head = &rest[..i];
        let lead = head.len() - head.trim_end_matches(BEFORE).len();
        let after = &rest[i + len..];
        let trail = after.len() - after.trim_start_matches(AFTER).len();
        if lead == 0 && trail == 0 {
            out.push_str(&rest[..i + len]);
        } else {
            out.push_str(&head[..head.len() - lead]);
            out.push_str("<span class=\"nobr\">");
            out.push_str(&head[head.len() - lead..]);
            out.push_str(m);
            out.push_str(&after[..trail]);
            out.push_str("</span>");
        }
        rest = &after[trail..];
    }
    out.push_str(rest);
    out
}

/// The `<merror>` elements of some HTML: formulas that did not parse.
pub fn errors(html: &str) -> usize {
    html.matches("<merror").count()
}

/// The LaTeX sources (annotations) of the formulas of some HTML that did not parse.
pub fn failed_sources(html: &str) -> Vec<String> {
    html.split("<math")
        .skip(1)
        .filter(|m| m.split("</math>").next().is_some_and(|m| m.contains("<merror")))
        .filter_map(|m| {
            let a = m.split("<annotation encoding=\"application/x-tex\">").nth(1)?;
            Some(a.split("</annotation>").next()?.to_string())
        })
        .collect()
}

/// `pulldown-latex`'s stylesheet with its fonts as `data:` URIs.
pub fn stylesheet() -> String {
    let fonts: [(&str, &[u8]); 4] = [
        ("font/latinmodern-math.woff2", include_bytes!("assets/latinmodern-math.woff2")),
        ("font/lmroman12-regular.woff2", include_bytes!("assets/lmroman12-regular.woff2")),
        ("font/lmroman12-italic.woff2", include_bytes!("assets/lmroman12-italic.woff2")),
        ("font/lmroman12-bold.woff2", include_bytes!("assets/lmroman12-bold.woff2")),
    ];
    let mut css = include_str!("assets/pulldown-latex.css").to_string();
    for (path, bytes) in fonts {
        css = css.replace(&format!("url('{path}')"), &format!("url('data:font/woff2;base64,{}')", base64::encode(bytes)));
    }
    css
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_formula_becomes_mathml_with_its_source() {
        let m = mathml(r"B_{22}(0) = 1 + \frac{43}{32}\varepsilon^2", false);
        assert!(m.starts_with("<math") && m.contains("<mfrac>") && m.contains("<msub>"), "{m}");
        assert!(m.contains(r"\frac{43}{32}"), "the LaTeX source is kept as an annotation: {m}");
        assert_eq!(errors(&m), 0);
        assert!(mathml("x", true).contains("display=\"block\""));
    }

    #[test]
    fn a_formula_that_does_not_parse_is_an_merror() {
        assert_eq!(errors(&mathml(r"\frac{1}", false)), 1);
        let bad = mathml(r"\nosuchcommand x", false);
        assert_eq!(errors(&bad), 1);
        assert_eq!(failed_sources(&format!("a {} b {}", mathml("x", false), bad)), [r"\nosuchcommand x"]);
    }

    #[test]
    fn a_formula_keeps_its_punctuation_on_its_line() {
        let (x, y) = (mathml("x", false), mathml("y", true));
        assert_eq!(bind_punctuation(&format!("a ({x}), b {x} c")), format!("a <span class=\"nobr\">({x}),</span> b {x} c"));
        assert_eq!(bind_punctuation(&format!("{y}.")), format!("{y}."), "a display formula is a block of its own");
        assert_eq!(bind_punctuation("no math (here)."), "no math (here).");
    }

    /// The source kept as annotation is escaped: `s<t` cannot open a tag.
    #[test]
    fn the_annotation_is_escaped() {
        let m = mathml("s<t", false);
        assert!(m.contains("s&lt;t") && !m.contains("s<t"), "{m}");
    }

    /// Every font the stylesheet names is embedded: no relative URL is left.
    #[test]
    fn the_stylesheet_embeds_every_font() {
        let css = stylesheet();
        assert!(!css.contains("url('font/"), "a font left as a file reference");
        assert_eq!(css.matches("data:font/woff2;base64,").count(), 4);
    }

    /// Every formula of paper/errata.md parses.
    #[test]
    fn errata_math_parses() {
        let md = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../paper/errata.md")).unwrap();
        let html = super::super::markdown::render(&md, false).html;
        let bad: Vec<&str> = html.split("<merror").skip(1).map(|s| &s[..s.len().min(200)]).collect();
        assert!(bad.is_empty(), "{} formula(s) of errata.md do not parse: {bad:#?}", bad.len());
    }
}
