//! Transmissibility (docs/model.md §4.6): the paper's peak-to-peak ratios
//! (Tables 11–12) and the model's frequency response from the road to any
//! linear output channel.
//!
//! Frequency response: with `r = R e^{iωt}`,
//! `(K − ω² M + iω C) Q = (K_r + iω C_r) R`, and an output
//! `y = a_q·q + a_v·q̇ + a_a·q̈ + b_r·r` has `Y = (a_q + iω a_v − ω² a_a)·Q + b_r·R`.

use std::f64::consts::TAU;

use num_complex::Complex64 as Complex;
use rayon::prelude::*;
use thiserror::Error;

use crate::linalg::{self, LinalgError, Matrix};
use crate::model::Model;
use crate::model::outputs::{self, ChannelKind, Output, Term};
use crate::sim::Response;
use crate::vehicle::{Side, Vehicle};

/// Errors of the transmissibility analyses.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TransmissibilityError {
    /// No linear output of that name.
    #[error("no frequency-response output `{name}`; available: {available}")]
    UnknownOutput {
        /// Requested name.
        name: String,
        /// Comma-separated list of valid names.
        available: String,
    },
    /// No station of that name.
    #[error("no station `{0}`")]
    UnknownStation(String),
    /// A channel needed for a ratio is missing from the response.
    #[error("channel `{0}` is not in the response")]
    MissingChannel(String),
    /// Bad frequency grid or speed.
    #[error("{0}")]
    BadSetting(String),
    /// The dynamic stiffness is singular at some frequency.
    #[error("frequency response failed at {frequency_hz} Hz: {source}")]
    Solve {
        /// Frequency.
        frequency_hz: f64,
        /// Cause.
        source: LinalgError,
    },
}

/// A linear output in the frequency domain:
/// `y = a_q·q + a_v·q̇ + a_a·q̈ + b_r·r + b_rd·ṙ`, the dynamic part of an
/// [`Output`] with every element force replaced by its linear law
/// `N = k (a·q + b r) + c (a·q̇ + b ṙ)`, in SI units (an angular rate in rad/s).
#[derive(Clone, Debug, PartialEq)]
pub struct LinearOutput {
    /// Channel name (as in the time simulation).
    pub name: String,
    /// Kind (unit).
    pub kind: ChannelKind,
    /// Displacement coefficients per DOF.
    pub a_q: Vec<f64>,
    /// Velocity coefficients per DOF.
    pub a_v: Vec<f64>,
    /// Acceleration coefficients per DOF.
    pub a_a: Vec<f64>,
    /// Road displacement coefficients per station.
    pub b_r: Vec<f64>,
    /// Road velocity coefficients per station.
    pub b_rd: Vec<f64>,
}

impl LinearOutput {
    /// The frequency-domain form of `output` for `model`, `None` when it is
    /// not linear (an indicator). Static parts (constants, static tensions)
    /// do not enter a frequency response.
    pub fn from_output(model: &Model, output: &Output) -> Option<Self> {
        if !output.is_linear() {
            return None;
        }
        let (n, m) = (model.n_dofs(), model.n_stations());
        let mut o = Self {
            name: output.name.clone(),
            kind: output.kind,
            a_q: vec![0.0; n],
            a_v: vec![0.0; n],
            a_a: vec![0.0; n],
            b_r: vec![0.0; m],
            b_rd: vec![0.0; m],
        };
        for t in &output.terms {
            match *t {
                Term::Q(j, a) => o.a_q[j.index()] += a,
                Term::Qd(j, a) => o.a_v[j.index()] += a,
                Term::Qdd(j, a) => o.a_a[j.index()] += a,
                Term::Road(s, b) => o.b_r[s] += b,
                Term::Force {
                    element, weight, ..
                } => {
                    let e = &model.elements[element];
                    for (k, c) in e.linear_parts() {
                        let (wk, wc) = (weight * k, weight * c);
                        for &(j, a) in e.couplings().as_slice() {
                            o.a_q[j.index()] += wk * a;
                            o.a_v[j.index()] += wc * a;
                        }
                        if let Some((s, b)) = e.road() {
                            o.b_r[s] += wk * b;
                            o.b_rd[s] += wc * b;
                        }
                    }
                }
            }
        }
        Some(o)
    }

    /// The output of the time-simulation channel `name`, where it is linear:
    /// accelerations, rates (rad/s), displacements, road heights,
    /// suspension deflections, suspension and contact forces and the hull
    /// force sums (their dynamic parts, spring part plus damper part of the
    /// linear model).
    ///
    /// # Errors
    /// [`TransmissibilityError::UnknownOutput`] listing the valid names.
    pub fn by_name(
        vehicle: &Vehicle,
        model: &Model,
        name: &str,
    ) -> Result<Self, TransmissibilityError> {
        outputs::all(vehicle, model)
            .iter()
            .find(|o| o.name == name)
            .and_then(|o| Self::from_output(model, o))
            .ok_or_else(|| TransmissibilityError::UnknownOutput {
                name: name.into(),
                available: Self::names(vehicle).join(", "),
            })
    }

    /// Every name accepted by [`LinearOutput::by_name`], in channel order.
    pub fn names(vehicle: &Vehicle) -> Vec<String> {
        outputs::all(vehicle, &Model::from_vehicle(vehicle))
            .into_iter()
            .filter(Output::is_linear)
            .map(|o| o.name)
            .collect()
    }

    /// Complex response `Y` for DOF amplitudes `Q` and road amplitudes `R` at ω.
    pub fn response(&self, omega: f64, q: &[Complex], r: &[Complex]) -> Complex {
        let mut y = Complex { re: 0.0, im: 0.0 };
        for j in 0..q.len() {
            let w = Complex {
                re: self.a_q[j] - omega * omega * self.a_a[j],
                im: omega * self.a_v[j],
            };
            y += w * q[j];
        }
        for s in 0..r.len() {
            y += r[s].scale(self.b_r[s]);
            if self.b_rd[s] != 0.0 {
                y += r[s]
                    * Complex {
                        re: 0.0,
                        im: omega * self.b_rd[s],
                    };
            }
        }
        y
    }
}

/// What drives the frequency response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrfInput {
    /// Unit road displacement under one station only.
    Station(usize),
    /// A sinusoidal road of wavelength λ = v / f under every station with
    /// its delay `x_i / v`; the right track shifted by `right_phase_rad`.
    Road {
        /// Speed, m/s.
        speed_mps: f64,
        /// Phase of the right track (0 in phase, π anti-phase), rad.
        right_phase_rad: f64,
    },
}

/// Road amplitudes under every station for a unit input at ω.
pub fn input_vector(vehicle: &Vehicle, input: FrfInput, omega: f64) -> Vec<Complex> {
    let m = vehicle.stations.len();
    match input {
        FrfInput::Station(i) => {
            let mut r = vec![Complex { re: 0.0, im: 0.0 }; m];
            r[i].re = 1.0;
            r
        }
        FrfInput::Road {
            speed_mps,
            right_phase_rad,
        } => vehicle
            .stations
            .iter()
            .map(|s| {
                let side = if s.side == Side::Right {
                    right_phase_rad
                } else {
                    0.0
                };
                Complex::from_polar(1.0, omega * s.x_m.value / speed_mps + side)
            })
            .collect(),
    }
}

/// One point of a frequency response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrfPoint {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Complex response per unit road displacement (output unit per m).
    pub h: Complex,
}

impl FrfPoint {
    /// |H|.
    pub fn magnitude(&self) -> f64 {
        self.h.norm()
    }

    /// Phase, deg.
    pub fn phase_deg(&self) -> f64 {
        self.h.arg().to_degrees()
    }
}

/// Frequency response of `output` (optionally divided by the response of
/// `reference`, e.g. seat over hull CG) to `input` at each frequency.
///
/// # Errors
/// [`TransmissibilityError::BadSetting`] for non-positive frequencies or
/// speed, [`TransmissibilityError::Solve`] if the dynamic stiffness is singular.
pub fn frequency_response(
    vehicle: &Vehicle,
    model: &Model,
    output: &LinearOutput,
    reference: Option<&LinearOutput>,
    input: FrfInput,
    frequencies_hz: &[f64],
) -> Result<Vec<FrfPoint>, TransmissibilityError> {
    if let FrfInput::Road { speed_mps, .. } = input {
        if !(speed_mps.is_finite() && speed_mps > 0.0) {
            return Err(TransmissibilityError::BadSetting(format!(
                "speed must be positive, got {speed_mps} m/s"
            )));
        }
    }
    let n = model.n_dofs();
    let m = model.n_stations();
    let mut out = Vec::with_capacity(frequencies_hz.len());
    let mut a_re = Matrix::zeros(n, n);
    let mut a_im = Matrix::zeros(n, n);
    for &f in frequencies_hz {
        if !(f.is_finite() && f > 0.0) {
            return Err(TransmissibilityError::BadSetting(format!(
                "frequencies must be positive, got {f} Hz"
            )));
        }
        let w = TAU * f;
        for i in 0..n {
            for j in 0..n {
                a_re[(i, j)] = model.K[(i, j)] - w * w * model.M[(i, j)];
                a_im[(i, j)] = w * model.C[(i, j)];
            }
        }
        let r = input_vector(vehicle, input, w);
        let mut b = vec![Complex { re: 0.0, im: 0.0 }; n];
        for i in 0..n {
            for s in 0..m {
                let z = Complex {
                    re: model.K_r[(i, s)],
                    im: w * model.C_r[(i, s)],
                };
                b[i] += z * r[s];
            }
        }
        let q = linalg::solve_complex(&a_re, &a_im, &b).map_err(|source| {
            TransmissibilityError::Solve {
                frequency_hz: f,
                source,
            }
        })?;
        let mut h = output.response(w, &q, &r);
        if let Some(rf) = reference {
            h = div(h, rf.response(w, &q, &r));
        }
        out.push(FrfPoint { frequency_hz: f, h });
    }
    Ok(out)
}

/// Frequency responses of every output in `outputs` to every input in
/// `inputs`, `h[input][output][frequency]`: the same values as
/// [`frequency_response`] without a reference, with one factorisation of
/// the dynamic stiffness `K − ω² M + iω C` per frequency for all of them
/// (O(n³ + inputs · n²) per frequency instead of O(inputs · outputs · n³):
/// the response to each of 100 stations of a 104-DOF vehicle costs one
/// triangular solve).
///
/// # Errors
/// As [`frequency_response`].
pub fn frequency_responses(
    vehicle: &Vehicle,
    model: &Model,
    outputs: &[&LinearOutput],
    inputs: &[FrfInput],
    frequencies_hz: &[f64],
) -> Result<Vec<Vec<Vec<FrfPoint>>>, TransmissibilityError> {
    for input in inputs {
        if let FrfInput::Road { speed_mps, .. } = *input {
            if !(speed_mps.is_finite() && speed_mps > 0.0) {
                return Err(TransmissibilityError::BadSetting(format!(
                    "speed must be positive, got {speed_mps} m/s"
                )));
            }
        }
    }
    let n = model.n_dofs();
    let m = model.n_stations();
    // One frequency: h[input][output], from one factorisation. The
    // frequencies are independent: computed in parallel, the same values.
    let at = |f: f64| -> Result<Vec<Vec<FrfPoint>>, TransmissibilityError> {
        if !(f.is_finite() && f > 0.0) {
            return Err(TransmissibilityError::BadSetting(format!(
                "frequencies must be positive, got {f} Hz"
            )));
        }
        let w = TAU * f;
        let mut a_re = Matrix::zeros(n, n);
        let mut a_im = Matrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                a_re[(i, j)] = model.K[(i, j)] - w * w * model.M[(i, j)];
                a_im[(i, j)] = w * model.C[(i, j)];
            }
        }
        let failed = |source| TransmissibilityError::Solve {
            frequency_hz: f,
            source,
        };
        let lu = linalg::ComplexLu::new(&a_re, &a_im).map_err(failed)?;
        inputs
            .iter()
            .map(|input| {
                let r = input_vector(vehicle, *input, w);
                let mut b = vec![Complex { re: 0.0, im: 0.0 }; n];
                for i in 0..n {
                    for s in 0..m {
                        // A station without road input adds ±0 (b stays as
                        // it would be): skipped, so one station's input costs
                        // O(n).
                        if r[s].re == 0.0 && r[s].im == 0.0 {
                            continue;
                        }
                        let z = Complex {
                            re: model.K_r[(i, s)],
                            im: w * model.C_r[(i, s)],
                        };
                        b[i] += z * r[s];
                    }
                }
                let q = lu.solve(&b).map_err(failed)?;
                Ok(outputs
                    .iter()
                    .map(|o| FrfPoint {
                        frequency_hz: f,
                        h: o.response(w, &q, &r),
                    })
                    .collect())
            })
            .collect()
    };
    // Collected in order, so that a failure names the lowest failing
    // frequency as a sequential loop would.
    let per_frequency: Vec<Vec<Vec<FrfPoint>>> = frequencies_hz
        .par_iter()
        .map(|&f| at(f))
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<_, _>>()?;
    let mut out: Vec<Vec<Vec<FrfPoint>>> = inputs
        .iter()
        .map(|_| {
            outputs
                .iter()
                .map(|_| Vec::with_capacity(frequencies_hz.len()))
                .collect()
        })
        .collect();
    for h in per_frequency {
        for (per_output, h_in) in out.iter_mut().zip(h) {
            for (points, p) in per_output.iter_mut().zip(h_in) {
                points.push(p);
            }
        }
    }
    Ok(out)
}

fn div(a: Complex, b: Complex) -> Complex {
    let d = b.norm_sqr();
    Complex {
        re: (a.re * b.re + a.im * b.im) / d,
        im: (a.im * b.re - a.re * b.im) / d,
    }
}

/// `points` log-spaced frequencies from `f_min` to `f_max`, Hz.
///
/// # Errors
/// [`TransmissibilityError::BadSetting`] unless `0 < f_min < f_max` and `points ≥ 2`.
pub fn log_frequencies(
    f_min_hz: f64,
    f_max_hz: f64,
    points: usize,
) -> Result<Vec<f64>, TransmissibilityError> {
    if !(f_min_hz > 0.0 && f_max_hz > f_min_hz && f_max_hz.is_finite() && points >= 2) {
        return Err(TransmissibilityError::BadSetting(format!(
            "need 0 < fmin < fmax and at least 2 points, got fmin {f_min_hz}, fmax {f_max_hz}, points {points}"
        )));
    }
    let (a, b) = (f_min_hz.ln(), f_max_hz.ln());
    Ok((0..points)
        .map(|k| (a + (b - a) * k as f64 / (points - 1) as f64).exp())
        .collect())
}

/// The paper's transmissibility: ratio of peak-to-peak accelerations of two
/// channels over the samples `[i0, i1)` (Tables 11–12: hull CG / wheel
/// station 1, seat / hull CG).
///
/// # Errors
/// [`TransmissibilityError::MissingChannel`] when a channel is absent,
/// [`TransmissibilityError::BadSetting`] when the window is empty or the
/// input's peak-to-peak is zero.
pub fn peak_to_peak_ratio(
    response: &Response,
    output: &str,
    input: &str,
    i0: usize,
    i1: usize,
) -> Result<PeakRatio, TransmissibilityError> {
    let get = |n: &str| {
        response
            .channel(n)
            .ok_or_else(|| TransmissibilityError::MissingChannel(n.into()))
    };
    let pp = |d: &[f64]| {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for &v in d {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        hi - lo
    };
    let (o, i) = (get(output)?, get(input)?);
    if i1 <= i0 || i1 > o.data.len() {
        return Err(TransmissibilityError::BadSetting("empty window".into()));
    }
    let (po, pi) = (pp(&o.data[i0..i1]), pp(&i.data[i0..i1]));
    if pi == 0.0 {
        return Err(TransmissibilityError::BadSetting(format!(
            "channel `{input}` has zero peak-to-peak"
        )));
    }
    Ok(PeakRatio {
        input_pp: pi,
        output_pp: po,
        ratio: po / pi,
    })
}

/// A peak-to-peak transmissibility.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeakRatio {
    /// Peak-to-peak of the input channel.
    pub input_pp: f64,
    /// Peak-to-peak of the output channel.
    pub output_pp: f64,
    /// output / input.
    pub ratio: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frf_tends_to_static_gain_at_low_frequency_and_to_one_for_the_road_channel() {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        let input = FrfInput::Road {
            speed_mps: 15.0 / 3.6,
            right_phase_rad: 0.0,
        };
        // At very low frequency the whole vehicle follows the road: hull displacement → 1.
        let out = LinearOutput::by_name(&v, &m, "disp_hull_cg").unwrap();
        let p = frequency_response(&v, &m, &out, None, input, &[1e-4]).unwrap();
        assert!(
            (p[0].magnitude() - 1.0).abs() < 1e-3,
            "{}",
            p[0].magnitude()
        );
        let road = LinearOutput::by_name(&v, &m, "road_L1").unwrap();
        let p =
            frequency_response(&v, &m, &road, None, FrfInput::Station(0), &[1.0, 10.0]).unwrap();
        assert!(p.iter().all(|x| (x.magnitude() - 1.0).abs() < 1e-15));
        assert!(LinearOutput::by_name(&v, &m, "nonsense").is_err());
    }

    #[test]
    fn log_grid() {
        let f = log_frequencies(0.1, 10.0, 3).unwrap();
        assert!((f[1] - 1.0).abs() < 1e-12);
        assert!(log_frequencies(1.0, 1.0, 3).is_err());
    }
}
