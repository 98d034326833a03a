//! The vehicle one communication step at a time, for a co-simulation master
//! (the FMI 3.0 FMU of `trackride-fmu`): the state is held between calls, the
//! inputs are given at the start of each step.
//!
//! Inputs over a step `[t_k, t_k + h]`, `τ = t − t_k`:
//!
//! ```text
//! r(t) = r_k + ṙ_k τ          (road height under each station, m)
//! ṙ(t) = ṙ_k                  (road velocity, m/s)
//! f(t) = f_k                  (force in each suspension unit, N, compression positive)
//! ```
//!
//! With `ṙ_k = (r_{k+1} − r_k) / h` this is exactly the first-order hold of
//! [`super::simulate`]. The linear solver steps the exact discretisation of
//! docs/model.md §4.3 with the unit forces held (zero-order hold),
//! `x_{k+1} = Φ x_k + (Γ₁ − Γ₂) r_k + Γ₂ r_{k+1} + Γ_f f_k`, `x = [q, p]`,
//! `p = q̇ − M⁻¹ C_r r` (one discretisation kept per step size); the
//! nonlinear solver runs the adaptive Dormand–Prince solver of
//! [`super::nonlinear`] inside the step, force-law switches located.
//! Between steps the stepper keeps `[q, q̇]`, so a road set at a step start
//! that differs from the previous step's extrapolation moves no velocity.

#![allow(non_snake_case)]

use super::forces::{ForceModel, Kinematics, NonlinearOptions};
use super::linear::LinearDiscretization;
use super::nonlinear::{self, RoadSource, StepStats, Tolerances};
use super::{SimError, Solver, check_tolerances, stall_error};
use crate::linalg::{self, Matrix};
use crate::model::Model;
use crate::model::outputs::{self, Output, Term};
use crate::statics;
use crate::vehicle::Vehicle;

/// Step sizes whose discretisation the linear stepper keeps (a master with
/// a variable step rarely uses more than a few).
pub const CACHED_STEPS: usize = 4;

/// Largest communication step accepted, s (a step longer than a day is a
/// mistake in the master's units, not a simulation).
pub const MAX_STEP_S: f64 = 86_400.0;

/// The channels a co-simulation gives by default: the hull CG and seat
/// accelerations, the pitch and roll rates, every suspension force and
/// deflection (names as [`super::available_channels`] lists them).
pub fn default_channels(vehicle: &Vehicle) -> Vec<String> {
    let model = Model::from_vehicle(vehicle);
    outputs::all(vehicle, &model)
        .into_iter()
        .map(|o| o.name)
        .filter(|n| {
            matches!(
                n.as_str(),
                "accel_hull_cg" | "accel_seat" | "pitch_rate" | "roll_rate"
            ) || n.starts_with("susp_force_")
                || n.starts_with("susp_defl_")
        })
        .collect()
}

/// The discretisation of one step size `h`: the road part of
/// [`LinearDiscretization`] and `Γ_f = ∫₀ʰ e^{Aτ} dτ B_f` (2n × m,
/// column-major) for the unit forces, `B_f = [0; M⁻¹ G]`, column s of `G`
/// holding the couplings `a_j` of station s's suspension unit.
#[derive(Clone, Debug)]
struct HeldStep {
    disc: LinearDiscretization,
    gamma_f: Vec<f64>,
}

impl HeldStep {
    /// Discretise `model` (compiled as `fm`) for step `h_s`.
    fn new(model: &Model, fm: &ForceModel, h_s: f64) -> Result<Self, SimError> {
        let disc = LinearDiscretization::new(model, h_s)?;
        let n = model.n_dofs();
        let m = model.n_stations();
        let ns = 2 * n;
        // exp([[A h, B_f h], [0, 0]]) = [[Φ, Γ_f], [0, I]].
        let mut F = Matrix::zeros(ns + m, ns + m);
        for i in 0..n {
            let w = 1.0 / model.mass_diag[i];
            F[(i, n + i)] = h_s;
            for j in 0..n {
                F[(n + i, j)] = -w * model.K[(i, j)] * h_s;
                F[(n + i, n + j)] = -w * model.C[(i, j)] * h_s;
            }
        }
        for (s, &element) in fm.suspension_of.iter().enumerate() {
            if element == usize::MAX {
                continue;
            }
            for &(j, a) in model.elements[element].couplings().as_slice() {
                let j = j.index();
                F[(n + j, ns + s)] += a / model.mass_diag[j] * h_s;
            }
        }
        let E = linalg::expm(&F)?;
        let mut gamma_f = vec![0.0; ns * m];
        for s in 0..m {
            for i in 0..ns {
                gamma_f[s * ns + i] = E[(i, ns + s)];
            }
        }
        Ok(Self { disc, gamma_f })
    }
}

/// How the stepper advances.
#[derive(Clone, Debug)]
enum Advance {
    /// Exact discretisation, the most recently used step sizes first.
    Linear(Vec<HeldStep>),
    /// The adaptive solver.
    Nonlinear {
        options: NonlinearOptions,
        tolerances: Tolerances,
    },
}

/// A vehicle in motion, advanced one communication step at a time.
#[derive(Clone, Debug)]
pub struct Stepper {
    model: Model,
    fm: ForceModel,
    /// The channels given, in output order.
    outputs: Vec<Output>,
    advance: Advance,
    t_s: f64,
    /// DOF displacements from static equilibrium (m, rad).
    q: Vec<f64>,
    /// DOF velocities (m/s, rad/s).
    qd: Vec<f64>,
    /// Road heights under the stations now, m.
    r: Vec<f64>,
    /// Road velocities, m/s.
    rd: Vec<f64>,
    /// Force in each station's suspension unit, N, compression positive.
    unit_force_n: Vec<f64>,
    stats: StepStats,
    scratch: Scratch,
}

/// Buffers of the linear step: the state `x = [q, p]` before and after,
/// the concatenation `[x, r_k, r_{k+1}]` and `r_{k+1}`.
#[derive(Clone, Debug)]
struct Scratch {
    x: Vec<f64>,
    x_next: Vec<f64>,
    work: Vec<f64>,
    r_next: Vec<f64>,
}

impl Stepper {
    /// Prepare `vehicle` (assembled as `model`) at rest in static
    /// equilibrium at `t = 0`, every input zero, giving the channels named
    /// in `channels` (see [`super::available_channels`]) or
    /// [`default_channels`] when `None`.
    ///
    /// # Errors
    /// [`SimError::BadSetting`] for an unknown channel name or tolerances
    /// out of range (positive and finite, `rtol ≥` [`super::MIN_RTOL`],
    /// `h_max ≥` [`super::MIN_H_MAX_S`]); [`SimError::Static`] when the vehicle has no static
    /// equilibrium.
    pub fn new(
        vehicle: &Vehicle,
        model: &Model,
        solver: Solver,
        channels: Option<&[&str]>,
    ) -> Result<Self, SimError> {
        let all = outputs::all(vehicle, model);
        let names: Vec<String> = match channels {
            Some(c) => c.iter().map(|s| s.to_string()).collect(),
            None => default_channels(vehicle),
        };
        if let Some(bad) = names.iter().find(|n| !all.iter().any(|o| &o.name == *n)) {
            return Err(SimError::BadSetting {
                name: "channels",
                value: f64::NAN,
                reason: format!("no channel called {bad:?}"),
            });
        }
        let outputs = all
            .into_iter()
            .filter(|o| names.contains(&o.name))
            .collect();
        let advance = match solver {
            Solver::Linear => Advance::Linear(Vec::new()),
            // Inside a communication step the adaptive solver runs whatever
            // the method: a step's inputs are set by the master.
            Solver::Nonlinear {
                options,
                tolerances,
                ..
            } => {
                check_tolerances(tolerances)?;
                Advance::Nonlinear {
                    options,
                    tolerances,
                }
            }
        };
        let st = statics::solve(vehicle, model)?;
        let fm = ForceModel::new(model, &st);
        let (n, m) = (model.n_dofs(), model.n_stations());
        Ok(Self {
            model: model.clone(),
            fm,
            outputs,
            advance,
            t_s: 0.0,
            q: vec![0.0; n],
            qd: vec![0.0; n],
            r: vec![0.0; m],
            rd: vec![0.0; m],
            unit_force_n: vec![0.0; m],
            stats: StepStats::default(),
            scratch: Scratch {
                x: vec![0.0; 2 * n],
                x_next: vec![0.0; 2 * n],
                work: vec![0.0; 2 * n + 2 * m],
                r_next: vec![0.0; m],
            },
        })
    }

    /// Back to rest in static equilibrium at `t0_s`, every input zero (the
    /// discretisations are kept).
    pub fn reset(&mut self, t0_s: f64) {
        self.t_s = t0_s;
        for v in [
            &mut self.q,
            &mut self.qd,
            &mut self.r,
            &mut self.rd,
            &mut self.unit_force_n,
        ] {
            v.fill(0.0);
        }
        self.stats = StepStats::default();
    }

    /// Current time, s.
    pub fn time_s(&self) -> f64 {
        self.t_s
    }

    /// Number of stations (entries of each input vector).
    pub fn n_stations(&self) -> usize {
        self.r.len()
    }

    /// The channels given, in order ([`Stepper::outputs_into`]'s order).
    pub fn outputs(&self) -> &[Output] {
        &self.outputs
    }

    /// Step statistics of the nonlinear solver summed over every step since
    /// the start or the last [`Stepper::reset`] (zero for the linear solver).
    pub fn stats(&self) -> StepStats {
        self.stats
    }

    /// Road heights (m) under the stations now.
    pub fn road_heights_m(&mut self) -> &mut [f64] {
        &mut self.r
    }

    /// Road velocities (m/s) under the stations now, held over the next step.
    pub fn road_velocities_mps(&mut self) -> &mut [f64] {
        &mut self.rd
    }

    /// Forces in the suspension units (N, compression positive, as
    /// `susp_force_*`), held over the next step.
    pub fn unit_forces_n(&mut self) -> &mut [f64] {
        &mut self.unit_force_n
    }

    /// Advance by `h_s` with the inputs set now: afterwards the time is
    /// `t + h_s` and the road heights are `r + ṙ h_s` (the velocities and
    /// forces are kept).
    ///
    /// # Errors
    /// [`SimError::BadSetting`] for a step not positive and finite or
    /// above [`MAX_STEP_S`], or a non-finite input; [`SimError::Linalg`]
    /// when a discretisation fails; [`SimError::TooStiff`] or
    /// [`SimError::Incomplete`] when the nonlinear solver cannot finish the
    /// step (a law too fast or chattering, its step collapsed or its step
    /// budget ran out, as in [`super::Simulator::run`]). On error the state
    /// and the time are unchanged.
    pub fn advance(&mut self, h_s: f64) -> Result<(), SimError> {
        if !(h_s.is_finite() && h_s > 0.0 && h_s <= MAX_STEP_S) {
            return Err(SimError::BadSetting {
                name: "step_s",
                value: h_s,
                reason: format!("must be positive, finite and at most {MAX_STEP_S} s"),
            });
        }
        for (name, v) in [
            ("road_heights_m", &self.r),
            ("road_velocities_mps", &self.rd),
            ("unit_forces_n", &self.unit_force_n),
        ] {
            if let Some(&bad) = v.iter().find(|x| !x.is_finite()) {
                return Err(SimError::BadSetting {
                    name,
                    value: bad,
                    reason: "must be finite".into(),
                });
            }
        }
        match &self.advance {
            Advance::Linear(_) => self.advance_linear(h_s)?,
            &Advance::Nonlinear {
                options,
                tolerances,
            } => self.advance_nonlinear(h_s, options, tolerances)?,
        }
        for (r, &rd) in self.r.iter_mut().zip(&self.rd) {
            *r += rd * h_s;
        }
        self.t_s += h_s;
        Ok(())
    }

    /// Put the held step for `h_s` first in the cache: found there (the
    /// others move down) or discretised now (the least recently used one
    /// dropped when the cache is full).
    fn prepare_held_step(&mut self, h_s: f64) -> Result<(), SimError> {
        let Advance::Linear(cache) = &mut self.advance else {
            unreachable!("called by the linear advance only");
        };
        match cache
            .iter()
            .position(|c| c.disc.dt_s.to_bits() == h_s.to_bits())
        {
            Some(i) => cache[..=i].rotate_right(1),
            None => {
                let step = HeldStep::new(&self.model, &self.fm, h_s)?;
                cache.truncate(CACHED_STEPS - 1);
                cache.insert(0, step);
            }
        }
        Ok(())
    }

    /// One exact step: `[q, q̇] → x = [q, p] → Φ x + (Γ₁ − Γ₂) r_k + Γ₂
    /// r_{k+1} + Γ_f f → [q, q̇]`, `r_{k+1} = r_k + ṙ_k h`.
    fn advance_linear(&mut self, h_s: f64) -> Result<(), SimError> {
        self.prepare_held_step(h_s)?;
        let Advance::Linear(cache) = &self.advance else {
            unreachable!("called by the linear advance only");
        };
        let step = &cache[0];
        let n = self.q.len();
        let Scratch {
            x,
            x_next,
            work,
            r_next,
        } = &mut self.scratch;
        for ((r1, &r0), &rd) in r_next.iter_mut().zip(&self.r).zip(&self.rd) {
            *r1 = r0 + rd * h_s;
        }
        x[..n].copy_from_slice(&self.q);
        x[n..].copy_from_slice(&self.qd);
        for &(i, s, v) in step.disc.minv_cr() {
            x[n + i] -= v * self.r[s];
        }
        step.disc.step(x, &self.r, r_next, work, x_next);
        for (s, &f) in self.unit_force_n.iter().enumerate() {
            if f != 0.0 {
                let col = &step.gamma_f[s * 2 * n..(s + 1) * 2 * n];
                for (xi, &g) in x_next.iter_mut().zip(col) {
                    *xi += g * f;
                }
            }
        }
        step.disc
            .q_and_qd(x_next, r_next, &mut self.q, &mut self.qd);
        Ok(())
    }

    /// One step of the adaptive solver from `[q, q̇]` over `[t, t + h]`
    /// with the road held linear, no slope break inside.
    fn advance_nonlinear(
        &mut self,
        h_s: f64,
        options: NonlinearOptions,
        tolerances: Tolerances,
    ) -> Result<(), SimError> {
        let n = self.q.len();
        let t0 = self.t_s;
        let road = RoadSource::Held {
            t0_s: t0,
            r0: self.r.clone(),
            rd0: self.rd.clone(),
        };
        let mut sys = nonlinear::System::with_source(&self.fm, road, self.r.len(), options);
        if self.unit_force_n.iter().any(|&f| f != 0.0) {
            sys.unit_forces_n = self.unit_force_n.clone();
        }
        let y0 = [self.q.as_slice(), self.qd.as_slice()].concat();
        let mut y_end = None;
        let result =
            nonlinear::integrate_from(&mut sys, tolerances, (t0, &y0), t0 + h_s, h_s, 2, &[], {
                let y_end = &mut y_end;
                let mut first = true;
                move |_, _, y: &[f64]| {
                    if first {
                        first = false;
                    } else {
                        *y_end = Some(y.to_vec());
                    }
                }
            });
        let stats =
            result.map_err(|stall| stall_error(&self.fm, options, &stall, t0 + h_s, 0, 1))?;
        let Some(y) = y_end else {
            return Err(SimError::Incomplete {
                t_reached_s: t0,
                samples: 0,
                wanted: 1,
            });
        };
        self.q.copy_from_slice(&y[..n]);
        self.qd.copy_from_slice(&y[n..]);
        let s = &mut self.stats;
        s.accepted += stats.accepted;
        s.rejected += stats.rejected;
        s.events += stats.events;
        s.rhs_evals += stats.rhs_evals;
        s.h_max_s = s.h_max_s.max(stats.h_max_s);
        s.h_min_s = if s.h_min_s == 0.0 {
            stats.h_min_s
        } else {
            s.h_min_s.min(stats.h_min_s)
        };
        Ok(())
    }

    /// The channels now (in [`Stepper::outputs`]' order, SI units), from
    /// the state and the inputs set now: each [`Output`]'s sum of its
    /// terms, with `q̈` and the element tensions of the solver's force laws
    /// (linear, or the nonlinear options) and the unit forces. `out` has
    /// one entry per channel.
    pub fn outputs_into(&self, out: &mut [f64]) {
        let n = self.q.len();
        let opts = match self.advance {
            Advance::Linear(_) => NonlinearOptions::NONE,
            Advance::Nonlinear { options, .. } => options,
        };
        let mut qdd = vec![0.0; n];
        let mut tension = vec![0.0; self.fm.n_elements()];
        let s = Kinematics {
            q: &self.q,
            qd: &self.qd,
            r: &self.r,
            rd: &self.rd,
        };
        self.fm.eval(opts, s, &mut tension, &mut qdd);
        self.fm
            .add_unit_forces(&self.unit_force_n, &mut tension, &mut qdd);
        for (o, v) in self.outputs.iter().zip(out.iter_mut()) {
            let mut acc = o.constant;
            for t in &o.terms {
                let x = match *t {
                    Term::Q(j, a) => a * self.q[j.index()],
                    Term::Qd(j, a) => a * self.qd[j.index()],
                    Term::Qdd(j, a) => a * qdd[j.index()],
                    Term::Road(s, b) => b * self.r[s],
                    Term::Force {
                        element,
                        weight,
                        with_static,
                    } => {
                        let n0 = if with_static {
                            self.fm.n0[element]
                        } else {
                            0.0
                        };
                        weight * (n0 + tension[element])
                    }
                };
                acc = Some(acc.map_or(x, |a| a + x));
            }
            let y = acc.unwrap_or(0.0);
            *v = if o.indicator {
                f64::from(u8::from(y <= 0.0))
            } else {
                y
            };
        }
    }
}
