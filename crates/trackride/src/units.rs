//! Physical constants and unit conversions used at the edges (SI inside).

/// Standard gravity g₀, m/s² (ISO 80000-3). Also the unit "g" for accelerations.
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.80665;

/// km/h → m/s.
pub fn kmh_to_mps(speed_kmh: f64) -> f64 {
    speed_kmh / 3.6
}

/// m/s → km/h.
pub fn mps_to_kmh(speed_mps: f64) -> f64 {
    speed_mps * 3.6
}

/// rad → deg (also rad/s → deg/s).
pub fn rad_to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// deg → rad (also deg/s → rad/s).
pub fn deg_to_rad(deg: f64) -> f64 {
    deg.to_radians()
}

/// m/s² → g (standard gravity).
pub fn mps2_to_g(accel_mps2: f64) -> f64 {
    accel_mps2 / STANDARD_GRAVITY_M_PER_S2
}
