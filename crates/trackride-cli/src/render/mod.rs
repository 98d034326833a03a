//! Rendering shared by the report and the commands: the colour of every
//! source ([`Source`]), SVG plots ([`plots`], [`parallel`]), the ride-limit curve
//! ([`ride_limit`]), the measured-vs-simulated tables ([`comparison`]),
//! HTML escaping and number formatting.

pub mod comparison;
pub mod parallel;
pub mod plots;
pub mod ride_limit;
mod source;

pub use source::Source;

/// Escape text for HTML element content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A number as a user would write it: plain (`0.001`, `60`) between 1e-4 and
/// 1e15, in exponent form (`1e-300`, `1e20`) outside, so that an extreme
/// value echoed in a message stays readable.
pub fn compact(value: f64) -> String {
    let a = value.abs();
    if a == 0.0 || !a.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grouping() {
        assert_eq!(grouped(75530.0, 0), "75,530");
        assert_eq!(grouped(-1234567.891, 2), "-1,234,567.89");
        assert_eq!(grouped(12.0, 1), "12.0");
        assert_eq!(grouped(-0.0001, 2), "0.00");
    }
}
