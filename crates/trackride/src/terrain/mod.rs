//! Terrain courses (docs/model.md §5): sinusoid, bumps (listed or seeded random),
//! ISO 8608 random road and measured profiles, each with a flat run-in and
//! optional track enveloping.
//!
//! Course distance `s` is measured along the course from its start; the
//! ground is flat (height 0) for `s < 0` — the run-in — and flat after the
//! end (at the end height for tabulated profiles).

pub mod bumps;
mod file;
pub mod iso8608;
pub mod profile;
pub mod rng;
pub mod sine;

use std::path::Path;

pub use bumps::{Bump, BumpShape, BumpSide, RandomBumps};
pub use iso8608::{Iso8608, LeftRight};
pub use profile::Tabulated;
pub use sine::Sine;

use crate::input::InputError;

/// The embedded default courses: `(name, TOML text)`.
pub const BUILTIN_COURSES: [(&str, &str); 3] = [
    ("sine-7m", include_str!("../../../../courses/sine-7m.toml")),
    (
        "apg-bumps",
        include_str!("../../../../courses/apg-bumps.toml"),
    ),
    ("iso-d", include_str!("../../../../courses/iso-d.toml")),
];

/// What a course is made of.
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    /// Sinusoid on both tracks.
    Sine(Sine),
    /// Discrete bumps (listed, or drawn by a random generator and then fixed).
    Bumps(BumpList),
    /// A tabulated profile (measured, ISO 8608 generated, or enveloped).
    Tabulated(Tabulated),
}

/// Bumps sorted by start position, for lookup in O(log n).
#[derive(Clone, Debug, PartialEq)]
pub struct BumpList {
    bumps: Vec<Bump>,
    max_length_m: f64,
}

impl BumpList {
    /// Sort `bumps` by position.
    pub fn new(mut bumps: Vec<Bump>) -> Self {
        bumps.sort_by(|a, b| a.position_m.total_cmp(&b.position_m));
        let max_length_m = bumps.iter().map(|b| b.length_m).fold(0.0, f64::max);
        Self {
            bumps,
            max_length_m,
        }
    }

    /// The bumps, by position.
    pub fn bumps(&self) -> &[Bump] {
        &self.bumps
    }

    /// Sum of the heights and slopes of the bumps covering `s_m` (overlaps add).
    pub fn eval(&self, right: bool, s_m: f64) -> (f64, f64) {
        self.eval_hinted(right, s_m, &mut Hint::default())
    }

    /// As [`BumpList::eval`], resuming from `hint` (where the previous call
    /// for this track reader ended; [`Hint::default`] at first): the search
    /// walks from the index found last time, and a distance inside the flat
    /// stretch found last time returns at once. O(1) for the slowly moving
    /// distances of a time march.
    #[inline]
    pub fn eval_hinted(&self, right: bool, s_m: f64, hint: &mut Hint) -> (f64, f64) {
        if hint.is_flat_at(s_m) {
            return (0.0, 0.0);
        }
        self.search_hinted(right, s_m, hint)
    }

    /// [`BumpList::eval_hinted`] outside the known flat stretch.
    #[inline(never)]
    fn search_hinted(&self, right: bool, s_m: f64, hint: &mut Hint) -> (f64, f64) {
        // Only bumps starting in (s − max_length, s) can cover s.
        let lo = s_m - self.max_length_m;
        let first = partition_point_from(hint.index, self.bumps.len(), |i| {
            self.bumps[i].position_m <= lo
        });
        hint.index = first;
        let mut covered = false;
        let mut h = 0.0;
        let mut d = 0.0;
        let mut next = first;
        for b in &self.bumps[first..] {
            if b.position_m >= s_m {
                break;
            }
            next += 1;
            let u = s_m - b.position_m;
            if b.side.covers(right) && u < b.length_m {
                covered = true;
                let (bh, bd) = b.eval(right, s_m);
                h += bh;
                d += bd;
            }
        }
        if covered {
            hint.flat_from_m = f64::INFINITY;
            hint.flat_to_m = f64::NEG_INFINITY;
        } else {
            // Flat from here to the next bump on this track.
            hint.flat_from_m = s_m;
            hint.flat_to_m = self.bumps[next..]
                .iter()
                .find(|b| b.side.covers(right))
                .map_or(f64::INFINITY, |b| b.position_m);
        }
        (h, d)
    }
}

/// How the course was specified, for reports.
#[derive(Clone, Debug, PartialEq)]
pub enum CourseKind {
    /// `[sine]`.
    Sine,
    /// `[[bumps]]`.
    Bumps,
    /// `[random_bumps]`, with its parameters.
    RandomBumps(RandomBumps),
    /// `[iso8608]`, with its parameters.
    Iso8608(Iso8608),
    /// `[profile]`, with the CSV path.
    Measured(String),
}

impl CourseKind {
    /// Short label: `sine`, `bumps`, `random bumps`, `ISO 8608`, `measured`.
    pub fn label(&self) -> &'static str {
        match self {
            CourseKind::Sine => "sine",
            CourseKind::Bumps => "bumps",
            CourseKind::RandomBumps(_) => "random bumps",
            CourseKind::Iso8608(_) => "ISO 8608",
            CourseKind::Measured(_) => "measured",
        }
    }
}

/// A validated course.
#[derive(Clone, Debug, PartialEq)]
pub struct Course {
    /// Name.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// How it was specified.
    pub kind: CourseKind,
    /// Course length, m (features lie in `0 ..= length_m`).
    pub length_m: f64,
    /// Flat run-in before the course start, m: the front wheel starts this far before it.
    pub run_in_m: f64,
    /// Track-enveloping contact length, m, if the filter is on.
    pub envelope_length_m: Option<f64>,
    /// The surface actually driven (after enveloping).
    pub surface: Surface,
}

impl Course {
    /// Height and slope `(h, dh/ds)` of one track at course distance `s_m`.
    pub fn eval(&self, right: bool, s_m: f64) -> (f64, f64) {
        match &self.surface {
            Surface::Sine(sine) => {
                if s_m <= 0.0 || s_m >= self.length_m {
                    (0.0, 0.0)
                } else {
                    sine.eval(right, s_m)
                }
            }
            Surface::Bumps(list) => list.eval(right, s_m),
            Surface::Tabulated(t) => t.eval(right, s_m),
        }
    }

    /// As [`Course::eval`], with a search hint kept by the caller per track
    /// reader (see [`BumpList::eval_hinted`]); same results, faster when
    /// successive calls read nearby distances.
    #[inline]
    pub fn eval_hinted(&self, right: bool, s_m: f64, hint: &mut Hint) -> (f64, f64) {
        if hint.is_flat_at(s_m) {
            return (0.0, 0.0);
        }
        match &self.surface {
            Surface::Bumps(list) => list.search_hinted(right, s_m, hint),
            Surface::Tabulated(t) => t.eval_hinted(right, s_m, &mut hint.index),
            Surface::Sine(_) => self.eval(right, s_m),
        }
    }

    /// Course distances where a track's slope jumps (bump edges, trapezoid
    /// corners, an abrupt sine start and end), m, sorted. Tabulated profiles
    /// report none: their many small kinks are left to error control.
    pub fn slope_breaks_m(&self) -> Vec<f64> {
        let mut out = Vec::new();
        match &self.surface {
            Surface::Sine(sine) => {
                if sine.fade_m <= 0.0 {
                    out.push(0.0);
                    out.push(self.length_m);
                }
            }
            Surface::Bumps(list) => {
                for b in list.bumps() {
                    out.push(b.position_m);
                    out.push(b.position_m + b.length_m);
                    if b.shape == BumpShape::Trapezoid {
                        let ramp = 0.5 * (b.length_m - b.top_length_m);
                        out.push(b.position_m + ramp);
                        out.push(b.position_m + ramp + b.top_length_m);
                    }
                }
            }
            Surface::Tabulated(_) => {}
        }
        out.sort_by(f64::total_cmp);
        out.dedup();
        out
    }

    /// Every course distance where a track's slope may jump, sorted: the
    /// slope breaks of [`Course::slope_breaks_m`] and, for a tabulated
    /// profile, every point of its table (linear interpolation has a kink at
    /// each). Between two of them the road is smooth.
    pub fn kinks_m(&self) -> std::borrow::Cow<'_, [f64]> {
        match &self.surface {
            Surface::Tabulated(t) => std::borrow::Cow::Borrowed(&t.distance_m),
            _ => std::borrow::Cow::Owned(self.slope_breaks_m()),
        }
    }

    /// Height of one track, m.
    pub fn height(&self, right: bool, s_m: f64) -> f64 {
        self.eval(right, s_m).0
    }

    /// The embedded course called `name`, if there is one.
    pub fn builtin(name: &str) -> Option<Self> {
        BUILTIN_COURSES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, text)| {
                Self::from_toml_str(text, &format!("courses/{n}.toml (embedded)"), None)
                    .expect("embedded courses are valid")
            })
    }

    /// An embedded course by name, otherwise a course file by path.
    ///
    /// # Errors
    /// As [`Course::from_file`] when `name_or_path` is not an embedded name.
    pub fn resolve(name_or_path: &str) -> Result<Self, InputError> {
        match Self::builtin(name_or_path) {
            Some(c) => Ok(c),
            None => Self::from_file(Path::new(name_or_path)),
        }
    }

    /// Read and validate a course file; a `[profile]` CSV is resolved relative to it.
    ///
    /// # Errors
    /// [`InputError::Io`] if unreadable, [`InputError::Invalid`] naming the
    /// file, field and line for anything invalid (including the profile CSV).
    pub fn from_file(path: &Path) -> Result<Self, InputError> {
        let text = crate::input::read_text(path, crate::input::FileKind::Toml)?;
        Self::from_toml_str(&text, &path.display().to_string(), path.parent())
    }

    /// Parse and validate course TOML; `dir` resolves relative profile paths.
    ///
    /// # Errors
    /// As [`Course::from_file`].
    pub fn from_toml_str(text: &str, file: &str, dir: Option<&Path>) -> Result<Self, InputError> {
        file::parse(text, file, dir)
    }

    /// Apply the track-enveloping filter: the wheel on its track follows the
    /// moving average of the ground over the contact length `L_c`,
    /// `h_e(s) = (1/L_c) ∫_{s−L_c/2}^{s+L_c/2} h(σ) dσ`, tabulated on a grid of
    /// `min(L_c/20, 0.01 m)`.
    pub fn enveloped(mut self, contact_length_m: f64) -> Self {
        let ds = (contact_length_m / 20.0).min(0.01);
        let start = -contact_length_m;
        let end = self.length_m + contact_length_m;
        let n = ((end - start) / ds).ceil() as usize + 1;
        let half = (0.5 * contact_length_m / ds).round() as usize;
        let mut out = Tabulated {
            distance_m: Vec::with_capacity(n),
            left_m: Vec::with_capacity(n),
            right_m: Vec::with_capacity(n),
        };
        for right in [false, true] {
            let raw: Vec<f64> = (0..n)
                .map(|i| self.height(right, start + i as f64 * ds))
                .collect();
            // Prefix sums of trapezoids for the running integral.
            let mut cum = vec![0.0; n];
            for i in 1..n {
                cum[i] = cum[i - 1] + 0.5 * (raw[i] + raw[i - 1]) * ds;
            }
            let dst = if right {
                &mut out.right_m
            } else {
                &mut out.left_m
            };
            for i in 0..n {
                let lo = i.saturating_sub(half);
                let hi = (i + half).min(n - 1);
                let width = (hi - lo) as f64 * ds;
                dst.push(if width > 0.0 {
                    (cum[hi] - cum[lo]) / width
                } else {
                    raw[i]
                });
            }
        }
        out.distance_m = (0..n).map(|i| start + i as f64 * ds).collect();
        self.surface = Surface::Tabulated(out);
        self.envelope_length_m = Some(contact_length_m);
        self
    }
}

/// Where a track reader's previous course lookup ended (see
/// [`Course::eval_hinted`]): an index into the bumps or profile points, and
/// a stretch `[flat_from_m, flat_to_m)` known to be flat at height 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hint {
    /// Index found by the last search (any value is safe).
    pub index: usize,
    /// Start of the known flat stretch, m.
    pub flat_from_m: f64,
    /// End of the known flat stretch (exclusive), m.
    pub flat_to_m: f64,
}

impl Default for Hint {
    /// No index, no flat stretch known.
    fn default() -> Self {
        Self {
            index: usize::MAX,
            flat_from_m: f64::INFINITY,
            flat_to_m: f64::NEG_INFINITY,
        }
    }
}

impl Hint {
    /// Whether `s_m` lies in the known flat stretch.
    #[inline]
    pub fn is_flat_at(&self, s_m: f64) -> bool {
        s_m >= self.flat_from_m && s_m < self.flat_to_m
    }
}

/// Steps a hinted search tries before it falls back to bisection.
const HINT_STEPS: usize = 8;

/// The first index in `0..len` at which the monotone predicate `below`
/// (true, …, true, false, …) is false, as [`slice::partition_point`], but
/// found by walking from `hint` when it is within [`HINT_STEPS`] of the
/// answer and by bisection otherwise (also for any out-of-range hint).
pub(crate) fn partition_point_from(
    hint: usize,
    len: usize,
    below: impl Fn(usize) -> bool,
) -> usize {
    if hint <= len {
        let mut i = hint;
        for _ in 0..HINT_STEPS {
            if i < len && below(i) {
                i += 1;
            } else if i > 0 && !below(i - 1) {
                i -= 1;
            } else {
                return i;
            }
        }
    }
    let (mut lo, mut hi) = (0, len);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if below(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hinted_search_finds_the_partition_point_from_any_hint() {
        let mut rng = rng::SplitMix64::new(7);
        for len in [0usize, 1, 2, 5, 40] {
            let mut v: Vec<f64> = (0..len).map(|_| rng.uniform(0.0, 10.0)).collect();
            v.sort_by(f64::total_cmp);
            for _ in 0..200 {
                let key = rng.uniform(-1.0, 11.0);
                let want = v.partition_point(|&x| x <= key);
                for hint in [
                    0,
                    want,
                    want.saturating_sub(3),
                    want + 2,
                    len,
                    len + 5,
                    usize::MAX,
                ] {
                    let got = partition_point_from(hint, len, |i| v[i] <= key);
                    assert_eq!(got, want, "len {len}, key {key}, hint {hint}");
                }
            }
        }
    }

    #[test]
    fn hinted_bump_lookup_equals_the_plain_one_along_a_march() {
        let c = Course::builtin("apg-bumps").unwrap();
        for right in [false, true] {
            let mut hint = Hint::default();
            let mut flat_hits = 0;
            for k in 0..60_000 {
                // Forwards with solver-like back-steps.
                let s = -5.0 + 0.005 * k as f64 - 0.003 * (k % 2) as f64;
                if hint.is_flat_at(s) {
                    flat_hits += 1;
                }
                assert_eq!(
                    c.eval_hinted(right, s, &mut hint),
                    c.eval(right, s),
                    "at {s}"
                );
            }
            assert!(
                flat_hits > 30_000,
                "the flat stretches are reused: {flat_hits}"
            );
        }
    }

    #[test]
    fn builtins_load() {
        for (name, _) in BUILTIN_COURSES {
            let c = Course::builtin(name).unwrap();
            assert_eq!(c.name, name);
            assert!(c.length_m > 250.0, "{name}: 60 s at 15 km/h needs 250 m");
        }
        assert!(Course::builtin("nope").is_none());
    }

    #[test]
    fn sine_is_flat_outside_and_matches_inside() {
        let c = Course::builtin("sine-7m").unwrap();
        assert_eq!(c.eval(false, -1.0), (0.0, 0.0));
        assert_eq!(c.eval(false, c.length_m + 1.0), (0.0, 0.0));
        let (h, _) = c.eval(false, 1.75);
        assert!((h - 0.1).abs() < 1e-12);
        assert!((c.height(false, 1.75) - 0.1).abs() < 1e-12);
        // The course ends on a whole wavelength: continuous at the end.
        assert!(c.height(false, c.length_m - 1e-9).abs() < 1e-6);
    }

    #[test]
    fn enveloping_averages_a_short_bump_and_keeps_long_waves() {
        let bump = Course {
            name: "b".into(),
            description: None,
            kind: CourseKind::Bumps,
            length_m: 10.0,
            run_in_m: 5.0,
            envelope_length_m: None,
            surface: Surface::Bumps(BumpList::new(vec![Bump {
                shape: BumpShape::Trapezoid,
                height_m: 0.1,
                length_m: 0.2,
                position_m: 5.0,
                side: BumpSide::Both,
                top_length_m: 0.0,
            }])),
        };
        // Triangle of area 0.01 m² under a 0.5 m contact: peak 0.02 m.
        let e = bump.clone().enveloped(0.5);
        let peak = (0..2000)
            .map(|i| e.height(false, 4.0 + i as f64 * 0.001))
            .fold(0.0, f64::max);
        assert!((peak - 0.02).abs() < 1e-3, "peak {peak}");
        let sine = Course::builtin("sine-7m").unwrap();
        let es = sine.clone().enveloped(0.3);
        // Averaging a 7 m wave over 0.3 m loses sinc(0.3/7) ≈ 0.3 %.
        let ratio = es.height(false, 1.75) / sine.height(false, 1.75);
        let k = std::f64::consts::PI * 0.3 / 7.0;
        assert!((ratio - k.sin() / k).abs() < 2e-3, "ratio {ratio}");
    }
}
