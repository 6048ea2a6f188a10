//! `paper`: renders the reproduction report from the pipeline's tables and figures, and checks it.
//!
//!     paper --out paper/build/index.html            # render, then check the written page
//!     paper --check paper/build/index.html          # check an existing page: it must be what its inputs
//!                                                   # (--data, --figures-out, --profile ...) render to
//!     paper --allow-missing --out /tmp/draft.html   # development: missing inputs become warning boxes
//!
//! Paths are relative to the repository root (run it from there, as `make paper` does).

use anyhow::{Context, Result, bail};
use clap::Parser;
use pipeline::config::Profile;
use pipeline::report::{self, Options};
use std::path::PathBuf;

#[derive(Parser)]
#[command(about = "Render the literate reproduction report (one self-contained HTML page) and check it")]
struct Args {
    /// Output page.
    #[arg(long, default_value = "paper/build/index.html")]
    out: PathBuf,
    /// Check this existing page against the tables instead of rendering.
    #[arg(long, conflicts_with = "allow_missing")]
    check: Option<PathBuf>,
    #[arg(long, default_value = "paper/report.md")]
    src: PathBuf,
    #[arg(long, default_value = "paper/errata.md")]
    errata: PathBuf,
    #[arg(long, default_value = "data")]
    data: PathBuf,
    #[arg(long, default_value = "figures")]
    figures_dir: PathBuf,
    /// Where `plot` wrote <fig>.svg, .csv, .caption.md.
    #[arg(long, default_value = "figures/out")]
    figures_out: PathBuf,
    #[arg(long, default_value = "paper")]
    profile: Profile,
    /// The git checkout whose commit and state the page records.
    #[arg(long, default_value = ".")]
    repo: PathBuf,
    /// Render even if inputs are missing, with a visible warning box (development only).
    #[arg(long)]
    allow_missing: bool,
}

/// Checks the page at `page`: against a fresh render of its inputs (`against`), or, right after
/// rendering it, by reading it back.
fn check(page: &std::path::Path, against: Option<&Options>) -> Result<()> {
    let html = std::fs::read_to_string(page).with_context(|| format!("reading {}", page.display()))?;
    let dir = page.parent().unwrap_or(std::path::Path::new("."));
    let result = match against {
        Some(opts) => report::check::check_against_inputs(&html, dir, opts),
        None => report::check::check(&html, dir),
    };
    match result {
        Ok(s) => {
            let kinds: Vec<String> = s.by_kind.iter().map(|(k, n)| format!("{n} {k}")).collect();
            println!(
                "paper: {} checked: {} bytes{}; {}; {} data URIs decoded; {} links resolved; no placeholder left",
                page.display(),
                s.bytes,
                if against.is_some() { ", identical to a fresh render of its inputs" } else { "" },
                kinds.join(", "),
                s.data_uris,
                s.links
            );
            Ok(())
        }
        Err(errs) => {
            for e in &errs {
                eprintln!("paper: {}: {e}", page.display());
            }
            bail!("{}: {} check failure(s)", page.display(), errs.len())
        }
    }
}

fn main() -> std::process::ExitCode {
    pipeline::cli::run_main(run)
}

fn run() -> Result<()> {
    host::sigpipe::restore_default();
    let a = Args::parse();
    let opts = Options {
        src: a.src,
        errata: a.errata,
        data: a.data,
        figures_dir: a.figures_dir,
        figures_out: a.figures_out,
        profile: a.profile,
        allow_missing: a.allow_missing,
        repo: a.repo,
        timing_rows: None,
    };
    if let Some(p) = &a.check {
        return check(p, Some(&opts));
    }
    let page = report::render(&opts)?;
    if let Some(dir) = a.out.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    pipeline::atomic::write_bytes_atomic(&a.out, page.html.as_bytes()).with_context(|| format!("writing {}", a.out.display()))?;
    println!("paper: wrote {} ({} bytes): {}", a.out.display(), page.html.len(), page.title);
    for (i, s) in page.sections.iter().enumerate() {
        println!("  {}. {s}", i + 1);
    }
    if !page.missing.is_empty() {
        eprintln!("paper: WARNING: {} missing input(s), shown in a warning box:", page.missing.len());
        for m in &page.missing {
            eprintln!("  {m}");
        }
        // a draft with missing numbers cannot pass the full check; check what is there
        return Ok(());
    }
    check(&a.out, None)
}
