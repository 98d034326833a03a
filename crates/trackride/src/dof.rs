//! Degrees of freedom of the 2N + 4 model (docs/model.md §1), in their fixed order
//! `q = [Z_h, θ, φ, Z_s, z_1 … z_2N]`.
//!
//! [`Dof`] names a coordinate in the public API of the model (element
//! couplings, outputs); the `usize` constants are the same coordinates as
//! indices into `q` and the rows of the matrices.

use serde::Serialize;

/// One coordinate of `q`: a hull motion, the seat, or a road wheel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Dof(usize);

impl Dof {
    /// Hull bounce Z_h, m, up positive.
    pub const HULL_BOUNCE: Dof = Dof(0);
    /// Hull pitch θ, rad, nose up positive.
    pub const HULL_PITCH: Dof = Dof(1);
    /// Hull roll φ, rad, left side up positive.
    pub const HULL_ROLL: Dof = Dof(2);
    /// Driver seat bounce Z_s, m, up positive.
    pub const SEAT_BOUNCE: Dof = Dof(3);

    /// Road wheel `station` (0-based, paper order).
    pub const fn wheel(station: usize) -> Dof {
        Dof(FIRST_WHEEL + station)
    }

    /// The coordinate at index `index` of `q`.
    pub const fn from_index(index: usize) -> Dof {
        Dof(index)
    }

    /// Index of the coordinate in `q` (and row of M, C, K).
    pub const fn index(self) -> usize {
        self.0
    }

    /// The station whose wheel this is, `None` for hull and seat.
    pub const fn station(self) -> Option<usize> {
        if self.0 >= FIRST_WHEEL {
            Some(self.0 - FIRST_WHEEL)
        } else {
            None
        }
    }

    /// Whether the coordinate is an angle (rad) rather than a length (m).
    pub const fn is_rotation(self) -> bool {
        self.0 == HULL_PITCH || self.0 == HULL_ROLL
    }
}

/// Index of [`Dof::HULL_BOUNCE`] in `q`.
pub const HULL_BOUNCE: usize = Dof::HULL_BOUNCE.index();
/// Index of [`Dof::HULL_PITCH`] in `q`.
pub const HULL_PITCH: usize = Dof::HULL_PITCH.index();
/// Index of [`Dof::HULL_ROLL`] in `q`.
pub const HULL_ROLL: usize = Dof::HULL_ROLL.index();
/// Index of [`Dof::SEAT_BOUNCE`] in `q`.
pub const SEAT_BOUNCE: usize = Dof::SEAT_BOUNCE.index();
/// Index of the first road-wheel DOF; wheel `i` (0-based station index) is `FIRST_WHEEL + i`.
pub const FIRST_WHEEL: usize = 4;

/// Index in `q` of road wheel `station` (0-based, paper order): [`Dof::wheel`].
pub const fn wheel(station: usize) -> usize {
    FIRST_WHEEL + station
}

/// Machine name of a DOF: `hull_bounce`, `hull_pitch`, `hull_roll`,
/// `seat_bounce`, `wheel_L1` … (`station_names` in paper order).
pub fn dof_id(dof: usize, station_names: &[String]) -> String {
    match dof {
        HULL_BOUNCE => "hull_bounce".into(),
        HULL_PITCH => "hull_pitch".into(),
        HULL_ROLL => "hull_roll".into(),
        SEAT_BOUNCE => "seat_bounce".into(),
        d => format!("wheel_{}", station_names[d - FIRST_WHEEL]),
    }
}

/// Human name of the motion of a DOF: `hull bounce`, `wheel L3 bounce`, ….
pub fn dof_motion_name(dof: usize, station_names: &[String]) -> String {
    match dof {
        HULL_BOUNCE => "hull bounce".into(),
        HULL_PITCH => "hull pitch".into(),
        HULL_ROLL => "hull roll".into(),
        SEAT_BOUNCE => "seat bounce".into(),
        d => format!("wheel {} bounce", station_names[d - FIRST_WHEEL]),
    }
}

/// Unit of a DOF coordinate: `m` or `rad`.
pub fn dof_unit(dof: usize) -> &'static str {
    if Dof::from_index(dof).is_rotation() {
        "rad"
    } else {
        "m"
    }
}

/// Vehicle side. Left is `y > 0` (z up, x forward).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Left track, `y > 0`.
    Left,
    /// Right track, `y < 0`.
    Right,
}

impl Side {
    /// `"left"` or `"right"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}
