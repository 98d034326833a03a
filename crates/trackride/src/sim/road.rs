//! Road inputs under the stations (docs/model.md §4.3): station i reads its
//! side's profile at `s(t) + x_i`, with `s(t) = s₀ + v t` the CG position.
//!
//! The wheelbase delay can be switched off for diagnosis
//! ([`WheelbaseDelay::Undelayed`]): then every station reads its side's road
//! under the front-most wheel, as a model without wheelbase filtering would.

use std::sync::Arc;

use crate::terrain::{Course, Hint};
use crate::vehicle::{Side, Vehicle};

/// Where along the course each station reads the road.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WheelbaseDelay {
    /// Station i reads its side's road at `s(t) + x_i`: the front wheels meet
    /// a feature first and the rear ones `(x_front − x_i) / v` later
    /// (docs/model.md §4.3). The physical input, and the default.
    #[default]
    Delayed,
    /// Every station reads its side's road at `s(t) + x_front`, under the
    /// front-most wheel: all stations of a side rise and fall together with
    /// no wheelbase filtering. A diagnostic, not a vehicle: it shows how much
    /// of a response comes from the delay between the axles, e.g. the pitch
    /// excited by a sine whose wavelength is about twice the wheelbase. The
    /// front-most wheel still meets the course at the same time, so analysis
    /// windows do not move.
    Undelayed,
}

impl WheelbaseDelay {
    /// `"delayed"` or `"undelayed"`.
    pub fn as_str(self) -> &'static str {
        match self {
            WheelbaseDelay::Delayed => "delayed",
            WheelbaseDelay::Undelayed => "undelayed",
        }
    }
}

/// Road displacement and velocity under every station at any time.
#[derive(Clone, Debug)]
pub struct RoadInput<'a> {
    course: &'a Course,
    /// Course offset (from the CG position) at which each station reads the road, m.
    read_x_m: Vec<f64>,
    right: Vec<bool>,
    delay: WheelbaseDelay,
    /// CG course position at t = 0, m.
    pub s0_m: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// The input tabulated on a time grid ([`RoadInput::tabulate`]), read
    /// at its grid times instead of evaluating the course.
    samples: Option<Arc<RoadSamples>>,
}

/// A road input tabulated at `t_k = k dt` (k = 0 … n − 1): heights and
/// velocities under every station, as [`RoadCursor::eval`] gives them, for
/// many runs of vehicles that read the road at the same places (a design
/// study whose parameters do not move the stations).
#[derive(Debug, PartialEq)]
pub struct RoadSamples {
    dt_s: f64,
    n: usize,
    /// What the table was made for: the course (by address), the read
    /// offsets, the sides, `s₀` and the speed.
    course: usize,
    read_x_m: Vec<f64>,
    right: Vec<bool>,
    s0_m: f64,
    speed_mps: f64,
    /// Heights, sample-major (`r[k m + i]`), m.
    r: Vec<f64>,
    /// Velocities, sample-major, m/s.
    rd: Vec<f64>,
}

impl RoadSamples {
    /// Output step of the table, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Samples per station.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the table has no sample.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
}

impl<'a> RoadInput<'a> {
    /// The vehicle placed so its front-most wheel starts `course.run_in_m`
    /// before the course start: `s₀ = −(run_in + max x_i)`; every station
    /// with its wheelbase delay ([`WheelbaseDelay::Delayed`]).
    pub fn new(vehicle: &Vehicle, course: &'a Course, speed_mps: f64) -> Self {
        Self::with_delay(vehicle, course, speed_mps, WheelbaseDelay::Delayed)
    }

    /// As [`RoadInput::new`], with the wheelbase delay chosen by `delay`.
    pub fn with_delay(
        vehicle: &Vehicle,
        course: &'a Course,
        speed_mps: f64,
        delay: WheelbaseDelay,
    ) -> Self {
        let x_m: Vec<f64> = vehicle.stations.iter().map(|s| s.x_m.value).collect();
        let x_front = x_m.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let read_x_m = match delay {
            WheelbaseDelay::Delayed => x_m,
            WheelbaseDelay::Undelayed => vec![x_front; x_m.len()],
        };
        Self {
            course,
            right: vehicle
                .stations
                .iter()
                .map(|s| s.side == Side::Right)
                .collect(),
            read_x_m,
            delay,
            s0_m: -(course.run_in_m + x_front),
            speed_mps,
            samples: None,
        }
    }

    /// The input at `t_k = k dt_s` for `k = 0 … n − 1`, evaluated by a
    /// [`RoadCursor`] exactly as a time march does (`t_k = k as f64 · dt_s`).
    pub fn tabulate(&self, dt_s: f64, n: usize) -> RoadSamples {
        let m = self.n_stations();
        let (mut r, mut rd) = (vec![0.0; n * m], vec![0.0; n * m]);
        let mut cursor = RoadCursor {
            road: self,
            hints: vec![Hint::default(); m],
            next: 0,
        };
        for k in 0..n {
            let t = k as f64 * dt_s;
            cursor.eval_course(t, &mut r[k * m..(k + 1) * m], &mut rd[k * m..(k + 1) * m]);
        }
        RoadSamples {
            dt_s,
            n,
            course: std::ptr::from_ref(self.course) as usize,
            read_x_m: self.read_x_m.clone(),
            right: self.right.clone(),
            s0_m: self.s0_m,
            speed_mps: self.speed_mps,
            r,
            rd,
        }
    }

    /// This input reading `samples` at their grid times, when they were
    /// tabulated from the same course, read offsets, sides, start and speed
    /// (bit for bit); `None` otherwise. Cursors of the input then copy the
    /// table at `t = k · dt` and evaluate the course at any other time, so
    /// every value is the one [`RoadInput::eval`] gives.
    pub fn with_samples(mut self, samples: Arc<RoadSamples>) -> Option<Self> {
        let same = samples.course == std::ptr::from_ref(self.course) as usize
            && samples.read_x_m.len() == self.read_x_m.len()
            && samples
                .read_x_m
                .iter()
                .zip(&self.read_x_m)
                .all(|(a, b)| a.to_bits() == b.to_bits())
            && samples.right == self.right
            && samples.s0_m.to_bits() == self.s0_m.to_bits()
            && samples.speed_mps.to_bits() == self.speed_mps.to_bits();
        same.then(|| {
            self.samples = Some(samples);
            self
        })
    }

    /// The course driven.
    pub fn course(&self) -> &'a Course {
        self.course
    }

    /// Whether the stations see the road with their wheelbase delays.
    pub fn delay(&self) -> WheelbaseDelay {
        self.delay
    }

    /// Number of stations.
    pub fn n_stations(&self) -> usize {
        self.read_x_m.len()
    }

    /// CG course position at time `t_s`, m.
    pub fn cg_position_m(&self, t_s: f64) -> f64 {
        self.s0_m + self.speed_mps * t_s
    }

    /// Road heights `r` (m) and velocities `ṙ = v dh/ds` (m/s) at time `t_s`.
    pub fn eval(&self, t_s: f64, r: &mut [f64], rd: &mut [f64]) {
        let s = self.cg_position_m(t_s);
        for i in 0..self.read_x_m.len() {
            let (h, slope) = self.course.eval(self.right[i], s + self.read_x_m[i]);
            r[i] = h;
            rd[i] = self.speed_mps * slope;
        }
    }

    /// A stateful reader of this input for a time march: the same values as
    /// [`RoadInput::eval`], with each station's course lookup resumed from
    /// where its previous call ended.
    pub fn cursor(&self) -> RoadCursor<'_, 'a> {
        RoadCursor {
            road: self,
            hints: vec![Hint::default(); self.read_x_m.len()],
            next: 0,
        }
    }

    /// Times in `(0, t_end_s)` at which some station crosses a slope break of
    /// the course (see [`Course::slope_breaks_m`]), sorted: the nonlinear
    /// solver ends steps there instead of stepping over an input kink.
    pub fn slope_break_times_s(&self, t_end_s: f64) -> Vec<f64> {
        let breaks = self.course.slope_breaks_m();
        let mut out = Vec::with_capacity(breaks.len() * self.read_x_m.len());
        for &x in &self.read_x_m {
            for &sb in &breaks {
                let t = (sb - x - self.s0_m) / self.speed_mps;
                if t > 0.0 && t < t_end_s {
                    out.push(t);
                }
            }
        }
        out.sort_by(f64::total_cmp);
        out.dedup_by(|a, b| (*a - *b).abs() <= 1e-12);
        out
    }

    /// Time at which the front-most wheel reaches the course start, s.
    pub fn course_entry_time_s(&self) -> f64 {
        self.course.run_in_m / self.speed_mps
    }

    /// Time at which the last station to read the course leaves its end, s
    /// (the rear-most wheel with the delay, the front-most without).
    pub fn course_exit_time_s(&self) -> f64 {
        let x_rear = self.read_x_m.iter().copied().fold(f64::INFINITY, f64::min);
        (self.course.length_m - x_rear - self.s0_m) / self.speed_mps
    }
}

/// The times at which some station crosses a kink of the course
/// ([`Course::kinks_m`]), in order, found as the march reaches them: each
/// station walks the sorted kink distances from where it stopped, so a
/// long run on a finely tabulated profile never lists them all.
#[derive(Clone, Debug)]
pub(crate) struct KinkTimes<'r> {
    kinks: std::borrow::Cow<'r, [f64]>,
    /// Course offset of each station's reading point plus `s₀`, m.
    offset_m: Vec<f64>,
    speed_mps: f64,
    /// Per station, the index of its next kink.
    next: Vec<usize>,
}

impl<'r> KinkTimes<'r> {
    /// The kinks `road`'s stations cross after `t0_s`.
    pub(crate) fn new(road: &'r RoadInput<'_>, t0_s: f64) -> Self {
        let kinks = road.course.kinks_m();
        let offset_m: Vec<f64> = road.read_x_m.iter().map(|x| x + road.s0_m).collect();
        let next = offset_m
            .iter()
            .map(|&o| {
                let s = o + road.speed_mps * t0_s;
                kinks.partition_point(|&k| k <= s)
            })
            .collect();
        Self {
            kinks,
            offset_m,
            speed_mps: road.speed_mps,
            next,
        }
    }

    /// The earliest kink time after `t_s` (s), if any; kinks at or before
    /// `t_s` are passed.
    pub(crate) fn next_after(&mut self, t_s: f64) -> Option<f64> {
        let mut best = f64::INFINITY;
        for (i, &o) in self.offset_m.iter().enumerate() {
            let mut j = self.next[i];
            while j < self.kinks.len() && (self.kinks[j] - o) / self.speed_mps <= t_s {
                j += 1;
            }
            self.next[i] = j;
            if j < self.kinks.len() {
                best = best.min((self.kinks[j] - o) / self.speed_mps);
            }
        }
        best.is_finite().then_some(best)
    }
}

/// [`RoadInput::eval`] with per-station search hints (see
/// [`Course::eval_hinted`]): O(1) lookups while time moves little between
/// calls, forwards or backwards, as in a solver's stages.
#[derive(Clone, Debug)]
pub struct RoadCursor<'r, 'a> {
    road: &'r RoadInput<'a>,
    hints: Vec<Hint>,
    /// The table sample after the last one read (a march reads them in
    /// order).
    next: usize,
}

impl RoadCursor<'_, '_> {
    /// Road heights `r` (m) and velocities `ṙ = v dh/ds` (m/s) at `t_s`,
    /// equal to [`RoadInput::eval`]'s: copied from the input's table
    /// ([`RoadInput::with_samples`]) when `t_s` is one of its grid times.
    pub fn eval(&mut self, t_s: f64, r: &mut [f64], rd: &mut [f64]) {
        if let Some(s) = &self.road.samples {
            // The sample after the last one read, else the nearest.
            let k = if self.next < s.n && self.next as f64 * s.dt_s == t_s {
                Some(self.next)
            } else {
                let k = (t_s / s.dt_s).round();
                (k >= 0.0 && (k as usize) < s.n && k * s.dt_s == t_s).then_some(k as usize)
            };
            if let Some(k) = k {
                let m = self.road.read_x_m.len();
                let at = k * m;
                for (d, &v) in r[..m].iter_mut().zip(&s.r[at..at + m]) {
                    *d = v;
                }
                for (d, &v) in rd[..m].iter_mut().zip(&s.rd[at..at + m]) {
                    *d = v;
                }
                self.next = k + 1;
                return;
            }
        }
        self.eval_course(t_s, r, rd);
    }

    /// [`RoadCursor::eval`] from the course itself.
    fn eval_course(&mut self, t_s: f64, r: &mut [f64], rd: &mut [f64]) {
        let road = self.road;
        let s = road.cg_position_m(t_s);
        let n = road.read_x_m.len();
        let (r, rd, hints) = (&mut r[..n], &mut rd[..n], &mut self.hints[..n]);
        for i in 0..n {
            let (h, slope) =
                road.course
                    .eval_hinted(road.right[i], s + road.read_x_m[i], &mut hints[i]);
            r[i] = h;
            rd[i] = road.speed_mps * slope;
        }
    }

    /// The input read.
    pub fn road(&self) -> &RoadInput<'_> {
        self.road
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval_at(road: &RoadInput, t: f64) -> (Vec<f64>, Vec<f64>) {
        let m = road.n_stations();
        let (mut r, mut rd) = (vec![0.0; m], vec![0.0; m]);
        road.eval(t, &mut r, &mut rd);
        (r, rd)
    }

    #[test]
    fn cursor_reads_the_same_road_as_eval_marching_forwards_and_backwards() {
        let v = Vehicle::bmp2();
        for name in ["apg-bumps", "iso-d", "sine-7m"] {
            let c = Course::builtin(name).unwrap();
            let road = RoadInput::new(&v, &c, 15.0 / 3.6);
            let mut cursor = road.cursor();
            let m = road.n_stations();
            let (mut r, mut rd) = (vec![0.0; m], vec![0.0; m]);
            // A march with solver-like back-steps and a few long jumps.
            let times = (0..20_000)
                .map(|k| 0.004 * k as f64 - 0.002 * (k % 3) as f64)
                .chain([50.0, 1.0, 30.0, 0.0]);
            for t in times {
                cursor.eval(t, &mut r, &mut rd);
                let (r_ref, rd_ref) = eval_at(&road, t);
                assert_eq!(r, r_ref, "{name} at {t}");
                assert_eq!(rd, rd_ref, "{name} at {t}");
            }
        }
    }

    #[test]
    fn delayed_stations_see_the_front_wheel_road_later_by_their_distance_over_speed() {
        let v = Vehicle::bmp2();
        let c = Course::builtin("sine-7m").unwrap();
        let speed = 15.0 / 3.6;
        let road = RoadInput::new(&v, &c, speed);
        assert_eq!(road.delay(), WheelbaseDelay::Delayed);
        let x_front = v
            .stations
            .iter()
            .map(|s| s.x_m.value)
            .fold(f64::MIN, f64::max);
        let front = v
            .stations
            .iter()
            .position(|s| s.x_m.value == x_front)
            .unwrap();
        let t = 12.345;
        let (r, rd) = eval_at(&road, t);
        for (i, s) in v.stations.iter().enumerate() {
            let lag = (x_front - s.x_m.value) / speed;
            let (r_front, rd_front) = eval_at(&road, t - lag);
            // Left and right are in phase on this course, so any side matches.
            assert!((r[i] - r_front[front]).abs() < 1e-12, "station {}", s.name);
            assert!((rd[i] - rd_front[front]).abs() < 1e-9, "station {}", s.name);
        }
    }

    #[test]
    fn undelayed_stations_of_a_side_share_one_input_and_the_entry_time() {
        let v = Vehicle::bmp2();
        let c = Course::builtin("apg-bumps").unwrap();
        let speed = 15.0 / 3.6;
        let delayed = RoadInput::new(&v, &c, speed);
        let undelayed = RoadInput::with_delay(&v, &c, speed, WheelbaseDelay::Undelayed);
        assert_eq!(undelayed.delay().as_str(), "undelayed");
        assert_eq!(
            delayed.course_entry_time_s(),
            undelayed.course_entry_time_s()
        );
        // Without the delay the course is left when the front wheel leaves it.
        assert!(undelayed.course_exit_time_s() < delayed.course_exit_time_s());
        let mut nonzero = 0;
        for k in 0..4000 {
            let t = 0.015 * k as f64;
            let (r, rd) = eval_at(&undelayed, t);
            for side in [Side::Left, Side::Right] {
                let idx: Vec<usize> = (0..v.stations.len())
                    .filter(|&i| v.stations[i].side == side)
                    .collect();
                for &i in &idx {
                    assert_eq!(r[i], r[idx[0]]);
                    assert_eq!(rd[i], rd[idx[0]]);
                }
            }
            // Under the front-most station the two inputs agree.
            let (rdel, _) = eval_at(&delayed, t);
            let x_front = v
                .stations
                .iter()
                .map(|s| s.x_m.value)
                .fold(f64::MIN, f64::max);
            for (i, s) in v.stations.iter().enumerate() {
                if s.x_m.value == x_front {
                    assert_eq!(r[i], rdel[i]);
                }
            }
            nonzero += r.iter().filter(|h| **h != 0.0).count();
        }
        assert!(nonzero > 0, "the sampled times cross some bumps");
    }

    #[test]
    fn a_tabulated_input_reads_the_same_values_bit_for_bit() {
        let v = Vehicle::bmp2();
        let course = Course::builtin("apg-bumps").unwrap();
        let road = RoadInput::new(&v, &course, 4.0);
        let dt = 1e-3;
        let table = std::sync::Arc::new(road.tabulate(dt, 5000));
        assert_eq!(table.len(), 5000);
        let tab = road
            .clone()
            .with_samples(table.clone())
            .expect("same input");
        let m = road.n_stations();
        let (mut c1, mut c2) = (road.cursor(), tab.cursor());
        let mut a = [vec![0.0; m], vec![0.0; m]];
        let mut b = [vec![0.0; m], vec![0.0; m]];
        // Grid times, off-grid times and times past the table.
        for t in (0..5000)
            .map(|k| k as f64 * dt)
            .chain([0.00051, 2.6180339, 4.9995, 5.0, 7.0])
        {
            let [ar, ard] = &mut a;
            c1.eval(t, ar, ard);
            let [br, brd] = &mut b;
            c2.eval(t, br, brd);
            for i in 0..m {
                assert_eq!(a[0][i].to_bits(), b[0][i].to_bits(), "r at t = {t}");
                assert_eq!(a[1][i].to_bits(), b[1][i].to_bits(), "rd at t = {t}");
            }
        }
        // Another speed, course or vehicle placement is refused.
        assert!(
            RoadInput::new(&v, &course, 4.5)
                .with_samples(table.clone())
                .is_none()
        );
        let other = Course::builtin("sine-7m").unwrap();
        assert!(
            RoadInput::new(&v, &other, 4.0)
                .with_samples(table.clone())
                .is_none()
        );
        let mut moved = v.clone();
        moved.stations[2].x_m.value += 0.01;
        assert!(
            RoadInput::new(&moved, &course, 4.0)
                .with_samples(table)
                .is_none()
        );
    }
}
