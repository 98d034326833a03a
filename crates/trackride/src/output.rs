//! The output definition: every signal the model can produce is one
//! [`Output`], a linear combination of the state, the road and element
//! forces, with a unit (docs/model.md §4.4). The time simulation's recorder,
//! the frequency responses ([`crate::transmissibility`]) and the report all
//! read these; [`crate::model::outputs::all`] lists a vehicle's.
//!
//! An [`Output`] is
//! `y = s · (c₀ + Σ a_q q + Σ a_v q̇ + Σ a_a q̈ + Σ b r + Σ w N_e)`, with `N_e`
//! an element's tension (its dynamic part, or static plus dynamic), summed
//! term after term in order starting from the constant `c₀` (or from the
//! first term when there is none), in SI units (angular rates in rad/s).
//! An indicator output is 1 where that sum is not positive and 0 elsewhere
//! (a lifted wheel). What a user sees is [`ChannelKind::display_unit`]: the
//! edges (files, tables, plots) multiply by [`ChannelKind::display_scale`].

use serde::Serialize;

use crate::dof::Dof;

/// Physical kind of an output (selects its unit and metrics at the edges).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ChannelKind {
    /// Vertical acceleration, m/s².
    Acceleration,
    /// Angular rate: rad/s in the engine, written and shown in deg/s
    /// ([`ChannelKind::display_unit`]).
    AngularRate,
    /// Displacement, m.
    Displacement,
    /// Force, N.
    Force,
    /// A 0/1 state.
    State,
}

impl ChannelKind {
    /// SI unit of the engine's values (samples, metrics, spectra, frequency
    /// responses): m/s², rad/s, m, N.
    pub fn unit(self) -> &'static str {
        match self {
            ChannelKind::Acceleration => "m/s^2",
            ChannelKind::AngularRate => "rad/s",
            ChannelKind::Displacement => "m",
            ChannelKind::Force => "N",
            ChannelKind::State => "-",
        }
    }

    /// Unit in which a value is shown to or written for a user: deg/s for an
    /// angular rate, [`ChannelKind::unit`] otherwise.
    pub fn display_unit(self) -> &'static str {
        match self {
            ChannelKind::AngularRate => "deg/s",
            k => k.unit(),
        }
    }

    /// Factor `s` from the SI value to the shown one ([`ChannelKind::display_unit`]):
    /// `180/π` for an angular rate, 1 otherwise. A spectral density scales by `s²`;
    /// a ratio of two channels by `s_out / s_in`.
    pub fn display_scale(self) -> f64 {
        match self {
            ChannelKind::AngularRate => crate::units::rad_to_deg(1.0),
            _ => 1.0,
        }
    }

    /// `x` (SI) in [`ChannelKind::display_unit`]: `s x`.
    pub fn to_display(self, x: f64) -> f64 {
        x * self.display_scale()
    }
}

/// One term of an [`Output`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Term {
    /// `a q_j`.
    Q(Dof, f64),
    /// `a q̇_j`.
    Qd(Dof, f64),
    /// `a q̈_j`.
    Qdd(Dof, f64),
    /// `b r_s`, road height under station `s`.
    Road(usize, f64),
    /// `w (N₀ + N)` of model element `element` (`with_static`), or `w N`.
    Force {
        /// Index into [`crate::Model::elements`].
        element: usize,
        /// Weight w.
        weight: f64,
        /// Whether the static tension N₀ is included.
        with_static: bool,
    },
}

/// One output signal.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Output {
    /// Machine name, e.g. `accel_hull_cg`, `susp_force_L4`.
    pub name: String,
    /// What it measures.
    pub description: String,
    /// Kind (unit and display scale).
    pub kind: ChannelKind,
    /// Constant the sum starts from (static parts are in the force terms).
    pub constant: Option<f64>,
    /// Terms, summed in order.
    pub terms: Vec<Term>,
    /// 1 where the sum is not positive, 0 elsewhere.
    pub indicator: bool,
}

impl Output {
    /// An output of `terms`, summed from the first term.
    pub fn new(name: String, description: String, kind: ChannelKind, terms: Vec<Term>) -> Self {
        Self {
            name,
            description,
            kind,
            constant: None,
            terms,
            indicator: false,
        }
    }

    /// The same output summed from `constant`.
    pub fn starting_at(mut self, constant: f64) -> Self {
        self.constant = Some(constant);
        self
    }

    /// Whether the output is linear in the state and road (not an
    /// indicator), so it has a frequency response (of its dynamic part).
    pub fn is_linear(&self) -> bool {
        !self.indicator
    }
}
