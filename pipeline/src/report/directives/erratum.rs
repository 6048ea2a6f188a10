//! `{{erratum n}}` (an erratum of `paper/errata.md` cited in the prose, linked to the appendix)
//! and `{{errata-appendix}}` (the whole of `paper/errata.md`, its headings nested under the page's).

use super::tmpl;
use crate::report::ReportError;
use crate::report::directive::Directive;
use crate::report::html::block;
use crate::report::markdown::{self, demote, inline_markup};
use crate::report::render::Ctx;
use maud::{PreEscaped, html};

/// Erratum `n` of errata.md: the heading `### n. …`, or the whole paragraph of a list item `n. …`.
pub fn erratum_title(errata: &str, n: u32) -> Option<String> {
    let pre = format!("{n}. ");
    let lines: Vec<&str> = errata.lines().collect();
    for (i, l) in lines.iter().enumerate() {
        if let Some(t) = l.strip_prefix("### ").and_then(|h| h.strip_prefix(&pre)) {
            return Some(t.trim().to_string());
        }
        if let Some(t) = l.strip_prefix(&pre) {
            let mut out = t.trim().to_string();
            for c in &lines[i + 1..] {
                if c.trim().is_empty() || !c.starts_with(' ') {
                    break;
                }
                out.push(' ');
                out.push_str(c.trim());
            }
            return Some(out);
        }
    }
    None
}

pub(super) fn erratum(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &[]).map_err(tmpl)?;
    let n: u32 = d
        .arg(0, "erratum number")
        .map_err(tmpl)?
        .parse()
        .map_err(|_| tmpl(format!("{}: erratum number must be an integer", d.at())))?;
    let t = erratum_title(&ctx.errata, n)
        .ok_or_else(|| tmpl(format!("{}: {} has no erratum {n}", d.at(), ctx.opts.errata.display())))?;
    let stop = if t.ends_with('.') { "" } else { "." };
    Ok(html! {
        span.erratum id={ "erratum-" (n) } {
            b { "Erratum " (n) } " (" a href="#errata-md" { "errata.md" } "): " (inline_markup(&t)) (stop)
        }
    }
    .into_string())
}

pub(super) fn appendix(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(0..=0, &[]).map_err(tmpl)?;
    let errata = markdown::render(&demote(&ctx.errata, 2), false).html;
    Ok(block(html! { section.appendix id="errata-md" { (PreEscaped(errata)) } }))
}

#[cfg(test)]
mod tests {
    use super::erratum_title;

    #[test]
    fn titles() {
        let e = "### 1. `predictionB`, element B_22(0)\n\n8. `eq6`: bracket\n9. two\n   lines.\n";
        assert_eq!(erratum_title(e, 1).unwrap(), "`predictionB`, element B_22(0)");
        assert_eq!(erratum_title(e, 8).unwrap(), "`eq6`: bracket");
        assert_eq!(erratum_title(e, 9).unwrap(), "two lines.");
        assert!(erratum_title(e, 2).is_none());
    }
}
