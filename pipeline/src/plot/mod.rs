//! The `plot` stage: the paper's Figs. 1-7 drawn from the tidy tables alone, and the figure-diff
//! checks that guard them.
//!
//! `plot` computes no physics. It reads `data/theory/*` (`route,alpha,quantity,s,value`) and
//! `data/reduced/*` (`source,alpha,quantity,s,value,stderr,n_traj`), selects rows as the figure's
//! `[plot]` table says, and writes `figures/out/<fig>.svg` (canonical), `<fig>.png`, `<fig>.csv`
//! (the plotted data: `series,x,y,yerr`) and `<fig>.caption.md`. Every byte is a function of the
//! tables and the `[plot]` table: the font is embedded ([`font`]), nothing records a time or a path
//! that depends on the machine.
//!
//! # The `[plot]` table of a figure config
//!
//! Each `figures/<fig>.toml` carries one `[plot]` table, passed to this module untouched. Unknown
//! keys are rejected everywhere.
//!
//! ```toml
//! [plot]
//! title   = "B₂₂(0) against α"            # caption heading (not drawn: journal figures have none)
//! caption = "Dimensionless matrix element …" # the caption text, markdown
//! notes   = ["…"]                         # optional: further caption sentences
//! not_reproduced = ["…"]                  # optional: what the paper's figure shows that this does not, and why
//! size    = [1280, 520]                   # optional canvas [width, height] in px (SVG user units);
//!                                         # default [720, 540] for one panel, [1280, 520] for two
//!
//! [[plot.panel]]                          # one or two panels, drawn left to right
//! x        = "alpha"                      # abscissa: "alpha" (one-time quantities, rows with s empty)
//!                                         #        or "s" (two-time quantities, rows at one alpha)
//! x_label  = "α"                          # optional; default "α" or "s"
//! y_label  = "B₂₂(0)"
//! x_range  = [0.6, 1.0]                   # optional; default: the data with 4 % padding
//! y_range  = [0.9, 1.7]                   # optional; same default (decades for a log axis)
//! log_y    = false                        # optional; logarithmic ordinate
//! legend   = "upper-left"                 # optional: upper-left|upper-right|lower-left|lower-right|none
//! tag      = "(a)"                        # optional; default "(a)", "(b)" when there are two panels
//!
//! [[plot.panel.series]]                   # drawn in order; every series gets a legend entry
//! kind     = "points"                     # simulation points with error bars, from data/reduced
//! quantity = "B22_0"
//! source   = "md"                         # optional, default "md"
//! alpha    = 0.9                          # required when x = "s", forbidden otherwise
//! label    = "MD"                         # legend text
//! optional = false                        # optional: a series with no rows is skipped (noted in
//!                                         # the caption) instead of being an error
//! color    = "blue"                       # optional overrides of the palette (see [`palette`]):
//! marker   = "circle"                     #   color: a palette name or "#rrggbb"
//! filled   = true                         #   marker: circle|square|triangle|diamond
//! every    = 10                           # optional: draw the first point and every 10th after it
//!                                         # (a long curve of lags); the plotted CSV holds those
//!
//! [[plot.panel.series]]
//! kind     = "curve"                      # a theory curve, from data/theory
//! quantity = "B22_0"
//! route    = "paper"                      # paper|exact|printed (any route name in the table)
//! label    = "kinetic theory, O(ε²)"
//! line     = "solid"                      # optional: solid|dashed|longdash|dotted|dashdot
//!                                         # (default from the route and a `_bgk` suffix)
//!
//! [[plot.panel.series]]
//! kind     = "slope"                      # reference line y = y₀ exp(−r (x − x₀)), r a theory number
//! rate     = "lambda2"                    # one-time theory quantity giving r
//! route    = "exact"
//! alpha    = 0.9
//! x_span   = [20.0, 60.0]                 # where the line is drawn
//! anchor_x = 20.0                         # optional, default x_span[0]
//! anchor_y = 0.1                          # either an explicit y₀ …
//! anchor_quantity = "B22_s_norm"          # … or the theory curve (same route, alpha) at anchor_x
//! anchor_factor   = 0.5                   # optional multiplier of y₀ (default 1), to draw the
//!                                         # line beside the curve rather than on it
//! label    = "slope −λ₂"
//! ```
//!
//! Series are named in the plotted-data CSV as `<panel>/<what>:<quantity>[@<alpha>]`, e.g.
//! `a/md:B22_0`, `b/paper:B33_s_norm@0.9`, `a/slope:lambda2@0.9`; the figure-diff checks match
//! series by these names.
//!
//! # Figure-diff checks
//! See [`compare`] (the rules) and the `check-figures` binary (the files).

pub mod caption;
pub mod compare;
pub mod diff;
pub mod font;
pub mod palette;
pub mod plotted;
pub mod render;
pub mod resolve;
pub mod spec;
pub mod tables;
pub mod text;
pub mod ticks;

use std::path::PathBuf;

/// Everything that can go wrong between a `[plot]` table and the files on disk.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("{file}: [plot]: {msg}")]
    Spec { file: String, msg: String },
    #[error("{path}: {msg}")]
    Table { path: PathBuf, msg: String },
    #[error("figure {figure}, series {series}: no rows in the {table} table match {filter}")]
    MissingData { figure: String, series: String, table: &'static str, filter: String },
    #[error("figure {figure}: {msg}")]
    Figure { figure: String, msg: String },
    #[error("drawing failed: {0}")]
    Draw(String),
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
}

impl PlotError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        PlotError::Io { path: path.into(), source }
    }
}

/// Writes `bytes` to `path` atomically ([`crate::atomic`]: an owned temporary, renamed into place).
pub fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> Result<(), PlotError> {
    crate::atomic::write_bytes_atomic(path, bytes).map_err(|e| PlotError::io(path, e))
}

/// The figure configs in `dir`: every `*.toml` with a `[plot]` table, by file stem, sorted.
pub fn figure_configs(dir: &std::path::Path) -> Result<Vec<(String, std::path::PathBuf, spec::PlotSpec)>, PlotError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| PlotError::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for f in files {
        if let Some(spec) = spec::PlotSpec::from_config_file(&f)? {
            let name = f.file_stem().and_then(|s| s.to_str()).unwrap_or_default().to_string();
            out.push((name, f, spec));
        }
    }
    Ok(out)
}

/// A figure's own tables, as the other stages name them: `<data>/theory/<name>` and
/// `<data>/reduced/<name>` (`.parquet`, else `.csv`), where `<name>` is the `name` key of the
/// config's `[theory]` / `[reduced]` table, or the config's stem. A table that does not exist is
/// left out (its series are then reported missing, or skipped if optional).
pub fn figure_inputs(config: &std::path::Path, data: &std::path::Path) -> Result<(Vec<PathBuf>, Vec<PathBuf>), PlotError> {
    let text = crate::config::read_config_text(config).map_err(|e| PlotError::io(config, e))?;
    let table: toml::Table =
        text.parse().map_err(|e: toml::de::Error| PlotError::Spec { file: config.display().to_string(), msg: e.to_string() })?;
    let stem = config.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
    let pick = |section: &str| -> Vec<PathBuf> {
        let Some(t) = table.get(section).and_then(|t| t.as_table()) else { return vec![] };
        let name = t.get("name").and_then(|n| n.as_str()).unwrap_or(stem);
        ["parquet", "csv"]
            .iter()
            .map(|ext| data.join(section).join(format!("{name}.{ext}")))
            .find(|p| p.is_file())
            .into_iter()
            .collect()
    };
    Ok((pick("theory"), pick("reduced")))
}

/// What [`write_figure`] wrote.
#[derive(Debug)]
pub struct Written {
    pub files: Vec<PathBuf>,
    pub remarks: Vec<String>,
}

/// Resolves one figure against the tables and writes `<out>/<name>.{svg,png,csv,caption.md}`.
pub fn write_figure(
    name: &str,
    spec: &spec::PlotSpec,
    tables: &tables::Tables,
    inputs: &[String],
    out: &std::path::Path,
    profile: Option<&str>,
    png: bool,
) -> Result<Written, PlotError> {
    let fig = resolve::resolve(name, spec, tables)?;
    // the figure's files land together or not at all; temporaries are owned, so concurrent
    // runs into one directory never publish each other's half-written files
    let mut set = crate::atomic::FileSet::new();
    let mut put = |ext: &str, bytes: &[u8]| -> Result<(), PlotError> {
        let p = out.join(format!("{name}.{ext}"));
        set.add(&p, bytes).map_err(|e| PlotError::io(&p, e))
    };
    put("svg", render::svg(&fig)?.as_bytes())?;
    put("csv", plotted::to_csv(&plotted::rows(&fig)).as_bytes())?;
    put("caption.md", caption::caption(spec, &fig, inputs, profile).as_bytes())?;
    if png {
        let (w, h, px) = render::raster(&fig)?;
        put("png", &render::png_bytes(w, h, &px)?)?;
    }
    let files = set.commit().map_err(|e| PlotError::io(out, e))?;
    Ok(Written { files, remarks: fig.remarks })
}
