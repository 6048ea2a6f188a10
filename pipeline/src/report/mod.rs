//! The literate reproduction report (issue 7): `paper/report.md`, a Markdown file with
//! `{{…}}` directives (documented in `paper/README.md`), rendered from the pipeline's own tables
//! and figures into one self-contained HTML page, and the checker that reads that page back.
//!
//! - [`directive`]: the placeholder syntax;
//! - [`render`]: the page: directives → HTML, Markdown → HTML, the shell around it;
//! - [`directives`]: one module per directive (tables, figures, verdicts, the diagnosis, the
//!   steady state, the decomposition, errata, provenance, timings, inline numbers), from
//!   `data/theory`, `data/reduced`, `figures/out`, written as `maud` templates;
//! - [`series`]: what a figure compares; [`compare`]: MD against theory, z-scores and scores;
//! - [`markdown`], [`math`]: Markdown and its LaTeX (MathML); [`html`]: escaping, the shell;
//! - [`numbers`], [`spans`]: every number as a tagged `<span>` stating its source and decimals;
//! - [`check`]: the page read back and compared with the tables;
//! - [`provenance`]: git, config hashes, machine, stage timings.

pub mod base64;
pub mod check;
pub mod compare;
pub mod directive;
pub mod directives;
pub mod html;
pub mod markdown;
pub mod math;
pub mod names;
pub mod numbers;
pub mod provenance;
pub mod render;
pub mod series;
pub mod spans;

use crate::config::Profile;
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    Template(String),
    #[error("missing inputs (rerun with --allow-missing to render a page that says so):\n  {}", .0.join("\n  "))]
    Missing(Vec<String>),
}

/// Where the report's inputs are; all paths as they should appear in the page (relative keeps it portable).
#[derive(Debug, Clone)]
pub struct Options {
    pub src: PathBuf,
    pub errata: PathBuf,
    pub data: PathBuf,
    pub figures_dir: PathBuf,
    pub figures_out: PathBuf,
    pub profile: Profile,
    pub allow_missing: bool,
    /// The git checkout whose commit is recorded.
    pub repo: PathBuf,
    /// Read only the first this many records of `timings.tsv` (re-rendering a page that was
    /// built when the file had that many; later runs append to it). `None`: all of them.
    pub timing_rows: Option<usize>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            src: "paper/report.md".into(),
            errata: "paper/errata.md".into(),
            data: "data".into(),
            figures_dir: "figures".into(),
            figures_out: "figures/out".into(),
            profile: Profile::Paper,
            allow_missing: false,
            repo: ".".into(),
            timing_rows: None,
        }
    }
}

pub use render::{Page, render};
