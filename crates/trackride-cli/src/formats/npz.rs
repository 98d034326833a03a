//! NumPy `.npz` archives: a zip of one `.npy` file per variable (members
//! stored, as `numpy.savez` writes them), read by `numpy.load` without
//! options (no pickled objects).
//!
//! A `.npy` file (NumPy's "format 1.0", NEP 1) is the magic `\x93NUMPY`,
//! the version bytes 1, 0, a little-endian `u16` header length and a
//! header that is a Python dict literal
//! (`{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }`) padded
//! with spaces and ended by a newline so the data starts at a multiple of
//! 64 bytes; then the data, C order. Matrices are `<f8`, strings `<U{n}`
//! (n UCS-4 code points each, little-endian, zero-padded).

use std::io::{Cursor, Write};

use anyhow::{Context, Result};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

use super::{Value, Variable};

/// The archive holding `variables` (`NAME.npy` each), with `comment` as the
/// zip file comment (say who wrote it).
///
/// # Errors
/// When the zip writer fails (it writes to memory, so only on a value too
/// large for a zip without the 64-bit extension).
pub fn write(comment: &str, variables: &[Variable]) -> Result<Vec<u8>> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Stored)
        .large_file(false);
    for v in variables {
        zip.start_file(format!("{}.npy", v.name), options)
            .with_context(|| format!("{}.npy: cannot add to the archive", v.name))?;
        zip.write_all(&npy(&v.value))
            .with_context(|| format!("{}.npy: cannot write", v.name))?;
    }
    zip.set_comment(comment);
    Ok(zip
        .finish()
        .context("cannot finish the archive")?
        .into_inner())
}

/// The zip comment of an archive, `None` when `bytes` is not a zip archive.
pub fn comment(bytes: &[u8]) -> Option<String> {
    let zip = ZipArchive::new(Cursor::new(bytes)).ok()?;
    Some(String::from_utf8_lossy(zip.comment()).into_owned())
}

/// The members of an archive and their bytes (for the tests).
///
/// # Errors
/// When `bytes` is not a readable zip archive.
#[cfg(test)]
pub fn members(bytes: &[u8]) -> Result<Vec<(String, Vec<u8>)>> {
    let mut zip = ZipArchive::new(Cursor::new(bytes)).context("not a zip archive")?;
    let mut out = Vec::new();
    for i in 0..zip.len() {
        let mut f = zip.by_index(i)?;
        let mut data = Vec::new();
        std::io::Read::read_to_end(&mut f, &mut data)?;
        out.push((f.name().to_string(), data));
    }
    Ok(out)
}

/// One `.npy` file.
pub fn npy(value: &Value) -> Vec<u8> {
    let (descr, shape, data) = match value {
        Value::Matrix { rows, cols, data } => {
            let mut bytes = Vec::with_capacity(8 * data.len());
            for v in data {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
            ("<f8".to_string(), format!("({rows}, {cols})"), bytes)
        }
        Value::Text(s) => {
            let width = s.chars().count().max(1);
            (format!("<U{width}"), "()".to_string(), ucs4(s, width))
        }
        Value::TextList(items) => {
            let width = items
                .iter()
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
                .max(1);
            let mut bytes = Vec::with_capacity(4 * width * items.len());
            for s in items {
                bytes.extend(ucs4(s, width));
            }
            (format!("<U{width}"), format!("({},)", items.len()), bytes)
        }
    };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // Magic (6) + version (2) + length (2) + header + '\n', to a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(&data);
    out
}

/// `s` as `width` little-endian UCS-4 code points, zero-padded.
fn ucs4(s: &str, width: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(4 * width);
    let mut n = 0;
    for c in s.chars() {
        out.extend_from_slice(&u32::from(c).to_le_bytes());
        n += 1;
    }
    out.resize(out.len() + 4 * (width - n), 0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_header_is_aligned_and_describes_the_data() {
        let v = Value::Matrix {
            rows: 2,
            cols: 3,
            data: vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        };
        let b = npy(&v);
        assert!(b.starts_with(b"\x93NUMPY\x01\x00"));
        let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
        assert_eq!((10 + hlen) % 64, 0);
        let header = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
        assert!(header.starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }"));
        assert!(header.ends_with('\n'));
        assert_eq!(b.len(), 10 + hlen + 48);
        let first = f64::from_le_bytes(b[10 + hlen..18 + hlen].try_into().unwrap());
        let second = f64::from_le_bytes(b[18 + hlen..26 + hlen].try_into().unwrap());
        assert_eq!((first, second), (1.0, 2.0), "C order");
    }

    #[test]
    fn strings_are_fixed_width_ucs4() {
        let b = npy(&Value::texts(["ab", "ⁱ"]));
        let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
        let header = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
        assert!(header.contains("'descr': '<U2'") && header.contains("'shape': (2,)"));
        let data = &b[10 + hlen..];
        assert_eq!(data.len(), 16);
        assert_eq!(&data[..8], &[b'a', 0, 0, 0, b'b', 0, 0, 0]);
        assert_eq!(u32::from_le_bytes(data[8..12].try_into().unwrap()), 0x2071);
        assert_eq!(&data[12..16], &[0, 0, 0, 0]);
        let b = npy(&Value::Text(String::new()));
        let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
        let header = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
        assert!(header.contains("'descr': '<U1'") && header.contains("'shape': ()"));
        assert_eq!(b.len(), 10 + hlen + 4);
    }

    #[test]
    fn archive_round_trip() {
        let vars = [
            Variable::new("A", Value::scalar(2.5)),
            Variable::new("names", Value::texts(["x"])),
        ];
        let z = write("written by trackride", &vars).unwrap();
        assert_eq!(comment(&z).as_deref(), Some("written by trackride"));
        let m = members(&z).unwrap();
        assert_eq!(m.len(), 2);
        assert_eq!(m[0].0, "A.npy");
        assert_eq!(m[0].1, npy(&vars[0].value));
        assert_eq!(m[1].0, "names.npy");
        assert_eq!(comment(b"not a zip"), None);
    }
}
