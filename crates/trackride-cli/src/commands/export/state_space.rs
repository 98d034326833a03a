//! `trackride export state-space`: the linear model's state space
//! ([`trackride::model::state_space`]) as a MATLAB `.mat`, a NumPy `.npz`
//! or JSON, with named states, inputs and outputs, the vehicle's name and
//! hash, and with `--dt-s` its exact first-order-hold discretisation.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use trackride::linalg::Matrix;
use trackride::model::outputs::{self, Output};
use trackride::model::state_space::{
    self, DiscreteStateSpace, Signal, StateSpace, StateSpaceError,
};
use trackride::{Model, Vehicle, statics};

use super::{Format, check_target, choose_format, written_by};
use crate::commands::{VehicleJson, fnv1a_hex, pretty_json};
use crate::formats::{Value, Variable, mat5, npz};
use crate::usage::UsageError;

#[derive(Args, Debug)]
pub struct StateSpaceArgs {
    /// Output file: .mat (MATLAB level 5), .npz (NumPy) or .json; the format
    /// follows the extension unless --format is given.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// File format (mat, npz or json).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Outputs, comma-separated channel names (`trackride channels` lists
    /// them; every channel but the 0/1 lift-off states is linear), or `all`;
    /// default: accel_hull_cg, accel_seat, pitch_rate, roll_rate and every
    /// susp_force_* and susp_defl_*.
    #[arg(long, value_delimiter = ',', value_name = "NAME,...")]
    pub outputs: Vec<String>,
    /// Also write the exact first-order-hold discretisation for this step, s.
    #[arg(long = "dt-s", alias = "dt", value_name = "S", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Replace FILE even when it is not a trackride export.
    #[arg(long)]
    pub force: bool,
}

/// The formats this export writes.
const FORMATS: [Format; 3] = [Format::Mat, Format::Npz, Format::Json];

/// The continuous system, as the files state it.
const CONTINUOUS_FORM: &str = "dx/dt = A x + B u, y = C x + D u + y0. x = [q; p]: q the DOF displacements from static, p = dq/dt - M^-1 C_r r (the state of trackride's exact linear solver). u = [r; dr/dt]: the road heights under the stations, then their rates (dr/dt must be the time derivative of r; it enters only D). y in the units of trackride simulate's channels.csv (angular rates in deg/s); y0 holds the static parts (suspension preloads).";

/// The discrete system, as the files state it.
const DISCRETE_FORM: &str = "xi[k+1] = Ad xi[k] + Bd u[k], y[k] = Cd xi[k] + Dd u[k] + y0 at t[k] = k dt: exact for a road linear between samples (first-order hold); xi[k] = x(t[k]) - Gamma2 u[k] (the form of scipy.signal.cont2discrete(method='foh')).";

/// `trackride export state-space`.
///
/// # Errors
/// [`UsageError`] naming the option for a bad `--out`, `--format` or
/// `--outputs`; the engine's error when the statics or the discretisation
/// fail; an I/O error when the file cannot be written.
pub fn run(vehicle: &Vehicle, text: &str, label: &str, args: &StateSpaceArgs) -> Result<()> {
    let format = choose_format(&args.out, args.format, &FORMATS)?;
    check_target(&args.out, format, args.force)?;
    let model = Model::from_vehicle(vehicle);
    let chosen = chosen_outputs(vehicle, &model, &args.outputs)?;
    let st = statics::solve(vehicle, &model)?;
    let ss = StateSpace::new(&model, &chosen, &st.q)?.in_display_units();
    let discrete = match args.dt {
        Some(dt) => Some(ss.discretize(dt).map_err(|e| match e {
            StateSpaceError::BadStep { .. } => UsageError(format!("--dt-s {dt}: {e}")).into(),
            other => anyhow::Error::from(other),
        })?),
        None => None,
    };
    let vehicle_ref = VehicleJson::new(vehicle, label, text)?;
    let bytes = match format {
        Format::Json => {
            let doc = StateSpaceJson::new(vehicle_ref, &ss, discrete.as_ref());
            let mut s = pretty_json(&doc)?;
            s.push('\n');
            s.into_bytes()
        }
        Format::Mat | Format::Npz => {
            let vars = variables(vehicle, label, text, &ss, discrete.as_ref());
            if format == Format::Mat {
                mat5::write(&format!("Created by: {}", written_by()), &vars)
            } else {
                npz::write(&written_by(), &vars)?
            }
        }
        Format::Csv | Format::Fmu => {
            unreachable!("choose_format refuses csv and fmu for a state space")
        }
    };
    let path = super::write(&args.out, &bytes)?;
    let discretised = discrete
        .as_ref()
        .map(|d| {
            format!(
                ", and its first-order-hold discretisation at dt = {} s",
                d.dt_s
            )
        })
        .unwrap_or_default();
    outln!(
        "wrote {}: the state space of {} ({} states, {} inputs, {} outputs){discretised}",
        path.display(),
        vehicle.name,
        ss.states.len(),
        ss.inputs.len(),
        ss.outputs.len()
    );
    Ok(())
}

/// The outputs `--outputs` names (`all`: every linear channel; none: the
/// default set), refused with the option's name.
fn chosen_outputs(vehicle: &Vehicle, model: &Model, names: &[String]) -> Result<Vec<Output>> {
    let list = outputs::all(vehicle, model);
    let names = crate::args::name_list("--outputs", names)?;
    match names.as_slice() {
        [] => Ok(state_space::default_outputs(&list)),
        ["all"] => Ok(list.into_iter().filter(Output::is_linear).collect()),
        _ => state_space::select_outputs(&list, &names).map_err(|e| {
            let (name, hint) = match &e {
                StateSpaceError::UnknownOutput { name } => (
                    name.as_str(),
                    format!(
                        "; `trackride channels` lists the {} channels of this vehicle",
                        list.len()
                    ),
                ),
                StateSpaceError::NotLinear { name } => (
                    name.as_str(),
                    "; a state space holds linear channels only".to_string(),
                ),
                StateSpaceError::Duplicate { name } => (name.as_str(), String::new()),
                _ => ("", String::new()),
            };
            UsageError(format!("--outputs {name}: {e}{hint}")).into()
        }),
    }
}

/// The variables of a `.mat` or `.npz` export.
fn variables(
    vehicle: &Vehicle,
    label: &str,
    text: &str,
    ss: &StateSpace,
    discrete: Option<&DiscreteStateSpace>,
) -> Vec<Variable> {
    let names = |s: &[Signal]| Value::texts(s.iter().map(|x| x.name.as_str()));
    let units = |s: &[Signal]| Value::texts(s.iter().map(|x| x.unit));
    let descriptions = |s: &[Signal]| Value::texts(s.iter().map(|x| x.description.as_str()));
    let mut vars = vec![
        Variable::new("A", Value::matrix(&ss.A)),
        Variable::new("B", Value::matrix(&ss.B)),
        Variable::new("C", Value::matrix(&ss.C)),
        Variable::new("D", Value::matrix(&ss.D)),
        Variable::new("y0", Value::column(&ss.y0)),
        Variable::new("state_names", names(&ss.states)),
        Variable::new("state_units", units(&ss.states)),
        Variable::new("state_descriptions", descriptions(&ss.states)),
        Variable::new("input_names", names(&ss.inputs)),
        Variable::new("input_units", units(&ss.inputs)),
        Variable::new("input_descriptions", descriptions(&ss.inputs)),
        Variable::new("output_names", names(&ss.outputs)),
        Variable::new("output_units", units(&ss.outputs)),
        Variable::new("output_descriptions", descriptions(&ss.outputs)),
        Variable::new("form", Value::Text(CONTINUOUS_FORM.into())),
        Variable::new("vehicle_name", Value::Text(vehicle.name.clone())),
        Variable::new("vehicle_file", Value::Text(label.into())),
        Variable::new("vehicle_fnv1a64", Value::Text(fnv1a_hex(text.as_bytes()))),
        Variable::new("tool", Value::Text(written_by())),
    ];
    if let Some(d) = discrete {
        vars.extend([
            Variable::new("dt", Value::scalar(d.dt_s)),
            Variable::new("Ad", Value::matrix(&d.Ad)),
            Variable::new("Bd", Value::matrix(&d.Bd)),
            Variable::new("Cd", Value::matrix(&d.Cd)),
            Variable::new("Dd", Value::matrix(&d.Dd)),
            Variable::new("Gamma2", Value::matrix(&d.Gamma2)),
            Variable::new("discrete_form", Value::Text(DISCRETE_FORM.into())),
        ]);
    }
    vars
}

/// The JSON export (keys in alphabetical order, see [`pretty_json`]).
#[derive(Serialize)]
#[allow(non_snake_case)]
struct StateSpaceJson<'a> {
    tool: String,
    vehicle: VehicleJson<'a>,
    form: &'static str,
    states: &'a [Signal],
    inputs: &'a [Signal],
    outputs: &'a [Signal],
    A: Vec<Vec<f64>>,
    B: Vec<Vec<f64>>,
    C: Vec<Vec<f64>>,
    D: Vec<Vec<f64>>,
    y0: &'a [f64],
    #[serde(skip_serializing_if = "Option::is_none")]
    discrete: Option<DiscreteJson>,
}

/// The discretisation in the JSON export.
#[derive(Serialize)]
#[allow(non_snake_case)]
struct DiscreteJson {
    dt_s: f64,
    form: &'static str,
    Ad: Vec<Vec<f64>>,
    Bd: Vec<Vec<f64>>,
    Cd: Vec<Vec<f64>>,
    Dd: Vec<Vec<f64>>,
    Gamma2: Vec<Vec<f64>>,
}

impl<'a> StateSpaceJson<'a> {
    fn new(
        vehicle: VehicleJson<'a>,
        ss: &'a StateSpace,
        discrete: Option<&DiscreteStateSpace>,
    ) -> Self {
        let rows = Matrix::to_rows;
        Self {
            tool: written_by(),
            vehicle,
            form: CONTINUOUS_FORM,
            states: &ss.states,
            inputs: &ss.inputs,
            outputs: &ss.outputs,
            A: rows(&ss.A),
            B: rows(&ss.B),
            C: rows(&ss.C),
            D: rows(&ss.D),
            y0: &ss.y0,
            discrete: discrete.map(|d| DiscreteJson {
                dt_s: d.dt_s,
                form: DISCRETE_FORM,
                Ad: rows(&d.Ad),
                Bd: rows(&d.Bd),
                Cd: rows(&d.Cd),
                Dd: rows(&d.Dd),
                Gamma2: rows(&d.Gamma2),
            }),
        }
    }
}
