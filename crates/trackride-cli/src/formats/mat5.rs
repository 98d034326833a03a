//! MATLAB level-5 MAT-files (uncompressed, little-endian), written to The
//! MathWorks' published "MAT-File Format" (Version 7 documentation, level 5
//! MAT-files: header, data elements, miMATRIX). `load` in MATLAB and
//! `scipy.io.loadmat` read them.
//!
//! The maintained Rust candidate, `matrw` 0.1, writes only to a path (no
//! in-memory writer, so no atomic write) and discards its write errors;
//! this writer is small and makes exactly what trackride needs: real
//! double matrices, char row vectors and n × 1 cell arrays of char rows.
//!
//! Layout:
//! - a 128-byte header: 116 bytes of text (`MATLAB 5.0 MAT-file, …`,
//!   space-padded), 8 bytes of subsystem-data offset (zero: none), the
//!   version `0x0100` and the endian indicator `IM` (little-endian);
//! - one `miMATRIX` data element per variable. A data element is an 8-byte
//!   tag (`u32` type, `u32` byte count) and its data padded to a multiple
//!   of 8 bytes; a matrix holds the sub-elements array flags (`miUINT32`
//!   × 2: class in the low byte, flags in the next), dimensions
//!   (`miINT32`), name (`miINT8`) and the real part (`miDOUBLE`,
//!   column-major) or characters (`miUINT16`, UTF-16 code units,
//!   column-major) or, for a cell array, one `miMATRIX` per cell (without
//!   a name).

use super::{Value, Variable};

/// Data type: 8-bit signed integers (names).
const MI_INT8: u32 = 1;
/// Data type: 16-bit unsigned integers (characters, UTF-16).
const MI_UINT16: u32 = 4;
/// Data type: 32-bit signed integers (dimensions).
const MI_INT32: u32 = 5;
/// Data type: 32-bit unsigned integers (array flags).
const MI_UINT32: u32 = 6;
/// Data type: IEEE double.
const MI_DOUBLE: u32 = 9;
/// Data type: a MATLAB array.
const MI_MATRIX: u32 = 14;

/// Array class: cell array.
const MX_CELL_CLASS: u8 = 1;
/// Array class: character array.
const MX_CHAR_CLASS: u8 = 4;
/// Array class: double-precision array.
const MX_DOUBLE_CLASS: u8 = 6;

/// Length of the header's descriptive text, bytes.
const HEADER_TEXT: usize = 116;

/// Bytes of the whole header.
pub const HEADER_LEN: usize = 128;

/// The file holding `variables`, with `description` (say who wrote it; cut
/// to the 116 bytes of header text after the `MATLAB 5.0 MAT-file, ` prefix)
/// in its header.
pub fn write(description: &str, variables: &[Variable]) -> Vec<u8> {
    let mut out = header(description);
    for v in variables {
        matrix(&mut out, &v.name, &v.value);
    }
    out
}

/// The 128-byte header.
fn header(description: &str) -> Vec<u8> {
    let mut text = format!("MATLAB 5.0 MAT-file, {description}").into_bytes();
    // Cut at a character boundary so the text stays valid UTF-8 (it is ASCII
    // in practice).
    let mut len = text.len().min(HEADER_TEXT);
    while len > 0 && std::str::from_utf8(&text[..len]).is_err() {
        len -= 1;
    }
    text.truncate(len);
    text.resize(HEADER_TEXT, b' ');
    let mut out = text;
    out.extend_from_slice(&[0u8; 8]);
    out.extend_from_slice(&0x0100u16.to_le_bytes());
    out.extend_from_slice(b"IM");
    debug_assert_eq!(out.len(), HEADER_LEN);
    out
}

/// The header text of a MAT-file (`None` when `bytes` is not a level-5
/// MAT-file), trailing spaces removed.
pub fn header_text(bytes: &[u8]) -> Option<String> {
    if bytes.len() < HEADER_LEN || &bytes[126..128] != b"IM" || !bytes.starts_with(b"MATLAB 5.0") {
        return None;
    }
    let text = String::from_utf8_lossy(&bytes[..HEADER_TEXT]);
    Some(text.trim_end().to_string())
}

/// A data element of type `ty` holding `data`, padded to 8 bytes.
fn element(out: &mut Vec<u8>, ty: u32, data: &[u8]) {
    out.extend_from_slice(&ty.to_le_bytes());
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(data);
    pad8(out);
}

/// Zeros up to the next multiple of 8 bytes.
fn pad8(out: &mut Vec<u8>) {
    while out.len() % 8 != 0 {
        out.push(0);
    }
}

/// One `miMATRIX` element named `name` (empty inside a cell).
fn matrix(out: &mut Vec<u8>, name: &str, value: &Value) {
    let mut body = Vec::new();
    match value {
        Value::Matrix { rows, cols, data } => {
            flags_dims_name(&mut body, MX_DOUBLE_CLASS, *rows, *cols, name);
            // Column-major.
            let mut bytes = Vec::with_capacity(8 * data.len());
            for c in 0..*cols {
                for r in 0..*rows {
                    bytes.extend_from_slice(&data[r * cols + c].to_le_bytes());
                }
            }
            element(&mut body, MI_DOUBLE, &bytes);
        }
        Value::Text(s) => char_row(&mut body, name, s),
        Value::TextList(items) => {
            flags_dims_name(&mut body, MX_CELL_CLASS, items.len(), 1, name);
            for s in items {
                let mut cell = Vec::new();
                char_row(&mut cell, "", s);
                element(&mut body, MI_MATRIX, &cell);
            }
        }
    }
    element(out, MI_MATRIX, &body);
}

/// The sub-elements of a char row vector (`0 × 0` when empty, as MATLAB's `''`).
fn char_row(body: &mut Vec<u8>, name: &str, s: &str) {
    let units: Vec<u16> = s.encode_utf16().collect();
    let (rows, cols) = if units.is_empty() {
        (0, 0)
    } else {
        (1, units.len())
    };
    flags_dims_name(body, MX_CHAR_CLASS, rows, cols, name);
    let mut bytes = Vec::with_capacity(2 * units.len());
    for u in units {
        bytes.extend_from_slice(&u.to_le_bytes());
    }
    element(body, MI_UINT16, &bytes);
}

/// Array flags (class, no flags), dimensions `rows × cols` and the name.
fn flags_dims_name(body: &mut Vec<u8>, class: u8, rows: usize, cols: usize, name: &str) {
    let mut flags = Vec::with_capacity(8);
    flags.extend_from_slice(&u32::from(class).to_le_bytes());
    flags.extend_from_slice(&0u32.to_le_bytes());
    element(body, MI_UINT32, &flags);
    let mut dims = Vec::with_capacity(8);
    dims.extend_from_slice(&(rows as i32).to_le_bytes());
    dims.extend_from_slice(&(cols as i32).to_le_bytes());
    element(body, MI_INT32, &dims);
    element(body, MI_INT8, name.as_bytes());
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small reader of what [`write`] makes, for the tests: each element's
    /// tag, walked from the start.
    fn tag(b: &[u8], at: usize) -> (u32, usize) {
        let ty = u32::from_le_bytes(b[at..at + 4].try_into().unwrap());
        let n = u32::from_le_bytes(b[at + 4..at + 8].try_into().unwrap()) as usize;
        (ty, n)
    }

    #[test]
    fn header_is_128_bytes_with_version_and_endian() {
        let b = write("Created by: trackride test", &[]);
        assert_eq!(b.len(), 128);
        assert!(b.starts_with(b"MATLAB 5.0 MAT-file, Created by: trackride test"));
        assert_eq!(&b[116..124], &[0u8; 8]);
        assert_eq!(&b[124..126], &[0x00, 0x01]);
        assert_eq!(&b[126..128], b"IM");
        assert_eq!(
            header_text(&b).unwrap(),
            "MATLAB 5.0 MAT-file, Created by: trackride test"
        );
        assert_eq!(header_text(b"not a mat file"), None);
        let long = write(&"x".repeat(300), &[]);
        assert_eq!(long.len(), 128);
    }

    /// A 2 × 3 matrix: tag, flags (double class), dims, name padded to 8,
    /// values column-major.
    #[test]
    fn double_matrix_layout() {
        let v = Variable::new(
            "A",
            Value::Matrix {
                rows: 2,
                cols: 3,
                data: vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            },
        );
        let b = write("t", &[v]);
        let (ty, n) = tag(&b, 128);
        assert_eq!(ty, MI_MATRIX);
        // flags 16 + dims 16 + name 8 + 8 + data 8 + 48.
        assert_eq!(n, 16 + 16 + 16 + 56);
        assert_eq!(b.len(), 128 + 8 + n);
        let body = &b[136..];
        assert_eq!(tag(body, 0), (MI_UINT32, 8));
        assert_eq!(body[8], MX_DOUBLE_CLASS);
        assert_eq!(tag(body, 16), (MI_INT32, 8));
        assert_eq!(i32::from_le_bytes(body[24..28].try_into().unwrap()), 2);
        assert_eq!(i32::from_le_bytes(body[28..32].try_into().unwrap()), 3);
        assert_eq!(tag(body, 32), (MI_INT8, 1));
        assert_eq!(&body[40..48], b"A\0\0\0\0\0\0\0");
        assert_eq!(tag(body, 48), (MI_DOUBLE, 48));
        let vals: Vec<f64> = body[56..104]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(vals, [1.0, 4.0, 2.0, 5.0, 3.0, 6.0]);
    }

    /// Characters as UTF-16 code units (a non-ASCII character is one unit,
    /// one outside the BMP two); a cell array holds unnamed char rows; an
    /// empty string is 0 × 0.
    #[test]
    fn text_and_cells() {
        let b = write("t", &[Variable::new("s", Value::Text("M⁻¹".into()))]);
        let body = &b[136..];
        assert_eq!(body[8], MX_CHAR_CLASS);
        assert_eq!(i32::from_le_bytes(body[28..32].try_into().unwrap()), 3);
        assert_eq!(tag(body, 48), (MI_UINT16, 6));
        assert_eq!(u16::from_le_bytes([body[58], body[59]]), 0x207B);
        let b = write("t", &[Variable::new("c", Value::texts(["ab", ""]))]);
        let body = &b[136..];
        assert_eq!(body[8], MX_CELL_CLASS);
        assert_eq!(i32::from_le_bytes(body[24..28].try_into().unwrap()), 2);
        // First cell after flags, dims and the name "c".
        let (ty, n) = tag(body, 48);
        assert_eq!(ty, MI_MATRIX);
        let cell = &body[56..56 + n];
        assert_eq!(cell[8], MX_CHAR_CLASS);
        assert_eq!(tag(cell, 32), (MI_INT8, 0));
        assert_eq!(tag(cell, 40), (MI_UINT16, 4));
        let second = &body[56 + n..];
        let (_, n2) = tag(second, 0);
        let cell2 = &second[8..8 + n2];
        assert_eq!(i32::from_le_bytes(cell2[24..28].try_into().unwrap()), 0);
        assert_eq!(i32::from_le_bytes(cell2[28..32].try_into().unwrap()), 0);
        assert_eq!(b.len() % 8, 0);
    }
}
