//! Numeric fields of a vehicle file addressed by path, for design studies
//! and calibration: `hull.mass_kg`,
//! `suspensions.front_damped.damper.compression_n_s_per_m`,
//! `stations.3.wheel_mass_kg`, `suspensions.*.spring.wheel_rate_n_per_m`.
//!
//! A path is a dot-separated list of segments. In a table a segment names a
//! key; in an array (`stations`, `sensors`) it is a 0-based index. `*` in a
//! segment matches any run of characters, so `*` alone is every key or
//! every element, and `*_damped` every key ending in `_damped`. A numeric
//! field is a bare number or a `{ value, source }` table; its path ends at
//! the field (`hull.mass_kg`), never at `value`.
//!
//! [`VehicleDocument`] holds the file as a TOML document: [`VehicleDocument::get`]
//! reads every field a path matches, [`VehicleDocument::with_values`] gives a
//! new document with fields set (their provenance recorded in `source`), and
//! [`VehicleDocument::vehicle`] validates it into a [`Vehicle`].

use thiserror::Error;
use toml::{Table, Value};

use super::{Vehicle, VehicleError};

/// Why a path does not address a numeric field.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PathError {
    /// The path is empty or has an empty segment.
    #[error("`{path}` is not a field path (segments separated by single dots)")]
    Malformed {
        /// The path as written.
        path: String,
    },
    /// No field matches.
    #[error("`{path}` matches no field of the vehicle: at `{at}` {reason}")]
    NoMatch {
        /// The path as written.
        path: String,
        /// The part of the path that was found.
        at: String,
        /// What is there instead (the keys or the array length).
        reason: String,
    },
    /// A matched field is not a number.
    #[error("`{path}` matches `{field}`, which is not a number")]
    NotNumeric {
        /// The path as written.
        path: String,
        /// The concrete field.
        field: String,
    },
}

/// A vehicle file as a TOML document, with the file name for messages.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleDocument {
    root: Table,
    file: String,
}

/// Whether `pattern` (with `*` matching any run of characters) matches `text`.
fn glob(pattern: &str, text: &str) -> bool {
    let Some((head, rest)) = pattern.split_once('*') else {
        return pattern == text;
    };
    let Some(mut tail) = text.strip_prefix(head) else {
        return false;
    };
    let pieces: Vec<&str> = rest.split('*').collect();
    let (last, middle) = pieces.split_last().expect("split gives one piece at least");
    for piece in middle {
        match tail.find(piece) {
            Some(i) => tail = &tail[i + piece.len()..],
            None => return false,
        }
    }
    tail.len() >= last.len() && tail.ends_with(last)
}

/// Whether `t` is a `{ value, source }` number rather than a section.
fn is_quantity(t: &Table) -> bool {
    t.contains_key("value") && t.keys().all(|k| k == "value" || k == "source")
}

/// The number a field holds: a bare number or the `value` of a
/// `{ value, source }` table.
fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        Value::Table(t) if is_quantity(t) => t.get("value").and_then(|v| match v {
            Value::Float(x) => Some(*x),
            Value::Integer(i) => Some(*i as f64),
            _ => None,
        }),
        _ => None,
    }
}

/// Every concrete field path under `v` matching `segments`, in document
/// order; `found` is the concrete path to `v`. On no match, the deepest
/// place the search reached and what is there.
fn resolve(
    v: &Value,
    segments: &[&str],
    found: &str,
    out: &mut Vec<String>,
) -> Option<(String, String)> {
    let Some((seg, rest)) = segments.split_first() else {
        out.push(found.to_string());
        return None;
    };
    let join = |k: &str| {
        if found.is_empty() {
            k.to_string()
        } else {
            format!("{found}.{k}")
        }
    };
    let mut miss = None;
    let before = out.len();
    match v {
        Value::Table(t) if is_quantity(t) => {
            return Some((
                found.into(),
                format!("there is a number (its path ends at `{found}`), so no `{seg}`"),
            ));
        }
        Value::Table(t) => return resolve_table(t, segments, found, out),
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                if glob(seg, &i.to_string()) {
                    if let Some(m) = resolve(child, rest, &join(&i.to_string()), out) {
                        miss.get_or_insert(m);
                    }
                }
            }
            if out.len() == before && miss.is_none() {
                return Some((
                    found.into(),
                    format!(
                        "`{seg}` is not an index of its {} entries (0 to {})",
                        items.len(),
                        items.len().saturating_sub(1)
                    ),
                ));
            }
        }
        _ => {
            return Some((
                found.into(),
                format!("there is a value, not a table, so no `{seg}`"),
            ));
        }
    }
    if out.len() == before { miss } else { None }
}

/// [`resolve`] for a table that is a section (not a `{ value, source }`
/// number); `segments` is not empty.
fn resolve_table(
    t: &Table,
    segments: &[&str],
    found: &str,
    out: &mut Vec<String>,
) -> Option<(String, String)> {
    let (seg, rest) = segments.split_first().expect("a segment to match");
    let before = out.len();
    let mut miss = None;
    for (k, child) in t {
        if glob(seg, k) {
            let path = if found.is_empty() {
                k.clone()
            } else {
                format!("{found}.{k}")
            };
            if let Some(m) = resolve(child, rest, &path, out) {
                miss.get_or_insert(m);
            }
        }
    }
    if out.len() == before && miss.is_none() {
        let keys: Vec<&str> = t.keys().map(String::as_str).collect();
        return Some((
            if found.is_empty() {
                "the top level".into()
            } else {
                found.into()
            },
            format!("there is no `{seg}`; the keys are {}", keys.join(", ")),
        ));
    }
    if out.len() == before { miss } else { None }
}

/// The value at concrete path `path` (segments known to exist).
fn at<'a>(root: &'a Table, path: &str) -> &'a Value {
    let mut segs = path.split('.');
    let first = segs.next().expect("a concrete path has a segment");
    let mut v = &root[first];
    for s in segs {
        v = match v {
            Value::Table(t) => &t[s],
            Value::Array(a) => &a[s.parse::<usize>().expect("resolved index")],
            _ => unreachable!("resolved paths run through tables and arrays"),
        };
    }
    v
}

/// [`at`], mutable.
fn at_mut<'a>(root: &'a mut Table, path: &str) -> &'a mut Value {
    let mut segs = path.split('.');
    let first = segs.next().expect("a concrete path has a segment");
    let mut v = root.get_mut(first).expect("resolved path exists");
    for s in segs {
        v = match v {
            Value::Table(t) => t.get_mut(s).expect("resolved path exists"),
            Value::Array(a) => &mut a[s.parse::<usize>().expect("resolved index")],
            _ => unreachable!("resolved paths run through tables and arrays"),
        };
    }
    v
}

impl VehicleDocument {
    /// The document of vehicle file text `text` (named `file` in messages).
    ///
    /// # Errors
    /// [`VehicleError`] if the text is not TOML or is not a valid vehicle.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, VehicleError> {
        // Validate first, so a document always describes a valid vehicle.
        Vehicle::from_toml_str(text, file)?;
        let root: Table = toml::from_str(text).expect("a valid vehicle file is TOML");
        Ok(Self {
            root,
            file: file.to_string(),
        })
    }

    /// The embedded BMP-II.
    pub fn bmp2() -> Self {
        Self::from_toml_str(super::BMP2_TOML, super::BMP2_FILE_NAME)
            .expect("the embedded BMP-II is valid")
    }

    /// The concrete paths of every numeric field `path` matches, in
    /// document order (`suspensions.*.damper.rebound_n_s_per_m` →
    /// `suspensions.front_damped.damper.rebound_n_s_per_m`, …).
    ///
    /// # Errors
    /// [`PathError`] when the path is malformed, matches nothing (naming
    /// where the match stopped and what is there) or matches a field that is
    /// not a number.
    pub fn fields(&self, path: &str) -> Result<Vec<String>, PathError> {
        let segments: Vec<&str> = path.split('.').collect();
        if path.trim().is_empty() || segments.iter().any(|s| s.is_empty()) {
            return Err(PathError::Malformed { path: path.into() });
        }
        let mut out = Vec::new();
        let miss = resolve_table(&self.root, &segments, "", &mut out);
        if out.is_empty() {
            let (at, reason) =
                miss.unwrap_or_else(|| ("the top level".into(), "nothing matches".into()));
            return Err(PathError::NoMatch {
                path: path.into(),
                at,
                reason,
            });
        }
        if let Some(field) = out.iter().find(|f| number(at(&self.root, f)).is_none()) {
            return Err(PathError::NotNumeric {
                path: path.into(),
                field: field.clone(),
            });
        }
        Ok(out)
    }

    /// Every numeric field `path` matches, as `(concrete path, value)`, in
    /// the file's units (the field's suffix names them).
    ///
    /// # Errors
    /// As [`VehicleDocument::fields`].
    pub fn get(&self, path: &str) -> Result<Vec<(String, f64)>, PathError> {
        Ok(self
            .fields(path)?
            .into_iter()
            .map(|f| {
                let x = number(at(&self.root, &f)).expect("checked numeric");
                (f, x)
            })
            .collect())
    }

    /// A new document with every field each `(path, value)` matches set to
    /// the value, applied in order (a later path overrides an earlier one);
    /// with `provenance`, each set field becomes `{ value, source =
    /// provenance }`, else the field keeps its form (a bare number stays
    /// bare, a table keeps its other keys).
    ///
    /// # Errors
    /// As [`VehicleDocument::fields`] for the first bad path.
    pub fn with_values(
        &self,
        values: &[(&str, f64)],
        provenance: Option<&str>,
    ) -> Result<Self, PathError> {
        let mut next = self.clone();
        for &(path, x) in values {
            for field in self.fields(path)? {
                let v = at_mut(&mut next.root, &field);
                match (v, provenance) {
                    (v, Some(source)) => {
                        let mut t = Table::new();
                        t.insert("value".into(), Value::Float(x));
                        t.insert("source".into(), Value::String(source.into()));
                        *v = Value::Table(t);
                    }
                    (Value::Table(t), None) => {
                        t.insert("value".into(), Value::Float(x));
                    }
                    (v, None) => *v = Value::Float(x),
                }
            }
        }
        Ok(next)
    }

    /// The document as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.root).expect("a TOML table serializes")
    }

    /// The validated vehicle the document describes.
    ///
    /// # Errors
    /// [`VehicleError`] when a set value makes it invalid (out of range, a
    /// station order broken), naming the field.
    pub fn vehicle(&self) -> Result<Vehicle, VehicleError> {
        // Lines of the rewritten text are not those of the user's file: the
        // name says so, the field path in the message is what finds it.
        Vehicle::from_toml_str(&self.to_toml(), &format!("{} (as rewritten)", self.file))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glob_matches_runs_of_characters() {
        assert!(glob("*", "anything"));
        assert!(glob("*_damped", "front_damped"));
        assert!(!glob("*_damped", "undamped"));
        assert!(glob("front*", "front_damped"));
        assert!(glob("f*t_d*d", "front_damped"));
        assert!(!glob("f*x*d", "front_damped"));
        assert!(glob("1", "1"));
        assert!(!glob("1", "10"));
    }

    /// Reading, globbing and setting fields of the BMP-II, and the vehicle
    /// built from the set document has the new values.
    #[test]
    fn paths_read_and_set_the_bmp2() {
        let doc = VehicleDocument::bmp2();
        let v = Vehicle::bmp2();
        let got = doc.get("hull.mass_kg").unwrap();
        assert_eq!(got.len(), 1);
        let (field, mass) = (&got[0].0, got[0].1);
        assert_eq!(field, "hull.mass_kg");
        assert_eq!(mass, v.hull.mass_kg.value);
        let rates = doc
            .get("suspensions.*.damper.compression_n_s_per_m")
            .unwrap();
        assert_eq!(rates.len(), 2, "{rates:?}");
        let wheels = doc.get("stations.*.wheel_mass_kg").unwrap();
        assert_eq!(wheels.len(), 12);
        assert_eq!(wheels[3].0, "stations.3.wheel_mass_kg");
        let next = doc
            .with_values(
                &[
                    ("hull.mass_kg", 13_000.0),
                    ("stations.*.wheel_mass_kg", 200.0),
                ],
                Some("study test, variant 1"),
            )
            .unwrap();
        let nv = next.vehicle().unwrap();
        assert_eq!(nv.hull.mass_kg.value, 13_000.0);
        assert_eq!(
            nv.hull.mass_kg.source.as_deref(),
            Some("study test, variant 1")
        );
        assert!(nv.stations.iter().all(|s| s.wheel_mass_kg.value == 200.0));
        // The original is untouched, and without provenance a table keeps its source.
        assert_eq!(doc.get("hull.mass_kg").unwrap()[0].1, mass);
        let quiet = doc
            .with_values(&[("hull.mass_kg", 12_500.0)], None)
            .unwrap();
        assert_eq!(
            quiet.vehicle().unwrap().hull.mass_kg.source,
            v.hull.mass_kg.source
        );
    }

    #[test]
    fn bad_paths_say_where_they_stop() {
        let doc = VehicleDocument::bmp2();
        let e = doc.get("hull.mas_kg").unwrap_err();
        assert!(
            matches!(&e, PathError::NoMatch { at, .. } if at == "hull"),
            "{e}"
        );
        assert!(e.to_string().contains("mass_kg"), "{e}");
        let e = doc.get("stations.12.x_m").unwrap_err();
        assert!(e.to_string().contains("0 to 11"), "{e}");
        assert!(matches!(
            doc.get("stations.0.side").unwrap_err(),
            PathError::NotNumeric { .. }
        ));
        for bad in ["", "hull..mass_kg", "hull."] {
            assert!(
                matches!(doc.get(bad).unwrap_err(), PathError::Malformed { .. }),
                "{bad}"
            );
        }
        assert!(doc.get("hull.mass_kg.value").is_err());
        // A value the validation refuses names its field.
        let e = doc
            .with_values(&[("hull.mass_kg", -1.0)], None)
            .unwrap()
            .vehicle()
            .unwrap_err();
        assert!(e.to_string().contains("hull.mass_kg"), "{e}");
    }
}
