//! The reproduction report in a real browser (headless Chromium, driven over
//! the DevTools protocol by `headless_chrome`): what a reader's browser makes
//! of `paper/build/index.html`, and the PDF a referee prints from it.
//!
//! The page is measured in the browser by [`PAGE_PROBE`] and judged here, in
//! [`Layout::problems`], so that the rules are plain Rust and tested without
//! a browser; the PDF's pages are judged by [`blank_page`] on `pdftoppm`'s
//! renderings.

use serde::Deserialize;

/// A viewport the page is checked at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Viewport {
    pub name: &'static str,
    pub width: u32,
    pub height: u32,
    /// Emulate a phone (touch, mobile viewport rules).
    pub mobile: bool,
}

/// A desktop browser window and a phone (the width of an iPhone 14).
pub const VIEWPORTS: [Viewport; 2] = [
    Viewport { name: "desktop", width: 1280, height: 900, mobile: false },
    Viewport { name: "phone", width: 390, height: 844, mobile: true },
];

/// JavaScript run in the page once it has loaded: waits for every image to
/// decode and the web fonts to load, then returns (as a JSON string) what
/// [`Layout`] holds.
pub const PAGE_PROBE: &str = r#"(async () => {
  await Promise.all([...document.images].map(i => i.decode().catch(() => {})));
  await document.fonts.ready;
  const maths = document.getElementsByTagName('math');
  const target = h => { try { return document.getElementById(decodeURIComponent(h.slice(1))); }
    catch (e) { return document.getElementById(h.slice(1)); } };
  const root = document.documentElement;
  const vw = root.clientWidth;
  const name = e => e.tagName.toLowerCase() + (e.id ? '#' + e.id : '') +
    (typeof e.className === 'string' && e.className ? '.' + e.className.split(' ')[0] : '');
  const scrolls = e => { for (let p = e.parentElement; p; p = p.parentElement) {
      const o = getComputedStyle(p).overflowX; if (o === 'auto' || o === 'scroll' || o === 'hidden') return true; }
    return false; };
  return JSON.stringify({
    viewport_width: vw,
    scroll_width: root.scrollWidth,
    scroll_height: root.scrollHeight,
    images: [...document.images].map(i => ({ name: i.alt || i.src.slice(0, 40), natural_width: i.naturalWidth,
      complete: i.complete })),
    math_errors: document.getElementsByTagName('merror').length,
    math_font: maths.length === 0 ||
      (getComputedStyle(maths[0]).fontFamily.includes('Latin Modern Math') && document.fonts.check('16px "Latin Modern Math"')),
    math: [...document.getElementsByTagName('math')].map(m => { const r = m.getBoundingClientRect();
      return { text: m.textContent.slice(0, 60), width: r.width, height: r.height }; }),
    toc: [...document.querySelectorAll('nav.toc a')].map(a => { const h = a.getAttribute('href') || '';
      const t = h.startsWith('#') ? target(h) : null;
      return { href: h, resolves: !!t, top: t ? t.getBoundingClientRect().top + window.scrollY : null }; }),
    too_wide: [...document.querySelectorAll('body *')].filter(e => e.getBoundingClientRect().right > vw + 1 && !scrolls(e))
      .slice(0, 12).map(name),
  });
})()"#;

/// What [`PAGE_PROBE`] measured in one viewport.
#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct Layout {
    pub viewport_width: f64,
    pub scroll_width: f64,
    pub scroll_height: f64,
    pub images: Vec<Image>,
    /// `<merror>` elements: formulas whose LaTeX did not parse.
    pub math_errors: usize,
    /// The formulas are set in the embedded math font (true when there are none).
    pub math_font: bool,
    pub math: Vec<Math>,
    pub toc: Vec<TocLink>,
    /// Elements that reach beyond the viewport outside any scrolling box.
    pub too_wide: Vec<String>,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct Image {
    pub name: String,
    pub natural_width: f64,
    pub complete: bool,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct Math {
    pub text: String,
    pub width: f64,
    pub height: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct TocLink {
    pub href: String,
    pub resolves: bool,
    /// Where its target starts on the page (px from the top).
    pub top: Option<f64>,
}

impl Layout {
    /// The page cut at the table of contents' targets: (name, top, height)
    /// of each section in page order, the first starting at the top of the
    /// page, the last ending at its bottom.
    pub fn sections(&self) -> Vec<(String, f64, f64)> {
        let mut starts: Vec<(String, f64)> =
            self.toc.iter().filter_map(|t| t.top.map(|y| (t.href.trim_start_matches('#').to_string(), y))).collect();
        starts.sort_by(|a, b| a.1.total_cmp(&b.1));
        starts.insert(0, ("top".into(), 0.0));
        let ends: Vec<f64> = starts.iter().skip(1).map(|s| s.1).chain([self.scroll_height]).collect();
        starts.into_iter().zip(ends).filter(|((_, y), end)| end > y).map(|((name, y), end)| (name, y, end - y)).collect()
    }

    /// Parses [`PAGE_PROBE`]'s result.
    pub fn from_json(text: &str) -> Result<Self, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// What a reader would stumble on, one line each: an image that did not
    /// decode, a formula with an empty box, a table-of-contents link to no
    /// section, a page wider than the viewport (it scrolls sideways), and an
    /// empty table of contents.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        for i in &self.images {
            if !(i.complete && i.natural_width > 0.0) {
                out.push(format!("image `{}` did not decode (natural width {})", i.name, i.natural_width));
            }
        }
        for m in &self.math {
            if !(m.width > 0.0 && m.height > 0.0) {
                out.push(format!("formula `{}` has an empty box ({} x {} px)", m.text, m.width, m.height));
            }
        }
        if self.math_errors > 0 {
            out.push(format!("{} formula(s) did not parse (<merror>)", self.math_errors));
        }
        if !self.math_font {
            out.push("the formulas are not set in Latin Modern Math (the embedded math font did not apply)".into());
        }
        if self.toc.is_empty() {
            out.push("the table of contents has no links".into());
        }
        for t in self.toc.iter().filter(|t| !t.resolves) {
            out.push(format!("table-of-contents link `{}` leads to no element", t.href));
        }
        if self.scroll_width > self.viewport_width + 0.5 {
            out.push(format!(
                "the page is {} px wide in a {} px viewport (scrolls sideways); too wide: {}",
                self.scroll_width,
                self.viewport_width,
                if self.too_wide.is_empty() { "(no single element)".to_string() } else { self.too_wide.join(", ") }
            ));
        }
        out
    }
}

/// True when an 8-bit RGB rendering of a page has nothing on it above its
/// bottom `footer` fraction (where the page number is printed): every pixel
/// there within `tolerance` of white.
pub fn blank_page(image: &image::RgbImage, tolerance: u8, footer: f64) -> bool {
    let rows = ((1.0 - footer) * image.height() as f64).floor() as u32;
    image.enumerate_pixels().filter(|(_, y, _)| *y < rows).all(|(_, _, p)| p.0.iter().all(|&c| c >= 255 - tolerance))
}

/// The bottom margin of the printed page (16 mm of A4's 297 mm, `@page` in the
/// report's stylesheet), where the page number goes.
pub const FOOTER_FRACTION: f64 = 16.0 / 297.0;

/// The page count in `pdfinfo`'s output (`Pages:          12`).
pub fn pdfinfo_pages(text: &str) -> Option<usize> {
    text.lines().find_map(|l| l.strip_prefix("Pages:")).and_then(|v| v.trim().parse().ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout() -> Layout {
        Layout {
            viewport_width: 390.0,
            scroll_width: 390.0,
            scroll_height: 5000.0,
            images: vec![Image { name: "Figure 1".into(), natural_width: 800.0, complete: true }],
            math_errors: 0,
            math_font: true,
            math: vec![Math { text: "x".into(), width: 10.0, height: 12.0 }],
            toc: vec![TocLink { href: "#s1".into(), resolves: true, top: Some(1200.0) }],
            too_wide: vec![],
        }
    }

    #[test]
    fn a_good_page_has_no_problems_and_each_rule_fires_alone() {
        assert!(layout().problems().is_empty());
        let mut l = layout();
        l.images[0].natural_width = 0.0;
        assert!(l.problems()[0].contains("did not decode"));
        let mut l = layout();
        l.math[0].height = 0.0;
        assert!(l.problems()[0].contains("empty box"));
        let mut l = layout();
        l.math_errors = 2;
        assert!(l.problems()[0].contains("2 formula(s) did not parse"));
        let mut l = layout();
        l.math_font = false;
        assert!(l.problems()[0].contains("Latin Modern Math"));
        let mut l = layout();
        l.toc[0].resolves = false;
        assert!(l.problems()[0].contains("leads to no element"));
        let mut l = layout();
        l.toc.clear();
        assert!(l.problems()[0].contains("no links"));
        let mut l = layout();
        (l.scroll_width, l.too_wide) = (391.0, vec!["table#t1".into()]);
        assert!(l.problems()[0].contains("391 px wide") && l.problems()[0].contains("table#t1"));
        // half a pixel of round-off is not an overflow
        let mut l = layout();
        l.scroll_width = 390.4;
        assert!(l.problems().is_empty());
    }

    #[test]
    fn sections_tile_the_page() {
        let mut l = layout();
        l.toc.push(TocLink { href: "#s0".into(), resolves: true, top: Some(300.0) });
        l.toc.push(TocLink { href: "#gone".into(), resolves: false, top: None });
        let s = l.sections();
        let names: Vec<&str> = s.iter().map(|x| x.0.as_str()).collect();
        assert_eq!(names, ["top", "s0", "s1"]);
        assert_eq!(s.iter().map(|x| x.2).sum::<f64>(), l.scroll_height);
        assert_eq!((s[2].1, s[2].2), (1200.0, 3800.0));
    }

    #[test]
    fn the_probe_result_parses() {
        let text = r##"{"viewport_width":390,"scroll_width":390,"scroll_height":100,"images":[],"math_errors":0,
            "math_font":true,"math":[],"toc":[{"href":"#a","resolves":true}],"too_wide":[]}"##;
        assert_eq!(Layout::from_json(text).unwrap().toc.len(), 1);
    }

    #[test]
    fn blank_and_inked_pages() {
        let mut img = image::RgbImage::from_pixel(20, 100, image::Rgb([255, 255, 255]));
        assert!(blank_page(&img, 4, FOOTER_FRACTION));
        // a page number alone in the footer leaves the page blank
        img.put_pixel(10, 98, image::Rgb([85, 85, 85]));
        assert!(blank_page(&img, 4, FOOTER_FRACTION), "only the footer is inked");
        assert!(!blank_page(&img, 4, 0.0), "with no footer band the number counts");
        img.put_pixel(3, 4, image::Rgb([252, 255, 255]));
        assert!(blank_page(&img, 4, FOOTER_FRACTION), "within the tolerance");
        img.put_pixel(3, 5, image::Rgb([0, 0, 0]));
        assert!(!blank_page(&img, 4, FOOTER_FRACTION));
    }

    #[test]
    fn page_count_from_pdfinfo() {
        assert_eq!(pdfinfo_pages("Producer:  Skia/PDF\nPages:           17\nEncrypted: no\n"), Some(17));
        assert_eq!(pdfinfo_pages("Pages: x\n"), None);
    }
}
