//! The directives of `paper/*.md` (`{{name args key=value}}`, listed in `paper/README.md`), one
//! module each, turning the pipeline's tables into HTML. Each returns the HTML that replaces it:
//! a block ([`super::html::block`]) or an inline fragment.

mod decomposition;
mod diagnosis;
mod erratum;
mod figure;
mod inline;
mod provenance;
mod routes;
mod steady;
mod table;
mod timings;
mod verdict;

pub use erratum::erratum_title;
pub use verdict::{significance_text, size_text};

use super::ReportError;
use super::directive::Directive;
use super::render::Ctx;

/// The HTML of directive `d`.
pub(super) fn run(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    match d.name.as_str() {
        "figure" => figure::figure(ctx, d),
        "table" => table::table(ctx, d),
        "verdict" => verdict::verdict(ctx, d),
        "conclusions" => verdict::conclusions(ctx, d),
        "diagnosis" => diagnosis::diagnosis(ctx, d),
        "steady" => steady::steady(ctx, d),
        "decomposition" => decomposition::decomposition(ctx, d),
        "value" => inline::value(ctx, d),
        "reldiff" => inline::reldiff(ctx, d),
        "z" => inline::z(ctx, d),
        "erratum" => erratum::erratum(ctx, d),
        "errata-appendix" => erratum::appendix(ctx, d),
        "routes" => routes::routes(ctx, d),
        "provenance" => provenance::provenance(ctx, d),
        "timings" => timings::timings(ctx, d),
        "stage-time" => timings::stage_time(ctx, d),
        "engine-version" => d.only(0..=0, &[]).map_err(tmpl).map(|_| provenance::engine_versions()),
        "profile" => d.only(0..=0, &[]).map_err(tmpl).map(|_| maud::html! { code { (ctx.opts.profile.name()) } }.into_string()),
        other => Err(tmpl(format!("{}: unknown directive `{other}` (see paper/README.md)", d.at()))),
    }
}

pub(super) fn tmpl(e: String) -> ReportError {
    ReportError::Template(e)
}

/// A comma-separated option of numbers, `key=a,b,…`; None when absent.
fn number_list(d: &Directive, key: &str) -> Result<Option<Vec<f64>>, ReportError> {
    d.opts
        .get(key)
        .map(|v| {
            v.split(',')
                .map(|x| {
                    x.parse::<f64>().map_err(|_| tmpl(format!("{}: {key} must be a comma-separated list of numbers", d.at())))
                })
                .collect()
        })
        .transpose()
}

/// A comma-separated option of names, `key=a,b,…`; empty when absent.
fn name_list(d: &Directive, key: &str) -> Vec<String> {
    d.opts.get(key).map(|e| e.split(',').map(str::to_string).collect()).unwrap_or_default()
}
