//! Discrete bumps (docs/model.md §5): half-sine, half-round (circular arc) and
//! trapezoid, listed explicitly or drawn by a seeded random generator.

use super::rng::SplitMix64;

/// Bump cross-section along the course.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BumpShape {
    /// `h sin(π u / L)` over the base length L (u from the bump start).
    HalfSine,
    /// A circular arc of height h over the chord L: radius `R = (L²/4 + h²) / (2h)`.
    HalfRound,
    /// Linear ramps up and down with a flat top of length `top_length_m`.
    Trapezoid,
}

impl BumpShape {
    /// File name of the shape: `half-sine`, `half-round`, `trapezoid`.
    pub fn as_str(self) -> &'static str {
        match self {
            BumpShape::HalfSine => "half-sine",
            BumpShape::HalfRound => "half-round",
            BumpShape::Trapezoid => "trapezoid",
        }
    }
}

/// Which track a bump lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BumpSide {
    /// Both tracks.
    Both,
    /// Left track only.
    Left,
    /// Right track only.
    Right,
}

impl BumpSide {
    /// `both`, `left` or `right`.
    pub fn as_str(self) -> &'static str {
        match self {
            BumpSide::Both => "both",
            BumpSide::Left => "left",
            BumpSide::Right => "right",
        }
    }

    pub(crate) fn covers(self, right: bool) -> bool {
        match self {
            BumpSide::Both => true,
            BumpSide::Left => !right,
            BumpSide::Right => right,
        }
    }
}

/// One bump.
#[derive(Clone, Debug, PartialEq)]
pub struct Bump {
    /// Shape.
    pub shape: BumpShape,
    /// Height h, m (negative for a pothole).
    pub height_m: f64,
    /// Base length L along the course, m.
    pub length_m: f64,
    /// Course distance of the bump start, m.
    pub position_m: f64,
    /// Track(s) it lies on.
    pub side: BumpSide,
    /// Flat-top length of a trapezoid, m (0 for other shapes).
    pub top_length_m: f64,
}

impl Bump {
    /// Height and slope `(h, dh/ds)` at course distance `s_m` on one track.
    pub fn eval(&self, right: bool, s_m: f64) -> (f64, f64) {
        let u = s_m - self.position_m;
        if !self.side.covers(right) || u <= 0.0 || u >= self.length_m {
            return (0.0, 0.0);
        }
        let (h, l) = (self.height_m, self.length_m);
        match self.shape {
            BumpShape::HalfSine => {
                let k = std::f64::consts::PI / l;
                (h * (k * u).sin(), h * k * (k * u).cos())
            }
            BumpShape::HalfRound => {
                // Arc through (0, 0), (L/2, h), (L, 0); works for potholes by symmetry.
                let a = h.abs();
                let r = (l * l / 4.0 + a * a) / (2.0 * a);
                let d = u - l / 2.0;
                let root = (r * r - d * d).max(0.0).sqrt();
                let y = root - (r - a);
                let dy = if root > 0.0 { -d / root } else { 0.0 };
                (h.signum() * y, h.signum() * dy)
            }
            BumpShape::Trapezoid => {
                let ramp = 0.5 * (l - self.top_length_m);
                if u < ramp {
                    (h * u / ramp, h / ramp)
                } else if u <= ramp + self.top_length_m {
                    (h, 0.0)
                } else {
                    (h * (l - u) / ramp, -h / ramp)
                }
            }
        }
    }
}

/// Parameters of a seeded random bump arrangement.
#[derive(Clone, Debug, PartialEq)]
pub struct RandomBumps {
    /// Seed of the generator (SplitMix64).
    pub seed: u64,
    /// Number of bumps.
    pub count: usize,
    /// Heights drawn uniformly from this list, m.
    pub heights_m: Vec<f64>,
    /// Base length range [min, max], m.
    pub length_range_m: [f64; 2],
    /// Clear spacing range between one bump's end and the next bump's start [min, max], m.
    pub spacing_range_m: [f64; 2],
    /// Shapes drawn uniformly from this list.
    pub shapes: Vec<BumpShape>,
    /// Probability that a bump lies on one track only (left or right equally).
    pub single_side_probability: f64,
    /// Course distance of the first bump start, m.
    pub start_m: f64,
}

impl RandomBumps {
    /// Draw the arrangement. Deterministic for a given seed on every machine:
    /// per bump, in order, draws are shape, height, length, spacing, side.
    pub fn generate(&self) -> Vec<Bump> {
        let mut rng = SplitMix64::new(self.seed);
        let mut out = Vec::with_capacity(self.count);
        let mut pos = self.start_m;
        for _ in 0..self.count {
            let shape = self.shapes[rng.index(self.shapes.len())];
            let height_m = self.heights_m[rng.index(self.heights_m.len())];
            let length_m = rng.uniform(self.length_range_m[0], self.length_range_m[1]);
            let spacing = rng.uniform(self.spacing_range_m[0], self.spacing_range_m[1]);
            let side = if rng.next_f64() < self.single_side_probability {
                if rng.next_f64() < 0.5 {
                    BumpSide::Left
                } else {
                    BumpSide::Right
                }
            } else {
                BumpSide::Both
            };
            let top_length_m = if shape == BumpShape::Trapezoid {
                0.4 * length_m
            } else {
                0.0
            };
            out.push(Bump {
                shape,
                height_m,
                length_m,
                position_m: pos,
                side,
                top_length_m,
            });
            pos += length_m + spacing;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bump(shape: BumpShape) -> Bump {
        Bump {
            shape,
            height_m: 0.1,
            length_m: 1.0,
            position_m: 2.0,
            side: BumpSide::Both,
            top_length_m: 0.4,
        }
    }

    #[test]
    fn every_shape_peaks_at_its_height_and_vanishes_outside() {
        for shape in [
            BumpShape::HalfSine,
            BumpShape::HalfRound,
            BumpShape::Trapezoid,
        ] {
            let b = bump(shape);
            assert!((b.eval(false, 2.5).0 - 0.1).abs() < 1e-12, "{shape:?}");
            assert_eq!(b.eval(false, 1.99), (0.0, 0.0));
            assert_eq!(b.eval(true, 3.01), (0.0, 0.0));
            assert!(b.eval(false, 2.001).0.abs() < 0.01);
        }
    }

    #[test]
    fn slopes_match_finite_differences() {
        for shape in [
            BumpShape::HalfSine,
            BumpShape::HalfRound,
            BumpShape::Trapezoid,
        ] {
            let b = bump(shape);
            for &s in &[2.1, 2.25, 2.45, 2.6, 2.85] {
                let e = 1e-6;
                let fd = (b.eval(false, s + e).0 - b.eval(false, s - e).0) / (2.0 * e);
                assert!(
                    (fd - b.eval(false, s).1).abs() < 1e-5,
                    "{shape:?} at {s}: {fd} vs {}",
                    b.eval(false, s).1
                );
            }
        }
    }

    #[test]
    fn half_round_is_a_semicircle_when_length_is_twice_height() {
        let b = Bump {
            length_m: 0.2,
            ..bump(BumpShape::HalfRound)
        };
        // Semicircle of radius 0.1 centred at s = 2.1.
        let y = b.eval(false, 2.15).0;
        assert!((y - (0.01f64 - 0.0025).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn single_side_bumps_leave_the_other_track_flat() {
        let b = Bump {
            side: BumpSide::Left,
            ..bump(BumpShape::HalfSine)
        };
        assert!(b.eval(false, 2.5).0 > 0.0);
        assert_eq!(b.eval(true, 2.5).0, 0.0);
    }

    #[test]
    fn random_arrangement_is_reproducible_and_respects_ranges() {
        let r = RandomBumps {
            seed: 11,
            count: 30,
            heights_m: vec![0.05, 0.1, 0.15],
            length_range_m: [0.5, 1.5],
            spacing_range_m: [3.0, 8.0],
            shapes: vec![BumpShape::HalfSine, BumpShape::HalfRound],
            single_side_probability: 0.3,
            start_m: 5.0,
        };
        let a = r.generate();
        assert_eq!(a, r.generate());
        assert_ne!(
            a,
            RandomBumps {
                seed: 12,
                ..r.clone()
            }
            .generate()
        );
        assert_eq!(a.len(), 30);
        for w in a.windows(2) {
            let gap = w[1].position_m - (w[0].position_m + w[0].length_m);
            assert!((3.0..8.0).contains(&gap));
        }
        assert!(
            a.iter()
                .all(|b| (0.5..1.5).contains(&b.length_m) && r.heights_m.contains(&b.height_m))
        );
    }
}
