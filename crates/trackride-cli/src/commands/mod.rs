//! One module per subcommand.

pub mod comfort;
pub mod compare;
pub mod course;
pub mod frf;
pub mod loads;
pub mod matrices;
pub mod modal;
pub mod params;
pub mod ride_limit;
pub mod simulate;
pub mod statics;
pub mod vehicle;

/// A bad combination of command-line arguments that clap cannot check on
/// its own (e.g. a minimum above a maximum); exits with code 2 like clap's
/// own argument errors.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// Format a number with a fixed number of decimals and thousands separators.
pub fn grouped(value: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, value.abs());
    let (int, frac) = match s.find('.') {
        Some(p) => (&s[..p], &s[p..]),
        None => (s.as_str(), ""),
    };
    let mut out = String::new();
    for (i, ch) in int.chars().enumerate() {
        if i > 0 && (int.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(ch);
    }
    let sign = if value < 0.0 && s.chars().any(|c| c.is_ascii_digit() && c != '0') {
        "-"
    } else {
        ""
    };
    format!("{sign}{out}{frac}")
}

/// Signed percentage difference `100 (a - b) / b`, formatted.
pub fn pct(a: f64, b: f64) -> String {
    if b == 0.0 {
        "—".into()
    } else {
        format!("{:+.1} %", 100.0 * (a - b) / b)
    }
}

/// 64-bit FNV-1a hash of `bytes` as 16 hex digits (identifies input files).
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Print a JSON value, pretty.
pub fn print_json(v: &serde_json::Value) -> anyhow::Result<()> {
    outln!("{}", serde_json::to_string_pretty(v)?);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_reference_values() {
        assert_eq!(fnv1a_hex(b""), "cbf29ce484222325");
        assert_eq!(fnv1a_hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a_hex(b"foobar"), "85944171f73967e8");
    }

    #[test]
    fn grouping() {
        assert_eq!(grouped(75530.0, 0), "75,530");
        assert_eq!(grouped(-1234567.891, 2), "-1,234,567.89");
        assert_eq!(grouped(12.0, 1), "12.0");
        assert_eq!(grouped(-0.0001, 2), "0.00");
    }
}
