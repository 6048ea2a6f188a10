//! `paper-browser`'s errors on bad input, without a browser: a missing page
//! and a file that is not a PDF are named, once, without a panic.

use std::process::Command;

fn run(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_paper-browser")).args(args).env("RUST_BACKTRACE", "1").output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_missing_page_is_named() {
    let dir = std::env::temp_dir().join(format!("paper-browser-cli-{}", std::process::id()));
    let (code, err) = run(&["check", "/nonexistent/index.html", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("/nonexistent/index.html: no such page") && !err.contains("panicked"), "{err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(!dir.exists(), "nothing written for a missing page");
}

#[test]
fn a_file_that_is_not_a_pdf_is_refused() {
    if Command::new("pdfinfo").arg("-v").output().is_err() {
        eprintln!("pdfinfo (poppler-utils) is not installed: skipped");
        return;
    }
    let path = std::env::temp_dir().join(format!("not-a-pdf-{}.pdf", std::process::id()));
    std::fs::write(&path, "plain text").unwrap();
    let (code, err) = run(&["pdf-check", path.to_str().unwrap()]);
    std::fs::remove_file(&path).ok();
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("not-a-pdf") && err.contains("pdfinfo") && !err.contains("panicked"), "{err}");
}
