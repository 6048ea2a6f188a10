//! The page: `paper/report.md` split into Markdown and directives, each directive replaced by
//! its HTML ([`super::directives`]), the Markdown typeset ([`super::markdown`]), and the whole
//! put in the page shell ([`super::html::page`]). Every number goes through
//! [`super::numbers::span`], so the checker can read it back.

use super::directive::{self, Directive, Piece};
use super::directives::{self, tmpl};
use super::html::{self, missing_box};
use super::{Options, ReportError, markdown};
use crate::config::{FigureConfig, Figures};
use crate::plot::spec::PlotSpec;
use crate::table::{self, ReducedRow, ReplicateRow, TheoryRow};
use maud::Markup;
use std::path::{Path, PathBuf};

/// A figure's config and tables; a table that is absent is `None` (and recorded as missing).
pub struct FigureInputs {
    pub name: String,
    pub config: FigureConfig,
    pub spec: PlotSpec,
    pub theory_path: PathBuf,
    pub theory: Option<Vec<TheoryRow>>,
    pub reduced_path: PathBuf,
    pub reduced: Option<Vec<ReducedRow>>,
    /// The jackknife replicates of the two-time rows (figures with two-time quantities only).
    pub replicates_path: PathBuf,
    pub replicates: Option<Vec<ReplicateRow>>,
}

/// The `.parquet` table if present, else the `.csv`; the `.parquet` path when neither exists.
fn table_path(data: &Path, section: &str, name: &str) -> PathBuf {
    let pq = data.join(section).join(format!("{name}.parquet"));
    let csv = data.join(section).join(format!("{name}.csv"));
    if !pq.is_file() && csv.is_file() { csv } else { pq }
}

pub(super) struct Ctx<'a> {
    pub opts: &'a Options,
    pub config: Figures,
    pub figs: Vec<FigureInputs>,
    pub errata: String,
    pub missing: Vec<String>,
    /// The paper's claims as judged by the verdicts rendered so far (for `{{conclusions}}`).
    pub claims: Vec<Markup>,
}

impl<'a> Ctx<'a> {
    pub fn load(opts: &'a Options) -> Result<Self, ReportError> {
        let config = Figures::load(&opts.figures_dir).map_err(|e| ReportError::Input(e.to_string()))?;
        let mut figs = Vec::new();
        let mut missing = Vec::new();
        for fc in &config.figures {
            let Some(spec) = PlotSpec::from_config_file(&fc.path).map_err(|e| ReportError::Input(e.to_string()))? else {
                continue;
            };
            let tname = fc.theory.as_ref().map(|t| t.name.clone()).unwrap_or_else(|| fc.name.clone());
            let rname = fc.reduced.as_ref().map(|r| r.name.clone()).unwrap_or_else(|| fc.name.clone());
            let theory_path = table_path(&opts.data, "theory", &tname);
            let reduced_path = table_path(&opts.data, "reduced", &rname);
            let theory = load_table(&theory_path, fc.theory.is_some(), "theory", &fc.name, &mut missing, table::read_theory)?;
            let reduced =
                load_table(&reduced_path, fc.reduced.is_some(), "reduced", &fc.name, &mut missing, table::read_reduced)?;
            let two_time = fc.reduced.as_ref().is_some_and(|r| r.quantities.iter().any(|q| q.is_two_time()));
            let replicates_path = table::replicates_path(&opts.data.join("reduced").join(&rname));
            let replicates = load_table(&replicates_path, two_time, "jackknife", &fc.name, &mut missing, table::read_replicates)?;
            figs.push(FigureInputs {
                name: fc.name.clone(),
                config: fc.clone(),
                spec,
                theory_path,
                theory,
                reduced_path,
                reduced,
                replicates_path,
                replicates,
            });
        }
        let errata =
            std::fs::read_to_string(&opts.errata).map_err(|e| ReportError::Io { path: opts.errata.clone(), source: e })?;
        Ok(Ctx { opts, config, figs, errata, missing, claims: Vec::new() })
    }

    pub(super) fn fig(&self, name: &str, d: &Directive) -> Result<&FigureInputs, ReportError> {
        self.figs.iter().find(|f| f.name == name).ok_or_else(|| {
            ReportError::Template(format!(
                "{}: no figure config `{name}` with a [plot] table (have: {})",
                d.at(),
                self.figs.iter().map(|f| f.name.as_str()).collect::<Vec<_>>().join(", ")
            ))
        })
    }

    /// Records a missing input and returns the box that says so where its output would be.
    pub(super) fn miss(&mut self, what: String) -> Markup {
        let html = missing_box(&what);
        if !self.missing.contains(&what) {
            self.missing.push(what);
        }
        html
    }
}

// The page

pub struct Page {
    pub html: String,
    pub title: String,
    pub sections: Vec<String>,
    pub missing: Vec<String>,
}

pub fn render(opts: &Options) -> Result<Page, ReportError> {
    let src = std::fs::read_to_string(&opts.src).map_err(|e| ReportError::Io { path: opts.src.clone(), source: e })?;
    if src.contains(['\u{E000}', '\u{E001}']) {
        return Err(tmpl(format!("{}: holds U+E000 or U+E001, which the renderer reserves", opts.src.display())));
    }
    let pieces = directive::parse(&src).map_err(|e| tmpl(format!("{}: {e}", opts.src.display())))?;
    let mut ctx = Ctx::load(opts)?;
    let mut md = String::new();
    // each directive's HTML, and whether it is a block (html::block: a paragraph of its own)
    let mut outputs: Vec<(String, bool)> = Vec::new();
    for p in pieces {
        match p {
            Piece::Text(t) => md.push_str(&t),
            Piece::Directive(d) => {
                let h = directives::run(&mut ctx, &d).map_err(|e| match e {
                    ReportError::Template(m) if !m.contains(&opts.src.display().to_string()) => {
                        tmpl(format!("{}: {m}", opts.src.display()))
                    }
                    e => e,
                })?;
                // A placeholder goes through the Markdown parser instead of the HTML, whose text
                // (numbers, MathML with its LaTeX annotation) Markdown would otherwise read as
                // emphasis, strike-through or math; the HTML replaces it afterwards.
                let core = h.trim();
                let at = h.len() - h.trim_start().len();
                md.push_str(&h[..at]);
                md.push_str(&placeholder(outputs.len()));
                md.push_str(&h[at + core.len()..]);
                outputs.push((core.to_string(), h.starts_with("\n\n")));
            }
        }
    }
    ctx.missing.sort();
    ctx.missing.dedup();
    if !ctx.missing.is_empty() && !opts.allow_missing {
        return Err(ReportError::Missing(ctx.missing.clone()));
    }
    let markdown::Rendered { html: mut body, h1, toc } = markdown::render(&md, true);
    if toc.iter().any(|t| t.html.contains('\u{E000}')) || h1.as_deref().is_some_and(|t| t.contains('\u{E000}')) {
        return Err(tmpl(format!("{}: a directive in a heading is not supported", opts.src.display())));
    }
    for (k, (h, is_block)) in outputs.iter().enumerate().rev() {
        let token = placeholder(k);
        if *is_block {
            body = body.replace(&format!("<p>{token}</p>"), h);
        }
        body = body.replace(&token, h);
    }
    if body.contains('\u{E000}') {
        return Err(tmpl(format!(
            "{}: a directive's output was lost (a directive inside a link or an attribute?)",
            opts.src.display()
        )));
    }
    let body = super::math::bind_punctuation(&body);
    let failed = super::math::failed_sources(&body);
    if !failed.is_empty() {
        return Err(tmpl(format!("{}: formula(s) that do not parse: {}", opts.src.display(), failed.join("; "))));
    }
    let title = h1.unwrap_or_else(|| "Reproduction report".into());
    let html = html::page(&title, &toc, &body, html::warning_box(&ctx.missing));
    Ok(Page { html, title, sections: toc.into_iter().map(|t| t.text).collect(), missing: ctx.missing })
}

/// The stand-in for directive k's HTML while the page's Markdown is parsed: private-use
/// characters, which Markdown leaves alone and no template contains.
fn placeholder(k: usize) -> String {
    format!("\u{E000}{k}\u{E001}")
}

/// Reads one of a figure's tables if it exists; a table the figure asks for but that is absent is
/// recorded in `missing` (reported together), not an immediate error.
fn load_table<T>(
    path: &Path,
    wanted: bool,
    what: &str,
    figure: &str,
    missing: &mut Vec<String>,
    read: impl Fn(&Path) -> Result<Vec<T>, table::TableError>,
) -> Result<Option<Vec<T>>, ReportError> {
    if path.is_file() {
        return read(path).map(Some).map_err(|e| ReportError::Input(e.to_string()));
    }
    if wanted {
        missing.push(format!("{} (or .csv): {what} table of {figure} — run `make figures`", path.display()));
    }
    Ok(None)
}
