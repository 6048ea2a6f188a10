//! The text of a figure config (titles, captions, labels, tags) is Markdown with LaTeX
//! mathematics in `$…$`, the same notation as the report, which typesets it. A plot cannot
//! typeset, so [`for_plot`] turns the mathematics into the plot's own text: Greek letters and
//! symbols as Unicode, `−` for a minus, and `_{…}` / `^{…}` kept as the sub- and superscript
//! markup that [`rich`] splits for the renderer. [`plain`] is the same with the scripts as Unicode
//! characters where they exist (an image's alt text, a terminal).

/// The level of a run of a plot's text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Normal,
    Sub,
    Sup,
}

/// Splits `B_{ij}(0)`, `c^{2}`, `c_y` into runs of normal, subscript and superscript text (one
/// level deep; Unicode sub- and superscript characters need no markup).
pub fn rich(text: &str) -> Vec<(String, Level)> {
    let mut out: Vec<(String, Level)> = Vec::new();
    let mut cur = String::new();
    let mut it = text.chars().peekable();
    while let Some(c) = it.next() {
        let level = match c {
            '_' => Level::Sub,
            '^' => Level::Sup,
            _ => {
                cur.push(c);
                continue;
            }
        };
        let mut run = String::new();
        if it.peek() == Some(&'{') {
            it.next();
            for d in it.by_ref() {
                if d == '}' {
                    break;
                }
                run.push(d);
            }
        } else if let Some(d) = it.next() {
            run.push(d);
        }
        if !cur.is_empty() {
            out.push((std::mem::take(&mut cur), Level::Normal));
        }
        if !run.is_empty() {
            out.push((run, level));
        }
    }
    if !cur.is_empty() {
        out.push((cur, Level::Normal));
    }
    out
}

/// The LaTeX commands the configs use, with the character each is drawn as.
const COMMANDS: [(&str, &str); 20] = [
    ("alpha", "α"),
    ("beta", "β"),
    ("chi", "χ"),
    ("varepsilon", "ε"),
    ("epsilon", "ε"),
    ("lambda", "λ"),
    ("sigma", "σ"),
    ("phi", "φ"),
    ("pi", "π"),
    ("zeta", "ζ"),
    ("langle", "⟨"),
    ("rangle", "⟩"),
    ("times", "×"),
    ("le", "≤"),
    ("ge", "≥"),
    ("infty", "∞"),
    ("sqrt", "√"),
    ("mathrm", ""),
    (",", "\u{2009}"),
    (" ", " "),
];

/// Errors of [`for_plot`]: a command it does not know, or an unclosed `$`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TextError {
    #[error("`{text}`: unknown LaTeX command `\\{command}` in a plot label (known: {known})")]
    UnknownCommand { text: String, command: String, known: String },
    #[error("`{0}`: a `$` without its closing `$`")]
    Unclosed(String),
}

/// The mathematics of `s` (between `$`s) as the plot's text with `_{…}`/`^{…}` markup; text
/// outside `$` unchanged.
pub fn for_plot(s: &str) -> Result<String, TextError> {
    let mut out = String::with_capacity(s.len());
    let mut parts = s.split('$');
    out.push_str(parts.next().unwrap_or(""));
    let mut in_math = true;
    for part in parts {
        if in_math {
            out.push_str(&math(s, part)?);
        } else {
            out.push_str(part);
        }
        in_math = !in_math;
    }
    // an even number of `$`: the last part is text again
    if in_math { Ok(out) } else { Err(TextError::Unclosed(s.to_string())) }
}

/// One formula: commands to characters, braces that only group removed; spaces as LaTeX sets
/// them (none but around `=`, `≤`, `≥` and a binary `−` or `+`).
fn math(whole: &str, f: &str) -> Result<String, TextError> {
    let mut out = String::new();
    let mut it = f.chars().peekable();
    // depth of braces that group a script (`_{…}`), kept for the markup; others are dropped
    let mut script_braces = 0usize;
    let mut prev = ' ';
    while let Some(c) = it.next() {
        match c {
            '\\' => {
                let mut name = String::new();
                match it.peek() {
                    Some(&d) if !d.is_ascii_alphabetic() => {
                        name.push(d);
                        it.next();
                    }
                    _ => {
                        while let Some(&d) = it.peek().filter(|d| d.is_ascii_alphabetic()) {
                            name.push(d);
                            it.next();
                        }
                    }
                }
                let Some((_, ch)) = COMMANDS.iter().find(|(n, _)| *n == name) else {
                    return Err(TextError::UnknownCommand {
                        text: whole.to_string(),
                        command: name,
                        known: COMMANDS.iter().map(|(n, _)| format!("\\{n}")).collect::<Vec<_>>().join(" "),
                    });
                };
                if matches!(*ch, "≤" | "≥" | "×") {
                    out.push_str(&format!(" {ch} "));
                } else {
                    out.push_str(ch);
                }
                prev = ch.chars().last().unwrap_or(' ');
                // a space after a command name only ends the name
                if name.chars().all(|d| d.is_ascii_alphabetic()) && it.peek() == Some(&' ') {
                    it.next();
                }
                continue;
            }
            '{' if prev == '_' || prev == '^' => {
                script_braces += 1;
                out.push('{');
            }
            '}' if script_braces > 0 => {
                script_braces -= 1;
                out.push('}');
            }
            '{' | '}' => {}
            ' ' => continue,
            '=' | '<' | '>' => out.push_str(&format!(" {c} ")),
            '-' | '+' => {
                let sign = if c == '-' { '\u{2212}' } else { '+' };
                // binary after an operand, unary (no spaces) otherwise
                if prev.is_alphanumeric() || matches!(prev, ')' | '}' | '⟩') {
                    out.push_str(&format!(" {sign} "));
                } else {
                    out.push(sign);
                }
            }
            c => out.push(c),
        }
        prev = c;
    }
    Ok(out)
}

/// [`for_plot`] with the scripts written as Unicode sub- and superscript characters where every
/// character of a script has one (`B_{22}` → `B₂₂`), else left as markup.
pub fn plain(s: &str) -> Result<String, TextError> {
    let mut out = String::new();
    for (run, level) in rich(&for_plot(s)?) {
        let (mark, table): (char, &[(char, char)]) = match level {
            Level::Normal => {
                out.push_str(&run);
                continue;
            }
            Level::Sub => ('_', &SUBSCRIPTS),
            Level::Sup => ('^', &SUPERSCRIPTS),
        };
        let mapped: Option<String> = run.chars().map(|d| table.iter().find(|(a, _)| *a == d).map(|(_, b)| *b)).collect();
        match mapped {
            Some(m) => out.push_str(&m),
            None if run.chars().count() == 1 => out.push_str(&format!("{mark}{run}")),
            None => out.push_str(&format!("{mark}{{{run}}}")),
        }
    }
    Ok(out)
}

const SUBSCRIPTS: [(char, char); 13] = [
    ('0', '₀'),
    ('1', '₁'),
    ('2', '₂'),
    ('3', '₃'),
    ('4', '₄'),
    ('5', '₅'),
    ('6', '₆'),
    ('7', '₇'),
    ('8', '₈'),
    ('9', '₉'),
    ('i', 'ᵢ'),
    ('j', 'ⱼ'),
    ('\u{2212}', '₋'),
];
const SUPERSCRIPTS: [(char, char); 12] = [
    ('0', '⁰'),
    ('1', '¹'),
    ('2', '²'),
    ('3', '³'),
    ('4', '⁴'),
    ('5', '⁵'),
    ('6', '⁶'),
    ('7', '⁷'),
    ('8', '⁸'),
    ('9', '⁹'),
    ('\u{2212}', '⁻'),
    ('I', 'ᴵ'),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_splits_into_levels() {
        use Level::*;
        assert_eq!(rich("B_{ij}(0)"), vec![("B".into(), Normal), ("ij".into(), Sub), ("(0)".into(), Normal)]);
        assert_eq!(
            rich("⟨c²c_y^{2}⟩"),
            vec![("⟨c²c".into(), Normal), ("y".into(), Sub), ("2".into(), Sup), ("⟩".into(), Normal)]
        );
        assert_eq!(rich("α"), vec![("α".into(), Normal)]);
    }

    #[test]
    fn formulas_become_plot_text() {
        assert_eq!(for_plot("$B_{22}(0)$ against $\\alpha$").unwrap(), "B_{22}(0) against α");
        assert_eq!(for_plot("slope $-\\lambda_2$").unwrap(), "slope −λ_2");
        assert_eq!(for_plot("$\\langle c^2c_y^2\\rangle$").unwrap(), "⟨c^2c_y^2⟩");
        assert_eq!(for_plot("$\\langle c^4 \\rangle = 2 + \\varepsilon^2$").unwrap(), "⟨c^4⟩ = 2 + ε^2");
        assert_eq!(for_plot("$1 - \\varepsilon^2/4$, $0.5 \\le s$").unwrap(), "1 − ε^2/4, 0.5 ≤ s");
        assert_eq!(for_plot("$O(\\varepsilon^2)$, $\\alpha = 0.80$").unwrap(), "O(ε^2), α = 0.80");
        assert_eq!(for_plot("$\\mathrm{MD}/\\mathrm{DSMC}$").unwrap(), "MD/DSMC");
        assert_eq!(for_plot("no math - here").unwrap(), "no math - here");
        assert!(matches!(for_plot("$\\nosuch x$"), Err(TextError::UnknownCommand { .. })));
        assert!(matches!(for_plot("$x"), Err(TextError::Unclosed(_))));
    }

    #[test]
    fn plain_text_uses_unicode_scripts() {
        assert_eq!(plain("$B_{22}(s)/B_{22}(0)$ at $\\alpha = 0.90$").unwrap(), "B₂₂(s)/B₂₂(0) at α = 0.90");
        assert_eq!(plain("$\\langle c^4\\rangle$ and $\\langle c^2c_y^2\\rangle$").unwrap(), "⟨c⁴⟩ and ⟨c²c_y²⟩");
        assert_eq!(plain("$P_{xy}$").unwrap(), "P_{xy}", "no Unicode subscript x: markup kept");
    }

    /// Every text of every figure config converts: no unknown command, no unclosed `$`.
    #[test]
    fn every_config_text_converts() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../figures");
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_none_or(|x| x != "toml") || p.file_name().is_some_and(|n| n == "runs.toml") {
                continue;
            }
            let t = std::fs::read_to_string(&p).unwrap();
            let v: toml::Value = toml::from_str(&t).unwrap();
            let mut texts = Vec::new();
            collect_strings(&v, &mut texts);
            for s in texts {
                let out = for_plot(&s).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                assert!(!out.contains('\\'), "{}: `{s}` leaves a backslash: {out}", p.display());
            }
        }
    }

    fn collect_strings(v: &toml::Value, out: &mut Vec<String>) {
        match v {
            toml::Value::String(s) => out.push(s.clone()),
            toml::Value::Array(a) => a.iter().for_each(|x| collect_strings(x, out)),
            toml::Value::Table(t) => t.values().for_each(|x| collect_strings(x, out)),
            _ => {}
        }
    }
}
