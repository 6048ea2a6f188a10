//! The report on synthetic tables and figures in a temporary directory (the real configs and
//! `paper/report.md`, made-up numbers whose z-scores are known), so it runs without the pipeline's
//! output. Every check of `report::check` must pass on the page, and fail once the page or a
//! table is tampered with.

use pipeline::config::{Figures, Profile};
use pipeline::report::{self, Options, ReportError, check};
use pipeline::table::{self, ReducedRow, ReplicateRow, TheoryRow};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}

fn route_k(route: &str) -> f64 {
    match route {
        "paper" => 1.0,
        "exact" => 1.1,
        "printed" => 1.4,
        _ => 2.0,
    }
}

fn qhash(q: &str) -> f64 {
    q.bytes().map(f64::from).sum::<f64>() % 7.0
}

/// Synthetic theory: smooth in alpha and s, different for each route.
fn theory_value(route: &str, q: &str, alpha: f64, s: Option<f64>) -> f64 {
    let k = route_k(route);
    match s {
        None => 1.0 + 0.1 * qhash(q) + k * (1.0 - alpha),
        Some(s) => {
            let rate = 0.2 + 0.05 * qhash(q) + 0.02 * k;
            let amp = if q.ends_with("_norm") { 1.0 } else { 1.3 };
            amp * (-rate * s).exp()
        }
    }
}

/// The z-score the synthetic MD is given against the `paper` route (`i`: index of α or of the lag).
fn target_z(q: &str, alpha: f64, i: usize) -> f64 {
    match q {
        "c4" | "c2cy2" => 6.0,                                   // resolved and > 3 % everywhere: differs
        "B24_0" if alpha < 0.8 => 8.0,                           // off at strong inelasticity only: differs
        "B33_0" if alpha < 0.7 => 8.0,                           // off at two alphas: an "agrees" claim holds in part
        "B34_0" => 4.0,                                          // resolved but 2.8 %: close
        "B33_s_norm" if alpha < 0.85 && i > 0 && i < 10 => 10.0, // off at short s only: differs
        _ => 0.9 * ((i as f64) * 1.7).sin(),                     // within noise: agrees
    }
}

/// Jackknife replicates of the two-time value `row` (at lag index `lag`) from its `n_traj`
/// trajectories whose stderr is exactly the row's: pseudo-random deviations, centred and scaled,
/// independent between lags.
fn replicates(row: &ReducedRow, lag: usize) -> Vec<ReplicateRow> {
    let (source, q, alpha) = (row.source.as_str(), row.quantity.as_str(), row.alpha);
    let (s, v, err) = (row.s.expect("a two-time row"), row.value, row.stderr.expect("a stderr"));
    let groups = row.n_traj as usize;
    let g = groups as f64;
    let u: Vec<f64> = (0..groups).map(|k| ((k * 7919 + lag * 104_729 + k * lag * 31) % 1000) as f64 / 500.0 - 1.0).collect();
    let mean = u.iter().sum::<f64>() / g;
    let ss = (u.iter().map(|x| (x - mean).powi(2)).sum::<f64>() * (g - 1.0) / g).sqrt();
    u.iter()
        .enumerate()
        .map(|(k, x)| ReplicateRow {
            source: source.into(),
            alpha,
            quantity: q.into(),
            s,
            group: k as i64,
            value: if err > 0.0 { v + (x - mean) * err / ss } else { v },
        })
        .collect()
}

struct Fixture {
    dir: PathBuf,
    opts: Options,
}

impl Drop for Fixture {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn fixture(name: &str) -> Fixture {
    let dir = std::env::temp_dir().join(format!("usf-report-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let figdir = dir.join("figures");
    std::fs::create_dir_all(&figdir).unwrap();
    for e in std::fs::read_dir(repo().join("figures")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            std::fs::copy(&p, figdir.join(p.file_name().unwrap())).unwrap();
        }
    }
    let figs = Figures::load(&figdir).unwrap();
    let out = dir.join("figures/out");
    std::fs::create_dir_all(&out).unwrap();
    for f in &figs.figures {
        if let Some(t) = &f.theory {
            let mut rows = Vec::new();
            for r in &t.routes {
                for q in &t.quantities {
                    for &a in &t.alpha {
                        let ss: Vec<Option<f64>> =
                            if q.needs_time() { t.s.iter().map(|&s| Some(s)).collect() } else { vec![None] };
                        for s in ss {
                            rows.push(TheoryRow {
                                route: r.name().into(),
                                alpha: a,
                                quantity: q.name().into(),
                                s,
                                value: theory_value(r.name(), q.name(), a, s),
                            });
                        }
                    }
                }
            }
            table::write_theory(&rows, &dir.join("data/theory").join(&t.name)).unwrap();
        }
        if let Some(spec) = &f.reduced {
            let mut rows = Vec::new();
            let mut reps = Vec::new();
            for run in &f.runs {
                let run = figs.runs.resolve(run, Profile::Quick).unwrap();
                // each run's series under its own source name, as `reduce` writes it
                let source = run.source.clone();
                for (i, &a) in run.alpha.iter().enumerate() {
                    if spec.alpha.as_ref().is_some_and(|l| !l.iter().any(|x| (x - a).abs() < 1e-12)) {
                        continue;
                    }
                    for q in &spec.quantities {
                        let q = q.name();
                        let e = 0.01;
                        if q.contains("_s") {
                            // an irregular lag grid (measured v_s), one lag beyond the theory's s range
                            for l in 0..=242 {
                                let s = l as f64 * 0.1037;
                                let (v, err) = if l == 0 && q.ends_with("_norm") {
                                    (1.0, 0.0)
                                } else {
                                    (theory_value("paper", q, a, Some(s)) + target_z(q, a, l) * e, e)
                                };
                                let row = ReducedRow {
                                    source: source.clone(),
                                    alpha: a,
                                    quantity: q.into(),
                                    s: Some(s),
                                    value: v,
                                    stderr: Some(err),
                                    n_traj: 16,
                                };
                                reps.extend(replicates(&row, l));
                                rows.push(row);
                            }
                        } else {
                            let v = theory_value("paper", q, a, None) + target_z(q, a, i) * e;
                            rows.push(ReducedRow {
                                source: source.clone(),
                                alpha: a,
                                quantity: q.into(),
                                s: None,
                                value: v,
                                stderr: Some(e),
                                n_traj: 16,
                            });
                        }
                    }
                    // the steady state, written by reduce for every (source, alpha)
                    for (k, q) in ["T_s", "Pxy_s", "Pyy_s", "nu_s"].into_iter().enumerate() {
                        rows.push(ReducedRow {
                            source: source.clone(),
                            alpha: a,
                            quantity: q.into(),
                            s: None,
                            value: 0.5 + k as f64 + 0.1 * a + if source == "md" { 0.02 } else { 0.0 },
                            stderr: Some(0.001),
                            n_traj: 16,
                        });
                    }
                    // the correlation parts C_ij = B_ij(0) - moment, also written for every (source, alpha)
                    for (k, q) in ["C22", "C23", "C24", "C33", "C34", "C44"].into_iter().enumerate() {
                        rows.push(ReducedRow {
                            source: source.clone(),
                            alpha: a,
                            quantity: q.into(),
                            s: None,
                            value: theory_value("paper", q, a, None) + 0.01 * target_z(q, a, i + k),
                            stderr: Some(0.01),
                            n_traj: 16,
                        });
                    }
                    rows.push(ReducedRow {
                        source: source.clone(),
                        alpha: a,
                        quantity: "n_unstable".into(),
                        s: None,
                        value: (i % 2) as f64,
                        stderr: None,
                        n_traj: 16,
                    });
                }
            }
            table::write_reduced(&rows, &dir.join("data/reduced").join(&spec.name)).unwrap();
            if !reps.is_empty() {
                table::write_replicates(&reps, &dir.join("data/reduced").join(&spec.name)).unwrap();
            }
        }
        let svg = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"><title>{}</title><rect width=\"10\" \
            height=\"10\"/></svg>",
            f.name
        );
        std::fs::write(out.join(format!("{}.svg", f.name)), svg).unwrap();
        std::fs::write(out.join(format!("{}.csv", f.name)), "series,x,y,yerr\na/md:q,0.8,1.0,0.01\n").unwrap();
        std::fs::write(out.join(format!("{}.caption.md", f.name)), format!("# {}: synthetic\n\nCaption.\n", f.name)).unwrap();
    }
    std::fs::create_dir_all(dir.join("data/provenance")).unwrap();
    std::fs::write(
        dir.join("data/provenance/timings.tsv"),
        "predict\t3.5\t0\nsimulate-paper\t612.25\t0\nreduce-paper\t40\t0\nsimulate-paper\t598.5\t0\npaper-quick\t2.7\t1\n",
    )
    .unwrap();
    let opts = Options {
        src: repo().join("paper/report.md"),
        errata: repo().join("paper/errata.md"),
        data: dir.join("data"),
        figures_dir: figdir,
        figures_out: out,
        profile: Profile::Quick,
        allow_missing: false,
        repo: dir.clone(),
        timing_rows: None,
    };
    Fixture { dir, opts }
}

/// The verdict (`data-verdict`) of the `<li data-kind="verdict" …>` comparing q with route's tq.
fn verdict_of(html: &str, q: &str, tq: &str, route: &str) -> String {
    let needle = format!("data-q=\"{q}\" data-tq=\"{tq}\" data-route=\"{route}\"");
    let tag = html
        .match_indices("<li data-kind=\"verdict\"")
        .map(|(i, _)| &html[i..i + html[i..].find('>').unwrap()])
        .find(|t| t.contains(&needle))
        .unwrap_or_else(|| panic!("no verdict for {needle}"));
    let v = tag.find("data-verdict=\"").unwrap() + 14;
    tag[v..v + tag[v..].find('"').unwrap()].to_string()
}

/// The outcome (`data-outcome`) of the first claim about MD `q` against the paper route.
fn claim_of(html: &str, q: &str) -> String {
    let needle = format!("data-src=\"md\" data-q=\"{q}\" data-tq=\"{q}\" data-route=\"paper\"");
    let tag = html
        .match_indices("<li data-kind=\"verdict\"")
        .map(|(i, _)| &html[i..i + html[i..].find('>').unwrap()])
        .find(|t| t.contains(&needle) && t.contains("data-outcome"))
        .unwrap_or_else(|| panic!("no claim for {needle}"));
    let v = tag.find("data-outcome=\"").unwrap() + 14;
    tag[v..v + tag[v..].find('"').unwrap()].to_string()
}

/// Greek letters, sub- and superscript characters and other symbols that stand for typeset
/// mathematics, where they occur in a page's text outside `<math>`, `<code>`, `<style>` and tags
/// (attributes included), each with some text around it.
fn unicode_math_outside_formulas(html: &str) -> Vec<String> {
    const STAND_INS: &str = "αβγδεζηθλμνξπρστφχψωΔΛΣΩ²³⁴⁻₀₁₂₃₄ᵢⱼ⟨⟩≤≥≈√∞∑∫";
    let mut text = String::new();
    let mut rest = html;
    while let Some(i) = rest.find('<') {
        text.push_str(&rest[..i]);
        let skip = ["math", "code", "style", "title"]
            .iter()
            .find(|t| rest[i + 1..].starts_with(**t) && rest[i + 1 + t.len()..].starts_with([' ', '>']));
        let end = match skip {
            Some(t) => rest[i..].find(&format!("</{t}>")).map(|e| i + e + t.len() + 3),
            None => rest[i..].find('>').map(|e| i + e + 1),
        };
        text.push(' ');
        rest = &rest[end.unwrap_or(rest.len())..];
    }
    text.push_str(rest);
    let chars: Vec<char> = text.chars().collect();
    (0..chars.len())
        .filter(|&k| STAND_INS.contains(chars[k]))
        .map(|k| chars[k.saturating_sub(30)..(k + 30).min(chars.len())].iter().collect())
        .collect()
}

#[test]
fn synthetic_report_renders_and_passes_its_own_check() {
    let fx = fixture("ok");
    let page = report::render(&fx.opts).unwrap();
    let html = &page.html;
    assert!(page.missing.is_empty());
    assert_eq!(
        page.sections,
        [
            "How to read this report",
            "The system and the statistics",
            "Theory: equations, routes and errata",
            r"Figure 1: $B_{22}(0)$ against $\alpha$",
            "Figure 2: the other elements of $B(0)$",
            "Figure 3: the one-particle moments",
            "Figure 4: $B_{22}(0)$ and $B_{24}(0)$ with BGK moments",
            "Figure 5: decay of $B_{22}(s)/B_{22}(0)$",
            "Figure 6: decay of $B_{33}(s)/B_{33}(0)$",
            "Figure 7: the common long-time decay",
            "The steady state",
            "The Boltzmann-level diagnosis",
            "Conclusions",
            "Provenance",
            "For reviewers: rerunning and comparing",
            "Appendix: paper/errata.md",
        ]
    );
    assert_eq!(html.matches("src=\"data:image/svg+xml;base64,").count(), 7);
    assert!(!html.contains("{{"));
    // every equation is typeset: no Unicode stand-in for one in the text outside formulas and code
    let stand_ins = unicode_math_outside_formulas(html);
    assert!(stand_ins.is_empty(), "Unicode mathematics outside <math>: {stand_ins:#?}");
    assert_eq!(unicode_math_outside_formulas("<p>B₂(0) and <code>α</code> <math>α</math></p>").len(), 1);
    let sum = check::check(html, &fx.dir).unwrap_or_else(|e| panic!("{}", e.join("\n")));
    // kept for looking at (not an input of any test)
    let keep = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report-synthetic.html");
    std::fs::write(&keep, html).unwrap();
    println!("synthetic page: {} ({} bytes)", keep.display(), html.len());
    println!("synthetic page: {} bytes, {:?}, {} data URIs, {} links", sum.bytes, sum.by_kind, sum.data_uris, sum.links);
    assert!(sum.by_kind["value"] > 300 && sum.by_kind["z"] > 300 && sum.by_kind["verdict"] >= 20, "{:?}", sum.by_kind);
    assert_eq!(sum.by_kind["timing"], 2 + 2 * 4, "two inline stage times, four table rows of seconds and minutes");
    // `paper` runs inside `scripts/timed`, which appends its own line after the page is written:
    // the check reads the records the page was rendered from (after an earlier failed run, the
    // page shows that failure and the check must not see the new success instead)
    let tsv = fx.opts.data.join("provenance/timings.tsv");
    let mut t = std::fs::read_to_string(&tsv).unwrap();
    t.push_str("paper-quick\t2.2\t0\n");
    std::fs::write(&tsv, t).unwrap();
    check::check(html, &fx.dir).unwrap_or_else(|e| panic!("after the stage's own line: {}", e.join("\n")));
    assert!(sum.by_kind["sources"] >= 6, "the diagnosis compares MD with DSMC: {:?}", sum.by_kind);
    // The verdicts follow the deviations the synthetic MD was built with.
    assert_eq!(verdict_of(html, "c4", "c4", "paper"), "differs");
    assert_eq!(verdict_of(html, "B24_0", "B24_0", "paper"), "differs"); // 8 sigma, 4.8 %, at 4 of 9 alphas
    assert_eq!(verdict_of(html, "B34_0", "B34_0", "paper"), "close"); // 4 sigma everywhere but 2.8 %
    assert_eq!(verdict_of(html, "B23_0", "B23_0", "paper"), "agrees");
    assert_eq!(verdict_of(html, "B22_0", "B22_0", "printed"), "differs"); // the route differs by 0.4 (1 − α)
    // a curve off at short s only: resolved through the lag covariance, 10 % of B(0)
    assert_eq!(verdict_of(html, "B33_s_norm", "B33_s_norm", "paper"), "differs");
    // the claims: B33_0 "agrees" holds in part (off at α = 0.60, 0.65), B34_0 "agrees" holds (close)
    assert!(claim_of(html, "B33_0") == "holds in part" && claim_of(html, "B34_0") == "holds", "{}", claim_of(html, "B33_0"));
    let c = html.find("<ul class=\"conclusions\">").expect("conclusions");
    assert!(html[c..].contains("data-q=\"B33_0\""), "every claim is gathered in the conclusions");
    // The longest successful run of a stage is shown (its cost from scratch), not a later,
    // shorter (e.g. cached) rerun.
    assert!(html.contains("data-stage=\"simulate-paper\" data-rows=\"5\">612</span>"), "longest simulate time");
    assert!(
        !html.contains("data-stage=\"simulate-paper\" data-rows=\"5\">599</span>"),
        "a shorter rerun must not hide the full run"
    );
}

#[test]
fn tampering_with_the_page_or_a_table_fails_the_check() {
    let fx = fixture("tamper");
    let html = report::render(&fx.opts).unwrap().html;
    // 1. a rendered number changed by one unit of its last decimal
    let i = html.find("data-kind=\"value\" data-dp=\"4\"").expect("a 4-decimal theory value");
    let open = i + html[i..].find('>').unwrap() + 1;
    let close = open + html[open..].find('<').unwrap();
    let shown = &html[open..close];
    let last = shown.chars().last().unwrap().to_digit(10).unwrap();
    let bumped = format!("{}{}", &shown[..shown.len() - 1], (last + 1) % 10);
    let bad = format!("{}{bumped}{}", &html[..open], &html[close..]);
    let errs = check::check(&bad, &fx.dir).unwrap_err();
    assert!(errs.iter().any(|e| e.contains("the table gives")), "{errs:?}");
    // 1b. the same for every kind of derived number: MD − DSMC (relative and z), MD − theory,
    // and a theory value computed when the page is built
    for kind in ["mdrel", "zsrc", "mdth", "theory"] {
        let i = html.find(&format!("data-kind=\"{kind}\"")).unwrap_or_else(|| panic!("a {kind} number"));
        let open = i + html[i..].find('>').unwrap() + 1;
        let close = open + html[open..].find('<').unwrap();
        let bad = format!("{}{}{}", &html[..open], "123.4", &html[close..]);
        let errs = check::check(&bad, &fx.dir).unwrap_err();
        assert!(errs.iter().any(|e| e.contains(&format!("({kind} ")) && e.contains("gives")), "{kind}: {errs:?}");
    }
    // ... and the MD − DSMC verdict of the diagnosis
    let i = html.find("data-kind=\"sources\"").expect("a diagnosis cell");
    let j = i + html[i..].find("data-verdict=\"").unwrap() + 14;
    let k = j + html[j..].find('"').unwrap();
    let other = if &html[j..k] == "differs" { "agrees" } else { "differs" };
    let bad = format!("{}{other}{}", &html[..j], &html[k..]);
    assert!(check::check(&bad, &fx.dir).unwrap_err().iter().any(|e| e.contains("(sources ") && e.contains("the tables give")));
    // 2. an untagged number slipped into a data table
    assert!(html.contains("<td>—</td>"), "a dash cell");
    let j = html.replacen("<td>—</td>", "<td>1.25</td>", 1);
    assert!(check::check(&j, &fx.dir).unwrap_err().iter().any(|e| e.contains("untagged")));
    // 3. a placeholder left over, and a corrupt image
    assert!(check::check(&html.replacen("</main>", "{{value x}}</main>", 1), &fx.dir).is_err());
    assert!(
        check::check(&html.replacen("base64,PHN2", "base64,P*N2", 1), &fx.dir).unwrap_err().iter().any(|e| e.contains("base64"))
    );
    // 4. a verdict edited by hand
    let v = html.replacen("data-verdict=\"differs\"", "data-verdict=\"agrees\"", 1);
    assert!(check::check(&v, &fx.dir).unwrap_err().iter().any(|e| e.contains("the tables give")));
    // ... its badge text, its p-value, or a claim's outcome
    let v = html.replacen("<span class=\"badge differs\">differs</span>", "<span class=\"badge differs\">agrees</span>", 1);
    assert!(check::check(&v, &fx.dir).unwrap_err().iter().any(|e| e.contains("does not show")));
    let v = html.replacen("data-outcome=\"holds in part\"", "data-outcome=\"holds\"", 1);
    assert!(check::check(&v, &fx.dir).unwrap_err().iter().any(|e| e.contains("the claim")));
    // ... or its typeset statistics: the chi-square's source, or the MathML a reader sees
    let at = html.find("data-kind=\"verdict\"").expect("a verdict");
    let chi = at + html[at..].find(r"\chi^2 = ").expect("a typeset chi-square") + r"\chi^2 = ".len();
    let bad = format!("{}9{}", &html[..chi], &html[chi..]);
    assert!(check::check(&bad, &fx.dir).unwrap_err().iter().any(|e| e.contains("does not show")), "annotation edited");
    let mn = at + html[at..].find("<mo>=</mo><mn>").expect("a typeset number") + "<mo>=</mo><mn>".len();
    let bad = format!("{}9{}", &html[..mn], &html[mn..]);
    assert!(check::check(&bad, &fx.dir).unwrap_err().iter().any(|e| e.contains("does not show")), "MathML edited");
    // 4b. the jackknife replicates replaced by another run's: the lag covariance no longer matches
    let jk = fx.opts.data.join("reduced/fig6.jackknife.parquet");
    let saved = std::fs::read(&jk).unwrap();
    let mut reps = table::read_replicates(&jk).unwrap();
    for r in reps.iter_mut() {
        r.value *= 1.0 + 1e-3 * (r.group as f64);
    }
    table::write_replicates(&reps, &fx.opts.data.join("reduced/fig6")).unwrap();
    assert!(check::check(&html, &fx.dir).unwrap_err().iter().any(|e| e.contains("stale or foreign")));
    std::fs::write(&jk, saved).unwrap();
    // 5. the table changes after the page was built: the page no longer matches it
    let p = fx.opts.data.join("reduced/fig2.parquet");
    let mut rows = table::read_reduced(&p).unwrap();
    for r in rows.iter_mut().filter(|r| r.quantity == "B33_0") {
        r.value += 0.05;
    }
    table::write_reduced(&rows, &p.with_extension("")).unwrap();
    let errs = check::check(&html, &fx.dir).unwrap_err();
    assert!(errs.iter().any(|e| e.contains("B33_0")), "{errs:?}");
    assert!(errs.iter().any(|e| e.contains("fig2.parquet: page says")), "the table's hash changed too: {errs:?}");
}

#[test]
fn missing_inputs_are_named_or_shown_in_a_warning_box() {
    let fx = fixture("missing");
    let svg = fx.opts.figures_out.join("fig3.svg");
    std::fs::remove_file(&svg).unwrap();
    std::fs::remove_file(fx.opts.data.join("reduced/fig5.parquet")).unwrap();
    std::fs::remove_file(fx.opts.data.join("reduced/fig5.csv")).unwrap();
    match report::render(&fx.opts) {
        Err(ReportError::Missing(m)) => {
            let all = m.join("\n");
            assert!(all.contains(&svg.display().to_string()), "{all}");
            assert!(all.contains("reduced/fig5.parquet"), "{all}");
        }
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("a page was rendered without fig3.svg"),
    }
    let page = report::render(&Options { allow_missing: true, ..fx.opts.clone() }).unwrap();
    let w = page.html.find("class=\"warning\"").expect("warning box");
    assert!(page.html[w..].contains(&svg.display().to_string()));
    assert_eq!(page.html.matches("src=\"data:image/svg+xml;base64,").count(), 6);
}

#[test]
fn a_template_error_names_the_line() {
    let fx = fixture("template");
    let src = fx.dir.join("bad.md");
    std::fs::write(&src, "# T\n\n## S\n\nok {{value B22_0 md 0.8}}\n\n{{value B22_0 nosuchroute 0.8}}\n").unwrap();
    let e = report::render(&Options { src: src.clone(), ..fx.opts.clone() }).err().expect("error").to_string();
    assert!(e.contains("line 7") && e.contains("nosuchroute"), "{e}");
    std::fs::write(&src, "# T\n\n{{tabel fig1}}\n").unwrap();
    let e = report::render(&Options { src, ..fx.opts.clone() }).err().expect("error").to_string();
    assert!(e.contains("unknown directive `tabel`"), "{e}");
}

/// `paper --check` on a page on disk: it must be what its inputs render to. Each forgery a hostile
/// user tried fails, as does an empty or foreign page and another data root; appended timing
/// records (a later stage's) do not.
#[test]
fn a_page_on_disk_must_be_what_its_inputs_render_to() {
    use pipeline::report::check::check_against_inputs;
    let fx = fixture("against");
    let html = report::render(&fx.opts).unwrap().html;
    let ok = |h: &str| check_against_inputs(h, &fx.dir, &fx.opts);
    let sum = ok(&html).unwrap_or_else(|e| panic!("{}", e.join("\n")));
    assert!(sum.by_kind["value"] > 300 && sum.data_uris >= 14, "{sum:?}");
    let fails = |h: &str, what: &str| {
        let e = ok(h).expect_err(what).join("\n");
        assert!(e.contains("first difference") || e.contains("not a page"), "{what}: {e}");
    };
    fails("", "an empty page");
    fails("<html>hello</html>", "a foreign page");
    // a point moved inside an embedded figure: one base64 character of an SVG changed
    let i = html.find("data:image/svg+xml;base64,").unwrap() + 40;
    let c = if &html[i..=i] == "A" { "B" } else { "A" };
    fails(&format!("{}{c}{}", &html[..i], &html[i + 1..]), "an embedded figure edited");
    // the embedded CSV of the plotted data
    let i = html.find("data:text/csv;base64,").unwrap() + 30;
    let c = if &html[i..=i] == "A" { "B" } else { "A" };
    fails(&format!("{}{c}{}", &html[..i], &html[i + 1..]), "the embedded CSV edited");
    // a tagged number turned into plain text (its span removed, the text kept)
    let open = html.find("<span class=\"num\" data-kind=\"value\"").unwrap();
    let gt = open + html[open..].find('>').unwrap() + 1;
    let close = gt + html[gt..].find("</span>").unwrap();
    let plain = format!("{}{}{}", &html[..open], &html[gt..close], &html[close + 7..]);
    fails(&plain, "a tagged number made plain text");
    // a caption's text
    let cap = html.find("Caption.").expect("a caption");
    fails(&format!("{}Caption, N = 2000.{}", &html[..cap], &html[cap + 8..]), "a caption edited");
    // another data root with other numbers
    let other = fixture("against-other");
    let p = other.opts.data.join("reduced/fig1.parquet");
    let mut rows = table::read_reduced(&p).unwrap();
    rows[0].value *= 1.01;
    table::write_reduced(&rows, &p.with_extension("")).unwrap();
    let e = check_against_inputs(&html, &fx.dir, &Options { data: other.opts.data.clone(), ..fx.opts.clone() }).unwrap_err();
    assert!(e.join("\n").contains("first difference"), "{e:?}");
    // a later stage appends its timing: the page still is what its records render to
    let tsv = fx.opts.data.join("provenance/timings.tsv");
    let mut t = std::fs::read_to_string(&tsv).unwrap();
    t.push_str("paper-quick\t2.2\t0\n");
    std::fs::write(&tsv, t).unwrap();
    ok(&html).unwrap_or_else(|e| panic!("after an appended timing: {}", e.join("\n")));
}

/// Two `plot` runs into one directory at once: both succeed, leave no temporary, and the files
/// are those of one run alone (each figure's set is staged under owned names, then renamed).
#[test]
fn concurrent_plots_into_one_directory_agree_with_one_plot() {
    let fx = fixture("plots");
    let plot = env!("CARGO_BIN_EXE_plot");
    let args = |out: &str| -> Vec<String> {
        ["--profile", "quick", "--no-png", "--data", "data", "--figures-dir", "figures", "--out", out]
            .iter()
            .map(|s| s.to_string())
            .collect()
    };
    let out = std::process::Command::new(plot).args(args("single")).current_dir(&fx.dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
        v.sort();
        v
    };
    let single = names(&fx.dir.join("single"));
    assert_eq!(single.len(), 7 * 3, "{single:?}");
    for attempt in 0..3 {
        let out = format!("shared{attempt}");
        let children: Vec<_> = (0..2)
            .map(|_| {
                std::process::Command::new(plot)
                    .args(args(&out))
                    .current_dir(&fx.dir)
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for c in children {
            let o = c.wait_with_output().unwrap();
            assert!(o.status.success(), "try {attempt}: {}", String::from_utf8_lossy(&o.stderr));
        }
        assert_eq!(names(&fx.dir.join(&out)), single, "try {attempt}: no temporary left");
        for n in &single {
            let (a, b) = (fx.dir.join("single").join(n), fx.dir.join(&out).join(n));
            assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap(), "try {attempt}: {n}");
        }
    }
    let bad = std::process::Command::new(plot).args(["--profile", "bogus"]).current_dir(&fx.dir).output().unwrap();
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success() && err.contains("unknown profile") && err.contains("paper, quick"), "{err}");
}

/// `check-figures` end to end: fresh figures equal to the references pass; a moved point fails
/// with the figure named and an overlay written; an SVG-only change fails in the quick profile;
/// a moved point within its error bar passes the paper profile's z-score rule and one far
/// outside fails; `--update` is the only way a reference changes.
#[test]
fn check_figures_passes_equal_figures_and_names_what_moved() {
    let fx = fixture("checkfig");
    let plot = env!("CARGO_BIN_EXE_plot");
    let check = env!("CARGO_BIN_EXE_check-figures");
    let run = |bin: &str, args: &[&str]| std::process::Command::new(bin).args(args).current_dir(&fx.dir).output().unwrap();
    let out = run(plot, &["--profile", "quick", "--no-png", "--data", "data", "--figures-dir", "figures", "--out", "fresh"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let cf = |profile: &str, extra: &[&str]| {
        let mut a = vec!["--profile", profile, "--fresh", "fresh", "--reference", "ref", "--figures-dir", "figures"];
        a.extend_from_slice(extra);
        run(check, &a)
    };
    let text = |o: &std::process::Output| format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    let o = cf("quick", &[]);
    assert!(!o.status.success() && text(&o).contains("no reference"), "{}", text(&o));
    let o = cf("quick", &["--update"]);
    assert!(o.status.success() && text(&o).contains("created"), "{}", text(&o));
    let o = cf("quick", &[]);
    assert!(o.status.success() && text(&o).matches("ok   fig").count() == 7, "{}", text(&o));

    // one plotted point moved by 1e-9 relative: the quick profile compares points exactly
    let csv = fx.dir.join("fresh/fig1.csv");
    let saved = std::fs::read_to_string(&csv).unwrap();
    let mut lines: Vec<String> = saved.lines().map(String::from).collect();
    let i = lines.iter().position(|l| l.starts_with("a/md:")).expect("an MD point");
    let mut f: Vec<String> = lines[i].split(',').map(String::from).collect();
    let y: f64 = f[2].parse().unwrap();
    let yerr: f64 = f[3].parse().unwrap();
    f[2] = format!("{}", y * (1.0 + 1e-9));
    lines[i] = f.join(",");
    std::fs::write(&csv, lines.join("\n") + "\n").unwrap();
    let o = cf("quick", &[]);
    assert!(!o.status.success() && text(&o).contains("FAIL fig1") && text(&o).contains("1 of 7 figures differ"), "{}", text(&o));
    assert!(fx.dir.join("fresh/diff/fig1.overlay.png").is_file(), "an overlay of what moved");
    // the paper profile's rule: within its error bar passes, 10 error bars off fails
    std::fs::create_dir_all(fx.dir.join("ref/paper")).unwrap();
    for e in std::fs::read_dir(fx.dir.join("ref/quick")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "csv") {
            std::fs::copy(&p, fx.dir.join("ref/paper").join(p.file_name().unwrap())).unwrap();
        }
    }
    assert!(cf("paper", &[]).status.success(), "a 1e-9 move is well inside the error bar");
    f[2] = format!("{}", y + 10.0 * yerr);
    lines[i] = f.join(",");
    std::fs::write(&csv, lines.join("\n") + "\n").unwrap();
    let o = cf("paper", &[]);
    assert!(!o.status.success() && text(&o).contains("FAIL fig1"), "{}", text(&o));
    std::fs::write(&csv, &saved).unwrap();

    // the same data with another SVG: a style or layout change, caught in the quick profile
    let svg = fx.dir.join("fresh/fig2.svg");
    let s = std::fs::read_to_string(&svg).unwrap();
    std::fs::write(&svg, s.replacen("</svg>", "<!-- restyled --></svg>", 1)).unwrap();
    let o = cf("quick", &[]);
    assert!(!o.status.success() && text(&o).contains("style or layout change"), "{}", text(&o));
    let reference = std::fs::read(fx.dir.join("ref/quick/fig2.svg")).unwrap();
    assert_ne!(reference, std::fs::read(&svg).unwrap(), "a failing check changes no reference");
}
