//! `paper-browser check PAGE --out DIR`: opens the report in headless
//! Chromium at a desktop and a phone width, fails on any image that did not
//! decode, formula with an empty box, console error, sideways scrolling or
//! table-of-contents link to nowhere, and writes a full-page screenshot per
//! width to DIR (`screenshot-desktop.png`, `screenshot-phone.png`).
//!
//! `paper-browser pdf PAGE OUT.pdf`: prints the page with Chromium (its print
//! stylesheet, A4, page numbers in the footer).
//!
//! `paper-browser pdf-check OUT.pdf`: renders every page with `pdftoppm` and
//! fails on a blank page; prints the page count.

use anyhow::{Context, Result, bail};
use base64::Engine;
use browser::{FOOTER_FRACTION, Layout, PAGE_PROBE, VIEWPORTS, Viewport, blank_page, pdfinfo_pages};
use clap::{Parser, Subcommand};
use headless_chrome::protocol::cdp::types::Event;
use headless_chrome::protocol::cdp::{Emulation, Page};
use headless_chrome::types::PrintToPdfOptions;
use headless_chrome::{Browser, LaunchOptions, Tab};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(name = "paper-browser", about = "The report in headless Chromium: checks, screenshots, PDF")]
struct Cli {
    /// The browser to drive (default: chromium, chromium-browser or google-chrome on PATH).
    #[arg(long, global = true)]
    chrome: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check the page at a desktop and a phone width and write full-page screenshots.
    Check {
        page: PathBuf,
        /// Where the screenshots go.
        #[arg(long)]
        out: PathBuf,
        /// Also one screenshot per section (screenshot-<width>-<nn>-<section>.png), to look at.
        #[arg(long)]
        sections: bool,
    },
    /// Print the page to a PDF.
    Pdf { page: PathBuf, out: PathBuf },
    /// Count a PDF's pages and fail on a blank one (needs pdftoppm and pdfinfo, poppler-utils).
    PdfCheck { pdf: PathBuf },
}

fn launch(chrome: Option<&Path>) -> Result<Browser> {
    let options = LaunchOptions::default_builder()
        .path(chrome.map(Path::to_path_buf))
        // root in a container has no user namespace for the sandbox
        .sandbox(false)
        .window_size(Some((1280, 900)))
        .idle_browser_timeout(Duration::from_secs(120))
        .build()
        .map_err(|e| anyhow::anyhow!("chromium launch options: {e}"))?;
    Browser::new(options)
        .context("could not start headless Chromium (install it with `apt-get install chromium`, or pass --chrome PATH)")
}

fn file_url(page: &Path) -> Result<String> {
    let abs = page.canonicalize().with_context(|| format!("{}: no such page", page.display()))?;
    let path = abs.to_str().with_context(|| format!("{}: the path is not UTF-8", page.display()))?;
    // the characters a file path may hold that a URL reads otherwise
    let escaped = path.replace('%', "%25").replace('#', "%23").replace('?', "%3F").replace(' ', "%20");
    Ok(format!("file://{escaped}"))
}

/// Console errors, uncaught exceptions and error log entries of a tab, as they arrive.
fn collect_errors(tab: &Tab) -> Result<Arc<Mutex<Vec<String>>>> {
    let errors = Arc::new(Mutex::new(Vec::new()));
    let sink = Arc::clone(&errors);
    tab.enable_log()?.enable_runtime()?;
    tab.add_event_listener(Arc::new(move |event: &Event| {
        let line = match event {
            Event::RuntimeExceptionThrown(e) => Some(format!("exception: {}", e.params.exception_details.text)),
            Event::RuntimeConsoleAPICalled(e)
                if e.params.Type == headless_chrome::protocol::cdp::Runtime::ConsoleAPICalledEventTypeOption::Error =>
            {
                Some(format!("console.error: {:?}", e.params.args.iter().map(|a| a.value.clone()).collect::<Vec<_>>()))
            }
            Event::LogEntryAdded(e) if e.params.entry.level == headless_chrome::protocol::cdp::Log::LogEntryLevel::Error => {
                Some(format!("log: {}", e.params.entry.text))
            }
            _ => None,
        };
        if let Some(line) = line
            && let Ok(mut v) = sink.lock()
        {
            v.push(line);
        }
    }))?;
    Ok(errors)
}

fn set_viewport(tab: &Tab, v: Viewport) -> Result<()> {
    tab.call_method(Emulation::SetDeviceMetricsOverride {
        width: v.width,
        height: v.height,
        device_scale_factor: 1.0,
        mobile: v.mobile,
        scale: None,
        screen_width: None,
        screen_height: None,
        position_x: None,
        position_y: None,
        dont_set_visible_size: None,
        screen_orientation: None,
        viewport: None,
        display_feature: None,
        device_posture: None,
    })?;
    Ok(())
}

fn probe(tab: &Tab) -> Result<Layout> {
    let value = tab.evaluate(PAGE_PROBE, true)?.value.context("the page probe returned nothing")?;
    let text = value.as_str().context("the page probe returned no string")?;
    Layout::from_json(text).context("the page probe's result")
}

/// A PNG of the page region from `y`, `height` px tall, the viewport's width.
fn capture(tab: &Tab, width: f64, y: f64, height: f64) -> Result<Vec<u8>> {
    let shot = tab.call_method(Page::CaptureScreenshot {
        format: Some(Page::CaptureScreenshotFormatOption::Png),
        quality: None,
        clip: Some(Page::Viewport { x: 0.0, y, width, height, scale: 1.0 }),
        from_surface: Some(true),
        capture_beyond_viewport: Some(true),
        optimize_for_speed: None,
    })?;
    base64::prelude::BASE64_STANDARD.decode(&shot.data).context("the screenshot is not base64")
}

fn check(chrome: Option<&Path>, page: &Path, out: &Path, sections: bool) -> Result<()> {
    let start = Instant::now();
    let url = file_url(page)?;
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
    let browser = launch(chrome)?;
    let mut failures = Vec::new();
    for v in VIEWPORTS {
        let tab = browser.new_tab()?;
        let errors = collect_errors(&tab)?;
        set_viewport(&tab, v)?;
        tab.navigate_to(&url)?.wait_until_navigated()?;
        let layout = probe(&tab)?;
        let png = capture(&tab, layout.viewport_width, 0.0, layout.scroll_height)?;
        if sections {
            // cut from the full-page screenshot: one capture per section re-rasterises the
            // whole page each time, minutes for a page with two thousand formulas
            let full =
                image::load_from_memory_with_format(&png, image::ImageFormat::Png).context("the screenshot is not a PNG")?;
            for (k, (name, y, h)) in layout.sections().into_iter().enumerate() {
                let (top, height) = (y.max(0.0) as u32, h.max(1.0) as u32);
                let height = height.min(full.height().saturating_sub(top)).max(1);
                let mut bytes = Vec::new();
                full.crop_imm(0, top, full.width(), height)
                    .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
                    .context("encoding a section's screenshot")?;
                let slug: String = name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '-' }).collect();
                write_atomic(&out.join(format!("screenshot-{}-{k:02}-{}.png", v.name, slug.trim_matches('-'))), &bytes)?;
            }
        }
        let path = out.join(format!("screenshot-{}.png", v.name));
        write_atomic(&path, &png)?;
        let mut problems = layout.problems();
        problems.extend(errors.lock().map(|e| e.clone()).unwrap_or_default());
        println!(
            "{} ({} px): {} images, {} formulas, {} table-of-contents links, page {} x {} px, screenshot {}: {}",
            v.name,
            v.width,
            layout.images.len(),
            layout.math.len(),
            layout.toc.len(),
            layout.scroll_width,
            layout.scroll_height,
            path.display(),
            if problems.is_empty() { "ok".to_string() } else { format!("{} problem(s)", problems.len()) }
        );
        for p in problems {
            println!("  {}: {p}", v.name);
            failures.push(format!("{}: {p}", v.name));
        }
    }
    println!("browser check: {:.1} s", start.elapsed().as_secs_f64());
    if !failures.is_empty() {
        bail!("{} problem(s) in {}", failures.len(), page.display());
    }
    Ok(())
}

fn pdf(chrome: Option<&Path>, page: &Path, out: &Path) -> Result<()> {
    let url = file_url(page)?;
    let browser = launch(chrome)?;
    let tab = browser.new_tab()?;
    tab.navigate_to(&url)?.wait_until_navigated()?;
    tab.evaluate(PAGE_PROBE, true)?;
    let footer = r#"<div style="font-size: 8px; width: 100%; text-align: center; color: #555;">
        <span class="pageNumber"></span> / <span class="totalPages"></span></div>"#;
    let bytes = tab.print_to_pdf(Some(PrintToPdfOptions {
        display_header_footer: Some(true),
        header_template: Some("<div></div>".into()),
        footer_template: Some(footer.into()),
        print_background: Some(true),
        prefer_css_page_size: Some(true),
        ..Default::default()
    }))?;
    write_atomic(out, &bytes)?;
    println!("{}: {} bytes", out.display(), bytes.len());
    Ok(())
}

fn pdf_check(pdf: &Path) -> Result<()> {
    let info =
        std::process::Command::new("pdfinfo").arg(pdf).output().context("pdfinfo did not run (apt-get install poppler-utils)")?;
    if !info.status.success() {
        bail!("{}: pdfinfo: {}", pdf.display(), String::from_utf8_lossy(&info.stderr).trim());
    }
    let pages = pdfinfo_pages(&String::from_utf8_lossy(&info.stdout)).context("pdfinfo printed no page count")?;
    let dir = std::env::temp_dir().join(format!("paper-browser-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let status = std::process::Command::new("pdftoppm")
        .args(["-r", "24", "-png"])
        .arg(pdf)
        .arg(dir.join("page"))
        .status()
        .context("pdftoppm did not run (apt-get install poppler-utils)")?;
    if !status.success() {
        bail!("{}: pdftoppm failed", pdf.display());
    }
    let mut rendered: Vec<PathBuf> = std::fs::read_dir(&dir)?.filter_map(|e| e.ok().map(|e| e.path())).collect();
    rendered.sort();
    let mut blank = Vec::new();
    for (k, p) in rendered.iter().enumerate() {
        let img =
            image::open(p).with_context(|| format!("{}: pdftoppm's page {} is not a readable PNG", pdf.display(), k + 1))?;
        if blank_page(&img.to_rgb8(), 4, FOOTER_FRACTION) {
            blank.push(k + 1);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!("{}: {pages} pages, {} rendered, blank: {blank:?}", pdf.display(), rendered.len());
    if rendered.len() != pages || pages == 0 {
        bail!("{}: {pages} pages but {} rendered", pdf.display(), rendered.len());
    }
    if !blank.is_empty() {
        bail!("{}: blank page(s) {blank:?}", pdf.display());
    }
    Ok(())
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    std::fs::write(&tmp, bytes).with_context(|| format!("{}: cannot write", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(())
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let chrome = cli.chrome.as_deref();
    let result = match &cli.command {
        Command::Check { page, out, sections } => check(chrome, page, out, *sections),
        Command::Pdf { page, out } => pdf(chrome, page, out),
        Command::PdfCheck { pdf } => pdf_check(pdf),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("paper-browser: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
