//! The embedded font: DejaVu Sans 2.37 (Bitstream Vera licence, `pipeline/assets/`), registered
//! with plotters' ab_glyph backend. Text is measured and rasterised from these bytes only, so the
//! layout, the SVG and the PNG are the same on every machine whatever fonts it has installed.

use plotters::style::{FontFamily, FontStyle, register_font};
use std::sync::OnceLock;

pub static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The family name is also written into the SVG as a CSS font list, so that a viewer without
/// DejaVu Sans falls back to a sans-serif face rather than to a serif one.
pub const FAMILY: &str = "DejaVu Sans, sans-serif";

/// Registers the font (idempotent; plotters keeps fonts in a process-wide table).
pub fn ensure_registered() -> Result<(), super::PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok { Ok(()) } else { Err(super::PlotError::Draw("embedded DejaVu Sans did not parse".into())) }
}

pub fn family() -> FontFamily<'static> {
    FontFamily::Name(FAMILY)
}
