//! Binary file formats for numerical tools: MATLAB level-5 MAT-files
//! ([`mat5`]) and NumPy `.npz` archives ([`npz`]), both written from one
//! list of named [`Variable`]s.

pub mod mat5;
pub mod npz;

/// The value of a [`Variable`].
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A real `rows × cols` matrix, row-major `data` (a column vector is
    /// `cols = 1`, a scalar `1 × 1`).
    Matrix {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// `rows · cols` values, row after row.
        data: Vec<f64>,
    },
    /// A string (MATLAB: a char row vector; NumPy: a 0-d `<U` array).
    Text(String),
    /// A list of strings (MATLAB: an n × 1 cell array of char rows; NumPy: a
    /// 1-d `<U` array).
    TextList(Vec<String>),
}

impl Value {
    /// A `1 × 1` matrix.
    pub fn scalar(v: f64) -> Self {
        Value::Matrix {
            rows: 1,
            cols: 1,
            data: vec![v],
        }
    }

    /// An `n × 1` column.
    pub fn column(v: &[f64]) -> Self {
        Value::Matrix {
            rows: v.len(),
            cols: 1,
            data: v.to_vec(),
        }
    }

    /// The engine's matrix.
    pub fn matrix(m: &trackride::linalg::Matrix) -> Self {
        let mut data = Vec::with_capacity(m.rows() * m.cols());
        for i in 0..m.rows() {
            data.extend_from_slice(m.row(i));
        }
        Value::Matrix {
            rows: m.rows(),
            cols: m.cols(),
            data,
        }
    }

    /// A list of strings.
    pub fn texts<S: AsRef<str>>(items: impl IntoIterator<Item = S>) -> Self {
        Value::TextList(items.into_iter().map(|s| s.as_ref().to_string()).collect())
    }
}

/// A named value. The name is a MATLAB identifier (a letter, then letters,
/// digits or underscores, at most 63 characters), which also makes a plain
/// `.npy` member name.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Name.
    pub name: String,
    /// Value.
    pub value: Value,
}

impl Variable {
    /// `name = value`.
    ///
    /// # Panics
    /// When `name` is not a MATLAB identifier (the names are trackride's
    /// own, so this is a programming error).
    pub fn new(name: &str, value: Value) -> Self {
        assert!(is_identifier(name), "`{name}` is not a MATLAB identifier");
        Self {
            name: name.to_string(),
            value,
        }
    }
}

/// Whether `name` is a MATLAB identifier: an ASCII letter, then ASCII
/// letters, digits or underscores, 63 characters at most.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name.len() <= 63
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers() {
        for ok in ["A", "state_names", "x1", &"a".repeat(63)] {
            assert!(is_identifier(ok), "{ok}");
        }
        for bad in ["", "1a", "_a", "a-b", "a b", "é", &"a".repeat(64)] {
            assert!(!is_identifier(bad), "{bad}");
        }
    }
}
