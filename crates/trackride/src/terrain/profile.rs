//! Tabulated profiles: measured CSV records, generated random roads and
//! enveloped courses, linearly interpolated.

use std::path::Path;

use crate::input::InputError;

/// Left and right heights tabulated at strictly increasing distances.
#[derive(Clone, Debug, PartialEq)]
pub struct Tabulated {
    /// Course distances, m, strictly increasing.
    pub distance_m: Vec<f64>,
    /// Left-track heights, m.
    pub left_m: Vec<f64>,
    /// Right-track heights, m.
    pub right_m: Vec<f64>,
}

/// Fewest points a measured profile may have.
pub const MIN_PROFILE_POINTS: usize = 4;

/// Largest height of a measured profile relative to its first row, m. The
/// ride model takes the road's roughness, not its elevation: the other
/// course types stay within ±2 m (bumps) and ±5 m (sine amplitude); a
/// profile beyond ±10 m is an elevation survey, or metres typed for
/// millimetres.
pub const MAX_PROFILE_HEIGHT_M: f64 = 10.0;

/// Steepest slope `|dh/ds|` of a measured profile between two rows, and of
/// a sine course (`2π A / λ`): 5, i.e. 79°. Terrain rarely exceeds 1 (45°);
/// the bump obstacles of a test track sampled every 5 cm reach 2–3 on their
/// flanks; a steeper slope is a wall, a spike or a unit slip.
pub const MAX_SLOPE: f64 = 5.0;

/// Row `i` of one track (heights `h` relative to the first row, distances
/// `d` from it): its height within [`MAX_PROFILE_HEIGHT_M`] and the slope
/// from the row before within [`MAX_SLOPE`].
fn check_row(d: &[f64], h: &[f64], i: usize) -> Result<(), String> {
    if h[i].abs() > MAX_PROFILE_HEIGHT_M {
        return Err(format!(
            "height {} m relative to the first row is beyond ±{MAX_PROFILE_HEIGHT_M} m: \
             the ride model takes the road's roughness, not its elevation \
             (remove the grade, or check the unit: heights are in metres)",
            h[i]
        ));
    }
    if i > 0 {
        let slope = (h[i] - h[i - 1]) / (d[i] - d[i - 1]);
        if slope.abs() > MAX_SLOPE {
            return Err(format!(
                "slope {slope:.3} from the row before (distance {} m to {} m from the first row) \
                 is steeper than ±{MAX_SLOPE} (79°)",
                d[i - 1],
                d[i]
            ));
        }
    }
    Ok(())
}

impl Tabulated {
    /// Height and slope `(h, dh/ds)` by linear interpolation; beyond either
    /// end the end value is held (slope 0).
    pub fn eval(&self, right: bool, s_m: f64) -> (f64, f64) {
        let mut hint = usize::MAX;
        self.eval_hinted(right, s_m, &mut hint)
    }

    /// As [`Tabulated::eval`], starting the segment search from `hint` and
    /// leaving the segment found there (see [`super::BumpList::eval_hinted`]).
    pub fn eval_hinted(&self, right: bool, s_m: f64, hint: &mut usize) -> (f64, f64) {
        let h = if right { &self.right_m } else { &self.left_m };
        let d = &self.distance_m;
        let n = d.len();
        if s_m <= d[0] {
            return (h[0], 0.0);
        }
        if s_m >= d[n - 1] {
            return (h[n - 1], 0.0);
        }
        // First index with d[i] > s: segment [i-1, i].
        let i = super::partition_point_from(*hint, n, |i| d[i] <= s_m);
        *hint = i;
        let (s0, s1) = (d[i - 1], d[i]);
        let slope = (h[i] - h[i - 1]) / (s1 - s0);
        (h[i - 1] + slope * (s_m - s0), slope)
    }

    /// Read a measured profile: CSV with a header row and columns
    /// `distance_m, left_m, right_m` (names matched case-insensitively;
    /// `right_m` may be omitted for identical tracks). Both tracks are shifted
    /// so they start at height 0 (the vehicle starts at rest on level ground).
    ///
    /// # Errors
    /// [`InputError::Io`] if unreadable; [`InputError::Invalid`] naming the file,
    /// the column and the row for a missing column, a non-numeric or
    /// non-finite value, distances not strictly increasing, fewer than
    /// [`MIN_PROFILE_POINTS`] rows, a height more than
    /// [`MAX_PROFILE_HEIGHT_M`] from the first row's, or a slope between two
    /// rows steeper than [`MAX_SLOPE`].
    pub fn from_csv_file(path: &Path) -> Result<Self, InputError> {
        let text = crate::input::read_text(path, crate::input::FileKind::Csv)?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// As [`Tabulated::from_csv_file`], from text; `file` names it in errors.
    ///
    /// # Errors
    /// As [`Tabulated::from_csv_file`].
    pub fn from_csv_str(text: &str, file: &str) -> Result<Self, InputError> {
        let bad = |line: usize, column: &str, reason: String| InputError::Invalid {
            file: file.to_string(),
            path: format!("column `{column}`"),
            line,
            column: 1,
            reason,
        };
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let headers = rdr
            .headers()
            .map_err(|e| bad(1, "(header)", format!("cannot read the header row: {e}")))?
            .clone();
        let find = |name: &str| headers.iter().position(|h| h.eq_ignore_ascii_case(name));
        let Some(ci_d) = find("distance_m") else {
            return Err(bad(
                1,
                "distance_m",
                format!(
                    "no such column; the header has: {}",
                    headers.iter().collect::<Vec<_>>().join(", ")
                ),
            ));
        };
        let Some(ci_l) = find("left_m") else {
            return Err(bad(
                1,
                "left_m",
                format!(
                    "no such column; the header has: {}",
                    headers.iter().collect::<Vec<_>>().join(", ")
                ),
            ));
        };
        let ci_r = find("right_m");
        let mut lines = Vec::new();
        let mut out = Tabulated {
            distance_m: Vec::new(),
            left_m: Vec::new(),
            right_m: Vec::new(),
        };
        for rec in rdr.records() {
            let rec = rec.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line() as usize);
                bad(line, "(row)", format!("malformed CSV row: {e}"))
            })?;
            let line = rec.position().map_or(0, |p| p.line() as usize);
            let get = |ci: usize, name: &str| -> Result<f64, InputError> {
                crate::input::finite_cell(&rec, ci).map_err(|reason| bad(line, name, reason))
            };
            let d = get(ci_d, "distance_m")?;
            let l = get(ci_l, "left_m")?;
            let r = match ci_r {
                Some(ci) => get(ci, "right_m")?,
                None => l,
            };
            if let Some(&prev) = out.distance_m.last() {
                if d <= prev {
                    return Err(bad(
                        line,
                        "distance_m",
                        format!("distance {d} m does not increase (previous row {prev} m)"),
                    ));
                }
            }
            out.distance_m.push(d);
            out.left_m.push(l);
            out.right_m.push(r);
            lines.push(line);
        }
        if out.distance_m.len() < MIN_PROFILE_POINTS {
            return Err(bad(
                1,
                "distance_m",
                format!(
                    "{} data rows; a profile needs at least {MIN_PROFILE_POINTS}",
                    out.distance_m.len()
                ),
            ));
        }
        let (l0, r0) = (out.left_m[0], out.right_m[0]);
        let d0 = out.distance_m[0];
        for i in 0..out.distance_m.len() {
            out.left_m[i] -= l0;
            out.right_m[i] -= r0;
            out.distance_m[i] -= d0;
        }
        let mut tracks = vec![(headers.get(ci_l).unwrap_or("left_m"), &out.left_m)];
        if let Some(ci) = ci_r {
            tracks.push((headers.get(ci).unwrap_or("right_m"), &out.right_m));
        }
        for i in 0..out.distance_m.len() {
            for &(name, h) in &tracks {
                check_row(&out.distance_m, h, i).map_err(|reason| bad(lines[i], name, reason))?;
            }
        }
        Ok(out)
    }

    /// Course length covered by the table, m.
    pub fn length_m(&self) -> f64 {
        self.distance_m[self.distance_m.len() - 1] - self.distance_m[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds_the_ends() {
        let p = Tabulated::from_csv_str(
            "distance_m,left_m,right_m\n0,0,0\n1,1,2\n2,0,0\n3,0.5,0\n",
            "p.csv",
        )
        .unwrap();
        assert_eq!(p.eval(false, 0.5), (0.5, 1.0));
        assert_eq!(p.eval(true, 1.5), (1.0, -2.0));
        assert_eq!(p.eval(false, 10.0), (0.5, 0.0));
        assert_eq!(p.eval(false, -1.0), (0.0, 0.0));
    }

    #[test]
    fn shifts_to_start_at_zero_and_copies_left_when_right_missing() {
        let p = Tabulated::from_csv_str("Distance_m,Left_m\n5,0.2\n6,0.3\n7,0.2\n8,0.2\n", "p.csv")
            .unwrap();
        assert_eq!(p.distance_m[0], 0.0);
        assert!((p.left_m[1] - 0.1).abs() < 1e-15);
        assert_eq!(p.left_m, p.right_m);
    }

    fn err_of(text: &str) -> (String, usize, String) {
        match Tabulated::from_csv_str(text, "p.csv") {
            Err(InputError::Invalid {
                path,
                line,
                reason,
                file,
                ..
            }) => {
                assert_eq!(file, "p.csv");
                (path, line, reason)
            }
            other => panic!("expected an error, got {other:?}"),
        }
    }

    #[test]
    fn bad_profiles_name_column_and_row() {
        let (p, l, _) = err_of("distance,left_m\n0,0\n");
        assert_eq!((p.as_str(), l), ("column `distance_m`", 1));
        let (p, l, r) = err_of("distance_m,left_m\n0,0\n1,abc\n2,0\n3,0\n");
        assert_eq!((p.as_str(), l), ("column `left_m`", 3));
        assert!(r.contains("abc"));
        let (p, l, _) = err_of("distance_m,left_m\n0,0\n1,NaN\n2,0\n3,0\n");
        assert_eq!((p.as_str(), l), ("column `left_m`", 3));
        let (p, l, r) = err_of("distance_m,left_m\n0,0\n1,0\n1,0\n3,0\n");
        assert_eq!((p.as_str(), l), ("column `distance_m`", 4));
        assert!(r.contains("does not increase"));
        let (_, _, r) = err_of("distance_m,left_m\n0,0\n1,0\n");
        assert!(r.contains("at least"));
    }
}
