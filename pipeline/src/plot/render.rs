//! Drawing a resolved [`Figure`] on any plotters backend, and the two encodings we ship.
//!
//! All geometry is computed in nominal pixels (the canvas of the `[plot]` table) and multiplied by
//! the backend's scale `k` at the last moment. plotters rounds coordinates to integers, so the SVG
//! is drawn at k = 2 and declares the nominal size (half-pixel precision), and the PNG is drawn at
//! k = 4 and box-filtered to k = 2 (anti-aliased lines; 2x the nominal size, about 300 dpi at a
//! printed width of 8.5 in).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::PlotError;
use super::font;
use super::palette::{self, LineKind, MarkerKind, Rgb, Style};
use super::resolve::{Figure, Panel, Series};
use super::spec::LegendPos;
use super::text::{Level, rich};
use super::ticks::{Scale, ticks};

/// One laid-out run of a label: its text, offset along the text, shift across it and size.
type LaidRun = (String, f64, f64, f64);

/// Scale of the SVG's user units over nominal pixels.
pub const SVG_SCALE: u32 = 2;
/// Scale of the PNG over nominal pixels, and of its supersampled drawing.
pub const PNG_SCALE: u32 = 2;
const PNG_SUPERSAMPLE: u32 = 2;

// Typography and geometry, nominal px.
const TICK_FONT: f64 = 17.0;
const LABEL_FONT: f64 = 21.0;
const LEGEND_FONT: f64 = 15.5;
const TAG_FONT: f64 = 18.0;
const FRAME_WIDTH: f64 = 1.1;
const MAJOR_TICK: f64 = 7.0;
const MINOR_TICK: f64 = 3.5;
const MARKER_R: f64 = 4.6;
const CAP_HALF: f64 = 3.0;

fn de(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}

fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

struct Pen<'a, DB: DrawingBackend> {
    area: &'a DrawingArea<DB, Shift>,
    k: f64,
    /// Font size factor applied when drawing, not when measuring (see [`SVG_TEXT_BOOST`]).
    boost: f64,
}

/// plotters measures and rasterises text at an ab_glyph scale whose em is size / 1.164 for
/// DejaVu Sans ((ascent − descent) / units per em = 2384 / 2048), but writes SVG font-size as
/// size / 1.24. Drawing SVG text this much larger makes the SVG's text the size it was measured
/// at, and the same as the PNG's.
pub const SVG_TEXT_BOOST: f64 = 1.24 / (2384.0 / 2048.0);

impl<DB: DrawingBackend> Pen<'_, DB> {
    fn p(&self, (x, y): (f64, f64)) -> (i32, i32) {
        ((x * self.k).round() as i32, (y * self.k).round() as i32)
    }
    fn w(&self, w: f64) -> u32 {
        ((w * self.k).round() as u32).max(1)
    }
    fn font(&self, size: f64) -> TextStyle<'static> {
        TextStyle::from(FontDesc::new(font::family(), size * self.k, FontStyle::Normal)).color(&BLACK)
    }
    /// Width of plain text in nominal px.
    fn plain_width(&self, text: &str, size: f64) -> Result<f64, PlotError> {
        let (w, _) = self.area.estimate_text_size(text, &self.font(size)).map_err(de)?;
        Ok(w as f64 / self.k)
    }
    /// Lays out a label with `_{…}` / `^{…}` markup: each run with its offset along the text, its
    /// shift across it (towards the text's "down") and its size; and the total advance.
    fn layout(&self, text: &str, size: f64) -> Result<(Vec<LaidRun>, f64), PlotError> {
        let mut out = Vec::new();
        let (mut adv, mut sub_start, mut sub_w) = (0.0, None::<f64>, 0.0f64);
        // the configs' texts were checked when their spec was read (`PlotSpec::validate`)
        let text = super::text::for_plot(text).unwrap_or_else(|_| text.to_string());
        for (run, level) in rich(&text) {
            let (sz, shift) = match level {
                Level::Normal => (size, 0.0),
                Level::Sub => (0.72 * size, 0.26 * size),
                Level::Sup => (0.72 * size, -0.36 * size),
            };
            let w = self.plain_width(&run, sz)?;
            let x = match (level, sub_start) {
                // A superscript right after a subscript stacks above it, as TeX does.
                (Level::Sup, Some(x0)) => {
                    adv = x0 + w.max(sub_w);
                    sub_start = None;
                    x0
                }
                (Level::Sub, _) => {
                    sub_start = Some(adv);
                    sub_w = w;
                    adv += w;
                    adv - w
                }
                _ => {
                    sub_start = None;
                    adv += w;
                    adv - w
                }
            };
            out.push((run, x, shift, sz));
        }
        Ok((out, adv))
    }
    /// Extent of a label (with markup) in nominal px.
    fn measure(&self, text: &str, size: f64) -> Result<(f64, f64), PlotError> {
        Ok((self.layout(text, size)?.1, size))
    }
    /// Draws a label (with markup); `h` places it along its baseline, `v` across; `rotate` turns
    /// it to read upwards.
    fn text(&self, text: &str, at: (f64, f64), size: f64, h: HPos, v: VPos, rotate: bool) -> Result<(), PlotError> {
        let (runs, total) = self.layout(text, size)?;
        let start = match h {
            HPos::Left => 0.0,
            HPos::Center => -total / 2.0,
            HPos::Right => -total,
        };
        // Every run is drawn centred on its own line; `v` moves the label's centre line.
        let across = match v {
            VPos::Top => 0.5 * size,
            VPos::Center => 0.0,
            VPos::Bottom => -0.5 * size,
        };
        for (run, x, shift, sz) in runs {
            let (along, off) = (start + x, across + shift);
            let p = if rotate { (at.0 + off, at.1 - along) } else { (at.0 + along, at.1 + off) };
            let mut style = self.font(sz * self.boost).pos(Pos::new(HPos::Left, VPos::Center));
            if rotate {
                style = style.transform(FontTransform::Rotate270);
            }
            self.area.draw(&Text::new(run, self.p(p), style)).map_err(de)?;
        }
        Ok(())
    }
    fn line(&self, pts: &[(f64, f64)], color: Rgb, width: f64) -> Result<(), PlotError> {
        let pts: Vec<_> = pts.iter().map(|&q| self.p(q)).collect();
        let style = ShapeStyle { color: rgb(color).to_rgba(), filled: false, stroke_width: self.w(width) };
        self.area.draw(&PathElement::new(pts, style)).map_err(de)
    }
    fn polygon(&self, pts: &[(f64, f64)], color: Rgb) -> Result<(), PlotError> {
        let pts: Vec<_> = pts.iter().map(|&q| self.p(q)).collect();
        self.area.draw(&Polygon::new(pts, rgb(color).filled())).map_err(de)
    }
    fn rect(&self, a: (f64, f64), b: (f64, f64), fill: Rgb) -> Result<(), PlotError> {
        self.area.draw(&Rectangle::new([self.p(a), self.p(b)], rgb(fill).filled())).map_err(de)
    }
    fn circle(&self, c: (f64, f64), r: f64, color: Rgb, fill: bool, width: f64) -> Result<(), PlotError> {
        let style = ShapeStyle { color: rgb(color).to_rgba(), filled: fill, stroke_width: self.w(width) };
        let r = ((r * self.k).round() as i32).max(1);
        self.area.draw(&Circle::new(self.p(c), r, style)).map_err(de)
    }
}

/// The frame of one panel in nominal px, and the data-to-pixel map.
#[derive(Debug, Clone, Copy)]
struct Frame {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    sx: Scale,
    sy: Scale,
}

impl Frame {
    fn map(&self, x: f64, y: f64) -> (f64, f64) {
        (self.x0 + self.sx.unit(x) * (self.x1 - self.x0), self.y1 - self.sy.unit(y) * (self.y1 - self.y0))
    }
    fn inside(&self, (x, y): (f64, f64)) -> bool {
        let eps = 1e-6;
        x >= self.x0 - eps && x <= self.x1 + eps && y >= self.y0 - eps && y <= self.y1 + eps
    }
}

/// Liang-Barsky: the part of segment a-b inside the frame.
fn clip(f: &Frame, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - f.x0), (dx, f.x1 - a.0), (-dy, a.1 - f.y0), (dy, f.y1 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
}

/// Splits a polyline into visible runs (clipped to the frame, non-finite points break it).
fn clip_polyline(f: &Frame, pts: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in pts.windows(2) {
        let ok = w.iter().all(|p| p.0.is_finite() && p.1.is_finite());
        match ok.then(|| clip(f, w[0], w[1])).flatten() {
            Some((a, b)) => {
                if cur.last().is_none_or(|l| (l.0 - a.0).abs() > 1e-9 || (l.1 - a.1).abs() > 1e-9) {
                    if cur.len() > 1 {
                        runs.push(std::mem::take(&mut cur));
                    }
                    cur = vec![a];
                }
                cur.push(b);
            }
            None => {
                if cur.len() > 1 {
                    runs.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        runs.push(cur);
    }
    runs
}

/// Cuts a run into dashes of the pattern (lengths in px, on/off alternating).
pub fn dashes(run: &[(f64, f64)], pattern: &[f64]) -> Vec<Vec<(f64, f64)>> {
    if pattern.is_empty() {
        return vec![run.to_vec()];
    }
    let mut out = Vec::new();
    let (mut i, mut left, mut on) = (0usize, pattern[0], true);
    let mut cur = vec![run[0]];
    for w in run.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        while len > left {
            let t = left / len;
            let m = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if on {
                cur.push(m);
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![m];
            }
            len -= left;
            a = m;
            on = !on;
            i = (i + 1) % pattern.len();
            left = pattern[i];
        }
        left -= len;
        if on {
            cur.push(b);
        }
    }
    if on && cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn draw_curve<DB: DrawingBackend>(pen: &Pen<DB>, f: &Frame, pts: &[(f64, f64)], st: &Style) -> Result<(), PlotError> {
    let px: Vec<_> = pts.iter().map(|&(x, y)| f.map(x, y)).collect();
    let kind = st.line.unwrap_or(LineKind::Solid);
    let pattern: Vec<f64> = kind.pattern().iter().map(|l| l * st.width).collect();
    for run in clip_polyline(f, &px) {
        for d in dashes(&run, &pattern) {
            pen.line(&d, st.color, st.width)?;
        }
    }
    Ok(())
}

fn marker_outline(m: MarkerKind, (x, y): (f64, f64), r: f64) -> Option<Vec<(f64, f64)>> {
    match m {
        MarkerKind::Circle => None,
        MarkerKind::Square => {
            let h = 0.88 * r;
            Some(vec![(x - h, y - h), (x + h, y - h), (x + h, y + h), (x - h, y + h)])
        }
        MarkerKind::Triangle => {
            let c = 1.25 * r;
            let s = 3f64.sqrt() / 2.0 * c;
            Some(vec![(x, y - c), (x + s, y + 0.5 * c), (x - s, y + 0.5 * c)])
        }
        MarkerKind::Diamond => {
            let c = 1.2 * r;
            Some(vec![(x, y - c), (x + 0.8 * c, y), (x, y + c), (x - 0.8 * c, y)])
        }
    }
}

fn draw_marker<DB: DrawingBackend>(
    pen: &Pen<DB>,
    c: (f64, f64),
    m: MarkerKind,
    filled: bool,
    color: Rgb,
    r: f64,
) -> Result<(), PlotError> {
    let edge = if filled { palette::BLACK } else { color };
    let (fill, ew) = if filled { (color, 0.5) } else { (Rgb(255, 255, 255), 1.3) };
    match marker_outline(m, c, r) {
        None => {
            pen.circle(c, r, fill, true, 1.0)?;
            pen.circle(c, r, edge, false, ew)
        }
        Some(poly) => {
            pen.polygon(&poly, fill)?;
            let mut closed = poly.clone();
            closed.push(poly[0]);
            pen.line(&closed, edge, ew)
        }
    }
}

// `!(e > 0.0)` deliberately also skips NaN error bars.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn draw_points<DB: DrawingBackend>(pen: &Pen<DB>, f: &Frame, s: &Series) -> Result<(), PlotError> {
    let st = &s.style;
    let (m, filled) = st.marker.unwrap_or((MarkerKind::Circle, true));
    let r = MARKER_R * st.size;
    // A joining line (points with a line style, e.g. the `measured` route), then error bars, so
    // that the markers sit on top of both.
    if st.line.is_some() {
        let mut pts: Vec<(f64, f64)> =
            s.points.iter().map(|q| (q.x, q.y)).filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        draw_curve(pen, f, &pts, &Style { width: 0.8 * st.width, ..*st })?;
    }
    for q in &s.points {
        let e = q.err.unwrap_or(0.0);
        if !(e > 0.0) || !f.sx.contains(q.x) {
            continue;
        }
        let lo = match f.sy {
            Scale::Log10 { lo, .. } if q.y - e <= 0.0 => lo,
            _ => q.y - e,
        };
        let (a, b) = (f.map(q.x, lo), f.map(q.x, q.y + e));
        if let Some((a, b)) = clip(f, a, b) {
            pen.line(&[a, b], st.color, st.width)?;
            for end in [a, b] {
                // A cap only where the bar really ends, not where the frame clips it.
                if end.1 > f.y0 + 1e-6 && end.1 < f.y1 - 1e-6 {
                    pen.line(&[(end.0 - CAP_HALF, end.1), (end.0 + CAP_HALF, end.1)], st.color, st.width)?;
                }
            }
        }
    }
    for q in &s.points {
        if !(f.sx.contains(q.x) && f.sy.contains(q.y)) || (matches!(f.sy, Scale::Log10 { .. }) && q.y <= 0.0) {
            continue;
        }
        let c = f.map(q.x, q.y);
        if f.inside(c) {
            draw_marker(pen, c, m, filled, st.color, r)?;
        }
    }
    Ok(())
}

/// One legend sample: the lines of its series, then their markers with a short error bar.
fn legend_sample<DB: DrawingBackend>(pen: &Pen<DB>, styles: &[Style], (x, y): (f64, f64), w: f64) -> Result<(), PlotError> {
    let mid = (x + w / 2.0, y);
    for st in styles.iter().filter(|s| s.marker.is_none() || s.line.is_some()) {
        let pattern: Vec<f64> = st.line.unwrap_or(LineKind::Solid).pattern().iter().map(|l| l * st.width).collect();
        for d in dashes(&[(x, y), (x + w, y)], &pattern) {
            pen.line(&d, st.color, st.width)?;
        }
    }
    for st in styles {
        if let Some((m, filled)) = st.marker {
            pen.line(&[(mid.0, y - 7.0), (mid.0, y + 7.0)], st.color, st.width)?;
            for yy in [y - 7.0, y + 7.0] {
                pen.line(&[(mid.0 - CAP_HALF, yy), (mid.0 + CAP_HALF, yy)], st.color, st.width)?;
            }
            draw_marker(pen, mid, m, filled, st.color, MARKER_R * st.size)?;
        }
    }
    Ok(())
}

/// Legend entries in order of first appearance; series sharing a label share an entry.
fn legend_entries(panel: &Panel) -> Vec<(&str, Vec<Style>)> {
    let mut out: Vec<(&str, Vec<Style>)> = Vec::new();
    for s in panel.series.iter().filter(|s| s.in_legend) {
        match out.iter_mut().find(|e| e.0 == s.label) {
            Some(e) => e.1.push(s.style),
            None => out.push((&s.label, vec![s.style])),
        }
    }
    out
}

fn draw_legend<DB: DrawingBackend>(pen: &Pen<DB>, f: &Frame, panel: &Panel) -> Result<(), PlotError> {
    let entries = legend_entries(panel);
    if panel.legend == LegendPos::None || entries.is_empty() {
        return Ok(());
    }
    let (sample_w, gap, pad, row) = (34.0, 8.0, 7.0, 1.5 * LEGEND_FONT);
    let mut tw: f64 = 0.0;
    for (label, _) in &entries {
        tw = tw.max(pen.measure(label, LEGEND_FONT)?.0);
    }
    let (w, h) = (pad + sample_w + gap + tw + pad, 2.0 * pad + row * entries.len() as f64 - 0.2 * row);
    let inset = 9.0;
    let bx = match panel.legend {
        LegendPos::UpperLeft | LegendPos::LowerLeft => f.x0 + inset,
        _ => f.x1 - inset - w,
    };
    let by = match panel.legend {
        LegendPos::UpperLeft | LegendPos::UpperRight => f.y0 + inset,
        _ => f.y1 - inset - h,
    };
    pen.rect((bx, by), (bx + w, by + h), Rgb(255, 255, 255))?;
    let edge = Rgb(170, 170, 170);
    pen.line(&[(bx, by), (bx + w, by), (bx + w, by + h), (bx, by + h), (bx, by)], edge, 0.8)?;
    for (i, (label, styles)) in entries.iter().enumerate() {
        let y = by + pad + 0.4 * row + row * i as f64;
        legend_sample(pen, styles, (bx + pad, y), sample_w)?;
        pen.text(label, (bx + pad + sample_w + gap, y), LEGEND_FONT, HPos::Left, VPos::Center, false)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(pen: &Pen<DB>, panel: &Panel, ox: f64, (pw, ph): (f64, f64)) -> Result<(), PlotError> {
    let xt = ticks(&panel.x, 5.0);
    let yt = ticks(&panel.y, 5.0);
    let mut ytw: f64 = 0.0;
    for (_, l) in &yt.major {
        ytw = ytw.max(pen.measure(l, TICK_FONT)?.0);
    }
    let label_h = LABEL_FONT;
    let left = 12.0 + label_h + 12.0 + ytw + 8.0;
    let bottom = 8.0 + TICK_FONT + 10.0 + label_h + 12.0;
    let f = Frame { x0: ox + left, y0: 14.0, x1: ox + pw - 22.0, y1: ph - bottom, sx: panel.x, sy: panel.y };

    for s in panel.series.iter().filter(|s| !s.is_key()) {
        if !s.is_points() {
            let pts: Vec<_> = s.points.iter().map(|q| (q.x, q.y)).collect();
            draw_curve(pen, &f, &pts, &s.style)?;
        }
    }
    for s in panel.series.iter().filter(|s| s.is_points() && !s.is_key()) {
        draw_points(pen, &f, s)?;
    }

    // Frame and inward ticks on all four sides; labels bottom and left.
    let tw = 1.0;
    for (v, label) in &xt.major {
        let (x, _) = f.map(*v, panel.y.bounds().0);
        pen.line(&[(x, f.y1), (x, f.y1 - MAJOR_TICK)], palette::BLACK, tw)?;
        pen.line(&[(x, f.y0), (x, f.y0 + MAJOR_TICK)], palette::BLACK, tw)?;
        pen.text(label, (x, f.y1 + 8.0), TICK_FONT, HPos::Center, VPos::Top, false)?;
    }
    for v in &xt.minor {
        let (x, _) = f.map(*v, panel.y.bounds().0);
        pen.line(&[(x, f.y1), (x, f.y1 - MINOR_TICK)], palette::BLACK, tw)?;
        pen.line(&[(x, f.y0), (x, f.y0 + MINOR_TICK)], palette::BLACK, tw)?;
    }
    for (v, label) in &yt.major {
        let (_, y) = f.map(panel.x.bounds().0, *v);
        pen.line(&[(f.x0, y), (f.x0 + MAJOR_TICK, y)], palette::BLACK, tw)?;
        pen.line(&[(f.x1, y), (f.x1 - MAJOR_TICK, y)], palette::BLACK, tw)?;
        pen.text(label, (f.x0 - 8.0, y), TICK_FONT, HPos::Right, VPos::Center, false)?;
    }
    for v in &yt.minor {
        let (_, y) = f.map(panel.x.bounds().0, *v);
        pen.line(&[(f.x0, y), (f.x0 + MINOR_TICK, y)], palette::BLACK, tw)?;
        pen.line(&[(f.x1, y), (f.x1 - MINOR_TICK, y)], palette::BLACK, tw)?;
    }
    let fr = [(f.x0, f.y0), (f.x1, f.y0), (f.x1, f.y1), (f.x0, f.y1), (f.x0, f.y0)];
    pen.line(&fr, palette::BLACK, FRAME_WIDTH)?;
    pen.text(&panel.x_label, ((f.x0 + f.x1) / 2.0, f.y1 + 8.0 + TICK_FONT + 10.0), LABEL_FONT, HPos::Center, VPos::Top, false)?;
    pen.text(&panel.y_label, (ox + 12.0, (f.y0 + f.y1) / 2.0), LABEL_FONT, HPos::Center, VPos::Top, true)?;

    draw_legend(pen, &f, panel)?;
    if let Some(tag) = &panel.tag {
        let (x, h) = if panel.legend == LegendPos::UpperLeft { (f.x1 - 12.0, HPos::Right) } else { (f.x0 + 12.0, HPos::Left) };
        pen.text(tag, (x, f.y0 + 12.0), TAG_FONT, h, VPos::Top, false)?;
    }
    Ok(())
}

/// Draws `fig` on `area`, whose size must be the figure's canvas times `k`.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, fig: &Figure, k: f64, text_boost: f64) -> Result<(), PlotError> {
    font::ensure_registered()?;
    area.fill(&WHITE).map_err(de)?;
    let pen = Pen { area, k, boost: text_boost };
    let (w, h) = (fig.size.0 as f64, fig.size.1 as f64);
    let n = fig.panels.len().max(1) as f64;
    for (i, p) in fig.panels.iter().enumerate() {
        draw_panel(&pen, p, i as f64 * w / n, (w / n, h))?;
    }
    Ok(())
}

/// The canonical encoding.
pub fn svg(fig: &Figure) -> Result<String, PlotError> {
    let (w, h) = fig.size;
    let (sw, sh) = (w * SVG_SCALE, h * SVG_SCALE);
    let mut out = String::new();
    {
        let area = SVGBackend::with_string(&mut out, (sw, sh)).into_drawing_area();
        draw(&area, fig, SVG_SCALE as f64, SVG_TEXT_BOOST)?;
        area.present().map_err(de)?;
    }
    // Declare the nominal size; the viewBox keeps the finer user units.
    let from = format!("<svg width=\"{sw}\" height=\"{sh}\" ");
    let to = format!("<svg width=\"{w}\" height=\"{h}\" ");
    if !out.starts_with(&from) {
        return Err(PlotError::Draw(format!("unexpected SVG header from plotters: {:.80}", out)));
    }
    Ok(out.replacen(&from, &to, 1))
}

/// RGB pixels of the figure at `PNG_SCALE`, anti-aliased by supersampling.
pub fn raster(fig: &Figure) -> Result<(u32, u32, Vec<u8>), PlotError> {
    let (w, h) = (fig.size.0 * PNG_SCALE, fig.size.1 * PNG_SCALE);
    let s = PNG_SUPERSAMPLE;
    let (bw, bh) = (w * s, h * s);
    let mut big = vec![255u8; (bw * bh * 3) as usize];
    {
        let area = BitMapBackend::with_buffer(&mut big, (bw, bh)).into_drawing_area();
        draw(&area, fig, (PNG_SCALE * s) as f64, 1.0)?;
        area.present().map_err(de)?;
    }
    Ok((w, h, downsample(&big, bw, bh, s)))
}

/// Box filter by an integer factor, with rounding that is the same on every machine.
pub fn downsample(src: &[u8], w: u32, h: u32, s: u32) -> Vec<u8> {
    let (ow, oh) = (w / s, h / s);
    let mut out = vec![0u8; (ow * oh * 3) as usize];
    let n = s * s;
    for y in 0..oh {
        for x in 0..ow {
            for c in 0..3 {
                let mut acc = 0u32;
                for dy in 0..s {
                    for dx in 0..s {
                        acc += src[(((y * s + dy) * w + x * s + dx) * 3 + c) as usize] as u32;
                    }
                }
                out[((y * ow + x) * 3 + c) as usize] = ((acc + n / 2) / n) as u8;
            }
        }
    }
    out
}

/// Encodes RGB pixels as PNG bytes (the encoder and settings plotters' bitmap backend uses).
pub fn png_bytes(w: u32, h: u32, rgb: &[u8]) -> Result<Vec<u8>, PlotError> {
    use image::ImageEncoder;
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| PlotError::Draw(format!("encoding a {w}x{h} PNG: {e}")))?;
    Ok(out)
}

/// Encodes RGB pixels as PNG at `path`, atomically.
pub fn write_png(path: &std::path::Path, w: u32, h: u32, rgb: &[u8]) -> Result<(), PlotError> {
    let bytes = png_bytes(w, h, rgb)?;
    crate::atomic::write_bytes_atomic(path, &bytes).map_err(|e| PlotError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::resolve::{resolve, tests as rt};

    #[test]
    fn dashes_follow_the_pattern_and_cover_the_run() {
        let d = dashes(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)], &[3.0, 2.0]);
        // 20 px of line, period 5: dashes [0,3] [5,8] [10,13 (around the corner)] [15,18].
        assert_eq!(d.len(), 4);
        assert_eq!(d[0], vec![(0.0, 0.0), (3.0, 0.0)]);
        assert_eq!(d[2], vec![(10.0, 0.0), (10.0, 3.0)]);
        assert_eq!(dashes(&[(0.0, 0.0), (1.0, 0.0)], &[]).len(), 1);
    }

    #[test]
    fn clipping_keeps_the_inside_part_only() {
        let f = Frame {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
            sx: Scale::Linear { lo: 0.0, hi: 1.0 },
            sy: Scale::Linear { lo: 0.0, hi: 1.0 },
        };
        assert_eq!(clip(&f, (-5.0, 5.0), (5.0, 5.0)), Some(((0.0, 5.0), (5.0, 5.0))));
        assert_eq!(clip(&f, (-5.0, -5.0), (-1.0, 20.0)), None);
        let runs = clip_polyline(&f, &[(1.0, 1.0), (5.0, 20.0), (9.0, 1.0)]);
        assert_eq!(runs.len(), 2, "the excursion above the frame splits the curve");
    }

    #[test]
    fn svg_is_byte_reproducible_and_png_is_pixel_reproducible() {
        let fig = resolve("syn", &rt::synthetic_spec(), &rt::synthetic_tables()).unwrap();
        let (a, b) = (svg(&fig).unwrap(), svg(&fig).unwrap());
        assert_eq!(a, b);
        assert!(a.starts_with("<svg width=\"1280\" height=\"520\" viewBox=\"0 0 2560 1040\""));
        assert!(a.contains("font-family=\"DejaVu Sans, sans-serif\""));
        assert!(a.contains("B₂₂(0)") && a.contains("10⁻¹"));
        let mut moved = fig.clone();
        moved.panels[0].series[0].points[2].y += 0.05;
        assert_ne!(svg(&moved).unwrap(), a, "a moved point changes the SVG");
        let (w, h, px) = raster(&fig).unwrap();
        assert_eq!((w, h), (2560, 1040));
        assert_eq!(px, raster(&fig).unwrap().2);
        // Something besides white was drawn, and mostly white remains.
        let ink = px.chunks(3).filter(|p| p != &[255, 255, 255]).count();
        assert!(ink > 10_000 && ink < (w * h / 2) as usize, "{ink}");
    }

    #[test]
    fn downsample_averages_blocks() {
        let src = [0u8, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255];
        assert_eq!(downsample(&src, 2, 2, 2), vec![191, 191, 191]);
    }
}
