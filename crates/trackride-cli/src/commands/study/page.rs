//! `study.html`: the study as one self-contained page (no scripts, no
//! outside resources): what was studied, the baseline, the best variants,
//! and the sensitivity table.

use trackride::study::design::execute::Variant;
use trackride::study::design::results::StudyResults;
use trackride::study::design::spec::StudySpec;

use super::journal;
use crate::render::{compact, escape};

/// Most rows of the best-variants table.
const BEST_ROWS: usize = 20;

fn num(x: f64) -> String {
    if x.is_finite() {
        let a = x.abs();
        if a != 0.0 && !(1e-3..1e6).contains(&a) {
            format!("{x:.4e}")
        } else {
            format!("{}", (x * 1e4).round() / 1e4)
        }
    } else {
        compact(x)
    }
}

/// The page.
pub fn html(
    spec: &StudySpec,
    variants: &[Variant],
    res: &StudyResults,
    baseline: &Result<Vec<f64>, String>,
) -> String {
    let mut h = String::new();
    let title = format!("trackride study: {}", escape(&spec.name));
    h.push_str(&format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title>\n<style>{CSS}</style></head><body>\n<h1>{title}</h1>\n"
    ));
    let failed = variants.iter().filter(|v| v.outcome.is_err()).count();
    let feasible = res.feasible.iter().filter(|f| **f).count();
    h.push_str(&format!(
        "<p>Study file <code>{}</code> on vehicle <code>{}</code>, method <b>{}</b>: {} variants, {} failed, {} feasible; Pareto set of {}.</p>\n",
        escape(&spec.file),
        escape(&spec.vehicle.label),
        spec.sampling.method().as_str(),
        variants.len(),
        failed,
        feasible,
        res.pareto.len()
    ));
    // Parameters and criteria.
    h.push_str("<h2 id=\"setup\">Parameters and criteria</h2>\n<div class=\"wide\"><table><tr><th>parameter</th><th>fields set</th><th>domain</th><th>vehicle file</th></tr>\n");
    for p in &spec.parameters {
        use trackride::study::design::parameters::Domain;
        let domain = match &p.domain {
            Domain::Range { lo, hi } => format!("{} to {}", num(*lo), num(*hi)),
            Domain::Scale { lo, hi } => format!("× {} to × {}", num(*lo), num(*hi)),
            Domain::Values(v) => v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", "),
        };
        h.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&p.path),
            p.fields.len(),
            domain,
            num(p.baseline())
        ));
    }
    h.push_str("</table></div>\n<div class=\"wide\"><table><tr><th>criterion</th><th>role</th><th>metric</th><th>goal or bounds</th><th>baseline</th></tr>\n");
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
            Ok(v) => num(v[j]),
            Err(_) => "failed".into(),
        };
        h.push_str(&format!(
            "<tr><td>{}</td><td>{role}</td><td><code>{}</code> {}</td><td>{aim}</td><td>{base}</td></tr>\n",
            escape(&c.name),
            c.metric.kind().as_str(),
            c.metric.kind().unit().map_or(String::new(), |u| format!("({u})"))
        ));
    }
    h.push_str("</table></div>\n");
    if let Err(e) = baseline {
        h.push_str(&format!(
            "<p class=\"warn\">The vehicle file itself failed: {}</p>\n",
            escape(e)
        ));
    }
    // Best variants: the Pareto set, recommended first.
    h.push_str("<h2 id=\"best\">Best variants</h2>\n");
    match res.recommended {
        Some(id) => h.push_str(&format!(
            "<p>Recommended: <b>variant {id}</b>, written as <a href=\"best.toml\"><code>best.toml</code></a> (the vehicle file with the study's values, each with its provenance).</p>\n"
        )),
        None => h.push_str("<p class=\"warn\">No variant meets every constraint.</p>\n"),
    }
    let header = journal::header(spec);
    let np = spec.parameters.len();
    let nc = spec.criteria().count();
    h.push_str("<div class=\"wide\"><table><tr>");
    for col in &header[..1 + np + nc] {
        h.push_str(&format!("<th>{}</th>", escape(col)));
    }
    h.push_str("</tr>\n");
    let mut ids: Vec<usize> = res.recommended.into_iter().collect();
    ids.extend(res.pareto.iter().filter(|id| Some(**id) != res.recommended));
    for id in ids.into_iter().take(BEST_ROWS) {
        let v = &variants[id - 1];
        h.push_str(&format!("<tr><td>{id}</td>"));
        for x in &v.x {
            h.push_str(&format!("<td>{}</td>", num(*x)));
        }
        for x in v.outcome.as_ref().map(|v| &v[..]).unwrap_or(&[]) {
            h.push_str(&format!("<td>{}</td>", num(*x)));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table></div>\n");
    // Sensitivity.
    h.push_str("<h2 id=\"sensitivity\">Sensitivity</h2>\n<div class=\"wide\"><table><tr><th>criterion</th><th>parameter</th><th>first-order S</th><th>total S_T</th><th>SRRC</th></tr>\n");
    for s in &res.sensitivity {
        let opt = |x: Option<f64>| x.map_or("—".to_string(), num);
        let ci = |x: Option<f64>, ci: Option<[f64; 2]>| match (x, ci) {
            (Some(x), Some([lo, hi])) => format!("{} [{}, {}]", num(x), num(lo), num(hi)),
            (x, _) => opt(x),
        };
        h.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&s.objective),
            escape(&s.parameter),
            ci(s.first_order, s.ci.as_ref().map(|c| c.first_order)),
            ci(s.total, s.ci.as_ref().map(|c| c.total)),
            opt(s.srrc)
        ));
    }
    h.push_str("</table></div>\n");
    for n in &res.notes {
        h.push_str(&format!("<p class=\"warn\">{}</p>\n", escape(n)));
    }
    h.push_str("<p>Every variant is in <a href=\"variants.csv\"><code>variants.csv</code></a>; the Pareto set in <a href=\"pareto.csv\"><code>pareto.csv</code></a>.</p>\n</body></html>\n");
    h
}

const CSS: &str = "body{font-family:sans-serif;max-width:1300px;margin:2em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}\
th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}.wide{overflow-x:auto}\
.warn{color:#a40000}code{font-size:0.95em}";
