//! `{{figure fig}}`: the plotted figure embedded as an SVG `data:` URI, its caption from the
//! config, its plotted data as a download, and the caption file `plot` wrote.

use super::tmpl;
use crate::report::directive::Directive;
use crate::report::html::block;
use crate::report::markdown::{self, demote, inline_markup};
use crate::report::render::Ctx;
use crate::report::{ReportError, base64, names};
use maud::{PreEscaped, html};
use std::path::Path;

pub(super) fn figure(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &[]).map_err(tmpl)?;
    let name = d.arg(0, "figure").map_err(tmpl)?.to_string();
    let fig = ctx.fig(&name, d)?;
    let (title, caption, not_rep) = (fig.spec.title.clone(), fig.spec.caption.clone(), fig.spec.not_reproduced.clone());
    let num = names::figure_number(&name);
    // the alt text is plain: the title's formulas as Unicode
    let title = crate::plot::text::plain(&title).unwrap_or(title);
    let panels = fig.spec.panels.len();
    let out = &ctx.opts.figures_out;
    let (svg_p, csv_p, cap_p) =
        (out.join(format!("{name}.svg")), out.join(format!("{name}.csv")), out.join(format!("{name}.caption.md")));
    let read = |p: &Path| std::fs::read(p).ok();
    let (svg, csv, cap) = (read(&svg_p), read(&csv_p), std::fs::read_to_string(&cap_p).ok());
    let mut missing = Vec::new();
    if svg.is_none() {
        missing.push(ctx.miss(format!("{}: figure {name} — run `make figures`", svg_p.display())));
    }
    if csv.is_none() {
        missing.push(ctx.miss(format!("{}: plotted data of {name} — run `make figures`", csv_p.display())));
    }
    if cap.is_none() {
        missing.push(ctx.miss(format!("{}: caption file of {name} — run `make figures`", cap_p.display())));
    }
    Ok(block(html! {
        figure.fig.multi[panels > 1] id=(name) {
            @if let Some(b) = &svg {
                // a box of its own, which scrolls sideways on a phone, where panels side by side are too small to read
                div.plot { img alt={ "Figure " (num) ": " (title) } src={ "data:image/svg+xml;base64," (base64::encode(b)) }; }
            }
            @for m in &missing { (m) }
            figcaption {
                b { "Figure " (num) "." } " " (inline_markup(&caption))
                @if !not_rep.is_empty() {
                    " " em { "Not reproduced:" } " " (not_rep.join(" "))
                }
                span.files {
                    @if let Some(b) = &csv {
                        " Plotted data: " a download={ (name) ".csv" } href={ "data:text/csv;base64," (base64::encode(b)) } { (name) ".csv" } "."
                    }
                }
                @if let Some(t) = &cap {
                    details {
                        summary { "Caption file written by " code { "plot" } " (" (cap_p.display()) ")" }
                        (PreEscaped(markdown::render(&demote(t, 3), false).html))
                    }
                }
            }
        }
    }))
}
