//! Browser check of `trackride report` and of a study's `study.html`,
//! driven by `tools/check-report.sh` and `tools/check-study.sh`.
//!
//! ```text
//! check_report probe  REPORT.html PROBE.html [--require ID,ID…]
//!                                               static checks; write a copy of the page
//!                                               with a script that records where each plot is
//! check_report height PROBE-DOM.html           print the page height in px (from the probe)
//! check_report verify REPORT.html PROBE-DOM.html SCREENSHOT.png BROWSER.log... [--require ID,ID…]
//! ```
//!
//! `--require` names elements (sections, plots) the page must have: each
//! `id="ID"` must occur in its HTML.
//!
//! The report itself has no scripts. To know where each plot landed, the
//! probe copy appends one small script that writes the page height and every
//! `svg.plot`'s box into a `<pre>`; headless Chromium's `--dump-dom` prints
//! the DOM after it ran; it records every shown table's full width and
//! right edge beside its box's and the main column's too. `verify` then
//! fails on a table that does not fit its box at the 1400 px window (its
//! right columns would be cut off or scrolled out of sight) and checks, on
//! the screenshot of the real page taken at that height: the PNG is not
//! blank, and every plot's box holds drawn (non-white) pixels in several
//! colours. It repeats the static
//! checks (every `<svg>` has an id and drawing elements; nothing is loaded
//! from outside) and fails on browser log lines that point at the page.

use std::fs;
use std::io::BufReader;
use std::process::ExitCode;

type Res<T> = Result<T, String>;

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut required: Vec<String> = Vec::new();
    if let Some(at) = args.iter().position(|a| a == "--require") {
        let list = args.get(at + 1).cloned().unwrap_or_default();
        required = list
            .split(',')
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        args.drain(at..(at + 2).min(args.len()));
    }
    let r = match args.first().map(String::as_str) {
        Some("probe") if args.len() == 3 => probe(&args[1], &args[2], &required),
        Some("height") if args.len() == 2 => height(&args[1]),
        Some("verify") if args.len() >= 4 => {
            verify(&args[1], &args[2], &args[3], &args[4..], &required)
        }
        _ => Err("usage: check_report probe REPORT PROBE [--require IDS] | height PROBE-DOM | verify REPORT PROBE-DOM PNG LOG... [--require IDS]".into()),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("check_report: FAILED: {e}");
            ExitCode::FAILURE
        }
    }
}

fn read(p: &str) -> Res<String> {
    fs::read_to_string(p).map_err(|e| format!("{p}: {e}"))
}

/// Every `<svg …>…</svg>` of the page with its id.
fn svgs(html: &str) -> Res<Vec<(String, &str)>> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(a) = rest.find("<svg ") {
        let tail = &rest[a..];
        let b = tail.find("</svg>").ok_or("an <svg> is not closed")? + "</svg>".len();
        let svg = &tail[..b];
        let head = &svg[..svg.find('>').unwrap_or(svg.len())];
        let id = head
            .split("id=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .ok_or_else(|| format!("an <svg> has no id: {}", &head[..head.len().min(120)]))?;
        out.push((id.to_string(), svg));
        rest = &tail[b..];
    }
    Ok(out)
}

/// Static checks on the report's HTML: self-contained, every plot with an
/// id and drawing elements, every element of `required` present.
fn static_checks(html: &str, required: &[String]) -> Res<usize> {
    for id in required {
        if !html.contains(&format!("id=\"{id}\"")) {
            return Err(format!("the page has no element with id=\"{id}\""));
        }
    }
    for bad in [
        "<script",
        "<link",
        "<img",
        "<iframe",
        "<object",
        " src=",
        "url(",
        "@import",
        "@font-face",
        "http://",
        "https://",
    ] {
        // The SVG namespace is the one URL a page may name without fetching it.
        let count = html.matches(bad).count();
        let allowed = if bad == "http://" {
            html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count()
        } else {
            0
        };
        if count > allowed {
            return Err(format!(
                "the report contains {bad} ({count} times): it must be self-contained"
            ));
        }
    }
    let plots = svgs(html)?;
    if plots.is_empty() {
        return Err("the report has no plots".into());
    }
    let mut seen = std::collections::BTreeSet::new();
    for (id, svg) in &plots {
        if !seen.insert(id.clone()) {
            return Err(format!("duplicate svg id {id}"));
        }
        // Beyond the background <rect>: lines, paths, shapes.
        let drawn: usize = ["<polyline", "<path", "<line", "<circle", "<polygon"]
            .iter()
            .map(|t| svg.matches(t).count())
            .sum();
        if drawn < 3 {
            return Err(format!("plot {id} has only {drawn} drawing elements"));
        }
    }
    Ok(plots.len())
}

const PROBE_SCRIPT: &str = r#"<script>
(function () {
  var out = ['height ' + Math.ceil(document.documentElement.scrollHeight)];
  var svgs = document.querySelectorAll('svg.plot');
  for (var i = 0; i < svgs.length; i++) {
    var r = svgs[i].getBoundingClientRect();
    out.push('box ' + svgs[i].id + ' ' + Math.round(r.left + window.scrollX) + ' ' +
             Math.round(r.top + window.scrollY) + ' ' + Math.round(r.width) + ' ' + Math.round(r.height));
  }
  // Each table against the box that shows it: the table's full width
  // (scrollWidth) and right edge, the visible width of its wrapper and the
  // right edge of the page's main column.
  var main = document.querySelector('main') || document.body;
  var mainRight = Math.round(main.getBoundingClientRect().right);
  var tables = document.querySelectorAll('table');
  for (var j = 0; j < tables.length; j++) {
    var t = tables[j];
    var box = t.parentElement;
    var tr = t.getBoundingClientRect();
    if (tr.width === 0 && tr.height === 0) { continue; }
    var name = t.getAttribute('data-table') || ('table' + j);
    out.push('table ' + name + ' ' + Math.ceil(t.scrollWidth) + ' ' + Math.round(tr.right) + ' ' +
             Math.floor(box.clientWidth) + ' ' + Math.round(box.getBoundingClientRect().right) + ' ' + mainRight);
  }
  var pre = document.createElement('pre');
  pre.id = 'trackride-probe';
  pre.textContent = 'PROBE-BEGIN\n' + out.join('\n') + '\nPROBE-END';
  document.body.appendChild(pre);
})();
</script>
"#;

fn probe(report: &str, out: &str, required: &[String]) -> Res<()> {
    let html = read(report)?;
    let n = static_checks(&html, required)?;
    let at = html.rfind("</body>").ok_or("no </body>")?;
    let copy = format!("{}{}{}", &html[..at], PROBE_SCRIPT, &html[at..]);
    fs::write(out, copy).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("check_report: static checks passed ({n} plots, no scripts or external resources)");
    Ok(())
}

/// A plot's box on the page: id, x, y, width, height (px).
type PlotBox = (String, i64, i64, i64, i64);

/// A table as laid out: name, its full width, its right edge, the visible
/// width of the box holding it, that box's right edge and the right edge of
/// the page's main column (px).
#[derive(Debug)]
struct TableBox {
    name: String,
    width: i64,
    right: i64,
    box_width: i64,
    box_right: i64,
    main_right: i64,
}

impl TableBox {
    /// Why the table is not wholly visible at this window width, if it is not:
    /// wider than its box (the box cuts it or scrolls it), or reaching past
    /// its box or the main column.
    fn cut(&self) -> Option<String> {
        let slack = 1;
        if self.width > self.box_width + slack {
            Some(format!(
                "table {} is {} px wide in a box of {} px: its right columns are cut off",
                self.name, self.width, self.box_width
            ))
        } else if self.right > self.box_right + slack || self.right > self.main_right + slack {
            Some(format!(
                "table {} ends at x = {} px, past its box ({} px) or the page column ({} px)",
                self.name, self.right, self.box_right, self.main_right
            ))
        } else {
            None
        }
    }
}

/// What the probe recorded.
struct Probe {
    height: u32,
    boxes: Vec<PlotBox>,
    tables: Vec<TableBox>,
}

/// Everything the probe recorded in the dumped DOM.
fn parse_probe_all(dom: &str) -> Res<Probe> {
    // The last occurrence: the first ones are in the probe script's own source.
    let a = dom
        .rfind("PROBE-BEGIN")
        .ok_or("the probe did not run (no PROBE-BEGIN in the dumped DOM)")?;
    let b = dom[a..].find("PROBE-END").ok_or("no PROBE-END")? + a;
    let mut h = None;
    let mut boxes = Vec::new();
    let mut tables = Vec::new();
    for line in dom[a..b].lines().skip(1) {
        let f: Vec<&str> = line.split_whitespace().collect();
        match f.as_slice() {
            ["height", v] => h = v.parse().ok(),
            ["box", id, x, y, w, hh] => {
                let n = |s: &str| s.parse::<i64>().map_err(|e| format!("box {id}: {e}"));
                boxes.push((id.to_string(), n(x)?, n(y)?, n(w)?, n(hh)?));
            }
            ["table", name, w, r, bw, br, mr] => {
                let n = |s: &str| s.parse::<i64>().map_err(|e| format!("table {name}: {e}"));
                tables.push(TableBox {
                    name: name.to_string(),
                    width: n(w)?,
                    right: n(r)?,
                    box_width: n(bw)?,
                    box_right: n(br)?,
                    main_right: n(mr)?,
                });
            }
            _ => {}
        }
    }
    Ok(Probe {
        height: h.ok_or("no page height in the probe")?,
        boxes,
        tables,
    })
}

fn height(dom: &str) -> Res<()> {
    println!("{}", parse_probe_all(&read(dom)?)?.height);
    Ok(())
}

/// Log lines that are about the machine, not the page. The container has no
/// D-Bus system bus, no GPU and no screensaver service, and the Debian
/// wrapper script prints a shell warning; Chromium reports each of these on
/// every start. Anything else at ERROR level, any console message and any
/// failed network request (net::ERR_…) fails the check; so does a harmless-
/// looking line that names the report file.
const HARMLESS: [&str; 16] = [
    "dbus/",
    "Failed to connect to the bus",
    "bluez",
    "Floss",
    "UPower",
    "ScreenSaver",
    "vaapi",
    "gpu",
    "GPU",
    "viz",
    "gl_",
    "angle",
    "sandbox",
    "Fontconfig",
    "ui/base/idle",
    "unexpected operator",
];

fn check_logs(logs: &[String], report_name: &str) -> Res<()> {
    for path in logs {
        let text = read(path)?;
        for line in text.lines() {
            let page = line.contains(report_name) || line.contains("file://");
            let console = line.contains("CONSOLE");
            let net = line.contains("net::ERR_");
            let error = line.contains(":ERROR:") || line.contains("ERROR:");
            let harmless = HARMLESS.iter().any(|h| line.contains(h));
            if console || net || (error && (page || !harmless)) {
                return Err(format!("browser log {path}: {line}"));
            }
        }
    }
    Ok(())
}

struct Image {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn px(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y * self.w + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

fn load_png(path: &str) -> Res<Image> {
    let f = fs::File::open(path).map_err(|e| format!("{path}: {e}"))?;
    let dec = png::Decoder::new_with_limits(BufReader::new(f), png::Limits { bytes: usize::MAX });
    let mut reader = dec.read_info().map_err(|e| format!("{path}: {e}"))?;
    let size = reader.output_buffer_size().ok_or("PNG too large")?;
    let mut buf = vec![0; size];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("{path}: {e}"))?;
    if info.bit_depth != png::BitDepth::Eight {
        return Err(format!("{path}: expected 8-bit channels"));
    }
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => return Err(format!("{path}: unexpected colour type {other:?}")),
    };
    let (w, h) = (info.width as usize, info.height as usize);
    let mut rgb = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        let row = &buf[y * info.line_size..y * info.line_size + w * channels];
        for x in 0..w {
            rgb.extend_from_slice(&row[x * channels..x * channels + 3]);
        }
    }
    Ok(Image { w, h, rgb })
}

fn is_ink(p: [u8; 3]) -> bool {
    p.iter().any(|&c| c < 225)
}

/// A saturated pixel: data curves, bars and markers are coloured, while axes,
/// grids and text are grey, so a plot with nothing but its frame has none.
fn is_colour(p: [u8; 3]) -> bool {
    let hi = p.iter().copied().max().unwrap_or(0);
    let lo = p.iter().copied().min().unwrap_or(0);
    hi - lo > 60
}

fn verify(
    report: &str,
    dom: &str,
    png_path: &str,
    logs: &[String],
    required: &[String],
) -> Res<()> {
    let html = read(report)?;
    let n_plots = static_checks(&html, required)?;
    let report_name = std::path::Path::new(report)
        .file_name()
        .map_or("report.html".into(), |n| n.to_string_lossy().into_owned());
    let Probe {
        height: page_h,
        boxes,
        tables,
    } = parse_probe_all(&read(dom)?)?;
    let n_tables = html.matches("<table").count();
    let cut: Vec<String> = tables.iter().filter_map(TableBox::cut).collect();
    if !cut.is_empty() {
        return Err(format!(
            "{} of {} tables do not fit the page at this width: {}",
            cut.len(),
            tables.len(),
            cut.join("; ")
        ));
    }
    check_logs(logs, &report_name)?;
    if boxes.len() != n_plots {
        return Err(format!(
            "the page lays out {} plots, the HTML has {n_plots}",
            boxes.len()
        ));
    }
    let img = load_png(png_path)?;
    if (img.h as u32) < page_h {
        return Err(format!(
            "screenshot is {} px tall, the page {page_h} px: part of it is missing",
            img.h
        ));
    }
    // Not blank: enough ink and colours over the whole page.
    let mut ink = 0usize;
    let mut colours = std::collections::HashSet::new();
    for y in (0..img.h).step_by(3) {
        for x in (0..img.w).step_by(3) {
            let p = img.px(x, y);
            if is_ink(p) {
                ink += 1;
            }
            if colours.len() < 10_000 {
                colours.insert(p);
            }
        }
    }
    let sampled = img.h.div_ceil(3) * img.w.div_ceil(3);
    let share = ink as f64 / sampled as f64;
    if share < 0.01 || colours.len() < 50 {
        return Err(format!(
            "the screenshot looks blank: {:.2} % ink, {} colours",
            100.0 * share,
            colours.len()
        ));
    }
    // Every plot drew something inside its box.
    for (id, x, y, w, h) in &boxes {
        if *w < 50 || *h < 50 {
            return Err(format!(
                "plot {id} is laid out {w} × {h} px: too small to read"
            ));
        }
        let (x0, y0) = (*x.max(&0) as usize, *y.max(&0) as usize);
        let (x1, y1) = ((x + w) as usize, (y + h) as usize);
        if x1 > img.w || y1 > img.h {
            return Err(format!("plot {id} lies outside the screenshot"));
        }
        let mut drawn = 0usize;
        let mut coloured = 0usize;
        let mut cols = std::collections::HashSet::new();
        for yy in y0..y1 {
            for xx in x0..x1 {
                let p = img.px(xx, yy);
                if is_colour(p) {
                    coloured += 1;
                }
                if is_ink(p) {
                    drawn += 1;
                    if cols.len() < 64 {
                        cols.insert(p);
                    }
                }
            }
        }
        let area = (x1 - x0) * (y1 - y0);
        if (drawn as f64) < 0.01 * area as f64 || cols.len() < 3 {
            return Err(format!(
                "plot {id} looks empty in the screenshot: {drawn} drawn pixels of {area}, {} colours",
                cols.len()
            ));
        }
        if (coloured as f64) < (0.001 * area as f64).max(30.0) {
            return Err(format!(
                "plot {id} shows its frame but no data: {coloured} coloured pixels of {area}"
            ));
        }
    }
    eprintln!(
        "check_report: OK: {}×{} px screenshot, {:.1} % ink; {} plots laid out and drawn; {} shown tables (of {n_tables}) fit their boxes; browser log clean",
        img.w,
        img.h,
        100.0 * share,
        boxes.len(),
        tables.len()
    );
    Ok(())
}
