//! Reads a rendered page back and checks it against its inputs: every tagged number against the
//! table it names (at its stated decimals), every verdict against a recount, every hash against
//! the file, every `data:` URI decodes, every local link resolves, no `{{` is left, and no
//! untagged number hides in a data table. Written independently of the renderer: it parses the
//! HTML text, not the renderer's structures.
//!
//! [`check_against_inputs`], what `paper --check` runs on a page on disk, adds the strongest test:
//! the page must be, byte for byte, what the renderer makes of the inputs now. That catches an
//! edit the read-back cannot see (a point moved inside an embedded figure, an edited caption, a
//! tagged number turned into plain text) and an empty or foreign page.

use super::base64;
use super::compare::{self, Pairing, Score, same};
use super::directives::{significance_text, size_text};
use super::numbers::{p_formula, parse_shown, pct};
use super::provenance;
use crate::table::{self, ReducedRow, ReplicateRow, TheoryRow};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use super::Options;

#[derive(Debug, Default)]
pub struct Summary {
    pub by_kind: BTreeMap<String, usize>,
    pub data_uris: usize,
    pub links: usize,
    pub bytes: usize,
}

#[derive(Debug, Clone)]
struct Element {
    attrs: BTreeMap<String, String>,
    inner: String,
    offset: usize,
}

fn unescape(s: &str) -> String {
    s.replace("&quot;", "\"").replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
}

fn parse_attrs(tag: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut rest = tag;
    while let Some(eq) = rest.find("=\"") {
        let name = rest[..eq].rsplit(|c: char| c.is_whitespace()).next().unwrap_or("");
        // `data-x` is stored as `x`; other attributes keep their names
        let name = name.strip_prefix("data-").unwrap_or(name).to_string();
        let after = &rest[eq + 2..];
        let Some(end) = after.find('"') else { break };
        out.insert(name, unescape(&after[..end]));
        rest = &after[end + 1..];
    }
    out
}

/// Each `<math>…</math>` of some HTML replaced by `$source$`, its LaTeX annotation (still
/// escaped): the text a verdict's formulas were written as. A formula whose MathML is not what
/// its annotation typesets to (edited by hand) becomes `$?$`, which no expected text contains.
fn math_as_source(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find("<math") {
        out.push_str(&rest[..i]);
        let Some(end) = rest[i..].find("</math>").map(|e| i + e) else { break };
        let m = &rest[i..end];
        let src = m.split("<annotation encoding=\"application/x-tex\">").nth(1).and_then(|a| a.split("</annotation>").next());
        let display = m[..m.find('>').unwrap_or(0)].contains("display=\"block\"");
        let faithful = src.filter(|src| super::math::mathml(&unescape(src), display) == format!("{m}</math>"));
        out.push('$');
        out.push_str(faithful.unwrap_or("?"));
        out.push('$');
        rest = &rest[end + "</math>".len()..];
    }
    out.push_str(rest);
    out
}

/// The text of some HTML, tags removed and entities decoded; formulas as `$source$`.
fn strip_tags(s: &str) -> String {
    let s = &math_as_source(s);
    let mut out = String::new();
    let mut in_tag = false;
    for c in s.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    unescape(&out)
}

/// Elements carrying `data-kind`, with their inner text (up to the element's closing tag).
fn tagged(html: &str) -> Vec<Element> {
    let mut out = Vec::new();
    let mut pos = 0;
    while let Some(i) = html[pos..].find(" data-kind=\"") {
        let at = pos + i;
        let start = html[..at].rfind('<').unwrap_or(at);
        let tag_end = at + html[at..].find('>').unwrap_or(0);
        let name: String = html[start + 1..].chars().take_while(|c| c.is_ascii_alphanumeric()).collect();
        let close = format!("</{name}>");
        let inner_end = tag_end + html[tag_end..].find(&close).unwrap_or(0);
        out.push(Element {
            attrs: parse_attrs(&html[start..tag_end]),
            inner: strip_tags(&html[tag_end + 1..inner_end.max(tag_end + 1)]),
            offset: start,
        });
        pos = tag_end + 1;
    }
    out
}

#[derive(Default)]
struct Tables {
    theory: HashMap<PathBuf, Vec<TheoryRow>>,
    reduced: HashMap<PathBuf, Vec<ReducedRow>>,
    replicates: HashMap<PathBuf, Vec<ReplicateRow>>,
}

impl Tables {
    fn theory(&mut self, p: &Path) -> Result<&Vec<TheoryRow>, String> {
        if !self.theory.contains_key(p) {
            let rows = table::read_theory(p).map_err(|e| e.to_string())?;
            self.theory.insert(p.to_path_buf(), rows);
        }
        Ok(&self.theory[p])
    }
    fn replicates(&mut self, p: &Path) -> Result<&Vec<ReplicateRow>, String> {
        if !self.replicates.contains_key(p) {
            let rows = table::read_replicates(p).map_err(|e| e.to_string())?;
            self.replicates.insert(p.to_path_buf(), rows);
        }
        Ok(&self.replicates[p])
    }
    fn reduced(&mut self, p: &Path) -> Result<&Vec<ReducedRow>, String> {
        if !self.reduced.contains_key(p) {
            let rows = table::read_reduced(p).map_err(|e| e.to_string())?;
            self.reduced.insert(p.to_path_buf(), rows);
        }
        Ok(&self.reduced[p])
    }
}

fn get<'e>(e: &'e Element, k: &str) -> Result<&'e str, String> {
    e.attrs.get(k).map(String::as_str).ok_or_else(|| format!("missing data-{k}"))
}
fn getf(e: &Element, k: &str) -> Result<f64, String> {
    get(e, k)?.parse().map_err(|_| format!("data-{k} is not a number"))
}
fn opt_s(e: &Element, k: &str) -> Result<Option<f64>, String> {
    e.attrs.get(k).map(|v| v.parse().map_err(|_| format!("data-{k} is not a number"))).transpose()
}
fn s_eq(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(x), Some(y)) => same(x, y),
        _ => false,
    }
}

fn theory_value(
    t: &mut Tables,
    table: &Path,
    route: &str,
    q: &str,
    alpha: f64,
    s: Option<f64>,
    interp: bool,
) -> Result<f64, String> {
    let rows = t.theory(table)?;
    if interp {
        let c = compare::curve(rows, route, q, alpha).ok_or("no theory curve")?;
        return c.at(s).ok_or_else(|| "s outside the theory grid".into());
    }
    rows.iter()
        .find(|r| r.route == route && r.quantity == q && same(r.alpha, alpha) && s_eq(r.s, s))
        .map(|r| r.value)
        .ok_or_else(|| format!("no theory row {route} {q} alpha={alpha} s={s:?} in {}", table.display()))
}

fn md_row(t: &mut Tables, table: &Path, src: &str, q: &str, alpha: f64, s: Option<f64>) -> Result<ReducedRow, String> {
    t.reduced(table)?
        .iter()
        .find(|r| r.source == src && r.quantity == q && same(r.alpha, alpha) && s_eq(r.s, s))
        .cloned()
        .ok_or_else(|| format!("no reduced row {src} {q} alpha={alpha} s={s:?} in {}", table.display()))
}

/// The displayed number must equal `truth` to within half a unit of its last shown decimal.
fn shown_matches(e: &Element, truth: f64) -> Result<(), String> {
    let dp: i32 = get(e, "dp")?.parse().map_err(|_| "bad data-dp")?;
    let shown = parse_shown(&e.inner).ok_or_else(|| format!("`{}` is not a number", e.inner))?;
    let tol = 0.5 * 10f64.powi(-dp) * (1.0 + 1e-9) + 1e-12 * truth.abs();
    if (shown - truth).abs() <= tol { Ok(()) } else { Err(format!("shows {} but the table gives {truth} (dp {dp})", e.inner)) }
}

fn check_element(t: &mut Tables, e: &Element) -> Result<(), String> {
    match get(e, "kind")? {
        "value" => {
            let (q, src, alpha, s) = (get(e, "q")?, get(e, "src")?, getf(e, "alpha")?, opt_s(e, "s")?);
            let table = Path::new(get(e, "table")?);
            let truth = match get(e, "t")? {
                "theory" => theory_value(t, table, src, q, alpha, s, e.attrs.contains_key("interp"))?,
                _ => {
                    let r = md_row(t, table, src, q, alpha, s)?;
                    match get(e, "field")? {
                        "stderr" => r.stderr.ok_or("row has no stderr")?,
                        "n_traj" => r.n_traj as f64,
                        _ => r.value,
                    }
                }
            };
            shown_matches(e, truth)
        }
        "z" => {
            let (q, tq, route, src, alpha, s) =
                (get(e, "q")?, get(e, "tq")?, get(e, "route")?, get(e, "src")?, getf(e, "alpha")?, opt_s(e, "s")?);
            let r = md_row(t, Path::new(get(e, "table")?), src, q, alpha, s)?;
            let th = match theory_value(t, Path::new(get(e, "thtable")?), route, tq, alpha, s, false) {
                Ok(v) => v,
                Err(_) => theory_value(t, Path::new(get(e, "thtable")?), route, tq, alpha, s, true)?,
            };
            let z = (r.value - th) / r.stderr.ok_or("row has no stderr")?;
            shown_matches(e, if e.attrs.contains_key("abs") { z.abs() } else { z })
        }
        "reldiff" => {
            let (q, alpha) = (get(e, "q")?, getf(e, "alpha")?);
            let a = theory_value(t, Path::new(get(e, "table")?), get(e, "src")?, q, alpha, opt_s(e, "s")?, false)?;
            let b = theory_value(t, Path::new(get(e, "reftable")?), get(e, "ref")?, q, alpha, opt_s(e, "refs")?, false)?;
            shown_matches(e, 100.0 * (a / b - 1.0))
        }
        "mdrel" => {
            let (table, q, alpha) = (Path::new(get(e, "table")?), get(e, "q")?, getf(e, "alpha")?);
            let a = md_row(t, table, get(e, "src")?, q, alpha, None)?;
            let b = md_row(t, table, get(e, "ref")?, q, alpha, None)?;
            shown_matches(e, 100.0 * (a.value / b.value - 1.0))
        }
        "theory" => {
            let route = theory::Route::from_name(get(e, "route")?).ok_or("unknown route")?;
            let q = theory::Quantity::from_name(get(e, "q")?).ok_or("unknown theory quantity")?;
            let cond = theory::Conditions { density: getf(e, "density")?, shear_rate: getf(e, "shear")? };
            let v = theory::evaluate(route, getf(e, "alpha")?, q, None, &cond)
                .map_err(|x| x.to_string())?
                .ok_or("the theory gives no value")?;
            shown_matches(e, v)
        }
        "mdth" => {
            let (q, tq, route, src, alpha) = (get(e, "q")?, get(e, "tq")?, get(e, "route")?, get(e, "src")?, getf(e, "alpha")?);
            let r = md_row(t, Path::new(get(e, "table")?), src, q, alpha, None)?;
            let th = theory_value(t, Path::new(get(e, "thtable")?), route, tq, alpha, None, false)?;
            shown_matches(e, r.value - th)
        }
        "zsrc" => {
            let (table, q, alpha) = (Path::new(get(e, "table")?), get(e, "q")?, getf(e, "alpha")?);
            let a = md_row(t, table, get(e, "src")?, q, alpha, None)?;
            let b = md_row(t, table, get(e, "ref")?, q, alpha, None)?;
            let se = (a.stderr.ok_or("row has no stderr")?.powi(2) + b.stderr.ok_or("row has no stderr")?.powi(2)).sqrt();
            shown_matches(e, (a.value - b.value) / se)
        }
        "alpha" | "s" => shown_matches(e, getf(e, "value")?),
        "timing" => {
            let f = get(e, "file")?;
            let text = std::fs::read_to_string(f).map_err(|x| format!("{f}: {x}"))?;
            let mut all = provenance::parse_timings(&text)?;
            // only the records the page was rendered from (later runs append to the file)
            let rows: usize = get(e, "rows")?.parse().map_err(|_| "bad data-rows")?;
            if rows > all.len() {
                return Err(format!("{f}: the page read {rows} timing records, the file has {}", all.len()));
            }
            all.truncate(rows);
            let stage = get(e, "stage")?;
            let (last, _) = provenance::latest(&all)
                .into_iter()
                .find(|(x, _)| x.stage == stage)
                .ok_or_else(|| format!("no stage {stage} in {f}"))?;
            let scale = match e.attrs.get("scale") {
                Some(x) => x.parse::<f64>().map_err(|_| "bad data-scale")?,
                None => 1.0,
            };
            shown_matches(e, last.seconds / scale)
        }
        "blake3" => {
            let f = get(e, "file")?;
            let h = blake3::hash(&std::fs::read(f).map_err(|x| format!("{f}: {x}"))?).to_hex().to_string();
            if e.inner.trim() == h {
                Ok(())
            } else {
                Err(format!("{f}: page says {} but the file hashes to {h}", e.inner.trim()))
            }
        }
        "verdict" => {
            let s_range = match (opt_s(e, "smin")?, opt_s(e, "smax")?) {
                (None, None) => None,
                (lo, hi) => Some((lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY))),
            };
            let p = Pairing {
                source: get(e, "src")?.into(),
                quantity: get(e, "q")?.into(),
                th_quantity: get(e, "tq")?.into(),
                route: get(e, "route")?.into(),
                alpha: opt_s(e, "alpha")?,
                s_range,
            };
            let red = t.reduced(Path::new(get(e, "table")?))?.clone();
            let th = t.theory(Path::new(get(e, "thtable")?))?.clone();
            let reps = match e.attrs.get("jktable") {
                Some(j) => Some(t.replicates(Path::new(j))?.clone()),
                None => None,
            };
            let tol = tolerance_of(e)?;
            let c = compare::compare(&red, &th, &p);
            let sc = c.score(reps.as_deref(), tol)?.ok_or("no point can be scored")?;
            check_score(e, &sc)?;
            if let Some(claim) = e.attrs.get("claim") {
                let agrees = match claim.as_str() {
                    "agrees" => true,
                    "deviates" => false,
                    other => return Err(format!("unknown claim `{other}`")),
                };
                let o = compare::claim_outcome(agrees, sc.verdict, &c.point_verdicts(tol));
                if get(e, "outcome")? != o.name() || !e.inner.contains(o.name()) {
                    return Err(format!("page says the claim {}, the tables give `{}`", get(e, "outcome")?, o.name()));
                }
            }
            Ok(())
        }
        "sources" => {
            let red = t.reduced(Path::new(get(e, "table")?))?.clone();
            let c = compare::compare_sources(&red, get(e, "q")?, get(e, "src")?, get(e, "ref")?);
            let sc = c.score(None, tolerance_of(e)?)?.ok_or("no α with both sources")?;
            check_score(e, &sc)
        }
        other => Err(format!("unknown data-kind `{other}`")),
    }
}

fn tolerance_of(e: &Element) -> Result<f64, String> {
    let tol = getf(e, "tol")?;
    if tol.is_finite() && tol > 0.0 && tol < 1.0 { Ok(tol) } else { Err(format!("data-tol {tol} is not a fraction in (0, 1)")) }
}

fn close_to(shown: f64, truth: f64) -> bool {
    shown == truth || (shown - truth).abs() <= 1e-9 * truth.abs().max(shown.abs())
}

/// A judgement's stated numbers and text against the recomputed score.
fn check_score(e: &Element, sc: &Score) -> Result<(), String> {
    let v = sc.verdict.name();
    if get(e, "verdict")? != v {
        return Err(format!("page says `{}`, the tables give `{v}`", get(e, "verdict")?));
    }
    let points: usize = get(e, "points")?.parse().map_err(|_| "bad data-points")?;
    let (p, chi2, size) = (getf(e, "p")?, getf(e, "chi2")?, getf(e, "size")?);
    if points != sc.significance.points
        || !close_to(p, sc.significance.p_value)
        || !close_to(chi2, sc.significance.chi2)
        || !close_to(size, sc.size)
    {
        return Err(format!(
            "page states {points} points, p = {p}, chi2 = {chi2}, size = {size}; the tables give {}, {}, {}, {}",
            sc.significance.points, sc.significance.p_value, sc.significance.chi2, sc.size
        ));
    }
    let mut shown = vec![v.to_string(), format!("${}$", p_formula(sc.significance.p_value)), pct(sc.size)];
    if e.inner.contains("largest deviation") {
        shown.push(significance_text(sc));
        shown.push(size_text(sc));
    }
    for s in shown {
        if !e.inner.contains(&s) {
            return Err(format!("the text does not show `{s}`: {}", e.inner));
        }
    }
    Ok(())
}

/// `href`/`src` values of the page.
fn links(html: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for key in [" href=\"", " src=\""] {
        let mut pos = 0;
        while let Some(i) = html[pos..].find(key) {
            let s = pos + i + key.len();
            let e = s + html[s..].find('"').unwrap_or(0);
            out.push((s, unescape(&html[s..e])));
            pos = e;
        }
    }
    out
}

fn check_link(html: &str, page_dir: &Path, l: &str) -> Result<bool, String> {
    if let Some(rest) = l.strip_prefix("data:") {
        let (meta, payload) = rest.split_once(',').ok_or("data URI without a comma")?;
        let bytes = if meta.ends_with(";base64") { base64::decode(payload)? } else { payload.as_bytes().to_vec() };
        if bytes.is_empty() {
            return Err("empty data URI".into());
        }
        if meta.starts_with("image/svg+xml") {
            let head = String::from_utf8_lossy(&bytes[..bytes.len().min(512)]).to_string();
            if !head.contains("<svg") {
                return Err("SVG data URI does not contain <svg".into());
            }
        }
        return Ok(true);
    }
    if let Some(id) = l.strip_prefix('#') {
        return if html.contains(&format!(" id=\"{id}\"")) { Ok(false) } else { Err(format!("anchor #{id} has no element")) };
    }
    if l.starts_with("http://") || l.starts_with("https://") || l.starts_with("mailto:") {
        return Ok(false);
    }
    let p = page_dir.join(l.split('#').next().unwrap_or(l));
    if p.exists() { Ok(false) } else { Err(format!("local link {} does not exist", p.display())) }
}

/// Digits in a data table that are not inside a checked span (headers and captions excepted).
fn untagged_numbers(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut pos = 0;
    while let Some(i) = html[pos..].find("<table class=\"data") {
        let s = pos + i;
        let e = s + html[s..].find("</table>").unwrap_or(html.len() - s);
        let mut t = html[s..e].to_string();
        for (open, close) in [
            ("<span class=\"num\"", "</span>"),
            ("<th", "</th>"),
            ("<caption", "</caption>"),
            ("<code", "</code>"),
            ("<td class=\"l\" data-kind=", "</td>"),
        ] {
            while let Some(a) = t.find(open) {
                let b = a + t[a..].find(close).map(|x| x + close.len()).unwrap_or(t.len() - a);
                t.replace_range(a..b, " ");
            }
        }
        let plain = strip_tags(&t);
        if plain.chars().any(|c| c.is_ascii_digit()) {
            out.push(format!("table at byte {s}: untagged text `{}`", plain.split_whitespace().collect::<Vec<_>>().join(" ")));
        }
        pos = e;
    }
    out
}

/// Checks `html` (the page in `page_dir`); paths in data attributes are resolved against the
/// current directory, as the renderer wrote them. Returns every failure, not only the first.
pub fn check(html: &str, page_dir: &Path) -> Result<Summary, Vec<String>> {
    let mut errors = Vec::new();
    let mut sum = Summary { bytes: html.len(), ..Default::default() };
    if let Some(i) = html.find("{{") {
        errors.push(format!("placeholder left at byte {i}: `{}`", &html[i..(i + 60).min(html.len())]));
    }
    if html.contains("}}") && !html.contains("{{") {
        // a half-substituted directive would leave its closing braces
        errors.push("stray `}}` in the page".into());
    }
    let mut t = Tables::default();
    for e in tagged(html) {
        let kind = e.attrs.get("kind").cloned().unwrap_or_default();
        match check_element(&mut t, &e) {
            Ok(()) => *sum.by_kind.entry(kind).or_default() += 1,
            Err(m) => {
                errors.push(format!("byte {} ({kind} {}): {m}", e.offset, e.attrs.get("q").map(String::as_str).unwrap_or("")))
            }
        }
    }
    for (at, l) in links(html) {
        match check_link(html, page_dir, &l) {
            Ok(true) => sum.data_uris += 1,
            Ok(false) => sum.links += 1,
            Err(m) => errors.push(format!("link at byte {at}: {m}")),
        }
    }
    errors.extend(untagged_numbers(html));
    if errors.is_empty() { Ok(sum) } else { Err(errors) }
}

/// Checks a page on disk against its inputs as `opts` names them: it must equal what
/// [`super::render`] makes of them now (reading the timing records the page was built from), pass
/// [`check`], and hold tagged numbers and figures.
pub fn check_against_inputs(html: &str, page_dir: &Path, opts: &Options) -> Result<Summary, Vec<String>> {
    let elements = tagged(html);
    if elements.is_empty() {
        return Err(vec![format!("not a page of this report: no tagged number in its {} bytes", html.len())]);
    }
    let timing_rows = match elements.iter().find(|e| e.attrs.get("kind").is_some_and(|k| k == "timing")) {
        Some(e) => match e.attrs.get("rows").map(|r| r.parse::<usize>()) {
            Some(Ok(n)) => Some(n),
            _ => return Err(vec![format!("byte {}: a timing without a valid data-rows", e.offset)]),
        },
        None => None,
    };
    let fresh = super::render(&Options { timing_rows, allow_missing: false, ..opts.clone() })
        .map_err(|e| vec![format!("cannot render the page from its inputs ({}): {e}", opts.data.display())])?;
    if fresh.html != html {
        return Err(vec![first_difference(html, &fresh.html)]);
    }
    let sum = check(html, page_dir)?;
    if sum.by_kind.values().sum::<usize>() == 0 || sum.data_uris == 0 {
        return Err(vec![format!(
            "the page holds {:?} checked numbers and {} figures: nothing to check",
            sum.by_kind, sum.data_uris
        )]);
    }
    Ok(sum)
}

/// Where `page` first differs from `fresh`, with some text of each around it.
fn first_difference(page: &str, fresh: &str) -> String {
    let mut at = page.bytes().zip(fresh.bytes()).take_while(|(a, b)| a == b).count();
    while !page.is_char_boundary(at) || !fresh.is_char_boundary(at) {
        at -= 1;
    }
    let around = |s: &str| {
        let mut lo = at.saturating_sub(60);
        while !s.is_char_boundary(lo) {
            lo -= 1;
        }
        let mut hi = (at + 60).min(s.len());
        while !s.is_char_boundary(hi) {
            hi += 1;
        }
        s[lo..hi].replace('\n', " ")
    };
    format!(
        "the page is not what its inputs render to (page {} bytes, fresh render {} bytes); first difference at byte {at}:\n  \
        page:  …{}…\n  fresh: …{}…",
        page.len(),
        fresh.len(),
        around(page),
        around(fresh)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_tagged_elements_and_attributes() {
        let h = concat!(
            r#"<p>x <span class="num" data-kind="alpha" data-dp="2" data-value="0.8">0.80</span> and "#,
            r#"<li data-kind="verdict" data-k="3">a <b>3/4</b></li></p>"#
        );
        let els = tagged(h);
        assert_eq!(els.len(), 2);
        assert_eq!(els[0].attrs["value"], "0.8");
        assert_eq!(els[0].inner, "0.80");
        assert_eq!(els[1].inner, "a 3/4");
        let mut t = Tables::default();
        assert!(check_element(&mut t, &els[0]).is_ok());
        let bad = Element { inner: "0.81".into(), ..els[0].clone() };
        assert!(check_element(&mut t, &bad).is_err());
    }

    #[test]
    fn formulas_read_back_as_their_source_unless_edited() {
        let m = super::super::math::mathml(r"\chi^2 = 4.1", false);
        let html = format!("<li>a {m}, <b>b</b> &lt; c</li>");
        assert_eq!(strip_tags(&html), r"a $\chi^2 = 4.1$, b < c");
        let edited = html.replacen("<mn>4.1</mn>", "<mn>4.7</mn>", 1);
        assert_ne!(edited, html, "the formula has a number to edit");
        assert_eq!(strip_tags(&edited), "a $?$, b < c");
        let s_lt = super::super::math::mathml("s<t", true);
        assert_eq!(strip_tags(&s_lt), "$s<t$");
    }

    #[test]
    fn links_and_untagged_numbers() {
        let h = "<a href=\"#x\">x</a><p id=\"x\"></p><img src=\"data:image/svg+xml;base64,PHN2Zy8+\"><a href=\"#nope\"></a>\
                 <table class=\"data\"><tr><th>B22</th><td>1.5</td></tr></table>";
        let errs = check(h, Path::new(".")).unwrap_err();
        assert!(errs.iter().any(|e| e.contains("#nope")), "{errs:?}");
        assert!(errs.iter().any(|e| e.contains("untagged text `1.5`")), "{errs:?}");
        assert_eq!(errs.len(), 2, "{errs:?}");
        assert!(check("<p>{{value x}}</p>", Path::new(".")).unwrap_err()[0].contains("placeholder"));
        assert!(check("<img src=\"data:image/png;base64,@@@@\">", Path::new(".")).is_err());
    }
}
