//! HTML escaping, the tagged elements the checker reads back, and the page shell: one file, no
//! external resources, journal-like typography. The page and every directive's output are
//! `maud` templates; only [`element`] writes a tag by hand, because its data attributes are
//! named at run time (maud's attribute names are fixed at compile time).

use maud::{DOCTYPE, Markup, PreEscaped, html};

/// Text escaped for HTML content (`&`, `<`, `>`), e.g. a formula's LaTeX source kept as its annotation.
pub fn text(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Text escaped for a double-quoted attribute value.
pub fn attr(s: &str) -> String {
    text(s).replace('"', "&quot;")
}

/// `<tag class="…" data-kind="…" data-k="v" …>inner</tag>`: an element that `paper --check` finds
/// by its `data-kind` and recomputes from its data attributes (`data-` is prefixed here).
pub fn element(tag: &str, class: Option<&str>, kind: &str, attrs: &[(&str, String)], inner: Markup) -> Markup {
    let mut s = format!("<{tag}");
    if let Some(c) = class {
        s += &format!(" class=\"{}\"", attr(c));
    }
    s += &format!(" data-kind=\"{}\"", attr(kind));
    for (k, v) in attrs {
        s += &format!(" data-{k}=\"{}\"", attr(v));
    }
    s += &format!(">{}</{tag}>", inner.into_string());
    PreEscaped(s)
}

/// A block of generated HTML, on lines of its own (blank lines removed), set apart by blank
/// lines so that the directive it replaces is a paragraph of its own.
pub fn block(m: Markup) -> String {
    let s = m.into_string();
    let body: Vec<&str> = s.lines().filter(|l| !l.trim().is_empty()).collect();
    format!("\n\n{}\n\n", body.join("\n"))
}

/// The box saying which inputs a page rendered with `--allow-missing` lacks.
pub fn warning_box(items: &[String]) -> Markup {
    html! {
        @if !items.is_empty() {
            div.warning role="alert" {
                strong { "Incomplete report (rendered with --allow-missing)." }
                " The following inputs were missing; the numbers and verdicts that need them are absent:"
                ul { @for w in items { li { (w) } } }
            }
        }
    }
}

/// `<div class="missing">Missing input: <code>what</code></div>`.
pub fn missing_box(what: &str) -> Markup {
    html! { div.missing { "Missing input: " code { (what) } } }
}

/// An entry of the table of contents: the heading's id and its HTML (typeset where it has math).
pub struct TocEntry {
    pub id: String,
    pub text: String,
    pub html: String,
}

/// The whole page. Every table sits in a box of its own that scrolls
/// sideways when the table is wider than the column (a phone, the wide
/// diagnosis tables), so that the page itself never does.
pub fn page(title: &str, toc: &[TocEntry], body: &str, warnings: Markup) -> String {
    let body = body.replace("<table", "<div class=\"scroll\"><table").replace("</table>", "</table></div>");
    let nav = html! {
        nav.toc {
            h2.toc-title { "Contents" }
            ol { @for t in toc { li { a href={ "#" (t.id) } { (PreEscaped(&t.html)) } } } }
        }
    };
    // the contents go where the template marks them (after the title and abstract), else first
    let body = match body.find(CONTENTS_MARK) {
        Some(at) => format!("{}{}\n{}", &body[..at], nav.into_string(), &body[at + CONTENTS_MARK.len()..]),
        None => format!("{}\n{body}", nav.into_string()),
    };
    let has_math = body.contains("<math");
    let doc = html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                meta name="viewport" content="width=device-width, initial-scale=1";
                title { (title) }
                style { (PreEscaped(CSS)) }
                // the math stylesheet and fonts (about 0.7 MB) only where there is math, in a
                // style element of its own: it starts with @namespace, which CSS accepts only
                // before every rule of a sheet
                @if has_math { style { (PreEscaped(super::math::stylesheet())) } }
            }
            body { main { (warnings) "\n" (PreEscaped(body)) "\n" } }
        }
    };
    doc.into_string() + "\n"
}

/// Where a template wants the table of contents (an HTML comment of its own).
pub const CONTENTS_MARK: &str = "<!-- contents -->";

pub const CSS: &str = r#"
:root { --ink: #1a1a1a; --muted: #5a5a5a; --rule: #1a1a1a; --light: #e6e6e6;
        --ok: #1b6e32; --mid: #8a5a00; --bad: #a4161a; --warn-bg: #fff4e5; }
html { font-size: 17px; }
body { margin: 0; color: var(--ink); background: #fff;
       font-family: "Charter", "Bitstream Charter", "Iowan Old Style", "Palatino Linotype", Palatino, Georgia, serif;
       line-height: 1.5; font-kerning: normal; text-rendering: optimizeLegibility; }
main { max-width: 46rem; margin: 0 auto; padding: 2.5rem 1.25rem 4rem; counter-reset: sec; }
h1 { font-size: 1.7rem; line-height: 1.2; text-align: center; margin: 0.5rem 0 0.3rem; font-weight: 600; }
h1 + p { text-align: center; color: var(--muted); margin-top: 0; }
h2 { font-size: 1.25rem; margin: 2.4rem 0 0.6rem; font-weight: 600; counter-increment: sec; counter-reset: sub; }
h2:not(.toc-title)::before { content: counter(sec) ".\2002"; }
h3 { font-size: 1.05rem; margin: 1.6rem 0 0.4rem; font-style: italic; font-weight: 600; counter-increment: sub; }
h2 + h3, main > h3 { }
p { text-align: justify; hyphens: auto; margin: 0.6rem 0; }
a { color: #1f4e8c; text-decoration: none; } a:hover { text-decoration: underline; }
code, pre { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 0.82em; }
pre { background: #f6f6f4; border-left: 3px solid var(--light); padding: 0.6rem 0.8rem; overflow-x: auto; line-height: 1.35; }
.abstract { margin: 1.2rem 2rem; font-size: 0.93rem; }
nav.toc { font-size: 0.9rem; margin: 1.5rem 0 2rem;
          border-top: 1px solid var(--rule); border-bottom: 1px solid var(--rule); padding: 0.3rem 0 0.6rem; }
nav.toc h2 { font-size: 0.9rem; margin: 0.4rem 0; text-transform: uppercase; letter-spacing: 0.08em; counter-increment: none; }
nav.toc ol { margin: 0; padding-left: 1.4rem; columns: 2; }
figure.fig { margin: 1.6rem 0; text-align: center; }
figure.fig img { max-width: 100%; height: auto; }
/* on a phone, figures of several panels keep a readable width and scroll sideways in their own box */
@media screen and (max-width: 600px) {
  figure.multi .plot { overflow-x: auto; } figure.multi .plot img { max-width: none; width: 720px; } }
figcaption { font-size: 0.88rem; text-align: justify; margin-top: 0.4rem; line-height: 1.4; }
figcaption .files { color: var(--muted); }
details { font-size: 0.85rem; margin: 0.4rem 0; } summary { cursor: pointer; color: var(--muted); }
table { border-collapse: collapse; margin: 0.8rem auto; font-size: 0.84rem; font-variant-numeric: tabular-nums lining-nums; }
table caption { caption-side: top; font-size: 0.86rem; text-align: left; padding-bottom: 0.3rem; }
thead tr:first-child th { border-top: 1.5px solid var(--rule); }
thead tr:last-child th { border-bottom: 0.8px solid var(--rule); }
tbody tr:last-child td { border-bottom: 1.5px solid var(--rule); }
th, td { padding: 0.18rem 0.55rem; text-align: right; white-space: nowrap; }
th { font-weight: 600; } td.l, th.l { text-align: left; }
td.z-bad { color: var(--bad); font-weight: 600; } td.z-ok { color: var(--ok); }
.pm { color: var(--muted); } .nobr { white-space: nowrap; }
.verdict { border-left: 4px solid var(--light); padding: 0.3rem 0.9rem; margin: 0.8rem 0;
           font-size: 0.92rem; background: #fafaf8; }
.verdict ul { margin: 0.2rem 0; padding-left: 1.2rem; }
.badge { display: inline-block; padding: 0 0.45em; border-radius: 3px; font-size: 0.8rem; font-weight: 600;
         letter-spacing: 0.03em; text-transform: uppercase; color: #fff; }
.badge.agrees { background: var(--ok); } .badge.close { background: var(--mid); } .badge.differs { background: var(--bad); }
.claim-ok { color: var(--ok); } .claim-part { color: var(--mid); font-weight: 600; }
.claim-no { color: var(--bad); font-weight: 600; }
ul.conclusions li { margin: 0.3rem 0; } p.reading { font-size: 0.95rem; }
.warning { background: var(--warn-bg); border: 2px solid var(--mid); padding: 0.6rem 1rem; margin: 1rem 0; font-size: 0.9rem; }
.missing { background: var(--warn-bg); border: 1px dashed var(--mid); padding: 0.4rem 0.8rem; font-size: 0.88rem; }
.hash { font-family: "DejaVu Sans Mono", monospace; font-size: 0.72rem; }
.appendix { font-size: 0.9rem; }
blockquote { margin: 0.6rem 1.5rem; color: #333; font-size: 0.95rem; }
.scroll { overflow-x: auto; margin: 0.8rem 0; }
p code, li code, .erratum code { overflow-wrap: anywhere; }
/* a formula is not broken across lines: on a phone one wider than the column scrolls in its own box */
math[display="block"] { max-width: 100%; overflow-x: auto; }
@media (max-width: 600px) {
  math:not([display="block"]) { display: inline-block; max-width: 100%; overflow-x: auto; overflow-y: hidden;
    vertical-align: middle; } }
.scroll > table { margin: 0 auto; }
/* the caption of a table wider than the column stays in view and wraps at the column's width */
.scroll caption { position: sticky; left: 0; max-width: min(46rem, calc(100vw - 1.6rem)); text-align: left; }
@media (max-width: 600px) {
  html { font-size: 15px; } main { padding: 1.2rem 0.8rem 3rem; } nav.toc ol { columns: 1; }
  .abstract { margin: 1rem 0; } blockquote { margin: 0.6rem 0.6rem; }
  p, li, figcaption { text-align: left; hyphens: auto; }
 }
@page { size: A4; margin: 15mm 12mm 16mm; }
@media print {
  html { font-size: 9.5pt; } main { max-width: none; padding: 0; } a { color: inherit; }
  nav.toc ol { columns: 2; } .scroll { overflow: visible; } table { font-size: 7.2pt; }
  .scroll caption { position: static; max-width: none; } .scroll > table { margin: 0 auto; }
  figure, tr, .verdict { break-inside: avoid; } thead { display: table-header-group; }
  h2, h3, caption { break-after: avoid; } }
"#;
