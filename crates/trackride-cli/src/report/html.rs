//! Page assembly: escaping, sections, tables (each also written as CSV and
//! JSON) and figures, into one self-contained HTML file (inline CSS and SVG,
//! no scripts, no external resources).

use std::fmt::Write as _;

use serde::{Serialize, Serializer};

use crate::render::grouped;
use crate::render::{Source, escape};

/// One table cell.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// Text.
    Text(String),
    /// A number shown with this many decimals (thousands grouped); the CSV
    /// and JSON carry the full value.
    Num(f64, usize),
    /// A signed percentage, shown with one decimal.
    Pct(f64),
    /// A number shown with six significant figures, trailing zeros dropped.
    Sig(f64),
    /// A number shown in scientific notation with three decimals (`1.600e-5`).
    Sci(f64),
    /// Nothing to show (the paper has no value, the station does not exist).
    Blank,
}

impl Cell {
    /// Text cell.
    pub fn text(s: impl Into<String>) -> Self {
        Cell::Text(s.into())
    }

    /// Number cell, or blank when `v` is `None`.
    pub fn opt(v: Option<f64>, decimals: usize) -> Self {
        v.map_or(Cell::Blank, |v| Cell::Num(v, decimals))
    }

    /// Signed percentage difference `100 (a − b) / b`; blank when either is
    /// missing or `b` is zero.
    pub fn diff(a: Option<f64>, b: Option<f64>) -> Self {
        match (a, b) {
            (Some(a), Some(b)) if b != 0.0 => Cell::Pct(100.0 * (a - b) / b),
            _ => Cell::Blank,
        }
    }

    fn html(&self) -> String {
        match self {
            Cell::Text(s) => escape(s),
            Cell::Num(v, d) => grouped(*v, *d),
            Cell::Pct(p) => format!("{p:+.1} %"),
            Cell::Sig(v) => significant(*v),
            Cell::Sci(v) => format!("{v:.3e}"),
            Cell::Blank => "—".into(),
        }
    }

    fn is_numeric(&self) -> bool {
        matches!(
            self,
            Cell::Num(..) | Cell::Pct(_) | Cell::Sig(_) | Cell::Sci(_)
        )
    }

    fn csv(&self) -> String {
        match self {
            Cell::Text(s) => csv_quote(s),
            Cell::Num(v, _) | Cell::Sig(v) | Cell::Sci(v) => format!("{v}"),
            Cell::Pct(p) => format!("{p}"),
            Cell::Blank => String::new(),
        }
    }
}

/// A cell in summary.json: its text, its full value (a percentage in
/// percent), or `null` when blank.
impl Serialize for Cell {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Cell::Text(t) => s.serialize_str(t),
            Cell::Num(v, _) | Cell::Sig(v) | Cell::Sci(v) | Cell::Pct(v) => s.serialize_f64(*v),
            Cell::Blank => s.serialize_none(),
        }
    }
}

/// Six significant figures with thousands grouped and trailing zeros dropped.
pub fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    let decimals = (5 - mag).clamp(0, 8) as usize;
    let s = grouped(v, decimals);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A column header in ASCII for the CSV files other tools read: units and
/// symbols spelled out (`m/s²` → `m/s^2`, `G_d(n₀)` → `G_d(n0)`, `ζ` →
/// `zeta`, `→` → `->`). Characters without a spelling are kept (the report
/// test fails on any that reaches a file).
pub fn ascii_header(h: &str) -> String {
    let mut out = String::with_capacity(h.len());
    for c in h.chars() {
        let s: &str = match c {
            '²' => "^2",
            '³' => "^3",
            '⁴' => "^4",
            '₀' => "0",
            '₁' => "1",
            '₂' => "2",
            '·' => "*",
            '×' => "x",
            '÷' => "/",
            'ζ' => "zeta",
            'ω' => "omega",
            'λ' => "lambda",
            'φ' | 'ϕ' => "phi",
            'α' => "alpha",
            'β' => "beta",
            'γ' => "gamma",
            'δ' => "delta",
            'ε' => "epsilon",
            'η' => "eta",
            'ν' => "nu",
            'ρ' => "rho",
            'σ' => "sigma",
            'τ' => "tau",
            'θ' => "theta",
            'Σ' => "sum ",
            'Δ' => "delta ",
            'µ' | 'μ' => "u",
            '°' => "deg",
            '±' => "+/-",
            '→' => "->",
            '–' | '—' => "-",
            '≤' => "<=",
            '≥' => ">=",
            '“' | '”' => "\"",
            '‘' | '’' => "'",
            '…' => "...",
            '\u{a0}' => " ",
            other => {
                out.push(other);
                continue;
            }
        };
        out.push_str(s);
    }
    out
}

/// Quote a CSV field when it holds a comma, quote or line break (RFC 4180).
pub fn csv_quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A table in summary.json.
#[derive(Serialize)]
pub struct TableJson<'a> {
    id: &'a str,
    caption: &'a str,
    /// `tables/<id>.csv`.
    file: String,
    columns: &'a [String],
    rows: &'a [Vec<Cell>],
    notes: &'a [String],
}

/// A table of the report; written to `tables/<id>.csv` as well.
#[derive(Clone, Debug)]
pub struct Table {
    /// File stem and HTML anchor.
    pub id: String,
    /// Caption.
    pub caption: String,
    /// Column headers, with units.
    pub header: Vec<String>,
    /// Which source each column shows, for the colour key of its header.
    pub sources: Vec<Option<Source>>,
    /// Rows.
    pub rows: Vec<Vec<Cell>>,
    /// Notes printed under the table.
    pub notes: Vec<String>,
}

impl Table {
    /// An empty table.
    pub fn new(id: &str, caption: impl Into<String>, header: &[&str]) -> Self {
        Self {
            id: id.into(),
            caption: caption.into(),
            header: header.iter().map(|h| h.to_string()).collect(),
            sources: vec![None; header.len()],
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Mark the source of each column (same length as the header).
    pub fn with_sources(mut self, sources: &[Option<Source>]) -> Self {
        assert_eq!(sources.len(), self.header.len(), "table {}", self.id);
        self.sources = sources.to_vec();
        self
    }

    /// Append a row.
    ///
    /// # Panics
    /// When the row does not have one cell per column (a programming error).
    pub fn row(&mut self, cells: Vec<Cell>) {
        assert_eq!(cells.len(), self.header.len(), "table {}", self.id);
        self.rows.push(cells);
    }

    /// Add a note under the table.
    pub fn note(&mut self, s: impl Into<String>) {
        self.notes.push(s.into());
    }

    /// CSV: the header, then one line per row.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let header: Vec<String> = self
            .header
            .iter()
            .map(|h| csv_quote(&ascii_header(h)))
            .collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for r in &self.rows {
            let cells: Vec<String> = r.iter().map(Cell::csv).collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    /// JSON: `{id, caption, file, columns, rows, notes}`.
    pub fn to_json(&self) -> TableJson<'_> {
        TableJson {
            id: &self.id,
            caption: &self.caption,
            file: format!("tables/{}.csv", self.id),
            columns: &self.header,
            rows: &self.rows,
            notes: &self.notes,
        }
    }

    /// HTML `<table>` with caption, source-coloured headers and notes.
    pub fn to_html(&self) -> String {
        let mut h = String::new();
        let _ = write!(
            h,
            "<div class=\"table-wrap\" id=\"table-{id}\">\n<table class=\"data{wide}\" data-table=\"{id}\">\n<caption>{cap} <a class=\"csv\" href=\"tables/{id}.csv\">{id}.csv</a></caption>\n<thead><tr>",
            id = escape(&self.id),
            cap = escape(&self.caption),
            wide = if self.header.len() >= WIDE_COLUMNS {
                " wide"
            } else {
                ""
            }
        );
        for (hd, src) in self.header.iter().zip(&self.sources) {
            match src {
                Some(s) => {
                    let _ = write!(
                        h,
                        "<th class=\"src {}\">{}</th>",
                        s.css_class(),
                        header_html(hd)
                    );
                }
                None => {
                    let _ = write!(h, "<th>{}</th>", header_html(hd));
                }
            }
        }
        h.push_str("</tr></thead>\n<tbody>\n");
        for r in &self.rows {
            h.push_str("<tr>");
            for c in r {
                if c.is_numeric() {
                    let _ = write!(h, "<td class=\"num\">{}</td>", c.html());
                } else if *c == Cell::Blank {
                    let _ = write!(h, "<td class=\"blank\">{}</td>", c.html());
                } else {
                    let _ = write!(h, "<td>{}</td>", c.html());
                }
            }
            h.push_str("</tr>\n");
        }
        h.push_str("</tbody>\n</table>\n");
        for n in &self.notes {
            let _ = writeln!(h, "<p class=\"note\">{}</p>", escape(n));
        }
        h.push_str("</div>\n");
        h
    }
}

/// Tables with at least this many columns are set tighter (class `wide`).
const WIDE_COLUMNS: usize = 12;

/// A column header in HTML: escaped, with a break opportunity after every
/// `.` and `_` of a field path (`damper.compression_n_s_per_m`), so a long
/// name wraps inside its column instead of widening the table past the page.
fn header_html(h: &str) -> String {
    escape(h).replace('.', ".<wbr>").replace('_', "_<wbr>")
}

/// A figure: an inline SVG with a caption.
pub struct Figure {
    /// The SVG markup (from [`crate::render::plots`]).
    pub svg: String,
    /// Caption (plain text).
    pub caption: String,
}

/// The page being written, section by section.
pub struct Page {
    title: String,
    head_html: String,
    body: String,
    toc: Vec<(String, String, u8)>,
    tables: Vec<Table>,
    in_section: bool,
    figure_count: usize,
}

impl Page {
    /// A page with this title; `head_html` goes above the table of contents.
    pub fn new(title: &str, head_html: String) -> Self {
        Self {
            title: title.into(),
            head_html,
            body: String::new(),
            toc: Vec::new(),
            tables: Vec::new(),
            in_section: false,
            figure_count: 0,
        }
    }

    /// Start a numbered top-level section.
    pub fn section(&mut self, id: &str, title: &str) {
        if self.in_section {
            self.body.push_str("</section>\n");
        }
        self.in_section = true;
        let _ = writeln!(
            self.body,
            "<section id=\"{}\">\n<h2>{}</h2>",
            escape(id),
            escape(title)
        );
        self.toc.push((id.into(), title.into(), 2));
    }

    /// A sub-heading inside the current section.
    pub fn subsection(&mut self, id: &str, title: &str) {
        let _ = writeln!(
            self.body,
            "<h3 id=\"{}\">{}</h3>",
            escape(id),
            escape(title)
        );
        self.toc.push((id.into(), title.into(), 3));
    }

    /// A paragraph of plain text (escaped).
    pub fn p(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
    }

    /// Raw HTML that the caller has escaped.
    pub fn raw(&mut self, html: &str) {
        self.body.push_str(html);
        self.body.push('\n');
    }

    /// A table inside a collapsed `<details>` element with this summary line
    /// (the table is in the page, shown on a click, and written as CSV).
    pub fn table_collapsed(&mut self, summary: &str, t: Table) {
        let _ = writeln!(
            self.body,
            "<details class=\"more\"><summary>{}</summary>",
            escape(summary)
        );
        self.table(t);
        self.body.push_str("</details>\n");
    }

    /// Tables side by side (wrapping on a narrow screen).
    pub fn tables_row(&mut self, tables: Vec<Table>) {
        self.body.push_str("<div class=\"table-row\">\n");
        for t in tables {
            self.table(t);
        }
        self.body.push_str("</div>\n");
    }

    /// Add a table (rendered here, kept for its CSV).
    pub fn table(&mut self, t: Table) {
        assert!(
            !self.tables.iter().any(|o| o.id == t.id),
            "duplicate table id {}",
            t.id
        );
        self.body.push_str(&t.to_html());
        self.tables.push(t);
    }

    /// A row of figures, laid out in a grid of `columns` per line.
    pub fn figures(&mut self, figs: Vec<Figure>, columns: usize) {
        let _ = writeln!(self.body, "<div class=\"figs cols{columns}\">");
        for f in figs {
            self.figure_count += 1;
            let _ = writeln!(
                self.body,
                "<figure>\n{}\n<figcaption><b>Figure {}.</b> {}</figcaption>\n</figure>",
                f.svg,
                self.figure_count,
                escape(&f.caption)
            );
        }
        self.body.push_str("</div>\n");
    }

    /// The tables added so far.
    pub fn tables(&self) -> &[Table] {
        &self.tables
    }

    /// Number of figures added so far.
    pub fn figure_count(&self) -> usize {
        self.figure_count
    }

    /// The finished HTML document and the tables.
    pub fn finish(mut self) -> (String, Vec<Table>) {
        if self.in_section {
            self.body.push_str("</section>\n");
        }
        let mut toc = String::from("<nav class=\"toc\"><h2>Contents</h2>\n<ol>\n");
        let mut i = 0;
        while i < self.toc.len() {
            let (id, title, _) = &self.toc[i];
            let _ = write!(toc, "<li><a href=\"#{}\">{}</a>", escape(id), escape(title));
            i += 1;
            let mut subs = String::new();
            while i < self.toc.len() && self.toc[i].2 == 3 {
                let (id, title, _) = &self.toc[i];
                let _ = writeln!(
                    subs,
                    "<li><a href=\"#{}\">{}</a></li>",
                    escape(id),
                    escape(title)
                );
                i += 1;
            }
            if !subs.is_empty() {
                let _ = write!(toc, "\n<ol>\n{subs}</ol>");
            }
            toc.push_str("</li>\n");
        }
        toc.push_str("</ol></nav>\n");
        let html = format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{title}</title>\n<style>\n{css}</style>\n</head>\n<body>\n<main>\n{head}\n{toc}\n{body}</main>\n</body>\n</html>\n",
            title = escape(&self.title),
            css = CSS,
            head = self.head_html,
            toc = toc,
            body = self.body,
        );
        (html, self.tables)
    }
}

/// The page style: system fonts only, nothing fetched.
const CSS: &str = r#"
:root { --lin: #1f77b4; --nl: #e6550d; --exp: #222222; --sim: #1b9e77; --diag: #8e44ad; --meas: #8b0a50; --ink: #1d2330; --muted: #5b6475; --rule: #d5dae3; --band: #f4f6fa; }
* { box-sizing: border-box; }
body { margin: 0; background: #eef1f5; color: var(--ink); font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif; }
main { max-width: 1360px; margin: 0 auto; padding: 24px 32px 64px; background: #ffffff; }
h1 { font-size: 28px; margin: 8px 0 4px; }
h2 { font-size: 22px; margin: 40px 0 12px; padding-bottom: 6px; border-bottom: 2px solid var(--rule); }
h3 { font-size: 17px; margin: 28px 0 8px; }
p { margin: 8px 0; max-width: 1100px; }
.subtitle { color: var(--muted); margin-top: 0; }
code { font: 13px ui-monospace, SFMono-Regular, Menlo, Consolas, monospace; background: var(--band); padding: 1px 4px; border-radius: 3px; }
.key { display: flex; flex-wrap: wrap; gap: 18px; margin: 12px 0; padding: 10px 14px; background: var(--band); border-radius: 6px; }
.key span { display: inline-flex; align-items: center; gap: 6px; }
.key i { display: inline-block; width: 26px; height: 4px; border-radius: 2px; }
.key i.dash { background: repeating-linear-gradient(90deg, var(--diag) 0 6px, transparent 6px 10px) !important; }
.toc { background: var(--band); border-radius: 6px; padding: 4px 18px 10px; margin: 16px 0; columns: 2; column-gap: 40px; }
.toc h2 { border: 0; margin: 8px 0 4px; font-size: 17px; column-span: all; }
.toc ol { margin: 0; padding-left: 0; list-style: none; }
.toc ol ol { padding-left: 22px; }
.toc > ol > li { break-inside: avoid; page-break-inside: avoid; padding-bottom: 4px; }
.toc a { color: var(--ink); text-decoration: none; }
.toc a:hover { text-decoration: underline; }
.table-wrap { overflow-x: auto; margin: 10px 0 18px; }
.table-row { display: flex; flex-wrap: wrap; gap: 0 28px; align-items: flex-start; }
table.data { border-collapse: collapse; font-size: 13.5px; min-width: 40%; }
table.data caption { text-align: left; font-weight: 600; padding: 4px 0 6px; }
table.data caption a.csv { font-weight: 400; font-size: 12px; color: var(--muted); margin-left: 8px; }
table.data th, table.data td { border: 1px solid var(--rule); padding: 4px 8px; vertical-align: top; }
table.data th { background: #e9edf3; text-align: left; font-weight: 600; }
table.data th.src { border-top: 4px solid; }
th.src.lin { border-top-color: var(--lin) !important; }
th.src.nl { border-top-color: var(--nl) !important; }
th.src.exp { border-top-color: var(--exp) !important; }
th.src.sim { border-top-color: var(--sim) !important; }
th.src.diag { border-top-color: var(--diag) !important; }
th.src.meas { border-top-color: var(--meas) !important; }
table.data td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.data td.blank { text-align: center; color: #9aa3b2; }
table.data.wide { font-size: 12.5px; }
table.data.wide th, table.data.wide td { padding: 3px 5px; }
table.data tbody tr:nth-child(even) { background: #fafbfd; }
p.note { font-size: 13px; color: var(--muted); margin: 4px 0; }
.figs { display: grid; gap: 18px 22px; margin: 14px 0 22px; }
.figs.cols1 { grid-template-columns: 1fr; }
.figs.cols2 { grid-template-columns: 1fr 1fr; }
.figs.cols3 { grid-template-columns: 1fr 1fr 1fr; }
.figs.cols4 { grid-template-columns: repeat(4, minmax(0, 1fr)); gap: 12px 14px; }
.figs.cols4 figcaption { font-size: 12px; }
figure { margin: 0; border: 1px solid var(--rule); border-radius: 6px; padding: 8px; background: #ffffff; }
figure svg { display: block; max-width: 100%; height: auto; margin: 0 auto; }
details.more { margin: 8px 0 16px; }
details.more summary { cursor: pointer; color: #1f4e8c; font-weight: 600; }
figcaption { font-size: 13px; color: var(--muted); margin-top: 6px; }
.diff { border-left: 4px solid var(--diag); background: #fbf8fd; padding: 6px 16px 10px; margin: 14px 0; border-radius: 0 6px 6px 0; }
.diff h3 { margin: 8px 0 4px; }
.diff .why { color: #3d4455; }
.verdict { font-weight: 600; }
.summary { background: var(--band); border-radius: 6px; padding: 4px 18px 14px; margin: 16px 0; }
.summary h2 { border: 0; margin: 8px 0 6px; font-size: 19px; }
.cards { display: grid; grid-template-columns: repeat(auto-fit, minmax(390px, 1fr)); gap: 12px 16px; }
.card { background: #ffffff; border: 1px solid var(--rule); border-radius: 6px; padding: 4px 12px 8px; min-width: 0; }
.card h3 { font-size: 15px; margin: 6px 0 4px; }
.card h3 a { color: #1f4e8c; }
.card .where { font-weight: 400; font-size: 12px; color: var(--muted); }
table.mini { border-collapse: collapse; font-size: 13px; width: 100%; }
table.mini th, table.mini td { border-bottom: 1px solid var(--rule); padding: 2px 6px; text-align: left; }
table.mini td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.warn { border-left: 4px solid var(--meas); background: #fdf3f3; padding: 6px 12px; max-width: none; }
footer { margin-top: 40px; color: var(--muted); font-size: 13px; }
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_and_csv_quoting() {
        assert_eq!(
            escape("<a href=\"x\">&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;"
        );
        assert_eq!(csv_quote("plain"), "plain");
        assert_eq!(csv_quote("a, b"), "\"a, b\"");
        assert_eq!(csv_quote("say \"hi\""), "\"say \"\"hi\"\"\"");
    }

    #[test]
    fn table_csv_has_a_header_and_full_precision_numbers() {
        let mut t = Table::new("t", "caption", &["name", "value [N]", "diff"]);
        t.row(vec![
            Cell::text("a, b"),
            Cell::Num(1234.5678, 1),
            Cell::Pct(-2.5),
        ]);
        t.row(vec![
            Cell::text("c"),
            Cell::Blank,
            Cell::diff(Some(2.0), Some(1.0)),
        ]);
        assert_eq!(
            t.to_csv(),
            "name,value [N],diff\n\"a, b\",1234.5678,-2.5\nc,,100\n"
        );
        let h = t.to_html();
        assert!(h.contains("1,234.6"), "{h}");
        assert!(h.contains("+100.0 %"), "{h}");
        assert_eq!(ascii_header("G_d(n₀) [m³]"), "G_d(n0) [m^3]");
        assert_eq!(ascii_header("a_w [m/s²]"), "a_w [m/s^2]");
        assert_eq!(ascii_header("damping ratio ζ"), "damping ratio zeta");
        assert_eq!(significant(9.80665), "9.80665");
        assert_eq!(significant(29261.4), "29,261.4");
        assert_eq!(significant(0.45), "0.45");
        assert_eq!(significant(75530.0), "75,530");
        assert_eq!(significant(1.0e6), "1,000,000");
    }

    #[test]
    fn table_json_carries_full_values_and_null_for_blank() {
        let mut t = Table::new("t", "caption", &["name", "value [N]", "diff", "sig"]);
        t.row(vec![
            Cell::text("a"),
            Cell::Num(1234.5678, 1),
            Cell::Pct(-2.5),
            Cell::Sig(0.125),
        ]);
        t.row(vec![
            Cell::text("b"),
            Cell::Blank,
            Cell::Num(f64::NAN, 2),
            Cell::Blank,
        ]);
        t.note("n");
        assert_eq!(
            serde_json::to_string(&t.to_json()).unwrap(),
            r#"{"id":"t","caption":"caption","file":"tables/t.csv","columns":["name","value [N]","diff","sig"],"rows":[["a",1234.5678,-2.5,0.125],["b",null,null,null]],"notes":["n"]}"#
        );
    }

    #[test]
    fn page_closes_sections_and_lists_them() {
        let mut p = Page::new("T", "<h1>T</h1>".into());
        p.section("one", "One");
        p.subsection("one-a", "One A");
        p.p("x < y");
        p.section("two", "Two");
        let (html, tables) = p.finish();
        assert!(tables.is_empty());
        assert_eq!(html.matches("<section").count(), 2);
        assert_eq!(html.matches("</section>").count(), 2);
        assert!(html.contains("<p>x &lt; y</p>"));
        assert!(html.contains("href=\"#one-a\""));
        assert!(!html.contains("<script"));
    }
}
