//! The parameters of a design study or a calibration: numeric fields of the
//! vehicle file (by [`crate::vehicle::paths`] path, globs allowed) and the
//! values each may take.
//!
//! A study maps a unit coordinate `u ∈ [0, 1]` onto each parameter:
//! - [`Domain::Range`] `[lo, hi]`: the value `lo + u (hi − lo)`, set on every
//!   field the path matches;
//! - [`Domain::Values`] `[v_0 … v_{n−1}]`: the value `v_⌊u n⌋` (index
//!   clamped to `n − 1`), set on every match;
//! - [`Domain::Scale`] `[s_lo, s_hi]`: the factor `s = s_lo + u (s_hi − s_lo)`,
//!   each match set to `s ×` its own value in the file.
//!
//! A glob therefore moves every match together: one sample, one value (or
//! one factor).

use thiserror::Error;

use crate::vehicle::{PathError, VehicleDocument};

/// The values a parameter may take.
#[derive(Clone, Debug, PartialEq)]
pub enum Domain {
    /// Every value from `lo` to `hi`, in the field's unit.
    Range {
        /// Smallest value.
        lo: f64,
        /// Largest value.
        hi: f64,
    },
    /// One of a list of values, in the field's unit.
    Values(Vec<f64>),
    /// A factor from `lo` to `hi` on the file's value of each match.
    Scale {
        /// Smallest factor.
        lo: f64,
        /// Largest factor.
        hi: f64,
    },
}

/// Why a parameter is refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ParameterError {
    /// The path does not address a numeric field.
    #[error(transparent)]
    Path(#[from] PathError),
    /// The domain is empty, reversed or not finite.
    #[error("{0}")]
    Domain(String),
    /// The path matches a field the model does not use: a geometry recorded
    /// beside stated rates for comparison only (`geometry_check`, a stated
    /// suspension ratio), so varying it would change no result.
    #[error(
        "`{path}` matches `{field}`, which the model does not use: {why}; to vary a torsion bar, give the spring as \
         torsion_bar (the rate from Eq. 2), or as wheel_rate_n_per_m with torsion_bar and reference_geometry (the stated \
         rate scaled by Eq. 2 as the bar changes), and vary torsion_bar's field"
    )]
    ComparisonOnly {
        /// The path as written.
        path: String,
        /// The concrete field.
        field: String,
        /// Why the model does not read it.
        why: &'static str,
    },
}

/// Why the model does not read `field`, if it does not: the file records it
/// beside stated rates for comparison only.
fn comparison_only(field: &str) -> Option<&'static str> {
    let segments: Vec<&str> = field.split('.').collect();
    if segments.contains(&"geometry_check") {
        Some("geometry_check records geometry beside stated rates for comparison only")
    } else if segments.last() == Some(&"stated_suspension_ratio") {
        Some("a stated suspension ratio is compared with the damper geometry, not used")
    } else if segments.contains(&"reference_geometry") {
        Some(
            "reference_geometry is the bar the stated rate belongs to; the rate follows torsion_bar",
        )
    } else {
        None
    }
}

/// A parameter: the path as written, the fields it matches with their
/// values in the file, and its domain.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// The path as the user wrote it (the column name in results).
    pub path: String,
    /// Every concrete field the path matches, with its value in the file
    /// (the field's unit).
    pub fields: Vec<(String, f64)>,
    /// The values it may take.
    pub domain: Domain,
}

impl Parameter {
    /// Resolve `path` in `doc` and check `domain`: a range or scale needs
    /// finite `lo ≤ hi`, a value list at least one finite value.
    ///
    /// # Errors
    /// [`ParameterError::Path`] when the path matches no numeric field,
    /// [`ParameterError::Domain`] for an empty, reversed or non-finite domain.
    pub fn resolve(
        doc: &VehicleDocument,
        path: &str,
        domain: Domain,
    ) -> Result<Self, ParameterError> {
        check_domain(&domain)?;
        let fields = doc.get(path)?;
        if let Some((field, why)) = fields
            .iter()
            .find_map(|(f, _)| comparison_only(f).map(|why| (f, why)))
        {
            return Err(ParameterError::ComparisonOnly {
                path: path.to_string(),
                field: field.clone(),
                why,
            });
        }
        Ok(Self {
            path: path.to_string(),
            fields,
            domain,
        })
    }

    /// Number of levels of a full-factorial plan this parameter fixes: the
    /// list's length for [`Domain::Values`], `None` (the plan's choice)
    /// otherwise.
    pub fn levels(&self) -> Option<usize> {
        match &self.domain {
            Domain::Values(v) => Some(v.len()),
            Domain::Range { .. } | Domain::Scale { .. } => None,
        }
    }

    /// The coordinate this parameter shows in results for unit coordinate
    /// `u` (clamped to [0, 1]): the value for a range or list, the factor
    /// for a scale.
    pub fn coordinate(&self, u: f64) -> f64 {
        let u = if u.is_nan() { 0.5 } else { u.clamp(0.0, 1.0) };
        match &self.domain {
            Domain::Range { lo, hi } | Domain::Scale { lo, hi } => lo + u * (hi - lo),
            Domain::Values(v) => v[((u * v.len() as f64) as usize).min(v.len() - 1)],
        }
    }

    /// The unit coordinate that gives `x` ([`Parameter::coordinate`]'s
    /// inverse; for a list, the middle of the level of the nearest value;
    /// for a degenerate range `lo = hi`, 0.5).
    pub fn unit(&self, x: f64) -> f64 {
        match &self.domain {
            Domain::Range { lo, hi } | Domain::Scale { lo, hi } => {
                if hi > lo {
                    ((x - lo) / (hi - lo)).clamp(0.0, 1.0)
                } else {
                    0.5
                }
            }
            Domain::Values(v) => {
                let i = (0..v.len())
                    .min_by(|&a, &b| (v[a] - x).abs().total_cmp(&(v[b] - x).abs()))
                    .unwrap_or(0);
                (i as f64 + 0.5) / v.len() as f64
            }
        }
    }

    /// The coordinate of the vehicle file itself: the value of the first
    /// match, or the factor 1 for a scale.
    pub fn baseline(&self) -> f64 {
        match self.domain {
            Domain::Scale { .. } => 1.0,
            Domain::Range { .. } | Domain::Values(_) => self.fields[0].1,
        }
    }

    /// The parameter's column in results: its path, or `PATH (scale)` for a
    /// factor.
    pub fn column(&self) -> String {
        if self.is_scale() {
            format!("{} (scale)", self.path)
        } else {
            self.path.clone()
        }
    }

    /// Whether results show a factor rather than a value.
    pub fn is_scale(&self) -> bool {
        matches!(self.domain, Domain::Scale { .. })
    }

    /// The field values that coordinate `x` sets: `x` on every match, or for
    /// a scale `x ×` each match's value in the file.
    pub fn assignments(&self, x: f64) -> impl Iterator<Item = (&str, f64)> + '_ {
        let scale = self.is_scale();
        self.fields
            .iter()
            .map(move |(f, v0)| (f.as_str(), if scale { x * v0 } else { x }))
    }
}

/// The domain is finite and not empty.
fn check_domain(domain: &Domain) -> Result<(), ParameterError> {
    match domain {
        Domain::Range { lo, hi } | Domain::Scale { lo, hi } => {
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(ParameterError::Domain(format!(
                    "[{lo}, {hi}]: both ends must be finite numbers"
                )));
            }
            if lo > hi {
                return Err(ParameterError::Domain(format!(
                    "[{lo}, {hi}]: the first end must not exceed the second"
                )));
            }
            Ok(())
        }
        Domain::Values(v) => {
            if v.is_empty() {
                return Err(ParameterError::Domain("the list of values is empty".into()));
            }
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(ParameterError::Domain(format!(
                    "the list holds {x}: every value must be a finite number"
                )));
            }
            Ok(())
        }
    }
}

/// The vehicle document with every parameter `k` set to coordinate `x[k]`
/// (as [`Parameter::assignments`]), each set field's provenance `source`
/// (or the field's own form kept when `None`).
///
/// # Errors
/// [`PathError`] only if a resolved field has gone from `doc` (a parameter
/// resolved against another document).
pub fn apply(
    doc: &VehicleDocument,
    parameters: &[Parameter],
    x: &[f64],
    source: Option<&str>,
) -> Result<VehicleDocument, PathError> {
    let values: Vec<(&str, f64)> = parameters
        .iter()
        .zip(x)
        .flat_map(|(p, &xk)| p.assignments(xk))
        .collect();
    doc.with_values(&values, source)
}

#[cfg(test)]
mod tests {
    use super::*;

    const RATE: &str = "suspensions.*.spring.wheel_rate_n_per_m";

    #[test]
    fn coordinates_map_the_unit_interval_onto_the_domain() {
        let doc = VehicleDocument::bmp2();
        let p =
            Parameter::resolve(&doc, "hull.mass_kg", Domain::Range { lo: 10e3, hi: 14e3 }).unwrap();
        assert_eq!(p.coordinate(0.0), 10e3);
        assert_eq!(p.coordinate(0.25), 11e3);
        assert_eq!(p.coordinate(1.0), 14e3);
        assert_eq!(p.coordinate(7.0), 14e3);
        assert!((p.unit(11e3) - 0.25).abs() < 1e-15);
        let l =
            Parameter::resolve(&doc, "hull.mass_kg", Domain::Values(vec![1e4, 2e4, 3e4])).unwrap();
        assert_eq!(l.levels(), Some(3));
        assert_eq!(l.coordinate(0.0), 1e4);
        assert_eq!(l.coordinate(0.34), 2e4);
        assert_eq!(l.coordinate(1.0), 3e4);
        for (i, v) in [1e4, 2e4, 3e4].into_iter().enumerate() {
            assert_eq!(l.unit(v), (i as f64 + 0.5) / 3.0);
            assert_eq!(l.coordinate(l.unit(v)), v);
        }
    }

    /// The shipped file's torsion bar sets the rate (scaled from the
    /// stated one), so a diameter parameter moves it as d⁴; a path into a
    /// comparison-only record (`geometry_check`, a stated ratio, the
    /// reference bar) is refused, naming the field.
    #[test]
    fn parameters_on_comparison_only_fields_are_refused() {
        let doc = VehicleDocument::bmp2();
        let d = "suspensions.*.spring.torsion_bar.bar_diameter_m";
        let p = Parameter::resolve(
            &doc,
            d,
            Domain::Range {
                lo: 0.034,
                hi: 0.042,
            },
        )
        .unwrap();
        assert_eq!(p.fields.len(), 3);
        let v = apply(&doc, &[p], &[0.038 * 1.1], None)
            .unwrap()
            .vehicle()
            .unwrap();
        let k = v.stations[0].spring.wheel_rate_n_per_m.value;
        assert!((k - 75530.0 * 1.1f64.powi(4)).abs() < 1e-6 * k, "{k}");
        for (path, word) in [
            (
                "suspensions.front_damped.damper.geometry_check.lever_length_m",
                "geometry_check",
            ),
            (
                "suspensions.rear_damped.damper.geometry_check.stated_suspension_ratio",
                "geometry_check",
            ),
            (
                "suspensions.undamped.spring.reference_geometry.bar_diameter_m",
                "reference_geometry",
            ),
        ] {
            let e = Parameter::resolve(&doc, path, Domain::Scale { lo: 0.9, hi: 1.1 }).unwrap_err();
            let ParameterError::ComparisonOnly { field, why, .. } = &e else {
                panic!("{path}: {e}")
            };
            assert_eq!(field, path);
            assert!(why.contains(word), "{why}");
            assert!(e.to_string().contains("torsion_bar"), "{e}");
        }
    }

    #[test]
    fn a_scale_moves_each_match_by_the_same_factor() {
        let doc = VehicleDocument::bmp2();
        let p = Parameter::resolve(&doc, RATE, Domain::Scale { lo: 0.5, hi: 1.5 }).unwrap();
        assert!(p.fields.len() >= 2, "{:?}", p.fields);
        assert_eq!(p.baseline(), 1.0);
        let next = apply(&doc, std::slice::from_ref(&p), &[1.2], Some("test")).unwrap();
        for (f, v0) in &p.fields {
            let got = next.get(f).unwrap()[0].1;
            assert!((got - 1.2 * v0).abs() <= 1e-9 * v0, "{f}: {got} vs {v0}");
        }
    }

    #[test]
    fn a_range_sets_every_match_to_one_value() {
        let doc = VehicleDocument::bmp2();
        let p = Parameter::resolve(&doc, RATE, Domain::Range { lo: 5e4, hi: 2e5 }).unwrap();
        let next = apply(&doc, std::slice::from_ref(&p), &[1e5], None).unwrap();
        assert!(next.get(RATE).unwrap().iter().all(|(_, v)| *v == 1e5));
        assert_eq!(p.baseline(), p.fields[0].1);
    }

    #[test]
    fn bad_domains_and_paths_are_refused() {
        let doc = VehicleDocument::bmp2();
        let bad = |d| Parameter::resolve(&doc, "hull.mass_kg", d).unwrap_err();
        assert!(matches!(
            bad(Domain::Range { lo: 2.0, hi: 1.0 }),
            ParameterError::Domain(_)
        ));
        assert!(matches!(
            bad(Domain::Scale {
                lo: f64::NAN,
                hi: 1.0
            }),
            ParameterError::Domain(_)
        ));
        assert!(matches!(
            bad(Domain::Values(vec![])),
            ParameterError::Domain(_)
        ));
        assert!(matches!(
            bad(Domain::Values(vec![1.0, f64::INFINITY])),
            ParameterError::Domain(_)
        ));
        let e = Parameter::resolve(&doc, "hull.mass_kgg", Domain::Range { lo: 1.0, hi: 2.0 })
            .unwrap_err();
        assert!(matches!(e, ParameterError::Path(_)), "{e}");
    }
}
