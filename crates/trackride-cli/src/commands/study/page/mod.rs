//! `study.html`: the study as one self-contained page (no scripts, no
//! outside resources, inline SVG): what was studied and the vehicle file's
//! own values, the best variants with the link to `best.toml`, the Pareto
//! front, the scatter matrix of parameters against criteria, parallel
//! coordinates, the sensitivity charts and table, and the failed variants.

mod charts;
mod view;

use trackride::study::design::execute::Variant;
use trackride::study::design::parameters::Domain;
use trackride::study::design::results::StudyResults;
use trackride::study::design::spec::StudySpec;

use crate::render::escape;
use view::View;

/// Most rows of the best-variants table.
const BEST_ROWS: usize = 20;
/// Most failed variants listed with their error.
const FAILED_ROWS: usize = 5;

/// A value for a table cell: 5 significant figures (no trailing zeros),
/// in exponent form outside 1e-3 … 1e6; a dash when not finite (a page
/// never shows "NaN").
fn num(x: f64) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    let a = x.abs();
    if a == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&a) {
        return format!("{x:.4e}");
    }
    let decimals = (4 - a.log10().floor() as i32).clamp(0, 8) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The page.
pub fn html(
    spec: &StudySpec,
    variants: &[Variant],
    res: &StudyResults,
    baseline: &Result<Vec<f64>, String>,
) -> String {
    let v = View::new(spec, variants, res, baseline);
    let mut h = String::new();
    let title = format!("trackride study: {}", escape(&spec.name));
    h.push_str(&format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title>\n<style>{CSS}</style></head><body>\n<h1>{title}</h1>\n"
    ));
    header(&mut h, &v, baseline);
    h.push_str("<nav>");
    for (id, name) in SECTIONS {
        h.push_str(&format!("<a href=\"#{id}\">{name}</a> "));
    }
    h.push_str("</nav>\n");
    setup(&mut h, &v, baseline);
    best(&mut h, &v);
    let chart = |h: &mut String, id: &str, name: &str, body: anyhow::Result<String>| {
        h.push_str(&format!("<h2 id=\"{id}\">{name}</h2>\n"));
        match body {
            Ok(b) => h.push_str(&b),
            Err(e) => h.push_str(&format!(
                "<p class=\"warn\">This chart could not be drawn: {}</p>\n",
                escape(&e.to_string())
            )),
        }
    };
    chart(&mut h, "pareto", SECTIONS[2].1, charts::front(&v));
    chart(&mut h, "scatter", SECTIONS[3].1, charts::scatter_matrix(&v));
    chart(&mut h, "parallel", SECTIONS[4].1, charts::parallel(&v));
    chart(
        &mut h,
        "sensitivity",
        SECTIONS[5].1,
        charts::sensitivity(&v),
    );
    sensitivity_table(&mut h, &v);
    failed(&mut h, &v);
    h.push_str("<p>Every variant is in <a href=\"variants.csv\"><code>variants.csv</code></a>; the Pareto set in <a href=\"pareto.csv\"><code>pareto.csv</code></a>; the indices in <a href=\"sensitivity.csv\"><code>sensitivity.csv</code></a>; everything above as numbers in <a href=\"summary.json\"><code>summary.json</code></a>.</p>\n</body></html>\n");
    h
}

/// Section anchors and headings, in page order.
const SECTIONS: [(&str, &str); 7] = [
    ("setup", "Parameters and criteria"),
    ("best", "Best variants"),
    ("pareto", "Pareto front"),
    ("scatter", "Scatter matrix: criteria against parameters"),
    ("parallel", "Parallel coordinates"),
    ("sensitivity", "Sensitivity"),
    ("failed", "Failed variants"),
];

fn header(h: &mut String, v: &View<'_>, baseline: &Result<Vec<f64>, String>) {
    let spec = v.spec;
    let failed = v.variants.iter().filter(|x| x.outcome.is_err()).count();
    let feasible = v.res.feasible.iter().filter(|f| **f).count();
    h.push_str(&format!(
        "<p>Study file <code>{}</code> on vehicle <code>{}</code>, method <b>{}</b>: <b>{}</b> variants, <b>{}</b> failed, <b>{}</b> feasible; Pareto set of <b>{}</b>.</p>\n",
        escape(&spec.file),
        escape(&spec.vehicle.label),
        spec.sampling.method().as_str(),
        v.variants.len(),
        failed,
        feasible,
        v.res.pareto.len()
    ));
    match baseline {
        Ok(vals) => {
            let list: Vec<String> = spec
                .criteria()
                .zip(vals)
                .map(|(c, x)| format!("{} = {}", escape(&c.name), num(*x)))
                .collect();
            let ok = spec
                .criteria()
                .zip(vals)
                .all(|(c, &x)| c.violation(x) == 0.0);
            h.push_str(&format!(
                "<p>The vehicle file itself (the baseline, marked ◆ in the charts): {}; it {} every constraint.</p>\n",
                list.join(", "),
                if ok { "meets" } else { "does not meet" }
            ));
        }
        Err(e) => h.push_str(&format!(
            "<p class=\"warn\">The vehicle file itself failed, so the charts have no baseline: {}</p>\n",
            escape(e)
        )),
    }
}

fn setup(h: &mut String, v: &View<'_>, baseline: &Result<Vec<f64>, String>) {
    let spec = v.spec;
    h.push_str(&format!(
        "<h2 id=\"setup\">{}</h2>\n<div class=\"wide\"><table><tr><th>parameter</th><th>short name</th><th>fields set</th><th>domain</th><th>vehicle file</th></tr>\n",
        SECTIONS[0].1
    ));
    for (p, label) in spec.parameters.iter().zip(&v.params) {
        let domain = match &p.domain {
            Domain::Range { lo, hi } => format!("{} to {}", num(*lo), num(*hi)),
            Domain::Scale { lo, hi } => format!("× {} to × {}", num(*lo), num(*hi)),
            Domain::Values(v) => v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", "),
        };
        h.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&p.path),
            escape(&label.short),
            p.fields.len(),
            domain,
            num(p.baseline())
        ));
    }
    h.push_str("</table></div>\n<div class=\"wide\"><table><tr><th>criterion</th><th>role</th><th>metric</th><th>goal or bounds</th><th>vehicle file</th></tr>\n");
    for (j, c) in spec.criteria().enumerate() {
        let role = if c.goal.is_some() {
            "objective"
        } else {
            "constraint"
        };
        let aim = match (c.goal, c.min, c.max) {
            (Some(g), _, _) => g.as_str().to_string(),
            (None, Some(lo), Some(hi)) => format!("{} ≤ x ≤ {}", num(lo), num(hi)),
            (None, Some(lo), None) => format!("≥ {}", num(lo)),
            (None, None, Some(hi)) => format!("≤ {}", num(hi)),
            (None, None, None) => String::new(),
        };
        let base = match baseline {
            Ok(vals) => num(vals[j]),
            Err(_) => "failed".into(),
        };
        h.push_str(&format!(
            "<tr><td>{}</td><td>{role}</td><td><code>{}</code></td><td>{aim}</td><td>{base}</td></tr>\n",
            escape(&c.name),
            escape(&v.criteria[j].axis),
        ));
    }
    h.push_str("</table></div>\n");
}

/// The best variants: the recommended one, the best of each objective,
/// then the rest of the Pareto set; with no feasible variant, the least
/// infeasible ones (the first rank).
fn best(h: &mut String, v: &View<'_>) {
    let res = v.res;
    h.push_str(&format!("<h2 id=\"best\">{}</h2>\n", SECTIONS[1].1));
    match res.recommended {
        Some(id) => h.push_str(&format!(
            "<p class=\"best\">Recommended: <b>variant {id}</b>. Its vehicle file is <a href=\"best.toml\" download><code>best.toml</code></a> beside this page: the study's vehicle file with the chosen values, each carrying its provenance (\"study {}, variant {id}\"), ready for <code>trackride simulate --vehicle best.toml</code>.</p>\n",
            escape(&v.spec.name)
        )),
        None => h.push_str(
            "<p class=\"warn\">No variant meets every constraint, so none is recommended and no <code>best.toml</code> is written. The table lists the variants nearest to feasible (the first constrained rank).</p>\n",
        ),
    }
    let mut rows: Vec<(usize, String)> = Vec::new();
    let push = |rows: &mut Vec<(usize, String)>, id: usize, role: String| match rows
        .iter_mut()
        .find(|(i, _)| *i == id)
    {
        Some((_, r)) => {
            r.push_str(", ");
            r.push_str(&role);
        }
        None => rows.push((id, role)),
    };
    if let Some(id) = res.recommended {
        push(&mut rows, id, "recommended".into());
    }
    for b in &res.best {
        push(&mut rows, b.id, format!("best {}", escape(&b.objective)));
    }
    if res.pareto.is_empty() {
        for (k, r) in res.rank.iter().enumerate() {
            if *r == Some(1) {
                push(&mut rows, k + 1, "least infeasible".into());
            }
        }
    } else {
        for &id in &res.pareto {
            push(&mut rows, id, "Pareto".into());
        }
    }
    let total = rows.len();
    if total == 0 {
        h.push_str("<p class=\"warn\">No variant has values.</p>\n");
        return;
    }
    h.push_str(
        "<div class=\"wide\"><table><tr><th>id</th><th>role</th><th>rank</th><th>feasible</th>",
    );
    for p in &v.params {
        h.push_str(&format!("<th>{}</th>", escape(&p.short)));
    }
    for c in &v.criteria {
        h.push_str(&format!("<th>{}</th>", escape(&c.short)));
    }
    h.push_str("</tr>\n");
    if let Some(base) = v.baseline {
        h.push_str("<tr class=\"base\"><td>file</td><td>the vehicle file</td><td></td><td></td>");
        for p in &v.spec.parameters {
            h.push_str(&format!("<td>{}</td>", num(p.baseline())));
        }
        for x in base {
            h.push_str(&format!("<td>{}</td>", num(*x)));
        }
        h.push_str("</tr>\n");
    }
    for (id, role) in rows.into_iter().take(BEST_ROWS) {
        let k = id - 1;
        let var = &v.variants[k];
        h.push_str(&format!(
            "<tr><td>{id}</td><td class=\"role\">{role}</td><td>{}</td><td>{}</td>",
            res.rank[k].map_or("—".into(), |r| r.to_string()),
            if res.feasible[k] { "yes" } else { "no" }
        ));
        for x in &var.x {
            h.push_str(&format!("<td>{}</td>", num(*x)));
        }
        for x in var.outcome.as_ref().map(|v| &v[..]).unwrap_or(&[]) {
            h.push_str(&format!("<td>{}</td>", num(*x)));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table></div>\n");
    if total > BEST_ROWS {
        h.push_str(&format!(
            "<p>The first {BEST_ROWS} of {total} rows; the whole Pareto set is in <a href=\"pareto.csv\"><code>pareto.csv</code></a>.</p>\n"
        ));
    }
}

fn sensitivity_table(h: &mut String, v: &View<'_>) {
    if v.res.sensitivity.is_empty() {
        h.push_str("<p>No sensitivity indices.</p>\n");
    } else {
        h.push_str("<div class=\"wide\"><table><tr><th>criterion</th><th>parameter</th><th>first-order S</th><th>total S_T</th><th>SRRC</th><th>R² of the rank regression</th></tr>\n");
        for s in &v.res.sensitivity {
            let opt = |x: Option<f64>| x.map_or("—".to_string(), num);
            let ci = |x: Option<f64>, ci: Option<[f64; 2]>| match (x, ci) {
                (Some(x), Some([lo, hi])) => format!("{} [{}, {}]", num(x), num(lo), num(hi)),
                (x, _) => opt(x),
            };
            h.push_str(&format!(
                "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                escape(&s.objective),
                escape(&s.parameter),
                ci(s.first_order, s.ci.as_ref().map(|c| c.first_order)),
                ci(s.total, s.ci.as_ref().map(|c| c.total)),
                opt(s.srrc),
                opt(s.srrc_r2)
            ));
        }
        h.push_str("</table></div>\n");
    }
    for n in &v.res.notes {
        h.push_str(&format!("<p class=\"warn\">{}</p>\n", escape(n)));
    }
}

fn failed(h: &mut String, v: &View<'_>) {
    h.push_str(&format!("<h2 id=\"failed\">{}</h2>\n", SECTIONS[6].1));
    let failed: Vec<(usize, &str)> = v
        .variants
        .iter()
        .filter_map(|x| x.outcome.as_ref().err().map(|e| (x.id, e.as_str())))
        .collect();
    if failed.is_empty() {
        h.push_str("<p>None: every variant has values.</p>\n");
        return;
    }
    h.push_str(&format!(
        "<p class=\"warn\">{} of {} variants failed (their rows in <code>variants.csv</code> carry the error){}:</p>\n<div class=\"wide\"><table><tr><th>id</th><th>error</th></tr>\n",
        failed.len(),
        v.variants.len(),
        if failed.len() > FAILED_ROWS {
            format!("; the first {FAILED_ROWS}")
        } else {
            String::new()
        }
    ));
    for (id, e) in failed.iter().take(FAILED_ROWS) {
        h.push_str(&format!(
            "<tr><td>{id}</td><td class=\"err\">{}</td></tr>\n",
            escape(e)
        ));
    }
    h.push_str("</table></div>\n");
}

const CSS: &str = "body{font-family:sans-serif;max-width:1300px;margin:2em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right;white-space:nowrap}\
th{background:#f0f0f0;white-space:normal;overflow-wrap:anywhere}td:first-child,th:first-child{text-align:left}.wide{overflow-x:auto;max-width:100%}\
td.err{text-align:left;white-space:normal;max-width:70em}td.role{white-space:normal;min-width:9em;text-align:left}tr.base td{background:#f6f6f6;font-style:italic}\
.warn{color:#a40000}code{font-size:0.95em}nav a{margin-right:1em}\
.figs{display:flex;flex-wrap:wrap;gap:12px}figure{margin:0.5em 0}figcaption{max-width:620px;font-size:0.9em;color:#444}\
.matrix{display:grid;gap:4px}.legend span{margin-right:1.2em;font-weight:bold}.best{font-size:1.1em}\
svg.plot{display:block}";

#[cfg(test)]
mod tests {
    use super::*;
    use trackride::study::design::results;

    /// A study of many made-up variants: the charts draw capped, seeded
    /// samples and say so, and the page stays free of "NaN".
    #[test]
    fn cells_show_five_significant_figures_and_never_nan() {
        assert_eq!(num(23672.5194), "23673");
        assert_eq!(num(0.712345678), "0.71235");
        assert_eq!(num(2000.0), "2000");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-5.55e-17), "-5.5500e-17");
        assert_eq!(num(f64::NAN), "—");
        assert_eq!(num(f64::INFINITY), "—");
    }

    #[test]
    fn a_large_study_is_drawn_as_a_sample() {
        let text = r#"
name = "large"
vehicle = "bmp2"
[[parameters]]
path = "suspensions.*.spring.wheel_rate_n_per_m"
scale = [0.7, 1.3]
[sampling]
method = "lhs"
samples = 4000
[[objectives]]
name = "f1"
metric = "mode_frequency_hz"
mode = "hull bounce"
goal = "minimize"
[[objectives]]
name = "f2"
metric = "mode_frequency_hz"
mode = "hull pitch"
goal = "minimize"
"#;
        let spec = StudySpec::from_toml_str(text, "large.toml", std::path::Path::new(".")).unwrap();
        let n = 4000;
        let variants: Vec<Variant> = (0..n)
            .map(|k| {
                let x = 0.7 + 0.6 * (k as f64 / n as f64);
                let t = (k as f64 * 0.37).sin();
                Variant {
                    id: k + 1,
                    x: vec![x],
                    // Every 50th variant on the front f1 + f2 = 1; the rest behind it.
                    outcome: if k % 97 == 5 {
                        Err("made-up failure".into())
                    } else if k % 50 == 0 {
                        Ok(vec![x - 0.7, 1.0 - (x - 0.7)])
                    } else {
                        Ok(vec![x - 0.7 + 0.1 + t.abs(), 1.2 - (x - 0.7) + t.abs()])
                    },
                }
            })
            .collect();
        let res = results::analyse(&spec, &variants);
        let on_front = (0..n).filter(|k| k % 50 == 0 && k % 97 != 5).count();
        assert_eq!(res.pareto.len(), on_front);
        let page = html(&spec, &variants, &res, &Ok(vec![0.4, 0.9]));
        assert!(!page.contains("NaN"));
        let front = {
            let a = page.find("<svg id=\"plot-pareto-1-2\"").unwrap();
            &page[a..a + page[a..].find("</svg>").unwrap()]
        };
        // Dominated feasible marks: capped at the front's sample size.
        let light = front.matches("fill=\"#9EC9E9\"").count();
        assert!(light <= charts::FRONT_POINTS + 1, "{light}");
        assert!(light > charts::FRONT_POINTS / 2, "{light}");
        assert!(page.contains(&format!(
            "a seeded sample of {} of the",
            charts::FRONT_POINTS
        )));
        // Parallel coordinates: every Pareto line, a sample of the others.
        assert!(page.contains(&format!(
            "a seeded sample of {} of the",
            charts::PARALLEL_LINES
        )));
        assert!(page.contains("failed"));
        assert!(page.contains("made-up failure"));
    }
}
