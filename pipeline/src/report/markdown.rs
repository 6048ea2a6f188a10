//! The report's Markdown (CommonMark with tables, footnotes and `$…$` / `$$…$$` LaTeX, which
//! becomes MathML through [`super::math`]) turned into HTML, with ids on the headings.

use super::html::TocEntry;
use pulldown_cmark::{CowStr, Event, HeadingLevel, Options as MdOptions, Parser, Tag, TagEnd};

/// Shifts every ATX heading down by `by` levels (so an included document nests under the page's).
pub fn demote(md: &str, by: usize) -> String {
    let mut in_code = false;
    md.lines()
        .map(|l| {
            if l.trim_start().starts_with("```") {
                in_code = !in_code;
            }
            if !in_code && l.starts_with('#') {
                let n = l.chars().take_while(|&c| c == '#').count();
                format!("{}{}", "#".repeat((n + by).min(6)), &l[n..])
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_alphanumeric() {
            out.extend(c.to_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    out.trim_end_matches('-').to_string()
}

/// A page's Markdown rendered: its HTML, the text of its first h1, and its h2s for the contents.
pub struct Rendered {
    pub html: String,
    pub h1: Option<String>,
    pub toc: Vec<TocEntry>,
}

/// Markdown to HTML; with `with_ids`, headings get ids (given as `{#id}` or made from their
/// text) and the h2s are listed for the table of contents.
pub fn render(md: &str, with_ids: bool) -> Rendered {
    let mut opts = MdOptions::empty();
    opts.insert(MdOptions::ENABLE_TABLES);
    opts.insert(MdOptions::ENABLE_FOOTNOTES);
    opts.insert(MdOptions::ENABLE_STRIKETHROUGH);
    opts.insert(MdOptions::ENABLE_HEADING_ATTRIBUTES);
    opts.insert(MdOptions::ENABLE_MATH);
    // $...$ and $$...$$ become MathML
    let typeset = |e: &Event<'_>| -> Event<'static> {
        match e {
            Event::InlineMath(t) => Event::InlineHtml(CowStr::from(super::math::mathml(t, false))),
            Event::DisplayMath(t) => Event::InlineHtml(CowStr::from(super::math::mathml(t, true))),
            e => e.clone().into_static(),
        }
    };
    let events: Vec<Event> = Parser::new_ext(md, opts).collect();
    let mut out: Vec<Event<'static>> = Vec::with_capacity(events.len());
    let (mut h1, mut toc) = (None, Vec::new());
    let mut used: Vec<String> = Vec::new();
    let mut i = 0;
    while i < events.len() {
        if let Event::Start(Tag::Heading { level, id, classes, attrs }) = &events[i] {
            let end = i + events[i..].iter().position(|e| matches!(e, Event::End(TagEnd::Heading(_)))).unwrap_or(0);
            let inner = &events[i + 1..end];
            // the heading as text, its formulas as `$source$`; the slug from its words alone
            let (mut t, mut words) = (String::new(), String::new());
            for e in inner {
                match e {
                    Event::Text(x) | Event::Code(x) => {
                        t.push_str(x);
                        words.push_str(x);
                    }
                    Event::InlineMath(x) => t.push_str(&format!("${x}$")),
                    _ => {}
                }
            }
            let id = match id {
                Some(id) => id.to_string(),
                None => {
                    let base = slug(&words);
                    let mut cand = base.clone();
                    let mut k = 2;
                    while used.contains(&cand) {
                        cand = format!("{base}-{k}");
                        k += 1;
                    }
                    cand
                }
            };
            used.push(id.clone());
            if *level == HeadingLevel::H1 && h1.is_none() {
                h1 = Some(t.clone());
            }
            if *level == HeadingLevel::H2 && with_ids {
                let mut html = String::new();
                pulldown_cmark::html::push_html(&mut html, inner.iter().map(typeset));
                toc.push(TocEntry { id: id.clone(), text: t.clone(), html });
            }
            out.push(Event::Start(Tag::Heading {
                level: *level,
                id: if with_ids { Some(CowStr::from(id)) } else { None },
                classes: classes.iter().map(|c| c.clone().into_static()).collect(),
                attrs: attrs.iter().map(|(k, v)| (k.clone().into_static(), v.clone().map(CowStr::into_static))).collect(),
            }));
            i += 1;
            continue;
        }
        out.push(typeset(&events[i]));
        i += 1;
    }
    let mut html = String::new();
    pulldown_cmark::html::push_html(&mut html, out.into_iter());
    Rendered { html, h1, toc }
}

/// The HTML of one paragraph of Markdown, without the `<p>` wrapper.
pub fn inline(s: &str) -> String {
    let h = render(s, false).html;
    let h = h.trim();
    h.strip_prefix("<p>").and_then(|x| x.strip_suffix("</p>")).unwrap_or(h).to_string()
}

/// [`inline`] for a template.
pub fn inline_markup(s: &str) -> maud::Markup {
    maud::PreEscaped(inline(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn demote_and_slug() {
        assert_eq!(demote("# A\ntext\n```\n# not\n```\n### B", 2), "### A\ntext\n```\n# not\n```\n##### B");
        assert_eq!(slug("2. Theory: routes & errata"), "2-theory-routes-errata");
    }

    #[test]
    fn ids_and_contents() {
        let r = render("# Title\n\n## One\n\n## One\n\n## $B_{22}$ x {#b}\n\ntext {{x}}\n", true);
        assert_eq!(r.h1.as_deref(), Some("Title"));
        let ids: Vec<&str> = r.toc.iter().map(|t| t.id.as_str()).collect();
        assert_eq!(ids, ["one", "one-2", "b"]);
        assert!(r.html.contains("<h2 id=\"one-2\">"), "{}", r.html);
        assert!(
            r.toc[2].html.starts_with("<math") && r.toc[2].html.ends_with(" x"),
            "a heading's formula is typeset in the contents: {}",
            r.toc[2].html
        );
        assert_eq!(inline("a *b* $x$").matches("<math").count(), 1);
    }
}
