//! The linear model as a state-space system, continuous and discretised with
//! a first-order hold (docs/model.md §4.3), for use in other tools.
//!
//! The state is the one the exact linear solver marches, `x = [q; p]` with
//! `p = q̇ − M⁻¹ C_r r` (the road-velocity term of
//! `M q̈ + C q̇ + K q = K_r r + C_r ṙ` is absorbed into the state), and the
//! input is `u = [r; ṙ]`, the road height and its rate under every station:
//!
//! ```text
//! ẋ = A x + B u,   A = [[0, I], [−M⁻¹K, −M⁻¹C]],
//!                  B = [[M⁻¹C_r, 0], [M⁻¹(K_r − C M⁻¹C_r), 0]],
//! y = C x + D u + y₀.
//! ```
//!
//! `ṙ` enters only the outputs (through `q̇ = p + M⁻¹C_r r` it does not
//! enter the state at all; `q̈ = ṗ + M⁻¹C_r ṙ`), so `u₂` must be the time
//! derivative of `u₁` for `y` to be the response of the model. `y₀` holds
//! the static parts of the outputs (a suspension force including its
//! preload): every output is affine in `(x, u)`.
//!
//! With the road linear between samples `t_k = k h` (first-order hold), the
//! block exponential `exp([[A h, B h, 0], [0, 0, I], [0, 0, 0]]) =
//! [[Φ, Γ₁, Γ₂], …]` gives `x_{k+1} = Φ x_k + (Γ₁ − Γ₂) u_k + Γ₂ u_{k+1}`
//! exactly (Franklin, Powell & Workman, *Digital Control of Dynamic
//! Systems*, §6.3.2). In the state `ξ_k = x_k − Γ₂ u_k` this is the proper
//! system `ξ_{k+1} = Φ ξ_k + (Γ₁ − Γ₂ + Φ Γ₂) u_k`,
//! `y_k = C ξ_k + (D + C Γ₂) u_k + y₀`: [`DiscreteStateSpace`].

#![allow(non_snake_case)]

use serde::Serialize;
use thiserror::Error;

use super::Model;
use crate::dof::Dof;
use crate::linalg::{self, LinalgError, Matrix};
use crate::output::{ChannelKind, Output, Term};

/// A named signal of a state-space system (state, input or output).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Signal {
    /// Machine name: `q_hull_bounce`, `road_L1`, `accel_seat`, ….
    pub name: String,
    /// Unit of the signal's values.
    pub unit: &'static str,
    /// What it is.
    pub description: String,
}

/// The continuous linear model `ẋ = A x + B u`, `y = C x + D u + y₀` (see
/// the module documentation for the state and the input).
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// `q_<dof>` (m or rad) for every DOF, then `p_<dof>` (m/s or rad/s).
    pub states: Vec<Signal>,
    /// `road_<station>` (m) for every station, then `road_vel_<station>` (m/s).
    pub inputs: Vec<Signal>,
    /// The outputs chosen, in the order asked for, in SI units (or display
    /// units after [`StateSpace::in_display_units`]).
    pub outputs: Vec<Signal>,
    /// Kind of each output.
    pub output_kinds: Vec<ChannelKind>,
    /// State matrix, 2n × 2n.
    pub A: Matrix,
    /// Input matrix, 2n × 2m (its `ṙ` columns are zero).
    pub B: Matrix,
    /// Output matrix, outputs × 2n.
    pub C: Matrix,
    /// Feedthrough matrix, outputs × 2m.
    pub D: Matrix,
    /// Output offset (static parts), one per output.
    pub y0: Vec<f64>,
}

/// The first-order-hold discretisation of a [`StateSpace`] for step `dt_s`:
/// `ξ_{k+1} = Ad ξ_k + Bd u_k`, `y_k = Cd ξ_k + Dd u_k + y₀`, with
/// `ξ_k = x(t_k) − Γ₂ u_k` (the form of `scipy.signal.cont2discrete(…,
/// method='foh')`).
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteStateSpace {
    /// Step h, s.
    pub dt_s: f64,
    /// `Φ = e^{A h}`.
    pub Ad: Matrix,
    /// `Γ₁ − Γ₂ + Φ Γ₂`.
    pub Bd: Matrix,
    /// `C`.
    pub Cd: Matrix,
    /// `D + C Γ₂`.
    pub Dd: Matrix,
    /// `Γ₂`, 2n × 2m: `x(t_k) = ξ_k + Γ₂ u_k`.
    pub Gamma2: Matrix,
}

/// The blocks of the first-order-hold exponential for one step.
#[derive(Clone, Debug, PartialEq)]
pub struct FohBlocks {
    /// `Φ = e^{A h}`.
    pub phi: Matrix,
    /// `Γ₁ = ∫₀ʰ e^{A τ} dτ B`.
    pub gamma1: Matrix,
    /// `Γ₂ = ∫₀ʰ e^{A τ} (h − τ)/h dτ B`.
    pub gamma2: Matrix,
}

/// Errors of building or discretising a [`StateSpace`].
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StateSpaceError {
    /// No output of the vehicle has this name.
    #[error("no channel `{name}`")]
    UnknownOutput {
        /// The name asked for.
        name: String,
    },
    /// The output is not affine in the state and the input (a 0/1 lift-off
    /// state).
    #[error("channel `{name}` is not linear in the state and the road input (it is a 0/1 state)")]
    NotLinear {
        /// The output's name.
        name: String,
    },
    /// The same output asked for twice.
    #[error("channel `{name}` is asked for twice")]
    Duplicate {
        /// The output's name.
        name: String,
    },
    /// A static displacement vector of the wrong length.
    #[error("the static displacement has {got} entries, the model {want} DOFs")]
    StaticLength {
        /// Entries given.
        got: usize,
        /// DOFs of the model.
        want: usize,
    },
    /// The step is not a positive finite number.
    #[error("dt = {dt_s} s: must be a positive finite number")]
    BadStep {
        /// The step, s.
        dt_s: f64,
    },
    /// The matrix exponential failed.
    #[error("discretisation failed: {0}")]
    Linalg(#[from] LinalgError),
}

/// The default outputs of an export: hull CG and seat accelerations, pitch
/// and roll rates, every suspension force and deflection (`susp_force_*`,
/// `susp_defl_*`), in the order of `all`.
pub fn default_outputs(all: &[Output]) -> Vec<Output> {
    all.iter()
        .filter(|o| {
            matches!(
                o.name.as_str(),
                "accel_hull_cg" | "accel_seat" | "pitch_rate" | "roll_rate"
            ) || o.name.starts_with("susp_force_")
                || o.name.starts_with("susp_defl_")
        })
        .cloned()
        .collect()
}

/// The outputs of `all` named in `names`, in that order.
///
/// # Errors
/// [`StateSpaceError::UnknownOutput`] for a name `all` does not have,
/// [`StateSpaceError::NotLinear`] for an indicator output,
/// [`StateSpaceError::Duplicate`] for a name given twice.
pub fn select_outputs(all: &[Output], names: &[&str]) -> Result<Vec<Output>, StateSpaceError> {
    let mut out: Vec<Output> = Vec::with_capacity(names.len());
    for &name in names {
        let Some(o) = all.iter().find(|o| o.name == name) else {
            return Err(StateSpaceError::UnknownOutput { name: name.into() });
        };
        if !o.is_linear() {
            return Err(StateSpaceError::NotLinear { name: name.into() });
        }
        if out.iter().any(|p| p.name == name) {
            return Err(StateSpaceError::Duplicate { name: name.into() });
        }
        out.push(o.clone());
    }
    Ok(out)
}

/// `A` (2n × 2n) and the road-height columns `B_r` (2n × m) of the model in
/// the state `x = [q; p]`, `p = q̇ − M⁻¹C_r r`:
/// `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`, `B_r = [[M⁻¹C_r], [M⁻¹(K_r − C M⁻¹C_r)]]`
/// (units: 1/s, 1/s²; per m of road: 1/s, 1/s²). What the exact linear
/// solver discretises ([`crate::sim::LinearDiscretization`]).
pub fn p_form(model: &Model) -> (Matrix, Matrix) {
    let n = model.n_dofs();
    let m = model.n_stations();
    let minv: Vec<f64> = model.mass_diag.iter().map(|v| 1.0 / v).collect();
    let mut A = Matrix::zeros(2 * n, 2 * n);
    let mut B = Matrix::zeros(2 * n, m);
    for i in 0..n {
        A[(i, n + i)] = 1.0;
        for j in 0..n {
            A[(n + i, j)] = -minv[i] * model.K[(i, j)];
            A[(n + i, n + j)] = -minv[i] * model.C[(i, j)];
        }
    }
    for i in 0..n {
        for s in 0..m {
            B[(i, s)] = minv[i] * model.C_r[(i, s)];
        }
    }
    for i in 0..n {
        for s in 0..m {
            let mut c_minv_cr = 0.0;
            for j in 0..n {
                c_minv_cr += model.C[(i, j)] * B[(j, s)];
            }
            B[(n + i, s)] = minv[i] * (model.K_r[(i, s)] - c_minv_cr);
        }
    }
    (A, B)
}

/// The first-order-hold blocks `Φ`, `Γ₁`, `Γ₂` of `ẋ = A x + B u` for step
/// `dt_s`: the exponential of `[[A h, B h, 0], [0, 0, I], [0, 0, 0]]`
/// (n + 2m square) read in blocks (module documentation).
///
/// # Errors
/// [`LinalgError`] when `A` is not square, `B` has another number of rows,
/// or the exponential fails.
pub fn first_order_hold(A: &Matrix, B: &Matrix, dt_s: f64) -> Result<FohBlocks, LinalgError> {
    let ns = A.rows();
    let m = B.cols();
    if A.cols() != ns || B.rows() != ns {
        return Err(LinalgError::Dimension(
            "first_order_hold needs a square A and B with as many rows",
        ));
    }
    let size = ns + 2 * m;
    let mut F = Matrix::zeros(size, size);
    for i in 0..ns {
        for j in 0..ns {
            F[(i, j)] = A[(i, j)] * dt_s;
        }
        for s in 0..m {
            F[(i, ns + s)] = B[(i, s)] * dt_s;
        }
    }
    for s in 0..m {
        F[(ns + s, ns + m + s)] = 1.0;
    }
    let E = linalg::expm(&F)?;
    let mut phi = Matrix::zeros(ns, ns);
    let mut gamma1 = Matrix::zeros(ns, m);
    let mut gamma2 = Matrix::zeros(ns, m);
    for i in 0..ns {
        for j in 0..ns {
            phi[(i, j)] = E[(i, j)];
        }
        for s in 0..m {
            gamma1[(i, s)] = E[(i, ns + s)];
            gamma2[(i, s)] = E[(i, ns + m + s)];
        }
    }
    Ok(FohBlocks {
        phi,
        gamma1,
        gamma2,
    })
}

impl StateSpace {
    /// The model's state space with `outputs` (from
    /// [`crate::model::outputs::all`], chosen by [`select_outputs`] or
    /// [`default_outputs`]), whose static parts are taken at the static
    /// displacement `static_q` (from [`crate::statics::solve`]: element
    /// tensions `N₀ = k δ(q₀)`, as the time simulation's).
    ///
    /// Each output term becomes a row of `[C | D]`: `a q_j`; `a q̇_j =
    /// a (p_j + (M⁻¹C_r r)_j)`; `a q̈_j = a (ṗ_j + (M⁻¹C_r ṙ)_j)` with `ṗ`
    /// the row of `[A | B]`; `b r_s`; and an element's `w N = w (k δ + c δ̇)`,
    /// `δ = Σ a_j q_j + b r_s`, with `k`, `c` its linear law's, plus `w N₀`
    /// in `y₀` when the static tension is included.
    ///
    /// # Errors
    /// [`StateSpaceError::NotLinear`] for an indicator output,
    /// [`StateSpaceError::StaticLength`] for a `static_q` of the wrong length.
    pub fn new(
        model: &Model,
        outputs: &[Output],
        static_q: &[f64],
    ) -> Result<Self, StateSpaceError> {
        let n = model.n_dofs();
        let m = model.n_stations();
        if static_q.len() != n {
            return Err(StateSpaceError::StaticLength {
                got: static_q.len(),
                want: n,
            });
        }
        let (A, B_r) = p_form(model);
        let mut B = Matrix::zeros(2 * n, 2 * m);
        for i in 0..2 * n {
            for s in 0..m {
                B[(i, s)] = B_r[(i, s)];
            }
        }
        let minv_cr = |j: usize, s: usize| model.C_r[(j, s)] / model.mass_diag[j];
        let mut C = Matrix::zeros(outputs.len(), 2 * n);
        let mut D = Matrix::zeros(outputs.len(), 2 * m);
        let mut y0 = vec![0.0; outputs.len()];
        for (o, out) in outputs.iter().enumerate() {
            if !out.is_linear() {
                return Err(StateSpaceError::NotLinear {
                    name: out.name.clone(),
                });
            }
            y0[o] = out.constant.unwrap_or(0.0);
            for t in &out.terms {
                match *t {
                    Term::Q(j, a) => C[(o, j.index())] += a,
                    Term::Qd(j, a) => {
                        let j = j.index();
                        C[(o, n + j)] += a;
                        for s in 0..m {
                            D[(o, s)] += a * minv_cr(j, s);
                        }
                    }
                    Term::Qdd(j, a) => {
                        let j = j.index();
                        for c in 0..2 * n {
                            C[(o, c)] += a * A[(n + j, c)];
                        }
                        for s in 0..m {
                            D[(o, s)] += a * B_r[(n + j, s)];
                            D[(o, m + s)] += a * minv_cr(j, s);
                        }
                    }
                    Term::Road(s, b) => D[(o, s)] += b,
                    Term::Force {
                        element,
                        weight,
                        with_static,
                    } => {
                        let e = &model.elements[element];
                        let (k, c) = crate::elements::ForceLaw::linear(&e.force_law());
                        for &(j, a) in e.couplings().as_slice() {
                            let j = j.index();
                            C[(o, j)] += weight * k * a;
                            C[(o, n + j)] += weight * c * a;
                            for s in 0..m {
                                D[(o, s)] += weight * c * a * minv_cr(j, s);
                            }
                        }
                        if let Some((s, b)) = e.road() {
                            D[(o, s)] += weight * k * b;
                            D[(o, m + s)] += weight * c * b;
                        }
                        if with_static {
                            y0[o] += weight * e.static_tension_n(static_q);
                        }
                    }
                }
            }
        }
        Ok(Self {
            states: state_signals(model),
            inputs: input_signals(model),
            outputs: outputs
                .iter()
                .map(|o| Signal {
                    name: o.name.clone(),
                    unit: o.kind.unit(),
                    description: o.description.clone(),
                })
                .collect(),
            output_kinds: outputs.iter().map(|o| o.kind).collect(),
            A,
            B,
            C,
            D,
            y0,
        })
    }

    /// The same system with every output in its display unit
    /// ([`ChannelKind::display_unit`]: angular rates in deg/s, as
    /// `trackride simulate` writes them): rows of `C`, `D` and `y₀` times
    /// [`ChannelKind::display_scale`].
    pub fn in_display_units(mut self) -> Self {
        for (o, kind) in self.output_kinds.iter().enumerate() {
            let s = kind.display_scale();
            self.outputs[o].unit = kind.display_unit();
            if s == 1.0 {
                continue;
            }
            for c in 0..self.C.cols() {
                self.C[(o, c)] *= s;
            }
            for c in 0..self.D.cols() {
                self.D[(o, c)] *= s;
            }
            self.y0[o] *= s;
        }
        self
    }

    /// The exact first-order-hold discretisation for step `dt_s` (module
    /// documentation). The exponential is taken over the road-height
    /// columns of `B` only, as the time simulation's
    /// ([`crate::sim::LinearDiscretization`]); the `ṙ` columns of `B` are
    /// zero, so theirs of `Γ₁`, `Γ₂` are too.
    ///
    /// # Errors
    /// [`StateSpaceError::BadStep`] for a step that is not positive and
    /// finite; [`StateSpaceError::Linalg`] when the exponential fails.
    pub fn discretize(&self, dt_s: f64) -> Result<DiscreteStateSpace, StateSpaceError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(StateSpaceError::BadStep { dt_s });
        }
        let ns = self.A.rows();
        let m = self.B.cols() / 2;
        let mut B_r = Matrix::zeros(ns, m);
        for i in 0..ns {
            for s in 0..m {
                B_r[(i, s)] = self.B[(i, s)];
            }
        }
        let foh = first_order_hold(&self.A, &B_r, dt_s)?;
        let mut gamma2 = Matrix::zeros(ns, 2 * m);
        let mut Bd = Matrix::zeros(ns, 2 * m);
        let phi_g2 = foh.phi.matmul(&foh.gamma2);
        for i in 0..ns {
            for s in 0..m {
                gamma2[(i, s)] = foh.gamma2[(i, s)];
                Bd[(i, s)] = foh.gamma1[(i, s)] - foh.gamma2[(i, s)] + phi_g2[(i, s)];
            }
        }
        let c_g2 = self.C.matmul(&gamma2);
        let mut Dd = self.D.clone();
        for o in 0..Dd.rows() {
            for c in 0..2 * m {
                Dd[(o, c)] += c_g2[(o, c)];
            }
        }
        Ok(DiscreteStateSpace {
            dt_s,
            Ad: foh.phi,
            Bd,
            Cd: self.C.clone(),
            Dd,
            Gamma2: gamma2,
        })
    }

    /// `y = C x + D u + y₀` for state `x` and input `u`.
    pub fn output(&self, x: &[f64], u: &[f64]) -> Vec<f64> {
        let cx = self.C.mul_vec(x);
        let du = self.D.mul_vec(u);
        (0..self.y0.len())
            .map(|o| cx[o] + du[o] + self.y0[o])
            .collect()
    }
}

/// `q_<dof>` then `p_<dof>` for every DOF of `model`.
fn state_signals(model: &Model) -> Vec<Signal> {
    let names = &model.station_names;
    let mut states = Vec::with_capacity(2 * model.n_dofs());
    for d in model.dofs() {
        states.push(Signal {
            name: format!("q_{}", d.id(names)),
            unit: d.unit(),
            description: format!("{} from static", d.motion_name(names)),
        });
    }
    for d in model.dofs() {
        let i = d.index();
        let damped_road = (0..model.n_stations()).any(|s| model.C_r[(i, s)] != 0.0);
        let description = if damped_road {
            format!(
                "{} rate less M⁻¹C_r r (the ground damping's share of the road height)",
                d.motion_name(names)
            )
        } else {
            format!("{} rate", d.motion_name(names))
        };
        states.push(Signal {
            name: format!("p_{}", d.id(names)),
            unit: rate_unit(d),
            description,
        });
    }
    states
}

/// `m/s` or `rad/s`.
fn rate_unit(d: Dof) -> &'static str {
    if d.is_rotation() { "rad/s" } else { "m/s" }
}

/// `road_<station>` then `road_vel_<station>` for every station.
fn input_signals(model: &Model) -> Vec<Signal> {
    let mut inputs = Vec::with_capacity(2 * model.n_stations());
    for s in &model.station_names {
        inputs.push(Signal {
            name: format!("road_{s}"),
            unit: "m",
            description: format!("road height under station {s}"),
        });
    }
    for s in &model.station_names {
        inputs.push(Signal {
            name: format!("road_vel_{s}"),
            unit: "m/s",
            description: format!("rate of the road height under station {s} (its time derivative)"),
        });
    }
    inputs
}
