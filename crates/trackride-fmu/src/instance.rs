//! One FMU instance in safe Rust: the FMI 3.0 co-simulation state machine
//! (§4.2: Instantiated → Initialization Mode → Step Mode → Terminated, and
//! a failed state after an error) over the [`ExportedModel`]'s stepper.
//! Every call returns `Err(message)` for a call the state or the value
//! references do not allow; [`crate::api`] turns it into `fmi3Error` and a
//! logged message.

use std::ffi::CString;

use trackride::sim::stepper::Stepper;

use crate::layout::Role;
use crate::model::ExportedModel;

/// Where the instance is in the FMI state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// After instantiation or reset: start values may be set.
    Instantiated,
    /// Between `fmi3EnterInitializationMode` and `fmi3ExitInitializationMode`.
    Initialization,
    /// Stepping.
    Step,
    /// After `fmi3Terminate`.
    Terminated,
    /// After an error: only getting values, reset and freeing are allowed.
    Failed,
}

impl State {
    fn word(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::Initialization => "Initialization Mode",
            State::Step => "Step Mode",
            State::Terminated => "Terminated",
            State::Failed => "the failed state after an error",
        }
    }
}

/// What `fmi3GetFMUState` saves: everything that moves.
#[derive(Clone, Debug)]
pub struct Snapshot {
    stepper: Stepper,
    speed_kmh: f64,
    state: State,
}

/// An instance.
#[derive(Debug)]
pub struct Instance {
    /// `instanceName`, for messages.
    pub name: String,
    /// Whether debug logging (`logEvents`) is on.
    pub debug: bool,
    model: ExportedModel,
    speed_kmh: f64,
    state: State,
    outputs: Vec<f64>,
    outputs_valid: bool,
    /// The String constants as C strings, by [`Role`]: name, hash.
    strings: [CString; 2],
}

/// Two times that a master's arithmetic may have made differ in the last bits.
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + b.abs())
}

impl Instance {
    /// A new instance of `model`, named `name`.
    pub fn new(name: String, model: ExportedModel) -> Self {
        let c = |s: &str| CString::new(s.replace('\0', "")).expect("no NUL left");
        let strings = [c(&model.vehicle.name), c(&model.vehicle_hash)];
        Self {
            name,
            debug: false,
            speed_kmh: model.config.speed_kmh,
            outputs: vec![0.0; model.stepper.outputs().len()],
            outputs_valid: false,
            state: State::Instantiated,
            strings,
            model,
        }
    }

    /// The state.
    pub fn state(&self) -> State {
        self.state
    }

    /// Enter the failed state (after an error the importer must reset or free).
    pub fn fail(&mut self) {
        self.state = State::Failed;
    }

    /// The exported model.
    pub fn model(&self) -> &ExportedModel {
        &self.model
    }

    fn require(&self, call: &str, allowed: &[State]) -> Result<(), String> {
        if allowed.contains(&self.state) {
            Ok(())
        } else {
            Err(format!("{call} is not allowed in {}", self.state.word()))
        }
    }

    /// `fmi3EnterInitializationMode`: the time starts at `start_time_s`,
    /// the vehicle at rest in static equilibrium, the inputs as set.
    pub fn enter_initialization(&mut self, start_time_s: f64) -> Result<(), String> {
        self.require("fmi3EnterInitializationMode", &[State::Instantiated])?;
        if !start_time_s.is_finite() {
            return Err(format!("startTime = {start_time_s}: must be finite"));
        }
        let st = &mut self.model.stepper;
        let inputs = (
            st.road_heights_m().to_vec(),
            st.road_velocities_mps().to_vec(),
            st.unit_forces_n().to_vec(),
        );
        st.reset(start_time_s);
        st.road_heights_m().copy_from_slice(&inputs.0);
        st.road_velocities_mps().copy_from_slice(&inputs.1);
        st.unit_forces_n().copy_from_slice(&inputs.2);
        self.outputs_valid = false;
        self.state = State::Initialization;
        Ok(())
    }

    /// `fmi3ExitInitializationMode`: on to Step Mode.
    pub fn exit_initialization(&mut self) -> Result<(), String> {
        self.require("fmi3ExitInitializationMode", &[State::Initialization])?;
        self.state = State::Step;
        Ok(())
    }

    /// `fmi3Terminate`.
    pub fn terminate(&mut self) -> Result<(), String> {
        self.require("fmi3Terminate", &[State::Initialization, State::Step])?;
        self.state = State::Terminated;
        Ok(())
    }

    /// `fmi3Reset`: as after instantiation.
    pub fn reset(&mut self) {
        self.model.stepper.reset(0.0);
        self.speed_kmh = self.model.config.speed_kmh;
        self.outputs_valid = false;
        self.state = State::Instantiated;
    }

    /// `fmi3DoStep` from `t_s` by `h_s`: the time after it.
    ///
    /// # Errors
    /// Outside Step Mode, for a communication point other than the
    /// instance's time, or when the step fails (the message says why; the
    /// instance is then failed).
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<f64, String> {
        self.require("fmi3DoStep", &[State::Step])?;
        let now = self.model.stepper.time_s();
        if !same_time(t_s, now) {
            return Err(format!(
                "fmi3DoStep at currentCommunicationPoint = {t_s} s, but the FMU is at {now} s"
            ));
        }
        self.outputs_valid = false;
        if let Err(e) = self.model.stepper.advance(h_s) {
            self.state = State::Failed;
            return Err(format!("fmi3DoStep from {t_s} s by {h_s} s: {e}"));
        }
        Ok(self.model.stepper.time_s())
    }

    /// The solver's step statistics so far, for the debug log.
    pub fn stats_line(&self) -> String {
        let s = self.model.stepper.stats();
        format!(
            "t = {} s; nonlinear solver so far: {} steps accepted, {} rejected, {} switch events",
            self.model.stepper.time_s(),
            s.accepted,
            s.rejected,
            s.events
        )
    }

    fn role(&self, vr: u32) -> Result<Role, String> {
        self.model
            .layout
            .variables
            .get(vr as usize)
            .map(|v| v.role)
            .ok_or_else(|| format!("no variable has value reference {vr}"))
    }

    fn name_of(&self, vr: u32) -> &str {
        &self.model.layout.variables[vr as usize].name
    }

    /// `fmi3GetFloat64`.
    pub fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        check_lengths(vrs.len(), values.len())?;
        for (&vr, v) in vrs.iter().zip(values.iter_mut()) {
            let role = self.role(vr)?;
            let st = &mut self.model.stepper;
            *v = match role {
                Role::Time => st.time_s(),
                Role::SpeedKmh => self.speed_kmh,
                Role::Road(s) => st.road_heights_m()[s],
                Role::RoadVelocity(s) => st.road_velocities_mps()[s],
                Role::Force(s) => st.unit_forces_n()[s],
                Role::Output(i) => {
                    if !self.outputs_valid {
                        st.outputs_into(&mut self.outputs);
                        self.outputs_valid = true;
                    }
                    self.outputs[i]
                }
                Role::VehicleName | Role::VehicleHash => {
                    return Err(format!(
                        "value reference {vr} ({}) is a String, not a Float64",
                        self.name_of(vr)
                    ));
                }
            };
        }
        Ok(())
    }

    /// `fmi3SetFloat64`: inputs in every state but Terminated and failed,
    /// the speed parameter before Step Mode. Nothing is set when a value or
    /// reference is refused.
    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        check_lengths(vrs.len(), values.len())?;
        self.require(
            "fmi3SetFloat64",
            &[State::Instantiated, State::Initialization, State::Step],
        )?;
        for (&vr, &v) in vrs.iter().zip(values) {
            let role = self.role(vr)?;
            let name = self.name_of(vr);
            match role {
                Role::Road(_) | Role::RoadVelocity(_) | Role::Force(_) => {}
                Role::SpeedKmh if self.state != State::Step => {}
                Role::SpeedKmh => {
                    return Err(format!(
                        "{name} is a fixed parameter: set it before fmi3ExitInitializationMode"
                    ));
                }
                _ => return Err(format!("{name} (value reference {vr}) cannot be set")),
            }
            if !v.is_finite() {
                return Err(format!("{name} = {v}: must be finite"));
            }
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            let role = self.role(vr)?;
            let st = &mut self.model.stepper;
            match role {
                Role::Road(s) => st.road_heights_m()[s] = v,
                Role::RoadVelocity(s) => st.road_velocities_mps()[s] = v,
                Role::Force(s) => st.unit_forces_n()[s] = v,
                Role::SpeedKmh => self.speed_kmh = v,
                _ => unreachable!("checked above"),
            }
        }
        self.outputs_valid = false;
        Ok(())
    }

    /// `fmi3GetString`: pointers valid while the instance lives.
    pub fn get_string(
        &self,
        vrs: &[u32],
        values: &mut [*const std::ffi::c_char],
    ) -> Result<(), String> {
        check_lengths(vrs.len(), values.len())?;
        for (&vr, v) in vrs.iter().zip(values.iter_mut()) {
            *v = match self.role(vr)? {
                Role::VehicleName => self.strings[0].as_ptr(),
                Role::VehicleHash => self.strings[1].as_ptr(),
                _ => {
                    return Err(format!(
                        "value reference {vr} ({}) is a Float64, not a String",
                        self.name_of(vr)
                    ));
                }
            };
        }
        Ok(())
    }

    /// `fmi3SetString`: the String variables are constants.
    pub fn set_string(&self, vrs: &[u32]) -> Result<(), String> {
        match vrs.first() {
            None => Ok(()),
            Some(&vr) => {
                self.role(vr)?;
                Err(format!(
                    "{} (value reference {vr}) cannot be set: the vehicle is fixed at export (export another FMU with --vehicle)",
                    self.name_of(vr)
                ))
            }
        }
    }

    /// Direct dependencies of output `vr` on the inputs (value references).
    pub fn dependencies(&self, vr: u32) -> Result<&[u32], String> {
        match self.role(vr)? {
            Role::Output(i) => Ok(&self.model.layout.dependencies[i]),
            _ => Err(format!(
                "{} (value reference {vr}) is not an output: only outputs have dependencies",
                self.name_of(vr)
            )),
        }
    }

    /// `fmi3GetFMUState`.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            stepper: self.model.stepper.clone(),
            speed_kmh: self.speed_kmh,
            state: self.state,
        }
    }

    /// `fmi3SetFMUState`.
    pub fn restore(&mut self, s: &Snapshot) {
        self.model.stepper.clone_from(&s.stepper);
        self.speed_kmh = s.speed_kmh;
        self.state = s.state;
        self.outputs_valid = false;
    }
}

/// FMI 3.0 scalar variables: one value per value reference.
fn check_lengths(n_vr: usize, n_values: usize) -> Result<(), String> {
    if n_vr == n_values {
        Ok(())
    } else {
        Err(format!(
            "nValues = {n_values} for nValueReferences = {n_vr}: every variable is a scalar"
        ))
    }
}
