//! Degrees of freedom of the 2N + 4 model (docs/model.md §1), in their fixed order
//! `q = [Z_h, θ, φ, Z_s, z_1 … z_2N]`.
//!
//! [`Dof`] names a coordinate everywhere in the public API (element
//! couplings, outputs, modes, paper targets). Vectors over the DOFs (`q`,
//! mode shapes, energy shares) and the rows of M, C, K stay plain slices,
//! indexed by [`Dof::index`]; [`crate::Model::dofs`] lists a model's DOFs.

use serde::Serialize;

/// Number of hull and seat DOFs before the first road wheel in `q`.
const FIRST_WHEEL: usize = 4;

/// One coordinate of `q`: a hull motion, the seat, or a road wheel.
///
/// Serialises as its index in `q` (a JSON number); its machine name needs the
/// station names ([`Dof::id`]).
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

    /// Road wheel `station` (0-based, paper order): index `4 + station` of `q`.
    pub const fn wheel(station: usize) -> Dof {
        Dof(FIRST_WHEEL + station)
    }

    /// The coordinate at index `index` of `q`.
    pub const fn from_index(index: usize) -> Dof {
        Dof(index)
    }

    /// Number of DOFs of a model with `n_stations` road-wheel stations:
    /// `n_stations + 4` (2N + 4 for N stations a side).
    pub const fn count(n_stations: usize) -> usize {
        FIRST_WHEEL + n_stations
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

    /// Whether the coordinate is a road wheel's bounce.
    pub const fn is_wheel(self) -> bool {
        self.0 >= FIRST_WHEEL
    }

    /// Whether the coordinate is an angle (rad) rather than a length (m).
    pub const fn is_rotation(self) -> bool {
        self.0 == Dof::HULL_PITCH.0 || self.0 == Dof::HULL_ROLL.0
    }

    /// Machine name: `hull_bounce`, `hull_pitch`, `hull_roll`,
    /// `seat_bounce`, `wheel_L1` … (`station_names` in paper order, as
    /// [`crate::Model::station_names`]).
    ///
    /// # Panics
    /// For a wheel of a station beyond `station_names`.
    pub fn id(self, station_names: &[String]) -> String {
        match self {
            Dof::HULL_BOUNCE => "hull_bounce".into(),
            Dof::HULL_PITCH => "hull_pitch".into(),
            Dof::HULL_ROLL => "hull_roll".into(),
            Dof::SEAT_BOUNCE => "seat_bounce".into(),
            Dof(d) => format!("wheel_{}", station_names[d - FIRST_WHEEL]),
        }
    }

    /// Human name of the motion: `hull bounce`, `seat bounce`, `wheel L3
    /// bounce`, … (`station_names` as for [`Dof::id`]).
    ///
    /// # Panics
    /// For a wheel of a station beyond `station_names`.
    pub fn motion_name(self, station_names: &[String]) -> String {
        match self {
            Dof::HULL_BOUNCE => "hull bounce".into(),
            Dof::HULL_PITCH => "hull pitch".into(),
            Dof::HULL_ROLL => "hull roll".into(),
            Dof::SEAT_BOUNCE => "seat bounce".into(),
            Dof(d) => format!("wheel {} bounce", station_names[d - FIRST_WHEEL]),
        }
    }

    /// The coordinate a user names by its motion (`hull pitch`, `wheel L3
    /// bounce`, as [`Dof::motion_name`]) or its machine name (`hull_pitch`,
    /// `wheel_L3`, as [`Dof::id`]); ASCII case and runs of spaces or
    /// underscores are not significant. `None` when no coordinate of a model
    /// with these `station_names` has that name.
    pub fn parse(name: &str, station_names: &[String]) -> Option<Dof> {
        let key = |s: &str| {
            s.split(|c: char| c.is_whitespace() || c == '_')
                .filter(|w| !w.is_empty())
                .map(str::to_ascii_lowercase)
                .collect::<Vec<_>>()
                .join(" ")
        };
        let wanted = key(name);
        (0..Dof::count(station_names.len()))
            .map(Dof::from_index)
            .find(|d| {
                key(&d.motion_name(station_names)) == wanted || key(&d.id(station_names)) == wanted
            })
    }

    /// SI unit of the coordinate: `rad` for pitch and roll, `m` otherwise.
    pub const fn unit(self) -> &'static str {
        if self.is_rotation() { "rad" } else { "m" }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Vec<String> {
        ["L1", "L2", "R1", "R2"].map(String::from).to_vec()
    }

    #[test]
    fn parse_reads_motion_and_machine_names() {
        let st = names();
        assert_eq!(Dof::parse("hull pitch", &st), Some(Dof::HULL_PITCH));
        assert_eq!(Dof::parse("Hull_Pitch", &st), Some(Dof::HULL_PITCH));
        assert_eq!(Dof::parse("  seat   bounce ", &st), Some(Dof::SEAT_BOUNCE));
        assert_eq!(Dof::parse("wheel R2 bounce", &st), Some(Dof::wheel(3)));
        assert_eq!(Dof::parse("wheel_L1", &st), Some(Dof::wheel(0)));
        assert_eq!(Dof::parse("wheel L3 bounce", &st), None);
        assert_eq!(Dof::parse("hull yaw", &st), None);
        assert_eq!(Dof::parse("", &st), None);
    }

    #[test]
    fn ids_motion_names_and_units_follow_the_order_of_q() {
        let st = names();
        let all: Vec<Dof> = (0..Dof::count(st.len())).map(Dof::from_index).collect();
        let ids: Vec<String> = all.iter().map(|d| d.id(&st)).collect();
        assert_eq!(
            ids,
            [
                "hull_bounce",
                "hull_pitch",
                "hull_roll",
                "seat_bounce",
                "wheel_L1",
                "wheel_L2",
                "wheel_R1",
                "wheel_R2"
            ]
        );
        assert_eq!(Dof::HULL_ROLL.motion_name(&st), "hull roll");
        assert_eq!(Dof::wheel(2).motion_name(&st), "wheel R1 bounce");
        let units: Vec<&str> = all.iter().map(|d| d.unit()).collect();
        assert_eq!(units, ["m", "rad", "rad", "m", "m", "m", "m", "m"]);
    }

    #[test]
    fn a_wheel_knows_its_station_and_hull_and_seat_have_none() {
        for i in 0..5 {
            let w = Dof::wheel(i);
            assert_eq!(w.station(), Some(i));
            assert!(w.is_wheel() && !w.is_rotation());
            assert_eq!(Dof::from_index(w.index()), w);
        }
        for d in [
            Dof::HULL_BOUNCE,
            Dof::HULL_PITCH,
            Dof::HULL_ROLL,
            Dof::SEAT_BOUNCE,
        ] {
            assert_eq!(d.station(), None);
            assert!(!d.is_wheel());
        }
        assert_eq!(Dof::count(12), 16);
    }

    #[test]
    fn serialises_as_its_index_in_q() {
        assert_eq!(serde_json::to_string(&Dof::wheel(2)).unwrap(), "6");
        assert_eq!(serde_json::to_string(&Dof::HULL_PITCH).unwrap(), "1");
    }
}
