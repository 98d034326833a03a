//! The charts of `study.html`, each an HTML fragment with its inline SVG:
//! the Pareto front (or, for one objective, its histogram), the scatter
//! matrix of parameters against criteria, parallel coordinates and the
//! sensitivity bars. A chart with nothing to draw is left out with a
//! sentence saying why, never drawn empty.

use anyhow::Result;
use plotters::style::RGBColor;

use super::view::{Class, Drawn, View, subsample};
use crate::render::Source;
use crate::render::escape;
use crate::render::parallel::{Axis, LineGroup, ParallelPlot};
use crate::render::plots::{
    BarChart, BarGroup, HLine, PointSet, Series, Shape, VLine, XyPlot, palette,
};

/// Most points of one class on a front plot.
pub const FRONT_POINTS: usize = 3000;
/// Most points of one class in a scatter-matrix panel.
pub const PANEL_POINTS: usize = 800;
/// Most Pareto polylines, and most other polylines, in parallel coordinates.
pub const PARALLEL_LINES: usize = 400;
/// Most objective pairs drawn as fronts.
const MAX_PAIRS: usize = 6;

/// Dominated feasible variants.
const FEASIBLE: RGBColor = palette::LINEAR_LIGHT;
/// Variants that break a constraint.
const INFEASIBLE: RGBColor = palette::GHOST;
/// The Pareto set.
fn pareto_color() -> RGBColor {
    Source::Nonlinear.color()
}
/// The vehicle file.
const BASELINE: RGBColor = palette::INK;
/// The recommended variant.
const RECOMMENDED: RGBColor = palette::MARK;
/// Constraint bounds.
const BOUND: RGBColor = RGBColor(0x1b, 0x9e, 0x77);

fn figure(svg: &str, caption: &str) -> String {
    format!("<figure>{svg}<figcaption>{caption}</figcaption></figure>\n")
}

/// "all 12" or "a seeded sample of 800 of 12,000".
fn drawn_text(d: &Drawn, what: &str) -> String {
    if d.shown.len() == d.of {
        format!("{} {what}", d.of)
    } else {
        format!(
            "a seeded sample of {} of the {} {what}",
            d.shown.len(),
            d.of
        )
    }
}

/// Points (x, y) of the variants `ks` for which both values exist.
fn xy(
    ks: &[usize],
    x: impl Fn(usize) -> Option<f64>,
    y: impl Fn(usize) -> Option<f64>,
) -> Vec<(f64, f64)> {
    ks.iter().filter_map(|&k| Some((x(k)?, y(k)?))).collect()
}

/// The three classes drawn, at most `cap` each.
fn classes(v: &View<'_>, cap: usize) -> [(Class, Drawn); 3] {
    [Class::Infeasible, Class::Feasible, Class::Pareto].map(|c| (c, subsample(&v.of_class(c), cap)))
}

fn class_points(class: Class, pts: Vec<(f64, f64)>, labelled: bool, n: usize) -> PointSet {
    let (label, color, shape, r) = match class {
        Class::Infeasible => (format!("infeasible ({n})"), INFEASIBLE, Shape::Cross, 3),
        Class::Feasible => (
            format!("feasible, dominated ({n})"),
            FEASIBLE,
            Shape::Dot,
            3,
        ),
        Class::Pareto => (format!("Pareto set ({n})"), pareto_color(), Shape::Dot, 4),
    };
    PointSet::new(
        if labelled { label } else { String::new() },
        color,
        shape,
        pts,
    )
    .radius(r)
}

/// A sentence on what a plot of these classes leaves out.
fn sampling_note(drawn: &[(Class, Drawn)]) -> String {
    let cut: Vec<String> = drawn
        .iter()
        .filter(|(_, d)| d.shown.len() < d.of)
        .map(|(c, d)| {
            let what = match c {
                Class::Pareto => "Pareto variants",
                Class::Feasible => "dominated feasible variants",
                Class::Infeasible => "infeasible variants",
            };
            drawn_text(d, what)
        })
        .collect();
    if cut.is_empty() {
        String::new()
    } else {
        format!(" Drawn: {}.", cut.join("; "))
    }
}

/// The Pareto section: fronts of objective pairs, or for one objective the
/// histogram of its values.
pub fn front(v: &View<'_>) -> Result<String> {
    let n_obj = v.spec.objectives.len();
    if !v.any_values() {
        return Ok(
            "<p class=\"warn\">No variant has values: there is no front to draw.</p>\n".into(),
        );
    }
    if n_obj < 2 {
        return histogram(v, 0);
    }
    let mut pairs = Vec::new();
    for a in 0..n_obj {
        for b in a + 1..n_obj {
            pairs.push((a, b));
        }
    }
    let total = pairs.len();
    pairs.truncate(MAX_PAIRS);
    let drawn = classes(v, FRONT_POINTS);
    let mut h = String::new();
    if n_obj > 2 {
        h.push_str(&format!(
            "<p>{n_obj} objectives: each plot is one pair, showing the Pareto set of all {n_obj} (its points are not joined, as a projection is not a front){}.</p>\n",
            if total > pairs.len() {
                format!("; the first {} of {total} pairs", pairs.len())
            } else {
                String::new()
            }
        ));
    }
    h.push_str("<div class=\"figs\">\n");
    for (a, b) in pairs {
        let title = if n_obj == 2 {
            format!(
                "Pareto front: {} against {}",
                v.criteria[b].short, v.criteria[a].short
            )
        } else {
            format!(
                "Pareto set: {} against {}",
                v.criteria[b].short, v.criteria[a].short
            )
        };
        let mut p = XyPlot::new(
            &format!("plot-pareto-{}-{}", a + 1, b + 1),
            &title,
            &v.criteria[a].axis,
            &v.criteria[b].axis,
        );
        p.size = if n_obj == 2 { (820, 500) } else { (620, 440) };
        for (class, d) in &drawn {
            let pts = xy(&d.shown, |k| v.value(k, a), |k| v.value(k, b));
            if pts.is_empty() {
                continue;
            }
            if *class == Class::Pareto && n_obj == 2 {
                let mut line = pts.clone();
                line.sort_by(|p, q| p.0.total_cmp(&q.0));
                p.series
                    .push(Series::new("", pareto_color(), line).width(1));
            }
            p.points.push(class_points(*class, pts, true, d.of));
        }
        if let Some(base) = v.baseline {
            p.points.push(
                PointSet::new(
                    "baseline: the vehicle file",
                    BASELINE,
                    Shape::Diamond,
                    vec![(base[a], base[b])],
                )
                .radius(6),
            );
        }
        if let Some(k) = v.recommended()
            && let (Some(x), Some(y)) = (v.value(k, a), v.value(k, b))
        {
            p.points.push(
                PointSet::new(
                    format!("recommended: variant {}", k + 1),
                    RECOMMENDED,
                    Shape::Ring,
                    vec![(x, y)],
                )
                .radius(9),
            );
        }
        p.pad_x();
        h.push_str(&figure(
            &p.render()?,
            &format!(
                "{} against {}: every evaluated variant; the Pareto set {}{}{}.{}",
                escape(&v.criteria[b].short),
                escape(&v.criteria[a].short),
                if n_obj == 2 {
                    "in orange, joined"
                } else {
                    "in orange"
                },
                if v.baseline.is_some() {
                    "; the vehicle file as a black diamond"
                } else {
                    ""
                },
                if v.recommended().is_some() {
                    "; the recommended variant ringed in red"
                } else {
                    ""
                },
                sampling_note(&drawn)
            ),
        ));
    }
    h.push_str("</div>\n");
    Ok(h)
}

/// Histogram of criterion `j` over the evaluated variants, and over the
/// feasible ones, with the vehicle file and the recommended variant marked.
fn histogram(v: &View<'_>, j: usize) -> Result<String> {
    let all: Vec<f64> = (0..v.variants.len())
        .filter_map(|k| v.value(k, j))
        .collect();
    let feasible: Vec<f64> = (0..v.variants.len())
        .filter(|&k| v.res.feasible[k])
        .filter_map(|k| v.value(k, j))
        .collect();
    let (mut lo, mut hi) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if hi - lo <= 1e-12 * (1.0 + hi.abs()) {
        let d = if hi == 0.0 { 0.5 } else { 0.05 * hi.abs() };
        lo -= d;
        hi += d;
    }
    let bins = ((all.len() as f64).sqrt().round() as usize).clamp(5, 40);
    let width = (hi - lo) / bins as f64;
    let stairs = |xs: &[f64]| -> Vec<(f64, f64)> {
        let mut counts = vec![0usize; bins];
        for &x in xs {
            let b = (((x - lo) / width) as usize).min(bins - 1);
            counts[b] += 1;
        }
        let mut pts = vec![(lo, 0.0)];
        for (b, &c) in counts.iter().enumerate() {
            let x0 = lo + b as f64 * width;
            pts.push((x0, c as f64));
            pts.push((x0 + width, c as f64));
        }
        pts.push((hi, 0.0));
        pts
    };
    let c = &v.criteria[j];
    let mut p = XyPlot::new(
        "plot-histogram",
        &format!("Distribution of {} over the variants", c.short),
        &c.axis,
        "variants per bin [-]",
    );
    p.size = (760, 400);
    p.x_range = Some((lo, hi));
    p.series
        .push(Series::of(Source::Linear, stairs(&all)).label(format!("evaluated ({})", all.len())));
    if !feasible.is_empty() {
        p.series.push(
            Series::new(
                format!("feasible ({})", feasible.len()),
                pareto_color(),
                stairs(&feasible),
            )
            .width(3),
        );
    }
    if let Some(base) = v.baseline {
        p.vlines.push(VLine {
            label: format!("the vehicle file ({})", crate::render::plots::tick(base[j])),
            color: BASELINE,
            x: base[j].clamp(lo, hi),
        });
    }
    if let Some(k) = v.recommended()
        && let Some(x) = v.value(k, j)
    {
        p.vlines.push(VLine {
            label: format!("recommended: variant {}", k + 1),
            color: RECOMMENDED,
            x,
        });
    }
    Ok(format!(
        "<p>One objective: no front; its distribution here, and its value against each parameter in the scatter matrix.</p>\n<div class=\"figs\">{}</div>\n",
        figure(
            &p.render()?,
            &format!(
                "How many variants give each value of {}: every evaluated variant (blue) and the feasible ones (orange).",
                escape(&c.short)
            )
        )
    ))
}

/// The scatter matrix: a panel per criterion (row) and parameter (column).
pub fn scatter_matrix(v: &View<'_>) -> Result<String> {
    if !v.any_values() {
        return Ok("<p class=\"warn\">No variant has values: nothing to plot.</p>\n".into());
    }
    let drawn = classes(v, PANEL_POINTS);
    let criteria: Vec<_> = v.spec.criteria().collect();
    let np = v.params.len();
    let mut h = format!(
        "<p class=\"legend\"><span style=\"color:#{}\">● Pareto set</span> <span style=\"color:#{}\">● feasible, dominated</span> <span style=\"color:#{}\">× infeasible</span> <span style=\"color:#{}\">◆ the vehicle file</span> <span style=\"color:#{}\">○ recommended</span> <span style=\"color:#{}\">- - constraint bound</span>{}</p>\n<div class=\"wide\"><div class=\"matrix\" style=\"grid-template-columns:repeat({np},310px)\">\n",
        hex(pareto_color()),
        hex(FEASIBLE),
        hex(INFEASIBLE),
        hex(BASELINE),
        hex(RECOMMENDED),
        hex(BOUND),
        sampling_note(&drawn)
    );
    for (j, c) in criteria.iter().enumerate() {
        for (i, param) in v.params.iter().enumerate() {
            let mut p = XyPlot::new(
                &format!("plot-scatter-c{}-p{}", j + 1, i + 1),
                &format!("{} against {}", v.criteria[j].short, param.short),
                &param.axis,
                &v.criteria[j].axis,
            );
            p.size = (310, 250);
            p.compact = true;
            let x_of = |k: usize| Some(v.variants[k].x[i]).filter(|x| x.is_finite());
            for (class, d) in &drawn {
                let pts = xy(&d.shown, x_of, |k| v.value(k, j));
                if !pts.is_empty() {
                    p.points.push(class_points(*class, pts, false, d.of));
                }
            }
            if let Some(base) = v.baseline {
                let bx = v.spec.parameters[i].baseline();
                p.points.push(
                    PointSet::new("", BASELINE, Shape::Diamond, vec![(bx, base[j])]).radius(5),
                );
            }
            if let Some(k) = v.recommended()
                && let (Some(x), Some(y)) = (x_of(k), v.value(k, j))
            {
                p.points
                    .push(PointSet::new("", RECOMMENDED, Shape::Ring, vec![(x, y)]).radius(7));
            }
            for y in [c.min, c.max]
                .into_iter()
                .flatten()
                .filter(|y| y.is_finite())
            {
                p.hlines.push(HLine {
                    label: String::new(),
                    color: BOUND,
                    y,
                    dashed: true,
                });
            }
            p.pad_x();
            h.push_str(&p.render()?);
            h.push('\n');
        }
    }
    h.push_str("</div></div>\n");
    Ok(h)
}

/// `RRGGBB` of a colour.
fn hex(c: RGBColor) -> String {
    format!("{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Parallel coordinates: parameters, then criteria.
pub fn parallel(v: &View<'_>) -> Result<String> {
    if !v.any_values() {
        return Ok("<p class=\"warn\">No variant has values: nothing to plot.</p>\n".into());
    }
    let nc = v.criteria.len();
    let row = |k: usize| -> Vec<f64> {
        let mut r = v.variants[k].x.clone();
        r.extend((0..nc).map(|j| v.value(k, j).unwrap_or(f64::NAN)));
        r
    };
    let evaluated: Vec<usize> = (0..v.variants.len())
        .filter(|&k| v.class[k].is_some())
        .collect();
    let mut axes: Vec<Axis> = v
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let label = if v.spec.parameters[i].is_scale() {
                format!("{} (×)", p.short)
            } else {
                p.short.clone()
            };
            let base = v.baseline.map(|_| v.spec.parameters[i].baseline());
            Axis::spanning(
                label,
                evaluated.iter().map(|&k| v.variants[k].x[i]).chain(base),
            )
        })
        .collect();
    for (j, c) in v.spec.criteria().enumerate() {
        let aim = match c.goal {
            Some(trackride::study::design::spec::Goal::Minimize) => " (min)",
            Some(trackride::study::design::spec::Goal::Maximize) => " (max)",
            None => " (constraint)",
        };
        axes.push(Axis::spanning(
            format!("{}{aim}", v.criteria[j].short),
            evaluated
                .iter()
                .filter_map(|&k| v.value(k, j))
                .chain(v.baseline.map(|b| b[j])),
        ));
    }
    let pareto = subsample(&v.of_class(Class::Pareto), PARALLEL_LINES);
    let mut others: Vec<usize> = v.of_class(Class::Feasible);
    others.extend(v.of_class(Class::Infeasible));
    others.sort_unstable();
    let others = subsample(&others, PARALLEL_LINES);
    let (mut infeasible, mut feasible) = (Vec::new(), Vec::new());
    for &k in &others.shown {
        if v.class[k] == Some(Class::Infeasible) {
            infeasible.push(row(k));
        } else {
            feasible.push(row(k));
        }
    }
    let mut groups = Vec::new();
    if !infeasible.is_empty() {
        let mut g = LineGroup::new(
            format!("infeasible ({})", infeasible.len()),
            INFEASIBLE,
            infeasible,
        );
        g.opacity = 0.55;
        groups.push(g);
    }
    if !feasible.is_empty() {
        let mut g = LineGroup::new(
            format!("feasible, dominated ({})", feasible.len()),
            Source::Linear.color(),
            feasible,
        );
        g.opacity = 0.35;
        groups.push(g);
    }
    if !pareto.shown.is_empty() {
        let mut g = LineGroup::new(
            format!("Pareto set ({})", pareto.shown.len()),
            pareto_color(),
            pareto.shown.iter().map(|&k| row(k)).collect(),
        );
        g.width = 2;
        g.opacity = 0.85;
        groups.push(g);
    }
    if let Some(base) = v.baseline {
        let mut r: Vec<f64> = v.spec.parameters.iter().map(|p| p.baseline()).collect();
        r.extend_from_slice(base);
        let mut g = LineGroup::new("the vehicle file", BASELINE, vec![r]);
        g.width = 2;
        g.dashed = true;
        groups.push(g);
    }
    if let Some(k) = v.recommended() {
        let mut g = LineGroup::new(
            format!("recommended: variant {}", k + 1),
            RECOMMENDED,
            vec![row(k)],
        );
        g.width = 3;
        groups.push(g);
    }
    let width = (150 * axes.len() as u32 + 120).clamp(760, 1260);
    let p = ParallelPlot {
        id: "plot-parallel".into(),
        title: "Parallel coordinates: parameters, then criteria".into(),
        axes,
        groups,
        size: (width, 470),
    };
    let drawn = if pareto.shown.len() < pareto.of || others.shown.len() < others.of {
        format!(
            " Drawn: {}, and {}.",
            drawn_text(&pareto, "Pareto variants"),
            drawn_text(&others, "other evaluated variants")
        )
    } else {
        String::new()
    };
    Ok(format!(
        "<div class=\"wide\">{}</div>\n",
        figure(
            &p.render()?,
            &format!(
                "One line per evaluated variant over axes each scaled from its smallest value (bottom) to its largest (top) among them and the vehicle file; failed variants are left out.{drawn}"
            )
        )
    ))
}

/// Sensitivity bars per criterion: Sobol' first-order and total indices
/// with their intervals when the plan gives them, else the SRRC.
pub fn sensitivity(v: &View<'_>) -> Result<String> {
    let cats: Vec<String> = v.params.iter().map(|p| p.short.clone()).collect();
    let mut h = String::from("<div class=\"figs\">\n");
    let mut skipped = Vec::new();
    let mut drawn = 0;
    for (j, c) in v.spec.criteria().enumerate() {
        let rows: Vec<_> = v
            .res
            .sensitivity
            .iter()
            .filter(|s| s.objective == c.name)
            .collect();
        let fin = |x: Option<f64>| x.filter(|x| x.is_finite());
        let sobol = rows
            .iter()
            .any(|s| fin(s.first_order).is_some() || fin(s.total).is_some());
        let srrc = rows.iter().any(|s| fin(s.srrc).is_some());
        let (groups, y_label, what) = if sobol {
            let ci = |f: fn(&trackride::study::design::results::Intervals) -> [f64; 2]| {
                rows.iter()
                    .map(|s| {
                        s.ci.as_ref()
                            .map(f)
                            .filter(|i| i.iter().all(|x| x.is_finite()))
                    })
                    .collect::<Vec<_>>()
            };
            (
                vec![
                    BarGroup::new(
                        "first-order S",
                        Source::Linear.color(),
                        rows.iter().map(|s| fin(s.first_order)).collect(),
                    )
                    .with_intervals(ci(|i| i.first_order)),
                    BarGroup::new(
                        "total S_T",
                        pareto_color(),
                        rows.iter().map(|s| fin(s.total)).collect(),
                    )
                    .with_intervals(ci(|i| i.total)),
                ],
                "Sobol' index [-]",
                "first-order and total Sobol' indices, whiskers their bootstrap confidence intervals",
            )
        } else if srrc {
            (
                vec![BarGroup::new(
                    "SRRC",
                    Source::Linear.color(),
                    rows.iter().map(|s| fin(s.srrc)).collect(),
                )],
                "SRRC [-] (signed)",
                "standardised rank-regression coefficients (signed: positive when the criterion grows with the parameter)",
            )
        } else {
            skipped.push(c.name.clone());
            continue;
        };
        let r2 = rows.iter().find_map(|s| fin(s.srrc_r2));
        let chart = BarChart {
            id: format!("plot-sensitivity-{}", j + 1),
            title: format!("Sensitivity of {}", v.criteria[j].short),
            y_label: y_label.into(),
            x_label: "parameter".into(),
            categories: cats.clone(),
            groups,
            size: ((140 * cats.len() as u32 + 260).clamp(620, 1260), 360),
        };
        let r2 = match (sobol, r2) {
            (false, Some(r2)) => format!(
                " The rank regression explains R² = {} of the ranks' variance.",
                crate::render::plots::tick(r2)
            ),
            _ => String::new(),
        };
        h.push_str(&figure(
            &chart.render()?,
            &format!("{}: {what}.{r2}", escape(&c.name)),
        ));
        drawn += 1;
    }
    h.push_str("</div>\n");
    if drawn == 0 {
        h.clear();
    }
    if !skipped.is_empty() {
        h.push_str(&format!(
            "<p class=\"warn\">No sensitivity to draw for {} (a constant criterion, or too few variants with values).</p>\n",
            escape(&skipped.join(", "))
        ));
    }
    Ok(h)
}
