//! Vehicle-file validation: every class of bad input gives a
//! `VehicleError::Invalid` naming the file, the field path and the line, and
//! nothing panics.
//!
//! How a case is written. The BMP-II file is parsed into a `toml::Table`
//! ([`Doc`]) and edited by field path (`hull.mass_kg`, `stations[3].x_m`,
//! `suspensions.undamped.travel.bump_m`) with an [`Op`]: set a field to TOML
//! text written verbatim (so it may be of the wrong type, or not TOML at
//! all), remove it, rename its key, push an item onto an array of tables, or
//! keep chosen items of an array in a chosen order. [`Doc::write`] writes the
//! document in a layout of its own and records the line of every field and
//! section header, so an expected line is looked up, never hard-coded.
//!
//! - A bad file is one row of [`CASES`]: the edits, then the expected error
//!   path, where it points ([`At`]) and words its reason must contain.
//! - A valid variant is a test: the edits ([`valid`]), then the validated
//!   values.
//! - What a table cannot hold (TOML syntax errors, columns within a line) is
//!   one textual change of the *written* document ([`Written::with_line`]),
//!   or a small text of its own.
//!
//! Only the document round trip and the paper-numbering test read the
//! embedded `vehicles/bmp2.toml` as text: editing its comments, key order or
//! whitespace cannot break a test here.

use trackride::vehicle::{BMP2_TOML, RateOrigin, Side, TrackTension};
use trackride::{Vehicle, VehicleError};

const FILE: &str = "bad.toml";

// ---------------------------------------------------------------------------
// Error assertions
// ---------------------------------------------------------------------------

#[derive(Debug)]
struct Invalid {
    path: String,
    line: usize,
    column: usize,
    reason: String,
}

/// Validate `text` as `bad.toml` and return the `Invalid` error's fields.
fn invalid(text: &str) -> Invalid {
    match Vehicle::from_toml_str(text, FILE) {
        Err(e @ VehicleError::Invalid { .. }) => {
            let shown = e.to_string();
            let VehicleError::Invalid {
                file,
                path,
                line,
                column,
                reason,
            } = e
            else {
                unreachable!()
            };
            assert_eq!(file, FILE);
            assert!(line >= 1 && column >= 1, "{shown}");
            assert_eq!(shown, format!("{FILE}:{line}:{column}: {path}: {reason}"));
            assert!(!reason.trim().is_empty(), "empty reason: {shown}");
            Invalid {
                path,
                line,
                column,
                reason,
            }
        }
        Err(other) => panic!("expected VehicleError::Invalid, got {other:?}"),
        Ok(v) => panic!("the edited file validated (vehicle `{}`)", v.name),
    }
}

/// Assert that `text` is rejected at `path`, `line`, with a reason containing
/// every word of `words`.
#[track_caller]
fn assert_invalid(text: &str, path: &str, line: usize, words: &[&str]) -> Invalid {
    let e = invalid(text);
    assert_eq!(e.path, path, "path; error: {e:?}");
    assert_eq!(e.line, line, "line; error: {e:?}");
    for w in words {
        assert!(e.reason.contains(w), "reason lacks {w:?}: {e:?}");
    }
    e
}

// ---------------------------------------------------------------------------
// The vehicle document: BMP-II parsed into a `toml::Table`, edited by field
// path, written back as TOML with the line of every key recorded
// ---------------------------------------------------------------------------

/// A value written verbatim (possibly not valid TOML) is stored as a string
/// starting with this marker.
const RAW: char = '\u{1}';

/// Top-level tables whose entries are sections of their own (`[suspensions.NAME]`).
const SUBSECTIONS: &[&str] = &["suspensions"];
/// Tables written as dotted keys inside their section (`spring.wheel_rate_n_per_m = …`),
/// as the vehicle files do.
const DOTTED: &[&str] = &["spring", "damper"];

/// One step of a field path: a key or an array index.
enum Seg {
    Key(String),
    Index(usize),
}

/// `stations[3].x_m` → [Key(stations), Index(3), Key(x_m)].
fn segments(path: &str) -> Vec<Seg> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, rest) = part.split_once('[').unwrap_or((part, ""));
        out.push(Seg::Key(key.to_string()));
        if !rest.is_empty() {
            out.push(Seg::Index(rest.trim_end_matches(']').parse().unwrap()));
        }
    }
    out
}

/// An edit of the document at a field path.
#[derive(Clone, Copy, Debug)]
enum Op {
    /// Set (or add) the field to this TOML text, written verbatim.
    Set(&'static str),
    /// Remove the field.
    Remove,
    /// Rename the field's key.
    Rename(&'static str),
    /// Append this inline table to the array of tables at the path.
    Push(&'static str),
    /// Keep only these items of the array at the path, in this order (none:
    /// an empty array).
    Items(&'static [usize]),
}

/// The BMP-II vehicle document.
#[derive(Clone)]
struct Doc {
    root: toml::Table,
}

/// A written document: its text, the line of every field path (nested
/// fields of an inline value share its line) and of every section header,
/// and the `key = value` lines in order as (field path, key as written).
struct Written {
    text: String,
    keys: std::collections::HashMap<String, usize>,
    headers: std::collections::HashMap<String, usize>,
    key_lines: Vec<(String, String)>,
}

impl Written {
    fn key(&self, path: &str) -> usize {
        *self
            .keys
            .get(path)
            .unwrap_or_else(|| panic!("no key {path} in the document"))
    }

    fn first(&self, path: &str) -> usize {
        let prefix = format!("{path}.");
        self.keys
            .iter()
            .filter(|(k, _)| k.starts_with(&prefix))
            .map(|(_, &l)| l)
            .min()
            .unwrap_or_else(|| panic!("no field under {path} in the document"))
    }

    fn header(&self, path: &str) -> usize {
        *self
            .headers
            .get(path)
            .unwrap_or_else(|| panic!("no section {path} in the document"))
    }

    /// The text of line `n` (1-based).
    fn line_text(&self, n: usize) -> &str {
        self.text
            .lines()
            .nth(n - 1)
            .unwrap_or_else(|| panic!("no line {n} in the document"))
    }

    /// The written text with line `n` (1-based) replaced by `change` of it:
    /// the one textual change of a test that a document cannot hold.
    fn with_line(&self, n: usize, change: impl FnOnce(&str) -> String) -> String {
        let mut lines: Vec<String> = self.text.lines().map(str::to_string).collect();
        let new = change(&lines[n - 1]);
        lines[n - 1] = new;
        let out = lines.join("\n") + "\n";
        assert_ne!(out, self.text, "line {n} unchanged");
        out
    }
}

impl Doc {
    fn bmp2() -> Self {
        Self {
            root: toml::from_str(BMP2_TOML).expect("BMP-II parses"),
        }
    }

    /// The parent table of `path` and the last key.
    fn parent(&mut self, path: &str) -> (&mut toml::Table, String) {
        let segs = segments(path);
        let (last, init) = segs.split_last().unwrap();
        let Seg::Key(last) = last else {
            panic!("{path}: ends in an index")
        };
        let mut table = &mut self.root;
        let mut k = 0;
        while k < init.len() {
            let Seg::Key(key) = &init[k] else {
                unreachable!()
            };
            let v = table
                .get_mut(key)
                .unwrap_or_else(|| panic!("{path}: no {key}"));
            let v = if let Some(Seg::Index(i)) = init.get(k + 1) {
                k += 1;
                &mut v.as_array_mut().unwrap()[*i]
            } else {
                v
            };
            table = v
                .as_table_mut()
                .unwrap_or_else(|| panic!("{path}: {key} is not a table"));
            k += 1;
        }
        (table, last.clone())
    }

    fn edit(mut self, path: &str, op: Op) -> Self {
        let (table, key) = self.parent(path);
        match op {
            Op::Set(text) => {
                table.insert(key, toml::Value::String(format!("{RAW}{text}")));
            }
            Op::Remove => {
                assert!(table.remove(&key).is_some(), "remove {path}: not there");
            }
            Op::Push(text) => {
                let item: toml::Table = toml::from_str(&format!("x = {text}")).unwrap();
                let item = item["x"].clone();
                table
                    .get_mut(&key)
                    .unwrap()
                    .as_array_mut()
                    .unwrap()
                    .push(item);
            }
            Op::Rename(new_key) => {
                let v = table
                    .remove(&key)
                    .unwrap_or_else(|| panic!("rename {path}: not there"));
                table.insert(new_key.to_string(), v);
            }
            Op::Items(keep) => {
                let a = table
                    .get_mut(&key)
                    .and_then(toml::Value::as_array_mut)
                    .unwrap_or_else(|| panic!("items of {path}: not an array"));
                let kept: Vec<toml::Value> = keep.iter().map(|&i| a[i].clone()).collect();
                *a = kept;
            }
        }
        self
    }

    /// Every edit in turn.
    fn edits(self, edits: &[(&str, Op)]) -> Self {
        edits
            .iter()
            .fold(self, |doc, &(path, op)| doc.edit(path, op))
    }

    fn write(&self) -> Written {
        let mut w = Written {
            text: String::new(),
            keys: Default::default(),
            headers: Default::default(),
            key_lines: Vec::new(),
        };
        let mut sections: Vec<(String, String, &toml::Table)> = Vec::new();
        let mut top = Vec::new();
        for (key, v) in &self.root {
            match v {
                toml::Value::Table(t) if SUBSECTIONS.contains(&key.as_str()) => {
                    for (name, sub) in t {
                        let sub = sub.as_table().expect("a section");
                        sections.push((format!("[{key}.{name}]"), format!("{key}.{name}"), sub));
                    }
                }
                // A value with its source stays an inline `key = { value, source }`.
                toml::Value::Table(t) if !t.contains_key("value") => {
                    sections.push((format!("[{key}]"), key.clone(), t))
                }
                toml::Value::Array(a) if a.iter().all(toml::Value::is_table) && !a.is_empty() => {
                    for (i, item) in a.iter().enumerate() {
                        sections.push((
                            format!("[[{key}]]"),
                            format!("{key}[{i}]"),
                            item.as_table().unwrap(),
                        ));
                    }
                }
                _ => top.push((key, v)),
            }
        }
        for (key, v) in top {
            w.line(key, key, v);
        }
        for (header, path, table) in sections {
            w.text.push('\n');
            w.text.push_str(&header);
            w.text.push('\n');
            let n = w.text.lines().count();
            w.headers.insert(path.clone(), n);
            for (key, v) in table {
                match v {
                    toml::Value::Table(t) if DOTTED.contains(&key.as_str()) => {
                        for (sub, sv) in t {
                            w.line(&format!("{key}.{sub}"), &format!("{path}.{key}.{sub}"), sv);
                        }
                    }
                    _ => w.line(key, &format!("{path}.{key}"), v),
                }
            }
        }
        w
    }
}

impl Written {
    /// Write `key = value` and record the line of `path` and of everything in `value`.
    fn line(&mut self, key: &str, path: &str, v: &toml::Value) {
        self.text.push_str(&format!("{key} = {}\n", inline(v)));
        self.key_lines.push((path.to_string(), key.to_string()));
        let n = self.text.lines().count();
        self.record(path, v, n);
    }

    fn record(&mut self, path: &str, v: &toml::Value, line: usize) {
        self.keys.insert(path.to_string(), line);
        if let toml::Value::Table(t) = v {
            for (k, sv) in t {
                self.record(&format!("{path}.{k}"), sv, line);
            }
        }
    }
}

/// A value as inline TOML; a raw value verbatim.
fn inline(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) if s.starts_with(RAW) => s[RAW.len_utf8()..].to_string(),
        toml::Value::Table(t) => {
            let items: Vec<String> = t
                .iter()
                .map(|(k, v)| format!("{k} = {}", inline(v)))
                .collect();
            format!("{{ {} }}", items.join(", "))
        }
        toml::Value::Array(a) => {
            let items: Vec<String> = a.iter().map(inline).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

/// Where a case expects the error.
#[derive(Clone, Copy, Debug)]
enum At {
    /// The line of this field path.
    Key(&'static str),
    /// The header line of this section.
    Header(&'static str),
    /// A fixed line.
    Line(usize),
    /// The first line of any field under this path (a table written as
    /// dotted keys starts there).
    First(&'static str),
}

/// One bad document: edits of the BMP-II document, then the expected error
/// path, where it points and words its reason must contain.
struct Case {
    edits: &'static [(&'static str, Op)],
    path: &'static str,
    at: At,
    words: &'static [&'static str],
}

/// A case whose only edit sets `field` to `value` and whose error is at that
/// field: `bad!("hull.mass_kg", "0", ["allowed", "kg"])`.
macro_rules! bad {
    ($field:literal, $value:literal, [$($w:literal),*]) => {
        Case {
            edits: &[($field, Op::Set($value))],
            path: $field,
            at: At::Key($field),
            words: &[$($w),*],
        }
    };
}

/// Apply `case` to the BMP-II document and check the error; no reason
/// leaks an internal name (a Rust type, a serde marker).
#[track_caller]
fn check(case: &Case) -> Invalid {
    let w = Doc::bmp2().edits(case.edits).write();
    let line = match case.at {
        At::Key(p) => w.key(p),
        At::Header(p) => w.header(p),
        At::Line(n) => n,
        At::First(p) => w.first(p),
    };
    let e = assert_invalid(&w.text, case.path, line, case.words);
    assert!(
        !e.reason.contains("Raw") && !e.reason.contains("$__"),
        "leaks an internal name: {e:?}"
    );
    e
}

/// Apply `edits` to the BMP-II document and validate the written text.
#[track_caller]
fn valid(edits: &[(&str, Op)]) -> Vehicle {
    let w = Doc::bmp2().edits(edits).write();
    Vehicle::from_toml_str(&w.text, FILE)
        .unwrap_or_else(|e| panic!("the edited document should validate: {e}\n{}", w.text))
}

/// The edits that make the BMP-II's track tension a belt (sprocket 2.4 m,
/// idler −2.3 m, 30 kN), without removing its stiffness.
macro_rules! belt_keeping_stiffness {
    ($($more:expr),*) => {
        &[
            ("track_tension.model", Op::Set("\"belt\"")),
            ("track_tension.tension_n", Op::Set("30000")),
            ("track_tension.sprocket_x_m", Op::Set("2.4")),
            ("track_tension.idler_x_m", Op::Set("-2.3")),
            $($more),*
        ]
    };
}

/// The BMP-II's track tension made a belt (sprocket 2.4 m, idler −2.3 m,
/// 30 kN), then `more` edits.
macro_rules! belt {
    ($($more:expr),*) => {
        belt_keeping_stiffness!(("track_tension.stiffness_n_per_m", Op::Remove) $(, $more)*)
    };
}

const GEOMETRY_CHECK_FRONT_SPRING: &str = "{ bar_diameter_m = 0.038, bar_length_m = 2.075, shear_modulus_pa = 84e9, arm_length_m = 0.325, arm_angle_deg = 30 }";
const GEOMETRY_CHECK_FRONT_DAMPER: &str = "{ coefficient_compression_n_s_per_m = 70000, lever_length_m = 0.125, damper_arm_angle_deg = 36, arm_length_m = 0.325, arm_angle_deg = 30, stated_suspension_ratio = 0.26 }";

/// Every bad document that is one row: (edits, error path, where, words).
const CASES: &[Case] = &[
    // TOML syntax (the others are textual changes of the written document).
    Case {
        edits: &[("stations[4].suspension", Op::Set("\"undamped"))],
        path: "(document)",
        at: At::Key("stations[4].suspension"),
        words: &["string"],
    },
    // Missing fields.
    Case {
        edits: &[("hull", Op::Remove)],
        path: "(document)",
        at: At::Line(1),
        words: &["missing field", "hull"],
    },
    Case {
        edits: &[("hull.mass_kg", Op::Remove)],
        path: "hull",
        at: At::Header("hull"),
        words: &["missing field", "mass_kg"],
    },
    Case {
        edits: &[("stations[1].wheel_mass_kg", Op::Remove)],
        path: "stations[1]",
        at: At::Header("stations[1]"),
        words: &["missing field", "wheel_mass_kg"],
    },
    Case {
        edits: &[("suspensions.undamped.travel.bump_m", Op::Remove)],
        path: "suspensions.undamped.travel",
        at: At::Key("suspensions.undamped.travel"),
        words: &["missing field", "bump_m"],
    },
    bad!(
        "seat.x_m",
        "{ source = \"assumed\" }",
        ["missing field", "value"]
    ),
    // Unknown fields.
    bad!("wheel_count", "12", ["unknown field", "wheel_count"]),
    Case {
        edits: &[("hull", Op::Rename("hulls"))],
        path: "hulls",
        at: At::Header("hulls"),
        words: &["unknown field", "hulls"],
    },
    bad!(
        "hull.yaw_inertia_kg_m2",
        "30000",
        ["unknown field", "yaw_inertia_kg_m2"]
    ),
    Case {
        edits: &[(
            "suspensions.front_damped.damper.rebound_n_s_per_m",
            Op::Rename("rebound_n_s_per_mm"),
        )],
        path: "suspensions.front_damped.damper.rebound_n_s_per_mm",
        at: At::Key("suspensions.front_damped.damper.rebound_n_s_per_mm"),
        words: &["unknown field", "rebound_n_s_per_mm"],
    },
    Case {
        edits: &[("stations[3].wheel_mass_kg", Op::Rename("wheel_mass"))],
        path: "stations[3].wheel_mass",
        at: At::Key("stations[3].wheel_mass"),
        words: &["unknown field", "wheel_mass"],
    },
    // Wrong types.
    bad!(
        "hull.roll_inertia_kg_m2",
        "\"7659.46\"",
        ["invalid type", "string"]
    ),
    bad!(
        "stations[2].x_m.value",
        "\"0.25\"",
        ["invalid type", "number"]
    ),
    bad!("stations[7].suspension", "2", ["invalid type", "string"]),
    bad!("name", "5", ["invalid type", "string"]),
    bad!("ground.damping_n_s_per_m", "true", ["invalid type"]),
    bad!("seat.mass_kg", "[90]", ["invalid type", "number"]),
    // An array for a table, of the wrong length or of the right one: never
    // read by position.
    bad!(
        "suspensions.undamped.travel",
        "[0.15, 0.10]",
        ["invalid type", "table"]
    ),
    bad!(
        "suspensions.undamped.travel",
        "[0.15, 0.10, 1.0e6]",
        ["invalid type", "table"]
    ),
    bad!(
        "hull",
        "[10250, 29261.40, 7659.46]",
        ["invalid type", "table"]
    ),
    // A number for a table.
    bad!(
        "suspensions.front_damped.travel",
        "0.15",
        ["invalid type", "table"]
    ),
    // Non-finite values.
    Case {
        edits: &[("hull.mass_kg.value", Op::Set("nan"))],
        path: "hull.mass_kg",
        at: At::Key("hull.mass_kg"),
        words: &["finite"],
    },
    bad!("track_tension.stiffness_n_per_m", "inf", ["finite"]),
    bad!("stations[9].x_m", "-inf", ["finite"]),
    // Values out of range.
    bad!("hull.mass_kg", "0", ["allowed", "kg"]),
    bad!("hull.mass_kg", "-10250", ["-10250"]),
    bad!("hull.pitch_inertia_kg_m2", "0", ["positive"]),
    bad!("hull.roll_inertia_kg_m2", "-7659.46", ["positive"]),
    // sqrt(1e8 / 10250) ≈ 99 m and sqrt(1 / 10250) ≈ 0.01 m: unit mistakes.
    bad!("hull.pitch_inertia_kg_m2", "1e8", ["radius of gyration"]),
    bad!("hull.roll_inertia_kg_m2", "1", ["radius of gyration"]),
    bad!("stations[0].wheel_mass_kg", "0", ["allowed"]),
    bad!("stations[8].wheel_mass_kg", "-398.7", ["allowed"]),
    bad!(
        "suspensions.front_damped.spring.wheel_rate_n_per_m",
        "0",
        ["positive"]
    ),
    bad!("ground.stiffness_n_per_m", "0", ["positive"]),
    bad!("seat.stiffness_n_per_m", "-17500", ["positive"]),
    bad!("track_tension.stiffness_n_per_m", "0", ["positive"]),
    bad!(
        "suspensions.undamped.travel.stop_stiffness_n_per_m",
        "0",
        ["positive"]
    ),
    Case {
        edits: &[("stations[4].ground", Op::Set("{ stiffness_n_per_m = -1 }"))],
        path: "stations[4].ground.stiffness_n_per_m",
        at: At::Key("stations[4].ground"),
        words: &["positive"],
    },
    bad!(
        "suspensions.undamped.spring.torsion_bar.bar_length_m",
        "0",
        ["allowed"]
    ),
    bad!(
        "suspensions.undamped.spring.torsion_bar.bar_diameter_m",
        "-0.038",
        ["allowed"]
    ),
    bad!(
        "suspensions.undamped.spring.torsion_bar.arm_length_m",
        "0",
        ["allowed"]
    ),
    bad!(
        "suspensions.undamped.spring.torsion_bar.shear_modulus_pa",
        "0",
        ["allowed"]
    ),
    // The same checks apply when the geometry sets the rate alone.
    Case {
        edits: &[
            (
                "suspensions.front_damped.spring.wheel_rate_n_per_m",
                Op::Remove,
            ),
            (
                "suspensions.front_damped.spring.reference_geometry",
                Op::Remove,
            ),
            (
                "suspensions.front_damped.spring.torsion_bar.arm_length_m",
                Op::Set("-0.325"),
            ),
        ],
        path: "suspensions.front_damped.spring.torsion_bar.arm_length_m",
        at: At::Key("suspensions.front_damped.spring.torsion_bar"),
        words: &["allowed"],
    },
    bad!(
        "suspensions.front_damped.damper.geometry_check.lever_length_m",
        "0",
        ["allowed"]
    ),
    bad!("seat.damping_n_s_per_m", "-1", ["negative"]),
    bad!("ground.damping_n_s_per_m", "-1000", ["negative"]),
    bad!(
        "suspensions.front_damped.damper.compression_n_s_per_m",
        "-4732",
        ["negative"]
    ),
    bad!(
        "suspensions.rear_damped.damper.rebound_n_s_per_m",
        "-231.44",
        ["negative"]
    ),
    bad!(
        "suspensions.front_damped.damper.geometry_check.coefficient_compression_n_s_per_m",
        "-70000",
        ["negative"]
    ),
    // Hull 1000 kg keeps plausible radii of gyration (5.4 m, 2.8 m).
    Case {
        edits: &[
            ("hull.mass_kg", Op::Set("1000")),
            ("seat.mass_kg", Op::Set("1000")),
        ],
        path: "seat.mass_kg",
        at: At::Key("seat.mass_kg"),
        words: &["hull mass"],
    },
    Case {
        edits: &[
            ("hull.mass_kg", Op::Set("1000")),
            ("seat.mass_kg", Op::Set("1500")),
        ],
        path: "seat.mass_kg",
        at: At::Key("seat.mass_kg"),
        words: &["hull mass"],
    },
    // sqrt(1 / 90) / 2π ≈ 0.017 Hz; sqrt(1e9 / 90) / 2π ≈ 530 Hz.
    bad!("seat.stiffness_n_per_m", "1", ["frequency", "Hz"]),
    bad!("seat.stiffness_n_per_m", "1e9", ["frequency", "Hz"]),
    bad!("seat.x_m", "20.5", ["allowed", "20"]),
    bad!("seat.x_m", "-25", ["allowed"]),
    bad!("seat.y_m", "5.01", ["allowed", "5"]),
    bad!("seat.y_m", "-6", ["allowed"]),
    bad!("stations[3].x_m", "21", ["allowed", "20"]),
    bad!("stations[10].x_m", "-20.01", ["allowed"]),
    bad!("stations[0].y_m", "5.5", ["allowed", "5"]),
    bad!("stations[6].y_m", "-5.5", ["allowed"]),
    bad!("sensors[0].y_m", "7", ["allowed"]),
    bad!("stations[2].y_m", "0", ["left station"]),
    bad!("stations[2].y_m", "-1.275", ["left station"]),
    bad!("stations[8].y_m", "0", ["right station"]),
    bad!("stations[8].y_m", "1.275", ["right station"]),
    Case {
        edits: &[("gravity_m_per_s2.value", Op::Set("0"))],
        path: "gravity_m_per_s2",
        at: At::Key("gravity_m_per_s2"),
        words: &["positive"],
    },
    Case {
        edits: &[(
            "suspensions.front_damped.travel.bump_m.value",
            Op::Set("150"),
        )],
        path: "suspensions.front_damped.travel.bump_m",
        at: At::Key("suspensions.front_damped.travel"),
        words: &["allowed"],
    },
    bad!("name", "\"  \"", ["empty"]),
    // Stations as a set.
    Case {
        edits: &[("stations", Op::Items(&[]))],
        path: "stations",
        at: At::Key("stations"),
        words: &["no station"],
    },
    Case {
        edits: &[("stations", Op::Items(&[0, 1, 2, 3, 4, 5]))],
        path: "stations",
        at: At::Header("stations[0]"),
        words: &["right side"],
    },
    Case {
        edits: &[("stations", Op::Items(&[6, 7, 8, 9, 10, 11]))],
        path: "stations",
        at: At::Header("stations[0]"),
        words: &["left side"],
    },
    // Station 2 (file index 1) moved onto station 1.
    bad!("stations[1].x_m", "1.575", ["same point", "stations[0]"]),
    // Right side, listed out of order: the later one in the file is reported.
    Case {
        edits: &[("stations[6].x_m", Op::Set("-1.795"))],
        path: "stations[11].x_m",
        at: At::Key("stations[11].x_m"),
        words: &["same point", "stations[6]"],
    },
    // Enumerated strings.
    bad!(
        "stations[2].suspension",
        "\"undampd\"",
        ["undampd", "undamped", "front_damped"]
    ),
    bad!(
        "stations[0].side",
        "\"middle\"",
        ["middle", "left", "right"]
    ),
    bad!("stations[0].side", "\"Left\"", ["Left"]),
    bad!(
        "linear_damping",
        "\"median\"",
        ["median", "compression", "rebound", "mean"]
    ),
    bad!(
        "track_tension.model",
        "\"spring\"",
        ["spring", "parallel", "belt"]
    ),
    // Springs and dampers given twice or not at all.
    Case {
        edits: &[(
            "suspensions.front_damped.spring.reference_geometry",
            Op::Remove,
        )],
        path: "suspensions.front_damped.spring.torsion_bar",
        at: At::Key("suspensions.front_damped.spring.torsion_bar"),
        words: &["both", "geometry_check", "reference_geometry"],
    },
    Case {
        edits: &[
            (
                "suspensions.front_damped.spring.wheel_rate_n_per_m",
                Op::Remove,
            ),
            (
                "suspensions.front_damped.spring.reference_geometry",
                Op::Rename("geometry_check"),
            ),
        ],
        path: "suspensions.front_damped.spring.geometry_check",
        at: At::Key("suspensions.front_damped.spring.geometry_check"),
        words: &["redundant"],
    },
    // A scaled spring has no geometry_check beside it either.
    Case {
        edits: &[(
            "suspensions.front_damped.spring.geometry_check",
            Op::Set(GEOMETRY_CHECK_FRONT_SPRING),
        )],
        path: "suspensions.front_damped.spring.geometry_check",
        at: At::Key("suspensions.front_damped.spring.geometry_check"),
        words: &["redundant"],
    },
    // reference_geometry needs both the stated rate and torsion_bar.
    Case {
        edits: &[(
            "suspensions.front_damped.spring.wheel_rate_n_per_m",
            Op::Remove,
        )],
        path: "suspensions.front_damped.spring.reference_geometry",
        at: At::Key("suspensions.front_damped.spring.reference_geometry"),
        words: &["wheel_rate_n_per_m", "torsion_bar"],
    },
    Case {
        edits: &[("suspensions.front_damped.spring.torsion_bar", Op::Remove)],
        path: "suspensions.front_damped.spring.reference_geometry",
        at: At::Key("suspensions.front_damped.spring.reference_geometry"),
        words: &["wheel_rate_n_per_m", "torsion_bar"],
    },
    // geometry_check alone does not set a rate.
    Case {
        edits: &[
            (
                "suspensions.front_damped.spring.wheel_rate_n_per_m",
                Op::Remove,
            ),
            ("suspensions.front_damped.spring.torsion_bar", Op::Remove),
            (
                "suspensions.front_damped.spring.reference_geometry",
                Op::Rename("geometry_check"),
            ),
        ],
        path: "suspensions.front_damped.spring",
        at: At::First("suspensions.front_damped.spring"),
        words: &["wheel_rate_n_per_m", "torsion_bar"],
    },
    // No spring at all.
    Case {
        edits: &[("suspensions.front_damped.spring", Op::Remove)],
        path: "suspensions.front_damped",
        at: At::Header("suspensions.front_damped"),
        words: &["missing field", "spring"],
    },
    Case {
        edits: &[(
            "suspensions.front_damped.damper.geometry_check",
            Op::Rename("geometry"),
        )],
        path: "suspensions.front_damped.damper.geometry",
        at: At::Key("suspensions.front_damped.damper.geometry"),
        words: &["both"],
    },
    // Rebound alone counts as "directly" too.
    Case {
        edits: &[
            (
                "suspensions.front_damped.damper.geometry_check",
                Op::Rename("geometry"),
            ),
            (
                "suspensions.front_damped.damper.compression_n_s_per_m",
                Op::Remove,
            ),
        ],
        path: "suspensions.front_damped.damper.geometry",
        at: At::Key("suspensions.front_damped.damper.geometry"),
        words: &["both"],
    },
    Case {
        edits: &[
            (
                "suspensions.front_damped.damper.compression_n_s_per_m",
                Op::Remove,
            ),
            (
                "suspensions.front_damped.damper.rebound_n_s_per_m",
                Op::Remove,
            ),
            (
                "suspensions.front_damped.damper.geometry_check",
                Op::Rename("geometry"),
            ),
            (
                "suspensions.front_damped.damper.geometry_check",
                Op::Set(GEOMETRY_CHECK_FRONT_DAMPER),
            ),
        ],
        path: "suspensions.front_damped.damper.geometry_check",
        at: At::Key("suspensions.front_damped.damper.geometry_check"),
        words: &["redundant"],
    },
    Case {
        edits: &[(
            "suspensions.front_damped.damper.compression_n_s_per_m",
            Op::Remove,
        )],
        path: "suspensions.front_damped.damper",
        at: At::First("suspensions.front_damped.damper"),
        words: &["compression_n_s_per_m"],
    },
    Case {
        edits: &[
            (
                "suspensions.front_damped.damper.compression_n_s_per_m",
                Op::Remove,
            ),
            (
                "suspensions.front_damped.damper.rebound_n_s_per_m",
                Op::Remove,
            ),
        ],
        path: "suspensions.front_damped.damper",
        at: At::First("suspensions.front_damped.damper"),
        words: &["missing damper rates"],
    },
    // Track tension.
    Case {
        edits: &[("track_tension.stiffness_n_per_m", Op::Remove)],
        path: "track_tension",
        at: At::Header("track_tension"),
        words: &["missing field", "stiffness_n_per_m", "parallel"],
    },
    bad!("track_tension.tension_n", "30000", ["not used", "parallel"]),
    Case {
        edits: belt_keeping_stiffness!(),
        path: "track_tension.stiffness_n_per_m",
        at: At::Key("track_tension.stiffness_n_per_m"),
        words: &["not used", "belt"],
    },
    Case {
        edits: &[("track_tension.model", Op::Set("\"none\""))],
        path: "track_tension.stiffness_n_per_m",
        at: At::Key("track_tension.stiffness_n_per_m"),
        words: &["not used", "none"],
    },
    Case {
        edits: belt!(("track_tension.tension_n", Op::Remove)),
        path: "track_tension",
        at: At::Header("track_tension"),
        words: &["missing field", "tension_n", "belt"],
    },
    // Sprocket behind L1 (x = 1.575 m).
    Case {
        edits: belt!(("track_tension.sprocket_x_m", Op::Set("1.0"))),
        path: "track_tension",
        at: At::Header("track_tension"),
        words: &["L1", "between"],
    },
    // Idler ahead of L6 (x = -1.885 m) but behind R6 (x = -1.795 m).
    Case {
        edits: belt!(("track_tension.idler_x_m", Op::Set("-1.85"))),
        path: "track_tension",
        at: At::Header("track_tension"),
        words: &["L6", "between"],
    },
    Case {
        edits: belt!(("track_tension.tension_n", Op::Set("0"))),
        path: "track_tension.tension_n",
        at: At::Key("track_tension.tension_n"),
        words: &["positive"],
    },
    // Sensors.
    Case {
        edits: &[(
            "sensors",
            Op::Push("{ name = \"turret_ring\", x_m = -1.0, y_m = 0.5 }"),
        )],
        path: "sensors[1].name",
        at: At::Key("sensors[1].name"),
        words: &["duplicate", "turret_ring"],
    },
    Case {
        edits: &[(
            "sensors",
            Op::Push("{ name = \"engine deck\", x_m = -1.0, y_m = 0.5 }"),
        )],
        path: "sensors[1].name",
        at: At::Key("sensors[1].name"),
        words: &["sensor name"],
    },
];

/// Every row of [`CASES`] is rejected where it says.
#[test]
fn every_case_is_rejected_at_its_field() {
    for (k, case) in CASES.iter().enumerate() {
        eprintln!("row {k}: {} {:?}", case.path, case.edits);
        check(case);
    }
}

// ---------------------------------------------------------------------------
// The document itself
// ---------------------------------------------------------------------------

/// The document round trip: BMP-II parsed and written back is the same
/// vehicle, and each edit changes what it names.
#[test]
fn the_document_writes_the_bmp2_back() {
    let w = Doc::bmp2().write();
    let v = Vehicle::from_toml_str(&w.text, FILE).expect("the written BMP-II is valid");
    assert_eq!(v, Vehicle::bmp2());
    let ls: Vec<&str> = w.text.lines().collect();
    assert!(ls[w.key("hull.mass_kg") - 1].starts_with("mass_kg = { "));
    assert_eq!(ls[w.header("hull") - 1], "[hull]");
    assert_eq!(ls[w.header("stations[3]") - 1], "[[stations]]");
    assert!(ls[w.key("stations[3].x_m") - 1].contains("a4 = 0.4 m"));
    assert!(ls[w.key("stations[11].x_m") - 1].contains("a12 = 1.795 m"));
    let edited = Doc::bmp2().edit("hull.mass_kg", Op::Set("1")).write();
    assert_eq!(
        edited.text.lines().nth(w.key("hull.mass_kg") - 1),
        Some("mass_kg = 1")
    );
    assert_eq!(edited.text.lines().count(), w.text.lines().count());
    let removed = Doc::bmp2().edit("hull.mass_kg", Op::Remove).write();
    assert_eq!(removed.text.lines().count(), w.text.lines().count() - 1);
    let no_hull = Doc::bmp2().edit("hull", Op::Remove).write();
    assert!(!no_hull.text.contains("[hull]"));
}

/// Each [`Op`] and [`Written::with_line`] change what they name and nothing
/// else, so a case cannot pass because its edit missed.
#[test]
fn every_op_changes_what_it_names() {
    let w = Doc::bmp2().write();
    let n = w.text.lines().count();
    let set = Doc::bmp2().edit("stations[3].x_m", Op::Set("1")).write();
    assert_eq!(set.line_text(w.key("stations[3].x_m")), "x_m = 1");
    assert_eq!(set.text.lines().count(), n);
    let removed = Doc::bmp2().edit("seat.x_m", Op::Remove).write();
    assert!(!removed.keys.contains_key("seat.x_m"));
    assert_eq!(removed.text.lines().count(), n - 1);
    let renamed = Doc::bmp2().edit("seat.x_m", Op::Rename("x_mm")).write();
    assert!(!renamed.keys.contains_key("seat.x_m"));
    let line = renamed.line_text(renamed.key("seat.x_mm"));
    assert_eq!(
        line,
        w.line_text(w.key("seat.x_m")).replacen("x_m", "x_mm", 1)
    );
    assert_eq!(renamed.text.lines().count(), n);
    let pushed = Doc::bmp2()
        .edit(
            "sensors",
            Op::Push("{ name = \"a\", x_m = 0.0, y_m = 0.0 }"),
        )
        .write();
    assert_eq!(pushed.line_text(pushed.header("sensors[1]")), "[[sensors]]");
    assert_eq!(
        pushed.line_text(pushed.key("sensors[1].name")),
        "name = \"a\""
    );
    let items = Doc::bmp2().edit("stations", Op::Items(&[11, 0])).write();
    assert!(
        items
            .line_text(items.key("stations[0].x_m"))
            .contains("value = -1.795")
    );
    assert!(
        items
            .line_text(items.key("stations[1].x_m"))
            .contains("value = 1.575")
    );
    assert!(!items.headers.contains_key("stations[2]"));
    let none = Doc::bmp2().edit("stations", Op::Items(&[])).write();
    assert_eq!(none.line_text(none.key("stations")), "stations = []");
    assert!(!none.text.contains("[[stations]]"));
    let t = w.with_line(w.header("hull"), |l| format!("{l} # note"));
    let changed: Vec<(&str, &str)> = t
        .lines()
        .zip(w.text.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(changed, [("[hull] # note", "[hull]")]);
    assert_eq!(t.lines().count(), n);
}

// ---------------------------------------------------------------------------
// Valid files
// ---------------------------------------------------------------------------

#[test]
fn bmp2_validates_and_numbers_stations_like_the_paper() {
    let v = Vehicle::from_toml_str(BMP2_TOML, FILE).expect("BMP-II is valid");
    assert_eq!(v.name, "ICV BMP-II");
    assert_eq!(v.stations.len(), 12);
    let names: Vec<&str> = v.stations.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "L1", "L2", "L3", "L4", "L5", "L6", "R1", "R2", "R3", "R4", "R5", "R6"
        ]
    );
    let numbers: Vec<usize> = v.stations.iter().map(|s| s.number).collect();
    assert_eq!(numbers, (1..=12).collect::<Vec<_>>());
    for (k, s) in v.stations.iter().enumerate() {
        let side = if k < 6 { Side::Left } else { Side::Right };
        assert_eq!(s.side, side, "{}", s.name);
        // The file lists the stations in paper order.
        assert_eq!(s.file_index, k);
    }
    for side in [Side::Left, Side::Right] {
        let xs: Vec<f64> = v.side_stations(side).map(|s| s.x_m.value).collect();
        assert!(xs.windows(2).all(|w| w[0] > w[1]), "front to rear: {xs:?}");
    }
    assert_eq!(v.stations[0].x_m.value, 1.575);
    assert_eq!(v.stations[6].x_m.value, 1.665);
    assert_eq!(v.stations[11].x_m.value, -1.795);
    assert_eq!(v.stations[0].suspension_type, "front_damped");
    assert_eq!(v.stations[2].suspension_type, "undamped");
    assert!(v.stations[2].damper.is_none());
    assert_eq!(v.stations[5].suspension_type, "rear_damped");
    assert_eq!(v.sensors.len(), 1);
    assert_eq!(v.sensors[0].name, "turret_ring");
    assert!(matches!(
        v.track_tension,
        TrackTension::Parallel { ref stiffness_n_per_m } if stiffness_n_per_m.value == 65672.0
    ));
    // `Vehicle::bmp2()` reads the same text under another file name.
    assert_eq!(v, Vehicle::bmp2());
}

/// Eq. 1 and 2 computed here, independently of the engine.
fn eq2_wheel_rate(d: f64, l: f64, g: f64, r: f64, phi_deg: f64) -> f64 {
    let k_theta = g * std::f64::consts::PI * d.powi(4) / (32.0 * l);
    k_theta / (r * phi_deg.to_radians().cos()).powi(2)
}

#[test]
fn spring_from_torsion_bar_geometry_gets_the_eq2_rate() {
    let v = valid(&[
        (
            "suspensions.front_damped.spring.wheel_rate_n_per_m",
            Op::Remove,
        ),
        (
            "suspensions.front_damped.spring.reference_geometry",
            Op::Remove,
        ),
        ("suspensions.undamped.spring.wheel_rate_n_per_m", Op::Remove),
        ("suspensions.undamped.spring.reference_geometry", Op::Remove),
        (
            "suspensions.rear_damped.spring.wheel_rate_n_per_m",
            Op::Remove,
        ),
        (
            "suspensions.rear_damped.spring.reference_geometry",
            Op::Remove,
        ),
    ]);
    let expected = eq2_wheel_rate(0.038, 2.075, 84e9, 0.325, 30.0);
    assert!((expected - 104_609.0).abs() < 1.0, "{expected}");
    for s in &v.stations {
        let k = s.spring.wheel_rate_n_per_m.value;
        assert!((k - expected).abs() < 1e-6 * expected, "{}: {k}", s.name);
        assert_eq!(s.spring.origin, RateOrigin::Geometry);
        assert!(s.spring.geometry.is_some());
    }
    // The shipped file uses the stated 75,530 N/m at the paper's geometry.
    let stated = Vehicle::bmp2();
    assert_eq!(stated.stations[0].spring.wheel_rate_n_per_m.value, 75530.0);
    assert_eq!(stated.stations[0].spring.origin, RateOrigin::Scaled);
}

/// A stated rate with its reference geometry follows the torsion bar by
/// Eq. 2: at the reference it is the stated rate (with its source), and a
/// thicker, longer bar on a longer arm at another angle scales it by
/// `(d/d₀)⁴ (l₀/l) (R₀ cos ϕ₀ / R cos ϕ)²` (and G/G₀).
#[test]
fn stated_rate_scales_with_the_torsion_bar_from_its_reference_geometry() {
    let v = Vehicle::bmp2();
    let s = &v.stations[0].spring;
    assert_eq!(
        s.wheel_rate_n_per_m.source.as_deref(),
        Some("paper Table 2 and text after Eq. 2")
    );
    let (reference, stated) = s
        .reference
        .as_ref()
        .expect("the shipped file scales its rate");
    assert_eq!(stated.value, 75530.0);
    assert_eq!(reference, s.geometry.as_ref().unwrap());
    let edited = valid(&[(
        "suspensions.front_damped.spring.torsion_bar",
        Op::Set(
            "{ bar_diameter_m = 0.040, bar_length_m = 2.2, shear_modulus_pa = 80e9, arm_length_m = 0.35, arm_angle_deg = 25 }",
        ),
    )]);
    let factor = (0.040f64 / 0.038).powi(4)
        * (2.075 / 2.2)
        * (80e9 / 84e9)
        * ((0.325 * 30f64.to_radians().cos()) / (0.35 * 25f64.to_radians().cos())).powi(2);
    for st in &edited.stations {
        let k = st.spring.wheel_rate_n_per_m.value;
        if st.suspension_type == "front_damped" {
            assert!((k - 75530.0 * factor).abs() < 1e-9 * k, "{}: {k}", st.name);
            assert_eq!(st.spring.origin, RateOrigin::Scaled);
            let src = st.spring.wheel_rate_n_per_m.source.as_deref().unwrap();
            assert!(
                src.contains("scaled by Eq. 2") && src.contains(&format!("{factor:.4}")),
                "{src}"
            );
        } else {
            assert_eq!(k, 75530.0, "{}", st.name);
        }
    }
}

#[test]
fn damper_from_geometry_gets_c_c_n_squared() {
    let v = valid(&[
        (
            "suspensions.front_damped.damper.compression_n_s_per_m",
            Op::Remove,
        ),
        (
            "suspensions.front_damped.damper.rebound_n_s_per_m",
            Op::Remove,
        ),
        (
            "suspensions.front_damped.damper.geometry_check",
            Op::Rename("geometry"),
        ),
    ]);
    // N = a sin α / (R cos θ), c = c_c N² (Table 1, Eq. 3).
    let n = 0.125 * 36f64.to_radians().sin() / (0.325 * 30f64.to_radians().cos());
    let c = 70000.0 * n * n;
    assert!((c - 4770.3).abs() < 0.5, "{c}");
    for name in ["L1", "L2", "R1", "R2"] {
        let s = v.stations.iter().find(|s| s.name == name).unwrap();
        let d = s.damper.as_ref().expect("front stations are damped");
        assert_eq!(d.origin, RateOrigin::Geometry);
        assert!((d.compression_n_s_per_m.value - c).abs() < 1e-9 * c);
        // No rebound coefficient: rebound equals compression.
        assert!((d.rebound_n_s_per_m.value - c).abs() < 1e-9 * c);
    }
    // The rear stations keep their stated rates.
    let l6 = v.stations.iter().find(|s| s.name == "L6").unwrap();
    let d = l6.damper.as_ref().unwrap();
    assert_eq!(d.origin, RateOrigin::Stated);
    assert_eq!(d.compression_n_s_per_m.value, 925.75);
}

#[test]
fn shuffled_stations_are_sorted_the_same_way() {
    // A fixed permutation that mixes sides and reverses front/rear.
    let order: &'static [usize] = &[11, 3, 6, 0, 9, 5, 1, 10, 2, 8, 4, 7];
    let shuffled = Doc::bmp2().edit("stations", Op::Items(order)).write();
    assert_ne!(shuffled.text, Doc::bmp2().write().text);
    let a = valid(&[]);
    let b = Vehicle::from_toml_str(&shuffled.text, FILE).unwrap();
    assert_eq!(a.stations.len(), b.stations.len());
    for (sa, sb) in a.stations.iter().zip(&b.stations) {
        assert_eq!(sa.name, sb.name);
        assert_eq!(sa.number, sb.number);
        assert_eq!(sa.side, sb.side);
        assert_eq!(sa.x_m, sb.x_m);
        assert_eq!(sa.y_m, sb.y_m);
        assert_eq!(sa.wheel_mass_kg, sb.wheel_mass_kg);
        assert_eq!(sa.suspension_type, sb.suspension_type);
        assert_eq!(sa.spring, sb.spring);
        assert_eq!(sa.damper, sb.damper);
        // file_index follows the shuffled file.
        assert_eq!(order[sb.file_index], sa.file_index, "{}", sa.name);
    }
}

#[test]
fn belt_track_tension_validates() {
    let v = valid(belt!());
    match v.track_tension {
        TrackTension::Belt {
            tension_n,
            sprocket_x_m,
            idler_x_m,
        } => {
            assert_eq!(tension_n.value, 30000.0);
            assert_eq!(sprocket_x_m.value, 2.4);
            assert_eq!(idler_x_m.value, -2.3);
        }
        other => panic!("expected a belt, got {other:?}"),
    }
    // Sprocket at the rear is fine too.
    let v = valid(belt!(
        ("track_tension.sprocket_x_m", Op::Set("-2.3")),
        ("track_tension.idler_x_m", Op::Set("2.4"))
    ));
    assert!(matches!(
        v.track_tension,
        TrackTension::Belt { sprocket_x_m, .. } if sprocket_x_m.value == -2.3
    ));
}

#[test]
fn bare_number_and_value_source_table_give_the_same_value() {
    let a = valid(&[]);
    let b = valid(&[("hull.mass_kg", Op::Set("10250"))]);
    assert_eq!(a.hull.mass_kg.value, 10250.0);
    assert_eq!(b.hull.mass_kg.value, a.hull.mass_kg.value);
    assert_eq!(
        a.hull.mass_kg.source.as_deref(),
        Some("paper Table 2: hull sprung mass M_h")
    );
    assert_eq!(b.hull.mass_kg.source, None);
    // Integer and float spellings, bare and in a table, agree.
    let c = valid(&[(
        "hull.mass_kg",
        Op::Set("{ value = 10250.0, source = \"s\" }"),
    )]);
    assert_eq!(c.hull.mass_kg.value, 10250.0);
    assert_eq!(c.hull.mass_kg.source.as_deref(), Some("s"));
    // Sources survive deep inside a station too.
    assert_eq!(
        a.stations[0].x_m.source.as_deref(),
        Some("paper Table 3: a1 = 1.575 m, ahead of the CG")
    );
}

#[test]
fn zero_damping_is_allowed() {
    let v = valid(&[("seat.damping_n_s_per_m", Op::Set("0"))]);
    assert_eq!(v.seat.damping_n_s_per_m.value, 0.0);
}

/// The seat just lighter than the hull is accepted (rows of [`CASES`]
/// reject 1000 kg and 1500 kg on a 1000 kg hull).
#[test]
fn seat_just_lighter_than_the_hull_is_valid() {
    let v = valid(&[
        ("hull.mass_kg", Op::Set("1000")),
        ("seat.mass_kg", Op::Set("999")),
    ]);
    assert_eq!(v.seat.mass_kg.value, 999.0);
}

/// Two stations at the same x on opposite sides are fine (on one side they
/// are rows of [`CASES`]).
#[test]
fn same_x_on_opposite_sides_is_valid() {
    let v = valid(&[("stations[6].x_m", Op::Set("1.575"))]);
    let r1 = v.stations.iter().find(|s| s.name == "R1").unwrap();
    assert_eq!(r1.x_m.value, 1.575);
    assert_eq!(r1.x_m.value, v.stations[0].x_m.value);
}

#[test]
fn other_linear_damping_choices_are_valid() {
    for (word, value, c_l1) in [
        ("rebound", "\"rebound\"", 690.93),
        ("mean", "\"mean\"", 0.5 * (4732.0 + 690.93)),
    ] {
        let v = valid(&[("linear_damping", Op::Set(value))]);
        assert_eq!(v.linear_damping.as_str(), word);
        let d = v.stations[0].damper.as_ref().unwrap();
        assert!((v.linear_damping.pick(d) - c_l1).abs() < 1e-9);
    }
}

#[test]
fn no_track_tension_is_valid() {
    let v = valid(&[("track_tension", Op::Remove)]);
    assert_eq!(v.track_tension, TrackTension::None);
    let v = valid(&[
        ("track_tension.stiffness_n_per_m", Op::Remove),
        ("track_tension.model", Op::Set("\"none\"")),
    ]);
    assert_eq!(v.track_tension, TrackTension::None);
}

/// A second sensor with a distinct name is fine (a repeated name is a row of
/// [`CASES`]).
#[test]
fn a_second_sensor_with_its_own_name_is_valid() {
    let v = valid(&[(
        "sensors",
        Op::Push("{ name = \"engine_deck\", x_m = -1.0, y_m = 0.5 }"),
    )]);
    assert_eq!(v.sensors.len(), 2);
    assert_eq!(v.sensors[1].name, "engine_deck");
}

// ---------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------

#[test]
fn from_file_reads_and_names_the_file() {
    let dir = std::env::temp_dir();
    let path = dir.join(format!("trackride-validation-{}.toml", std::process::id()));
    let bad = Doc::bmp2().edit("hull.mass_kg", Op::Set("0")).write();
    std::fs::write(&path, &bad.text).unwrap();
    let got = Vehicle::from_file(&path);
    let good_path = dir.join(format!(
        "trackride-validation-ok-{}.toml",
        std::process::id()
    ));
    std::fs::write(&good_path, Doc::bmp2().write().text).unwrap();
    let good = Vehicle::from_file(&good_path);
    std::fs::remove_file(&path).unwrap();
    std::fs::remove_file(&good_path).unwrap();
    match got {
        Err(VehicleError::Invalid {
            file,
            path: p,
            line,
            ..
        }) => {
            assert_eq!(file, path.display().to_string());
            assert_eq!(p, "hull.mass_kg");
            assert_eq!(line, bad.key("hull.mass_kg"));
        }
        other => panic!("expected Invalid, got {other:?}"),
    }
    assert_eq!(good.unwrap().stations.len(), 12);
}

#[test]
fn from_file_on_a_missing_path_is_an_io_error_naming_it() {
    let path = std::env::temp_dir().join(format!(
        "trackride-no-such-dir-{}/missing.toml",
        std::process::id()
    ));
    match Vehicle::from_file(&path) {
        Err(e @ VehicleError::Io { .. }) => {
            let shown = e.to_string();
            let VehicleError::Io { file, message } = e else {
                unreachable!()
            };
            assert_eq!(file, path.display().to_string());
            assert!(!message.is_empty());
            assert!(
                shown.starts_with(&format!("{}: cannot read", path.display())),
                "{shown}"
            );
        }
        other => panic!("expected VehicleError::Io, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------
// TOML syntax: one textual change of the written document
// ---------------------------------------------------------------------------

#[test]
fn syntax_error_unclosed_header() {
    let w = Doc::bmp2().write();
    let line = w.header("seat");
    let t = w.with_line(line, |l| {
        assert_eq!(l, "[seat]");
        "[seat".to_string()
    });
    assert_invalid(&t, "(document)", line, &["expected"]);
}

#[test]
fn syntax_error_duplicate_key() {
    let w = Doc::bmp2().write();
    let t = w.with_line(w.header("seat"), |l| format!("{l}\nx_m = 1.0"));
    // The document's own `x_m` line, one further down after the insertion.
    let second = w.key("seat.x_m") + 1;
    assert_eq!(
        t.lines().nth(second - 1).unwrap(),
        w.line_text(w.key("seat.x_m"))
    );
    assert!(w.line_text(w.key("seat.x_m")).contains("value = 1.9"));
    assert_invalid(&t, "(document)", second, &["duplicate key"]);
}

// ---------------------------------------------------------------------------
// Columns and robustness
// ---------------------------------------------------------------------------

#[test]
fn unknown_field_in_a_value_source_table() {
    let w = Doc::bmp2()
        .edit("hull.pitch_inertia_kg_m2.source", Op::Rename("sorce"))
        .write();
    let line = w.key("hull.pitch_inertia_kg_m2");
    let e = assert_invalid(
        &w.text,
        "hull.pitch_inertia_kg_m2.sorce",
        line,
        &["unknown field", "sorce", "value", "source"],
    );
    // The column points at the misspelt key.
    assert_eq!(
        e.column,
        w.line_text(line).find("sorce").unwrap() + 1,
        "{e:?}"
    );
}

#[test]
fn column_counts_characters_not_bytes() {
    // A multi-byte source note before the bad value on the same line.
    let w = Doc::bmp2()
        .edit(
            "suspensions.undamped.travel",
            Op::Set(
                "{ bump_m = { value = 0.15, source = \"assumed → ϕ ≈ 30°\" }, \
                 rebound_m = nan, stop_stiffness_n_per_m = 1.0e6 }",
            ),
        )
        .write();
    let line = w.key("suspensions.undamped.travel");
    let text_line = w.line_text(line);
    let byte = text_line.find("nan").unwrap();
    let chars = text_line[..byte].chars().count();
    assert!(
        chars < byte,
        "the edit must put multi-byte characters before the error"
    );
    let e = assert_invalid(
        &w.text,
        "suspensions.undamped.travel.rebound_m",
        line,
        &["finite"],
    );
    assert_eq!(e.column, chars + 1, "{e:?}");
}

#[test]
fn column_of_a_simple_error() {
    let w = Doc::bmp2()
        .edit("stations[5].wheel_mass_kg", Op::Set("0"))
        .write();
    let e = invalid(&w.text);
    assert_eq!(e.path, "stations[5].wheel_mass_kg");
    assert_eq!(e.line, w.key("stations[5].wheel_mass_kg"));
    assert_eq!(e.column, "wheel_mass_kg = ".len() + 1);
}

#[test]
fn empty_and_garbage_inputs_give_errors_not_panics() {
    for text in [
        "",
        "\n",
        "# only a comment\n",
        "=",
        "[[",
        "name = ",
        "\u{feff}",
        "ü = 1",
        "[hull]\nmass_kg = 1\n[hull]\n",
    ] {
        let e = invalid(text);
        assert!(e.line >= 1, "{text:?}: {e:?}");
        let n_lines = text.lines().count().max(1);
        assert!(
            e.line <= n_lines + 1,
            "{text:?}: line {} of {n_lines}",
            e.line
        );
    }
}

#[test]
fn inserting_odd_characters_anywhere_never_panics() {
    // The written document, with a comment line and a commented header so
    // the insertions land in comments too.
    let w = Doc::bmp2().write();
    let t = w.with_line(w.header("hull"), |l| {
        format!("# the hull, ϕ ≈ 30°\n{l}  # sprung mass")
    });
    for ins in [
        "é", "😀", "\"", "[", "=", "{", "\u{0}", "\r", "\"é", "\n\"ϕ",
    ] {
        for (i, _) in t.char_indices().step_by(53) {
            let s = format!("{}{ins}{}", &t[..i], &t[i..]);
            if let Err(VehicleError::Invalid { line, .. }) = Vehicle::from_toml_str(&s, FILE) {
                assert!((1..=s.lines().count() + 1).contains(&line));
            }
        }
    }
}

/// Every `key = value` line of the BMP-II document, in turn, given a value
/// of a type no key accepts: the error names that key and that line, and no
/// internal name (Rust type, serde marker) leaks into the message.
#[test]
fn every_key_with_a_wrong_type_is_reported_at_its_line() {
    let w = Doc::bmp2().write();
    let mut checked = 0;
    for (path, key) in &w.key_lines {
        let edited = Doc::bmp2().edit(path, Op::Set("[true]")).write();
        let line = edited.key(path);
        assert_eq!(edited.line_text(line), format!("{key} = [true]"));
        let e = invalid(&edited.text);
        assert_eq!(e.path, *path, "line {line}: {e:?}");
        assert_eq!(e.line, line, "{e:?}");
        assert_eq!(e.column, key.len() + 4, "{e:?}");
        // toml words the enum case (`side`) its own way.
        assert!(
            e.reason.contains("invalid type") || e.reason.contains("wanted string"),
            "{e:?}"
        );
        assert!(
            !e.reason.contains("Raw") && !e.reason.contains("$__"),
            "{e:?}"
        );
        checked += 1;
    }
    // Top level 4, hull 3, seat 5, ground 2, track tension 2, suspensions
    // 7 + 4 + 7 (each spring's rate, torsion_bar and reference_geometry),
    // sensor 3, stations 12 × 5.
    assert_eq!(checked, 4 + 3 + 5 + 2 + 2 + 7 + 4 + 7 + 3 + 60);
}
