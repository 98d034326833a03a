//! The FMU's variables and their value references (the index in
//! [`Layout::variables`]), and which inputs each output depends on
//! directly (FMI 3.0 §2.4.8, `ModelStructure`).
//!
//! ```text
//! vr 0          time                 independent, s
//! vr 1, 2       vehicle_name, vehicle_hash   String, local constant
//! vr 3          speed_kmh            Float64 parameter (documentation only)
//! then          road_<st>            m    road height under station st, up positive
//!               road_vel_<st>        m/s  its rate, held over the step
//!               force_<st>           N    additive force in st's suspension unit,
//!                                         compression positive, held over the step
//!               the output channels  SI units (angular rates in rad/s)
//! ```

use trackride::model::Element;
use trackride::model::outputs::{Output, Term};
use trackride::{Model, Vehicle};

/// What a variable is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The independent variable, s.
    Time,
    /// The vehicle's name (String constant).
    VehicleName,
    /// The hash of the vehicle file (String constant).
    VehicleHash,
    /// The speed the road inputs are meant for, km/h (documentation).
    SpeedKmh,
    /// Road height under station `s`, m.
    Road(usize),
    /// Road velocity under station `s`, m/s.
    RoadVelocity(usize),
    /// Additive force in station `s`'s suspension unit, N, compression positive.
    Force(usize),
    /// Output channel `i` of the stepper.
    Output(usize),
}

/// One variable of the model description.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Name, e.g. `road_L1`, `accel_seat`.
    pub name: String,
    /// Its role.
    pub role: Role,
    /// What it is.
    pub description: String,
    /// Unit name in `UnitDefinitions`, none for a dimensionless value or a string.
    pub unit: Option<&'static str>,
}

/// The variables of an FMU, value reference = index.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// In value-reference order.
    pub variables: Vec<Variable>,
    /// Value references of the outputs' direct dependencies on inputs,
    /// ascending, one list per output channel.
    pub dependencies: Vec<Vec<u32>>,
}

impl Layout {
    /// The variables of `vehicle` (assembled as `model`) giving `outputs`.
    pub fn new(vehicle: &Vehicle, model: &Model, outputs: &[Output]) -> Self {
        let mut variables = vec![
            var("time", Role::Time, "simulation time".into(), Some("s")),
            var(
                "vehicle_name",
                Role::VehicleName,
                "the vehicle the FMU was exported with".into(),
                None,
            ),
            var(
                "vehicle_hash",
                Role::VehicleHash,
                "FNV-1a 64 hash of the vehicle file in resources/vehicle.toml".into(),
                None,
            ),
            var(
                "speed_kmh",
                Role::SpeedKmh,
                "the speed the road inputs are meant for (documentation only: the road comes in through road_* and road_vel_*)".into(),
                Some("km/h"),
            ),
        ];
        let stations = &vehicle.stations;
        for (s, st) in stations.iter().enumerate() {
            variables.push(var(
                &format!("road_{}", st.name),
                Role::Road(s),
                format!(
                    "road height under station {} at the step start, up positive (moves on with road_vel_{} over the step)",
                    st.name, st.name
                ),
                Some("m"),
            ));
        }
        for (s, st) in stations.iter().enumerate() {
            variables.push(var(
                &format!("road_vel_{}", st.name),
                Role::RoadVelocity(s),
                format!(
                    "rate of the road height under station {}, held over the step",
                    st.name
                ),
                Some("m/s"),
            ));
        }
        for (s, st) in stations.iter().enumerate() {
            variables.push(var(
                &format!("force_{}", st.name),
                Role::Force(s),
                format!(
                    "force added in the suspension unit of station {} (an actuator or controlled damper), compression positive, held over the step",
                    st.name
                ),
                Some("N"),
            ));
        }
        let first_input = variables
            .iter()
            .position(|v| matches!(v.role, Role::Road(_)))
            .expect("a vehicle has stations");
        let m = stations.len();
        let vr = |role: Role| -> u32 {
            let base = first_input as u32;
            match role {
                Role::Road(s) => base + s as u32,
                Role::RoadVelocity(s) => base + (m + s) as u32,
                Role::Force(s) => base + (2 * m + s) as u32,
                _ => unreachable!("inputs only"),
            }
        };
        let mut dependencies = Vec::with_capacity(outputs.len());
        for (i, o) in outputs.iter().enumerate() {
            variables.push(var(
                &o.name,
                Role::Output(i),
                o.description.clone(),
                unit_of(o),
            ));
            let mut d: Vec<u32> = direct_inputs(model, o).into_iter().map(vr).collect();
            d.sort_unstable();
            d.dedup();
            dependencies.push(d);
        }
        Self {
            variables,
            dependencies,
        }
    }

    /// Value reference of the variable called `name`.
    pub fn value_reference(&self, name: &str) -> Option<u32> {
        self.variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32)
    }
}

fn var(name: &str, role: Role, description: String, unit: Option<&'static str>) -> Variable {
    Variable {
        name: name.to_string(),
        role,
        description,
        unit,
    }
}

/// The unit of an output as [`trackride::sim::ChannelKind::unit`] names it,
/// none for a 0/1 state.
fn unit_of(o: &Output) -> Option<&'static str> {
    match o.kind.unit() {
        "-" => None,
        u => Some(u),
    }
}

/// The inputs `o` reads without passing through the state: its road terms,
/// and through `q̈` and element forces the road height (stiffness) and rate
/// (damping) of every ground contact involved and the added force of every
/// suspension unit involved.
fn direct_inputs(model: &Model, o: &Output) -> Vec<Role> {
    let mut roles = Vec::new();
    let element_inputs = |e: &Element, roles: &mut Vec<Role>| {
        if let Some((s, _)) = e.road() {
            if e.stiffness_n_per_m() != 0.0 {
                roles.push(Role::Road(s));
            }
            if e.damping_n_s_per_m() != 0.0 {
                roles.push(Role::RoadVelocity(s));
            }
        }
        if let Element::Suspension(u) = e {
            roles.push(Role::Force(u.station));
        }
    };
    for t in &o.terms {
        match *t {
            Term::Q(..) | Term::Qd(..) => {}
            Term::Road(s, _) => roles.push(Role::Road(s)),
            Term::Qdd(j, _) => {
                for e in &model.elements {
                    if e.couplings()
                        .as_slice()
                        .iter()
                        .any(|&(d, a)| d == j && a != 0.0)
                    {
                        element_inputs(e, &mut roles);
                    }
                }
            }
            Term::Force { element, .. } => element_inputs(&model.elements[element], &mut roles),
        }
    }
    roles
}
