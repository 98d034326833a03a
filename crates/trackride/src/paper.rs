//! Published values of Gagneza & Chandramohan (2018), for side-by-side output.
//!
//! These are facts quoted from the paper (see `shared/reference/`), not
//! results: the tool prints them beside its own numbers and never uses them
//! as inputs.

use crate::model::Dof;
use serde::Serialize;

/// What a Table 4 row describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Table4Target {
    /// A hull or seat DOF ([`Dof::HULL_BOUNCE`] …).
    Body(Dof),
    /// Wheel station in paper numbering (1..12: left 1–6, right 7–12).
    WheelStation(usize),
}

impl Table4Target {
    /// The model DOF this row names, given the number of stations.
    pub fn dof(self, n_stations: usize) -> Option<Dof> {
        match self {
            Table4Target::Body(d) => Some(d),
            Table4Target::WheelStation(k) if k >= 1 && k <= n_stations => Some(Dof::wheel(k - 1)),
            Table4Target::WheelStation(_) => None,
        }
    }
}

/// Table 4: natural frequencies "estimated using 2N + 4 full car model", Hz.
pub const TABLE4_NATURAL_FREQUENCIES: [(&str, Table4Target, f64); 16] = [
    (
        "sprung mass bounce",
        Table4Target::Body(Dof::HULL_BOUNCE),
        2.38,
    ),
    (
        "sprung mass pitch",
        Table4Target::Body(Dof::HULL_PITCH),
        1.42,
    ),
    ("sprung mass roll", Table4Target::Body(Dof::HULL_ROLL), 0.82),
    (
        "driver seat bounce",
        Table4Target::Body(Dof::SEAT_BOUNCE),
        2.25,
    ),
    (
        "wheel station 1 bounce",
        Table4Target::WheelStation(1),
        14.43,
    ),
    (
        "wheel station 2 bounce",
        Table4Target::WheelStation(2),
        16.36,
    ),
    (
        "wheel station 3 bounce",
        Table4Target::WheelStation(3),
        16.88,
    ),
    (
        "wheel station 4 bounce",
        Table4Target::WheelStation(4),
        15.91,
    ),
    (
        "wheel station 5 bounce",
        Table4Target::WheelStation(5),
        15.23,
    ),
    (
        "wheel station 6 bounce",
        Table4Target::WheelStation(6),
        13.89,
    ),
    (
        "wheel station 7 bounce",
        Table4Target::WheelStation(7),
        14.43,
    ),
    (
        "wheel station 8 bounce",
        Table4Target::WheelStation(8),
        16.36,
    ),
    (
        "wheel station 9 bounce",
        Table4Target::WheelStation(9),
        16.88,
    ),
    (
        "wheel station 10 bounce",
        Table4Target::WheelStation(10),
        15.91,
    ),
    (
        "wheel station 11 bounce",
        Table4Target::WheelStation(11),
        15.23,
    ),
    (
        "wheel station 12 bounce",
        Table4Target::WheelStation(12),
        13.89,
    ),
];

/// Table 6: weighbridge load per left station 1–6, N.
pub const TABLE6_STATIC_WHEEL_LOADS_N: [f64; 6] =
    [4022.0, 13980.0, 16628.0, 14028.0, 10300.0, 1815.0];

/// Eq. 2 result as stated in the text, N/m.
pub const STATED_TORSION_BAR_WHEEL_RATE_N_PER_M: f64 = 75_530.0;

/// Table 1 damper wheel rates, N·s/m: (compression, tension) for stations 1–2 and 6.
pub const TABLE1_DAMPER_RATES_N_S_PER_M: [(&str, f64, f64); 2] = [
    ("stations 1 and 2", 4732.0, 690.93),
    ("station 6", 925.75, 231.44),
];

/// Table 5 / 6 calibration: station 4 static load (N) and strain (µm/m).
pub const STRAIN_CALIBRATION: (f64, f64) = (14_028.0, 48.32);

/// Eq. 10 road-load estimate as printed, N.
pub const EQ10_PRINTED_N: f64 = 26_647.52;

/// Test speed of every trial and simulation, km/h ("constant vehicle speed of 15 kmph").
pub const TEST_SPEED_KMH: f64 = 15.0;

/// Sinusoidal track: pitch (wavelength), m.
pub const SINE_WAVELENGTH_M: f64 = 7.0;

/// Sinusoidal track: peak amplitude, m.
pub const SINE_AMPLITUDE_M: f64 = 0.1;

/// Eq. 10 circular frequency as printed (2π × 0.595 Hz), rad/s.
pub const EQ10_OMEGA_RAD_PER_S: f64 = 3.7385;

/// Eq. 10 excitation frequency as printed, Hz.
pub const EQ10_FREQUENCY_HZ: f64 = 0.595;

/// Peak strain at wheel station 4 on the sinusoidal track (Fig. 5a), µm/m,
/// and the load the paper calibrates it to, N.
pub const STRAIN_EXAMPLE: (f64, f64) = (92.0, 26_708.94);

/// Wheel-to-hull transmissibility quoted in the abstract and conclusions ("about 0.6").
pub const WHEEL_TO_HULL_TRANSMISSIBILITY_QUOTED: f64 = 0.6;

/// Where a row of Tables 7 and 9 was measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Location {
    /// On the hull at the wheel-arm pivot of wheel station k (1..6; the
    /// paper's accelerometers sat on the hull, not on the wheels).
    WheelStation(usize),
    /// The driver seat.
    DriverSeat,
    /// The hull (sprung mass) CG.
    HullCg,
}

/// One row of an acceleration table (Tables 7, 9), as printed: peak-to-peak
/// and RMS, experimental and simulated. The paper labels the columns g; their
/// magnitudes match m/s² (docs/model.md §6).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AccelerationRow {
    /// The row label as printed.
    pub label: &'static str,
    /// Where it was measured.
    pub location: Location,
    /// Experimental peak-to-peak.
    pub experimental_pp: f64,
    /// Experimental RMS.
    pub experimental_rms: f64,
    /// Simulated peak-to-peak.
    pub simulated_pp: f64,
    /// Simulated RMS.
    pub simulated_rms: f64,
}

const fn acc(
    label: &'static str,
    location: Location,
    experimental_pp: f64,
    experimental_rms: f64,
    simulated_pp: f64,
    simulated_rms: f64,
) -> AccelerationRow {
    AccelerationRow {
        label,
        location,
        experimental_pp,
        experimental_rms,
        simulated_pp,
        simulated_rms,
    }
}

/// Table 7: vertical accelerations on the sinusoidal track (labelled g).
pub const TABLE7_SINE_ACCELERATIONS: [AccelerationRow; 8] = [
    acc(
        "wheel station 1",
        Location::WheelStation(1),
        3.18,
        0.90,
        3.01,
        0.82,
    ),
    acc(
        "wheel station 2",
        Location::WheelStation(2),
        3.06,
        0.86,
        2.52,
        0.86,
    ),
    acc(
        "wheel station 3",
        Location::WheelStation(3),
        1.68,
        0.18,
        1.62,
        0.15,
    ),
    acc(
        "wheel station 4",
        Location::WheelStation(4),
        1.17,
        0.35,
        0.89,
        0.31,
    ),
    acc(
        "wheel station 5",
        Location::WheelStation(5),
        2.00,
        0.43,
        1.27,
        0.41,
    ),
    acc(
        "wheel station 6",
        Location::WheelStation(6),
        2.64,
        0.59,
        1.61,
        0.56,
    ),
    acc("driver seat", Location::DriverSeat, 3.13, 0.74, 2.44, 0.67),
    acc("hull CG", Location::HullCg, 1.75, 0.83, 2.65, 0.77),
];

/// Table 9: vertical accelerations on the APG track (labelled g). The paper
/// prints "wheel station 3" twice; the fourth row is station 4.
pub const TABLE9_APG_ACCELERATIONS: [AccelerationRow; 8] = [
    acc(
        "wheel station 1",
        Location::WheelStation(1),
        10.82,
        1.16,
        8.83,
        0.39,
    ),
    acc(
        "wheel station 2",
        Location::WheelStation(2),
        3.76,
        0.63,
        3.65,
        0.47,
    ),
    acc(
        "wheel station 3",
        Location::WheelStation(3),
        1.90,
        0.25,
        1.49,
        0.18,
    ),
    acc(
        "wheel station 4",
        Location::WheelStation(4),
        2.14,
        0.21,
        2.10,
        0.19,
    ),
    acc(
        "wheel station 5",
        Location::WheelStation(5),
        1.42,
        0.16,
        1.10,
        0.14,
    ),
    acc(
        "wheel station 6",
        Location::WheelStation(6),
        2.33,
        0.26,
        2.13,
        0.23,
    ),
    acc("driver seat", Location::DriverSeat, 2.14, 0.27, 1.64, 0.25),
    acc("hull CG", Location::HullCg, 2.09, 0.26, 1.92, 0.23),
];

/// Hull rotation of a rate table row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Rotation {
    /// Roll, about x.
    Roll,
    /// Pitch, about y.
    Pitch,
}

/// One row of a rate table (Tables 8, 10), deg/s: peak-to-peak and RMS,
/// experimental and simulated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RateRow {
    /// Which rotation.
    pub rotation: Rotation,
    /// Experimental peak-to-peak, deg/s.
    pub experimental_pp_deg_s: f64,
    /// Experimental RMS, deg/s.
    pub experimental_rms_deg_s: f64,
    /// Simulated peak-to-peak, deg/s.
    pub simulated_pp_deg_s: f64,
    /// Simulated RMS, deg/s.
    pub simulated_rms_deg_s: f64,
}

const fn rate(rotation: Rotation, epp: f64, erms: f64, spp: f64, srms: f64) -> RateRow {
    RateRow {
        rotation,
        experimental_pp_deg_s: epp,
        experimental_rms_deg_s: erms,
        simulated_pp_deg_s: spp,
        simulated_rms_deg_s: srms,
    }
}

/// Table 8: hull roll and pitch rates on the sinusoidal track, deg/s.
pub const TABLE8_SINE_RATES: [RateRow; 2] = [
    rate(Rotation::Roll, 0.74, 0.10, 0.66, 0.10),
    rate(Rotation::Pitch, 1.45, 0.25, 1.04, 0.37),
];

/// Table 10: hull roll and pitch rates on the APG track, deg/s.
pub const TABLE10_APG_RATES: [RateRow; 2] = [
    rate(Rotation::Roll, 0.66, 0.10, 0.41, 0.06),
    rate(Rotation::Pitch, 2.93, 0.29, 1.99, 0.42),
];

/// Test track of a transmissibility row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Track {
    /// The 7 m / 0.1 m sinusoidal track.
    Sinusoidal,
    /// The APG bump track.
    Apg,
}

/// Source of a published value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// Measured on the vehicle.
    Experimental,
    /// The paper's Simulink model.
    Simulation,
}

/// One row of a transmissibility table (Tables 11, 12), as printed:
/// peak-to-peak accelerations of input and output and their ratio.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TransmissibilityRow {
    /// Track.
    pub track: Track,
    /// Experimental or simulation.
    pub source: Source,
    /// Input peak-to-peak (wheel station 1 in Table 11, hull CG in Table 12).
    pub input_pp: f64,
    /// Output peak-to-peak (hull CG in Table 11, driver seat in Table 12).
    pub output_pp: f64,
    /// Transmissibility output / input.
    pub ratio: f64,
}

const fn tr(
    track: Track,
    source: Source,
    input_pp: f64,
    output_pp: f64,
    ratio: f64,
) -> TransmissibilityRow {
    TransmissibilityRow {
        track,
        source,
        input_pp,
        output_pp,
        ratio,
    }
}

/// Table 11: wheel station 1 → hull CG.
pub const TABLE11_WHEEL_TO_HULL: [TransmissibilityRow; 4] = [
    tr(Track::Sinusoidal, Source::Experimental, 4.01, 2.58, 0.64),
    tr(Track::Sinusoidal, Source::Simulation, 2.39, 1.86, 0.78),
    tr(Track::Apg, Source::Experimental, 3.43, 2.67, 0.78),
    tr(Track::Apg, Source::Simulation, 4.38, 2.20, 0.50),
];

/// Table 12: hull CG → driver seat (the paper divides seat by hull).
pub const TABLE12_HULL_TO_SEAT: [TransmissibilityRow; 4] = [
    tr(Track::Sinusoidal, Source::Experimental, 3.13, 2.58, 0.82),
    tr(Track::Sinusoidal, Source::Simulation, 2.84, 2.45, 0.86),
    tr(Track::Apg, Source::Experimental, 3.12, 1.74, 0.56),
    tr(Track::Apg, Source::Simulation, 2.20, 1.62, 0.73),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transmissibility_ratios_are_output_over_input_as_printed() {
        for row in TABLE11_WHEEL_TO_HULL.iter().chain(&TABLE12_HULL_TO_SEAT) {
            let r = row.output_pp / row.input_pp;
            // Rounded to two decimals, once (APG simulation, 0.736) cut instead.
            assert!((r - row.ratio).abs() < 0.01, "{row:?}: {r}");
        }
    }

    #[test]
    fn strain_example_follows_from_the_calibration_point() {
        let (load, strain) = STRAIN_CALIBRATION;
        let (peak_ue, peak_n) = STRAIN_EXAMPLE;
        assert!((load / strain * peak_ue - peak_n).abs() < 0.01);
    }

    #[test]
    fn eq10_frequency_is_speed_over_wavelength() {
        let v = TEST_SPEED_KMH / 3.6;
        assert!((v / SINE_WAVELENGTH_M - EQ10_FREQUENCY_HZ).abs() < 5e-4);
        // The paper's ω is 2π times its rounded f.
        assert!((std::f64::consts::TAU * EQ10_FREQUENCY_HZ - EQ10_OMEGA_RAD_PER_S).abs() < 5e-5);
    }
}
