//! Reading input files: errors that name the file, field path and line, and
//! numbers with provenance notes. Shared by vehicle and course files.

use std::fmt;
use std::ops::Range;

use serde::Deserialize;
use serde::de::{self, DeserializeOwned, MapAccess, Visitor};
use thiserror::Error;
use toml::Spanned;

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

/// 64-bit FNV-1a hash of `bytes` as 16 lower-case hex digits: how
/// trackride's outputs identify the files they were made from (a vehicle, a
/// course, a study file). `h₀ = 0xcbf29ce484222325`, then for each byte
/// `h = (h ⊕ b) · 0x100000001b3 mod 2⁶⁴`. Not a cryptographic hash.
pub fn fnv1a64_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// A number with an optional provenance note: as read from a file (a bare
/// number or `{ value = NUMBER, source = "..." }`, in the unit its key
/// names), and as validated (in SI units, the note carried along).
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// The value: in the unit the key names as read, in SI units once validated.
    pub value: f64,
    /// Provenance note (`"paper Table 2"`, `"assumed: …"`), if the file gave one.
    pub source: Option<String>,
}

impl Quantity {
    /// A quantity with no provenance note.
    pub fn bare(value: f64) -> Self {
        Self {
            value,
            source: None,
        }
    }

    /// The provenance note or `"(not stated)"`.
    pub fn source_or_unstated(&self) -> &str {
        self.source.as_deref().unwrap_or("(not stated)")
    }
}

impl<'de> Deserialize<'de> for Quantity {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct QuantityVisitor;
        impl<'de> Visitor<'de> for QuantityVisitor {
            type Value = Quantity;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or a table { value = NUMBER, source = \"...\" }")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Quantity, E> {
                Ok(Quantity {
                    value: v,
                    source: None,
                })
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Quantity, E> {
                Ok(Quantity {
                    value: v as f64,
                    source: None,
                })
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Quantity, E> {
                Ok(Quantity {
                    value: v as f64,
                    source: None,
                })
            }
            // Integers beyond 64 bits are numbers too; the range check
            // that follows names the field.
            fn visit_i128<E: de::Error>(self, v: i128) -> Result<Quantity, E> {
                Ok(Quantity {
                    value: v as f64,
                    source: None,
                })
            }
            fn visit_u128<E: de::Error>(self, v: u128) -> Result<Quantity, E> {
                Ok(Quantity {
                    value: v as f64,
                    source: None,
                })
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Quantity, A::Error> {
                let mut value: Option<f64> = None;
                let mut source: Option<String> = None;
                while let Some(key) = map.next_key::<QuantityKey>()? {
                    match key {
                        QuantityKey::Value => {
                            if value.is_some() {
                                return Err(de::Error::duplicate_field("value"));
                            }
                            value = Some(map.next_value::<NumberOnly>()?.0);
                        }
                        QuantityKey::Source => {
                            if source.is_some() {
                                return Err(de::Error::duplicate_field("source"));
                            }
                            source = Some(map.next_value()?);
                        }
                    }
                }
                let value = value.ok_or_else(|| de::Error::missing_field("value"))?;
                Ok(Quantity { value, source })
            }
        }
        d.deserialize_any(QuantityVisitor)
    }
}

/// A key of a [`Quantity`] table. An unknown key fails while the key itself is
/// read, so the error path names it (`hull.mass_kg.sorce`).
enum QuantityKey {
    Value,
    Source,
}

/// The key under which the toml crate hands a date or time to serde.
const TOML_DATETIME_KEY: &str = "$__toml_private_datetime";

impl<'de> Deserialize<'de> for QuantityKey {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct KeyVisitor;
        impl Visitor<'_> for KeyVisitor {
            type Value = QuantityKey;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("`value` or `source`")
            }
            fn visit_str<E: de::Error>(self, k: &str) -> Result<QuantityKey, E> {
                match k {
                    "value" => Ok(QuantityKey::Value),
                    "source" => Ok(QuantityKey::Source),
                    TOML_DATETIME_KEY => Err(E::custom(
                        "found a date or time, expected a number or a table { value = NUMBER, source = \"...\" }",
                    )),
                    other => Err(E::unknown_field(other, &["value", "source"])),
                }
            }
        }
        d.deserialize_identifier(KeyVisitor)
    }
}

/// A bare number (integer or float), for `value = …` inside a [`Quantity`] table.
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
            fn visit_i128<E: de::Error>(self, v: i128) -> Result<NumberOnly, E> {
                Ok(NumberOnly(v as f64))
            }
            fn visit_u128<E: de::Error>(self, v: u128) -> Result<NumberOnly, E> {
                Ok(NumberOnly(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

/// A spanned number.
pub type Num = Spanned<Quantity>;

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

/// Define a choice among fixed names in a file (`linear_damping = "mean"`):
/// an enum that serde reads from a string, with one name table for reading
/// (`TryFrom<String>`) and writing ([`as_str`](#method.as_str)).
///
/// serde's derive of a plain enum would read a TOML table as a variant
/// (`{ a = 1 }` as variant `a`) and answer a number with "wanted string or
/// table"; reading a `String` first gives "invalid type: integer `42`,
/// expected a string", and a name that is not a choice gives
/// "unknown NOUN `x`, expected `a`, `b` or `c`", at the value's line and
/// column under its field path like every other error.
macro_rules! choice {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident ($noun:literal) {
            $($(#[$vmeta:meta])* $variant:ident = $text:literal),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
        #[serde(try_from = "String")]
        $vis enum $name {
            $($(#[$vmeta])* $variant),+
        }

        impl $name {
            /// The names as written in a file, in the order listed.
            #[allow(dead_code)]
            pub const NAMES: &'static [&'static str] = &[$($text),+];

            /// The name as written in a file.
            #[allow(dead_code)]
            pub fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }
        }

        impl TryFrom<String> for $name {
            type Error = String;
            fn try_from(s: String) -> Result<Self, String> {
                match s.as_str() {
                    $($text => Ok($name::$variant),)+
                    other => Err($crate::input::unknown_choice($noun, other, Self::NAMES)),
                }
            }
        }
    };
}
pub(crate) use choice;

/// "unknown NOUN `got`, expected `a`, `b` or `c`": the message for a name
/// that is not one of `names`.
pub(crate) fn unknown_choice(noun: &str, got: &str, names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    let list = match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => quoted.join(""),
    };
    format!("unknown {noun} `{got}`, expected {list}")
}

/// Largest TOML file read (vehicle, course, manifest), bytes: 16 MiB.
pub const MAX_TOML_BYTES: u64 = 16 << 20;

/// Largest CSV file read (profiles, records, signals), bytes: 2 GiB.
pub const MAX_CSV_BYTES: u64 = 2 << 30;

/// The kinds of input file, each with its size limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A TOML file: at most [`MAX_TOML_BYTES`].
    Toml,
    /// A CSV file: at most [`MAX_CSV_BYTES`].
    Csv,
}

impl FileKind {
    /// Size limit, bytes.
    pub fn limit_bytes(self) -> u64 {
        match self {
            FileKind::Toml => MAX_TOML_BYTES,
            FileKind::Csv => MAX_CSV_BYTES,
        }
    }

    fn label(self) -> &'static str {
        match self {
            FileKind::Toml => "TOML",
            FileKind::Csv => "CSV",
        }
    }
}

/// A byte count in MiB or GiB for messages.
fn size_label(bytes: u64) -> String {
    if bytes >= 1 << 30 {
        format!("{:.1} GiB", bytes as f64 / f64::from(1u32 << 30))
    } else {
        format!("{:.1} MiB", bytes as f64 / f64::from(1u32 << 20))
    }
}

/// Read a whole text file of the given kind.
///
/// The file must be a regular file (or a link to one): a folder, device,
/// FIFO or socket is refused before it is opened, so `/dev/zero` is not read
/// and a FIFO does not block. It is read with the kind's size limit
/// ([`FileKind::limit_bytes`]), also enforced while reading a file that
/// grows. Invalid UTF-8 is reported at its line and column.
///
/// # Errors
/// [`InputError::Io`] naming the file when it is missing, not a regular
/// file, larger than the limit or unreadable; [`InputError::Invalid`] at the
/// first byte that is not UTF-8.
pub fn read_text(path: &std::path::Path, kind: FileKind) -> Result<String, InputError> {
    use std::io::Read;
    let file = path.display().to_string();
    let io = |message: String| InputError::Io {
        file: file.clone(),
        message,
    };
    let limit = kind.limit_bytes();
    let check = |m: &std::fs::Metadata| -> Result<(), InputError> {
        if !m.is_file() {
            let what = if m.is_dir() {
                "a folder"
            } else {
                "not a regular file (a device, FIFO or socket)"
            };
            return Err(io(format!("is {what}; expected a {} file", kind.label())));
        }
        if m.len() > limit {
            return Err(io(format!(
                "{} is larger than the {} limit for {} files",
                size_label(m.len()),
                size_label(limit),
                kind.label()
            )));
        }
        Ok(())
    };
    check(&std::fs::metadata(path).map_err(|e| io(e.to_string()))?)?;
    let f = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    check(&f.metadata().map_err(|e| io(e.to_string()))?)?;
    let mut bytes = Vec::new();
    f.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > limit {
        return Err(io(format!(
            "grew past the {} limit for {} files while being read",
            size_label(limit),
            kind.label()
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        let bad = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let before = String::from_utf8_lossy(&bytes[..bad]);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |p| p + 1);
        let column = before[line_start..].chars().count() + 1;
        InputError::Invalid {
            file: file.clone(),
            path: "(document)".into(),
            line,
            column,
            reason: format!(
                "byte 0x{:02x} is not valid UTF-8; save the file as UTF-8 text",
                bytes[bad]
            ),
        }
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
    let cleaned = cleaned.replace(&format!(".{TOML_DATETIME_KEY}"), "");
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
        let mut reason = e.message().trim().to_string();
        // serde sees a TOML date or time as a map; say what the user wrote.
        if let Some(expected) = reason.strip_prefix("invalid type: map, expected ")
            && self.is_datetime_at(span.start)
        {
            reason = format!("found a date or time, expected {expected}");
        }
        self.err(path, span, reason)
    }

    /// Whether the text at `offset` starts like a TOML date or time
    /// (`1979-05-27`, `07:32:00`).
    fn is_datetime_at(&self, offset: usize) -> bool {
        let b = self.text.as_bytes().get(offset..).unwrap_or_default();
        let digits =
            |r: std::ops::Range<usize>| b.get(r).is_some_and(|d| d.iter().all(u8::is_ascii_digit));
        (digits(0..4) && b.get(4) == Some(&b'-') && digits(5..7))
            || (digits(0..2) && b.get(2) == Some(&b':') && digits(3..5))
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

    fn scratch(tag: &str) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("trackride-input-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        p
    }

    #[test]
    fn fnv1a_reference_values() {
        // The published FNV-1a 64 test vectors.
        assert_eq!(fnv1a64_hex(b""), "cbf29ce484222325");
        assert_eq!(fnv1a64_hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a64_hex(b"foobar"), "85944171f73967e8");
    }

    #[test]
    fn read_text_refuses_special_and_oversized_files() {
        let d = scratch("special");
        let e = read_text(&d, FileKind::Toml).unwrap_err().to_string();
        assert!(e.contains("is a folder"), "{e}");
        #[cfg(unix)]
        {
            let e = read_text(std::path::Path::new("/dev/zero"), FileKind::Csv)
                .unwrap_err()
                .to_string();
            assert!(e.contains("not a regular file"), "{e}");
        }
        let big = d.join("big.toml");
        std::fs::File::create(&big)
            .unwrap()
            .set_len(MAX_TOML_BYTES + 1)
            .unwrap();
        let e = read_text(&big, FileKind::Toml).unwrap_err().to_string();
        assert!(e.contains("16.0 MiB limit for TOML files"), "{e}");
        // The same size is fine for a CSV (its limit is 2 GiB).
        assert_eq!(
            read_text(&big, FileKind::Csv).unwrap().len() as u64,
            MAX_TOML_BYTES + 1
        );
        let e = read_text(&d.join("missing.toml"), FileKind::Toml)
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing.toml"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn invalid_utf8_is_reported_at_its_line_and_column() {
        let d = scratch("utf8");
        let f = d.join("v.toml");
        std::fs::write(&f, b"a = 1\nb = \"\xc3\xa9\xff\"\n").unwrap();
        match read_text(&f, FileKind::Toml).unwrap_err() {
            InputError::Invalid {
                line,
                column,
                reason,
                ..
            } => {
                // The column counts the character é as one.
                assert_eq!((line, column), (2, 7));
                assert!(reason.contains("0xff"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    choice! {
        /// A test choice.
        enum Fruit("fruit") {
            Apple = "apple",
            Pear = "pear",
            Fig = "fig",
        }
    }

    #[derive(Debug, serde::Deserialize)]
    struct OneChoice {
        x: Spanned<Fruit>,
    }

    #[test]
    fn choices_read_their_names_and_name_the_others() {
        let ctx = FileCtx::new("f.toml", "x = \"pear\"\n");
        let v: OneChoice = ctx.parse_toml().unwrap();
        assert_eq!(*v.x.get_ref(), Fruit::Pear);
        assert_eq!(v.x.get_ref().as_str(), "pear");
        assert_eq!(Fruit::NAMES, ["apple", "pear", "fig"]);
        for (text, reason) in [
            (
                "x = \"kiwi\"",
                "unknown fruit `kiwi`, expected `apple`, `pear` or `fig`",
            ),
            (
                "x = \"Apple\"",
                "unknown fruit `Apple`, expected `apple`, `pear` or `fig`",
            ),
            ("x = 42", "invalid type: integer `42`, expected a string"),
            ("x = { apple = 1 }", "invalid type: map, expected a string"),
        ] {
            match FileCtx::new("f.toml", text).parse_toml::<OneChoice>() {
                Err(InputError::Invalid {
                    path,
                    line,
                    column,
                    reason: r,
                    ..
                }) => {
                    assert_eq!((path.as_str(), line, column), ("x", 1, 5), "{text}");
                    assert_eq!(r, reason, "{text}");
                }
                other => panic!("{text}: {other:?}"),
            }
        }
        assert_eq!(
            unknown_choice("side", "up", &["left", "right"]),
            "unknown side `up`, expected `left` or `right`"
        );
    }

    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct OneNumber {
        x: Quantity,
    }

    #[test]
    fn huge_integers_are_numbers_and_dates_are_named() {
        let ctx = FileCtx::new("f.toml", "x = 99999999999999999999999\n");
        let v: OneNumber = ctx.parse_toml().unwrap();
        assert_eq!(v.x.value, 1e23);
        for text in ["x = 1979-05-27\n", "x = { value = 07:32:00 }\n"] {
            let ctx = FileCtx::new("f.toml", text);
            let e = ctx.parse_toml::<OneNumber>().unwrap_err().to_string();
            assert!(e.contains("found a date or time, expected a number"), "{e}");
            assert!(!e.contains("$__toml"), "{e}");
        }
    }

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
