//! Reading input files: errors that name the file, field path and line, and
//! numbers with provenance notes. Shared by vehicle and course files.

use std::fmt;
use std::ops::Range;

use serde::Deserialize;
use serde::de::{self, DeserializeOwned, MapAccess, Visitor};
use thiserror::Error;
use toml::Spanned;

use crate::vehicle::Quantity;

/// Errors from reading an input file (vehicle, course, profile).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum InputError {
    /// The file could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// File name as given.
        file: String,
        /// OS message.
        message: String,
    },
    /// The file was read but is not valid.
    #[error("{file}:{line}:{column}: {path}: {reason}")]
    Invalid {
        /// File name as given.
        file: String,
        /// Field path, e.g. `stations[3].x_m` (`(document)` for syntax errors).
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        reason: String,
    },
}

/// A number with an optional provenance note.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The value, in the unit the key names.
    pub value: f64,
    /// Where it comes from (`"paper Table 2"`, `"assumed: …"`).
    pub source: Option<String>,
}

impl<'de> Deserialize<'de> for Param {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct ParamVisitor;
        impl<'de> Visitor<'de> for ParamVisitor {
            type Value = Param;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or a table { value = NUMBER, source = \"...\" }")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Param, E> {
                Ok(Param {
                    value: v,
                    source: None,
                })
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Param, E> {
                Ok(Param {
                    value: v as f64,
                    source: None,
                })
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Param, E> {
                Ok(Param {
                    value: v as f64,
                    source: None,
                })
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Param, A::Error> {
                let mut value: Option<f64> = None;
                let mut source: Option<String> = None;
                while let Some(key) = map.next_key::<ParamKey>()? {
                    match key {
                        ParamKey::Value => {
                            if value.is_some() {
                                return Err(de::Error::duplicate_field("value"));
                            }
                            value = Some(map.next_value::<NumberOnly>()?.0);
                        }
                        ParamKey::Source => {
                            if source.is_some() {
                                return Err(de::Error::duplicate_field("source"));
                            }
                            source = Some(map.next_value()?);
                        }
                    }
                }
                let value = value.ok_or_else(|| de::Error::missing_field("value"))?;
                Ok(Param { value, source })
            }
        }
        d.deserialize_any(ParamVisitor)
    }
}

/// A key of a [`Param`] table. An unknown key fails while the key itself is
/// read, so the error path names it (`hull.mass_kg.sorce`).
#[derive(Deserialize)]
#[serde(field_identifier, rename_all = "lowercase")]
enum ParamKey {
    Value,
    Source,
}

/// A bare number (integer or float), for `value = …` inside a [`Param`] table.
struct NumberOnly(f64);

impl<'de> Deserialize<'de> for NumberOnly {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = NumberOnly;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<NumberOnly, E> {
                Ok(NumberOnly(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<NumberOnly, E> {
                Ok(NumberOnly(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<NumberOnly, E> {
                Ok(NumberOnly(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

/// A spanned number.
pub type Num = Spanned<Param>;

/// Make the listed structs deserialize from a TOML table only.
///
/// serde's derive also reads a struct from an array, by position, so
/// `travel = [0.15, 0.1, 1e6]` would be accepted with no key naming a unit, and
/// a wrong-length array or a number got a message naming the Rust type. Each
/// struct derives with `#[serde(remote = "Self")]`, which makes the derived
/// code an inherent `deserialize`; the trait impl here asks for a map and hands
/// it to that code.
macro_rules! table_only {
    ($($ty:ident),* $(,)?) => {$(
        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct TableVisitor;
                impl<'de> serde::de::Visitor<'de> for TableVisitor {
                    type Value = $ty;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        f.write_str("a table")
                    }
                    fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<$ty, A::Error> {
                        $ty::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    }
                }
                d.deserialize_map(TableVisitor)
            }
        }
    )*};
}
pub(crate) use table_only;

/// Read a whole text file, mapping failure to [`InputError::Io`].
///
/// # Errors
/// [`InputError::Io`] naming the file when it cannot be read as UTF-8 text.
pub fn read_text(path: &std::path::Path) -> Result<String, InputError> {
    std::fs::read_to_string(path).map_err(|e| InputError::Io {
        file: path.display().to_string(),
        message: e.to_string(),
    })
}

/// `v` as written in plain decimals, or in exponent form when that would
/// take more than a few dozen digits (`1e-300`, not 300 zeros).
fn readable(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-6..1e16).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Drop serde_spanned's private marker from a path.
fn clean_path(p: &str) -> String {
    let cleaned = p.replace(".$__serde_spanned_private_value", "");
    let cleaned = cleaned.replace("$__serde_spanned_private_value", "");
    if cleaned.is_empty() || cleaned == "." {
        "(document)".to_string()
    } else {
        cleaned
    }
}

/// A file being read: its name and text, for error messages with lines.
pub struct FileCtx<'a> {
    file: &'a str,
    text: &'a str,
}

impl<'a> FileCtx<'a> {
    /// Context for `text` read from `file`.
    pub fn new(file: &'a str, text: &'a str) -> Self {
        Self { file, text }
    }

    /// Deserialize the TOML text into `T`, with field paths in errors.
    ///
    /// # Errors
    /// [`InputError::Invalid`] for syntax errors, missing or unknown fields and wrong types.
    pub fn parse_toml<T: DeserializeOwned>(&self) -> Result<T, InputError> {
        let de = toml::Deserializer::parse(self.text).map_err(|e| self.toml_error("", &e))?;
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = clean_path(&e.path().to_string());
            self.toml_error(&path, e.inner())
        })
    }

    /// 1-based (line, column) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        // Columns count characters, as editors do, not bytes.
        let line_start = before.rfind('\n').map_or(0, |p| p + 1);
        let col = before[line_start..].chars().count() + 1;
        (line, col)
    }

    /// An [`InputError::Invalid`] at `span`.
    pub fn err(&self, path: &str, span: Range<usize>, reason: impl Into<String>) -> InputError {
        let (line, column) = self.line_col(span.start);
        InputError::Invalid {
            file: self.file.to_string(),
            path: path.to_string(),
            line,
            column,
            reason: reason.into(),
        }
    }

    fn toml_error(&self, path: &str, e: &toml::de::Error) -> InputError {
        let span = e.span().unwrap_or(0..0);
        let path = if path.is_empty() { "(document)" } else { path };
        self.err(path, span, e.message().trim().to_string())
    }

    fn quantity(
        &self,
        path: &str,
        n: &Num,
        lo: f64,
        hi: f64,
        unit: &str,
        inclusive_lo: bool,
    ) -> Result<Quantity, InputError> {
        let v = n.get_ref().value;
        if !v.is_finite() {
            return Err(self.err(path, n.span(), format!("must be a finite number, got {v}")));
        }
        let low_ok = if inclusive_lo { v >= lo } else { v > lo };
        if !low_ok || v > hi {
            let lo_word = if inclusive_lo { "≥" } else { ">" };
            let what = if !low_ok && lo == 0.0 && inclusive_lo {
                "must not be negative"
            } else if !low_ok && lo >= 0.0 && v <= 0.0 {
                "must be positive"
            } else {
                "is outside the allowed range"
            };
            return Err(self.err(
                path,
                n.span(),
                format!(
                    "{what}: got {} {unit}, allowed {lo_word} {lo} and ≤ {hi} {unit}",
                    readable(v)
                ),
            ));
        }
        Ok(Quantity {
            value: v,
            source: n.get_ref().source.clone(),
        })
    }

    /// Strictly positive, at most `hi`.
    ///
    /// # Errors
    /// [`InputError::Invalid`] when not finite or outside (0, hi].
    pub fn positive(
        &self,
        path: &str,
        n: &Num,
        hi: f64,
        unit: &str,
    ) -> Result<Quantity, InputError> {
        self.quantity(path, n, 0.0, hi, unit, false)
    }

    /// Non-negative, at most `hi`.
    ///
    /// # Errors
    /// [`InputError::Invalid`] when not finite or outside [0, hi].
    pub fn non_negative(
        &self,
        path: &str,
        n: &Num,
        hi: f64,
        unit: &str,
    ) -> Result<Quantity, InputError> {
        self.quantity(path, n, 0.0, hi, unit, true)
    }

    /// Within `[lo, hi]`.
    ///
    /// # Errors
    /// [`InputError::Invalid`] when not finite or outside [lo, hi].
    pub fn within(
        &self,
        path: &str,
        n: &Num,
        lo: f64,
        hi: f64,
        unit: &str,
    ) -> Result<Quantity, InputError> {
        self.quantity(path, n, lo, hi, unit, true)
    }

    /// An angle in degrees within `[lo, hi]`, returned in radians.
    ///
    /// # Errors
    /// [`InputError::Invalid`] when not finite or outside [lo, hi] degrees.
    pub fn angle_deg(&self, path: &str, n: &Num, lo: f64, hi: f64) -> Result<Quantity, InputError> {
        let q = self.within(path, n, lo, hi, "deg")?;
        Ok(Quantity {
            value: q.value.to_radians(),
            source: q.source,
        })
    }
}

/// One numeric column of a CSV record, with the time column if there is one.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvColumn {
    /// Name of the column read.
    pub name: String,
    /// Its values.
    pub values: Vec<f64>,
    /// The time column (a header starting with `time` or `t`), if present, s.
    pub time_s: Option<Vec<f64>>,
    /// Header of the time column, if present.
    pub time_name: Option<String>,
    /// 1-based line in the file of each row read (comment lines are skipped),
    /// so a check on the values can name the line.
    pub lines: Vec<usize>,
}

/// An [`InputError::Invalid`] for CSV column `col` of `file` at 1-based `line`
/// (path ``column `col` ``, column 1).
pub fn column_error(file: &str, col: &str, line: usize, reason: String) -> InputError {
    InputError::Invalid {
        file: file.to_string(),
        path: format!("column `{col}`"),
        line,
        column: 1,
        reason,
    }
}

/// Read column `column` (or, if `None`, the first column that is not time)
/// of a CSV text with a header row; lines starting with `#` are comments.
///
/// # Errors
/// [`InputError::Invalid`] naming the file, the column and the row for a
/// missing column, an unparsable or non-finite value, or no data rows.
pub fn csv_column(text: &str, file: &str, column: Option<&str>) -> Result<CsvColumn, InputError> {
    let bad = |line: usize, col: &str, reason: String| column_error(file, col, line, reason);
    // The reader's own line count leaves out comment lines, and a record's
    // position is where reading it began (before any comment or blank lines
    // it skipped): count the newlines before that offset, then step over
    // the skipped lines.
    let newlines: Vec<usize> = text
        .bytes()
        .enumerate()
        .filter(|&(_, b)| b == b'\n')
        .map(|(i, _)| i)
        .collect();
    let line_at = |pos: Option<&csv::Position>| {
        let Some(p) = pos else { return 0 };
        let mut off = (p.byte() as usize).min(text.len());
        let mut line = 1 + newlines.partition_point(|&i| i < off);
        loop {
            let rest = &text[off..];
            let skipped =
                rest.starts_with('#') || rest.starts_with('\n') || rest.starts_with("\r\n");
            match (skipped, rest.find('\n')) {
                (true, Some(nl)) => {
                    off += nl + 1;
                    line += 1;
                }
                _ => return line,
            }
        }
    };
    // The header is the first line that is not a comment or blank.
    let header_line = 1 + text
        .lines()
        .take_while(|l| l.starts_with('#') || l.trim().is_empty())
        .count();
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = rdr
        .headers()
        .map_err(|e| {
            bad(
                header_line,
                "(header)",
                format!("cannot read the header row: {e}"),
            )
        })?
        .clone();
    let is_time = |h: &str| {
        let l = h.to_ascii_lowercase();
        l == "t" || l.starts_with("time")
    };
    let t_col = headers.iter().position(is_time);
    let v_col = match column {
        Some(c) => headers
            .iter()
            .position(|h| h == c || h.split(" [").next() == Some(c)),
        None => headers.iter().position(|h| !is_time(h)),
    };
    let Some(v_col) = v_col else {
        let list: Vec<&str> = headers.iter().collect();
        return Err(bad(
            header_line,
            column.unwrap_or("(data)"),
            format!("no such column; the header has: {}", list.join(", ")),
        ));
    };
    let name = headers.get(v_col).unwrap_or_default().to_string();
    let mut values = Vec::new();
    let mut lines = Vec::new();
    let mut time = t_col.map(|_| Vec::new());
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let line = line_at(e.position());
            bad(line, &name, format!("malformed CSV row: {e}"))
        })?;
        let line = line_at(rec.position());
        let parse = |ci: usize, cname: &str| -> Result<f64, InputError> {
            finite_cell(&rec, ci).map_err(|reason| bad(line, cname, reason))
        };
        values.push(parse(v_col, &name)?);
        lines.push(line);
        if let (Some(tc), Some(t)) = (t_col, time.as_mut()) {
            t.push(parse(tc, headers.get(tc).unwrap_or("time"))?);
        }
    }
    if values.is_empty() {
        return Err(bad(header_line, &name, "no data rows".into()));
    }
    Ok(CsvColumn {
        name,
        values,
        time_s: time,
        time_name: t_col.and_then(|tc| headers.get(tc)).map(str::to_string),
        lines,
    })
}

/// The number in cell `ci` of a CSV row, which must be present, numeric and
/// finite.
///
/// # Errors
/// The reason (`missing value`, `` `x` is not a number``, `value inf is not
/// finite`), for the caller to place with the file, line and column.
pub(crate) fn finite_cell(rec: &csv::StringRecord, ci: usize) -> Result<f64, String> {
    let cell = rec.get(ci).ok_or_else(|| "missing value".to_string())?;
    let v: f64 = cell
        .trim()
        .parse()
        .map_err(|_| format!("`{cell}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("value {v} is not finite"));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_column_reads_named_and_default_columns() {
        let t = "time [s],a [g],b\n0,1,2\n0.1,3,4\n";
        let c = csv_column(t, "f.csv", None).unwrap();
        assert_eq!(
            (c.name.as_str(), c.values.clone(), c.time_s.clone()),
            ("a [g]", vec![1.0, 3.0], Some(vec![0.0, 0.1]))
        );
        let c = csv_column(t, "f.csv", Some("b")).unwrap();
        assert_eq!(c.values, vec![2.0, 4.0]);
        let c = csv_column(t, "f.csv", Some("a")).unwrap();
        assert_eq!(c.name, "a [g]");
        assert_eq!(c.time_name.as_deref(), Some("time [s]"));
        assert_eq!(c.lines, vec![2, 3]);
        // Comment lines are skipped but counted.
        let c = csv_column(
            "# a comment
x,y
1,2
# another
3,4
",
            "f.csv",
            Some("y"),
        )
        .unwrap();
        assert_eq!(
            (c.values, c.lines, c.time_name),
            (vec![2.0, 4.0], vec![3, 5], None)
        );
        let e = csv_column("t,a\n# note\n0,1\n# note\n1,x\n", "f.csv", None).unwrap_err();
        assert!(matches!(e, InputError::Invalid { line: 5, .. }), "{e:?}");
    }

    #[test]
    fn csv_column_errors_name_column_and_row() {
        let e = csv_column("t,a\n0,1\n1,x\n", "f.csv", None).unwrap_err();
        assert!(
            matches!(&e, InputError::Invalid { line: 3, path, .. } if path == "column `a`"),
            "{e:?}"
        );
        let e = csv_column("t,a\n0,1\n", "f.csv", Some("zz")).unwrap_err();
        assert!(e.to_string().contains("no such column"), "{e}");
        // The header's own line, after comments.
        let e = csv_column("# note\n\nt,a\n0,1\n", "f.csv", Some("zz")).unwrap_err();
        assert!(matches!(e, InputError::Invalid { line: 3, .. }), "{e:?}");
        let e = csv_column("t,a\n0,inf\n", "f.csv", None).unwrap_err();
        assert!(e.to_string().contains("not finite"));
        assert!(csv_column("t,a\n", "f.csv", None).is_err());
    }
}
