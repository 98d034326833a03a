//! What the charts of `study.html` share: short names and axis labels of
//! parameters and criteria, the class of every variant (Pareto, feasible,
//! infeasible, failed), and the seeded subsample drawn when a study has
//! more variants than a chart can show.

use trackride::study::design::execute::Variant;
use trackride::study::design::metric::Metric;
use trackride::study::design::results::StudyResults;
use trackride::study::design::spec::{Criterion, Goal, StudySpec};

/// How a variant is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// In the Pareto set (feasible, rank 1).
    Pareto,
    /// Meets every constraint, dominated.
    Feasible,
    /// Has values, breaks a constraint.
    Infeasible,
}

/// Names and labels of one axis quantity.
#[derive(Clone, Debug)]
pub struct Label {
    /// Short name (unique in the study).
    pub short: String,
    /// Axis label: short name, unit, and for an objective the direction
    /// that is better.
    pub axis: String,
}

/// The study as the charts see it.
pub struct View<'a> {
    /// The study.
    pub spec: &'a StudySpec,
    /// Every variant, id order.
    pub variants: &'a [Variant],
    /// The findings.
    pub res: &'a StudyResults,
    /// The vehicle file's own values, when it has them.
    pub baseline: Option<&'a [f64]>,
    /// Per parameter.
    pub params: Vec<Label>,
    /// Per criterion (objectives, then constraints).
    pub criteria: Vec<Label>,
    /// Per variant: its class, `None` for a failed one.
    pub class: Vec<Option<Class>>,
}

impl<'a> View<'a> {
    /// The view of a finished study.
    pub fn new(
        spec: &'a StudySpec,
        variants: &'a [Variant],
        res: &'a StudyResults,
        baseline: &'a Result<Vec<f64>, String>,
    ) -> Self {
        let paths: Vec<&str> = spec.parameters.iter().map(|p| p.path.as_str()).collect();
        let params = short_names(&paths)
            .into_iter()
            .zip(&spec.parameters)
            .map(|(short, p)| {
                let axis = if p.is_scale() {
                    format!("{short} [× file value]")
                } else {
                    short.clone()
                };
                Label { short, axis }
            })
            .collect();
        let units = criterion_units(spec);
        let criteria = spec
            .criteria()
            .zip(units)
            .map(|(c, unit)| Label {
                short: c.name.clone(),
                axis: criterion_axis(c, unit.as_deref()),
            })
            .collect();
        let class = variants
            .iter()
            .enumerate()
            .map(|(k, v)| {
                v.outcome.as_ref().ok().map(|_| {
                    if res.pareto.binary_search(&v.id).is_ok() {
                        Class::Pareto
                    } else if res.feasible[k] {
                        Class::Feasible
                    } else {
                        Class::Infeasible
                    }
                })
            })
            .collect();
        Self {
            spec,
            variants,
            res,
            baseline: baseline.as_ref().ok().map(|v| &v[..]),
            params,
            criteria,
            class,
        }
    }

    /// Criterion `j` of variant `k` (index, not id), when it has values.
    pub fn value(&self, k: usize, j: usize) -> Option<f64> {
        self.variants[k]
            .outcome
            .as_ref()
            .ok()
            .and_then(|v| v.get(j).copied())
            .filter(|x| x.is_finite())
    }

    /// Indices of the variants of `class`.
    pub fn of_class(&self, class: Class) -> Vec<usize> {
        (0..self.variants.len())
            .filter(|&k| self.class[k] == Some(class))
            .collect()
    }

    /// Whether any variant has values.
    pub fn any_values(&self) -> bool {
        self.class.iter().any(Option::is_some)
    }

    /// The index of the recommended variant.
    pub fn recommended(&self) -> Option<usize> {
        self.res.recommended.map(|id| id - 1)
    }
}

/// What a chart draws of a group of variants: at most `cap` of `all`.
pub struct Drawn {
    /// Indices drawn (ascending).
    pub shown: Vec<usize>,
    /// How many there were.
    pub of: usize,
}

/// At most `cap` of `indices`, chosen by a fixed seeded hash of each
/// variant's index (so the same study always draws the same ones, and a
/// larger cap draws a superset), returned in ascending order.
pub fn subsample(indices: &[usize], cap: usize) -> Drawn {
    if indices.len() <= cap {
        return Drawn {
            shown: indices.to_vec(),
            of: indices.len(),
        };
    }
    let mut keyed: Vec<(u64, usize)> = indices.iter().map(|&k| (mix(k as u64), k)).collect();
    keyed.sort_unstable();
    let mut shown: Vec<usize> = keyed[..cap].iter().map(|&(_, k)| k).collect();
    shown.sort_unstable();
    Drawn {
        shown,
        of: indices.len(),
    }
}

/// SplitMix64's finaliser of `x` plus a fixed seed: a well-spread hash.
fn mix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Short names of parameter paths: the last segment, or more segments
/// until every name differs (the whole path at worst).
pub fn short_names(paths: &[&str]) -> Vec<String> {
    let segments: Vec<Vec<&str>> = paths.iter().map(|p| p.split('.').collect()).collect();
    let tail = |k: usize, n: usize| -> String {
        let s = &segments[k];
        s[s.len().saturating_sub(n)..].join(".")
    };
    let mut depth = vec![1usize; paths.len()];
    loop {
        let names: Vec<String> = (0..paths.len()).map(|k| tail(k, depth[k])).collect();
        let mut changed = false;
        for a in 0..paths.len() {
            let clash = (0..paths.len()).any(|b| b != a && names[b] == names[a]);
            if clash && depth[a] < segments[a].len() {
                depth[a] += 1;
                changed = true;
            }
        }
        if !changed {
            return names;
        }
    }
}

/// The unit of each criterion's values: the metric's, or for a channel
/// statistic the channel's (SI), when the vehicle names it.
fn criterion_units(spec: &StudySpec) -> Vec<Option<String>> {
    let channels = spec
        .vehicle
        .document
        .vehicle()
        .map(|v| trackride::sim::available_channels(&v))
        .unwrap_or_default();
    spec.criteria()
        .map(|c| {
            let kind = c.metric.kind();
            match (&c.metric, kind.unit()) {
                (_, Some(u)) => Some(u.to_string()),
                (Metric::Channel { channel, .. }, None) => channels
                    .iter()
                    .find(|(n, _, _)| n == channel)
                    .map(|(_, _, k)| k.unit().to_string()),
                (_, None) => None,
            }
        })
        .collect()
}

/// `name [unit] (← better)` for an objective to minimise, `(better →)` to
/// maximise; a constraint shows its bounds.
fn criterion_axis(c: &Criterion, unit: Option<&str>) -> String {
    let unit = match unit {
        Some("1") => " [-]".to_string(),
        Some(u) => format!(" [{u}]"),
        None => String::new(),
    };
    let aim = match c.goal {
        Some(Goal::Minimize) => " (← better)",
        Some(Goal::Maximize) => " (better →)",
        None => "",
    };
    format!("{}{unit}{aim}", c.name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_names_grow_until_they_differ() {
        assert_eq!(
            short_names(&["a.b.rate", "a.c.rate", "x.mass"]),
            vec!["b.rate", "c.rate", "mass"]
        );
        assert_eq!(short_names(&["same", "same"]), vec!["same", "same"]);
    }

    #[test]
    fn a_subsample_is_capped_stable_and_sorted() {
        let all: Vec<usize> = (0..10_000).collect();
        let a = subsample(&all, 300);
        assert_eq!(a.shown.len(), 300);
        assert_eq!(a.of, 10_000);
        assert!(a.shown.windows(2).all(|w| w[0] < w[1]));
        let b = subsample(&all, 600);
        assert!(a.shown.iter().all(|k| b.shown.contains(k)));
        assert_eq!(subsample(&all[..5], 300).shown, vec![0, 1, 2, 3, 4]);
        // Spread over the range, not the first ids.
        assert!(a.shown.iter().any(|&k| k > 9_000));
    }
}
