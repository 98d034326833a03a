//! The linear 2N + 4 DOF model `M q̈ + C q̇ + K q = K_r r + C_r ṙ` (docs/model.md §2).

#![allow(non_snake_case)]

mod assemble;
pub mod outputs;
pub mod state_space;

/// The DOF numbering, at the crate root ([`crate::dof`]); here for the model's users.
pub use crate::dof;
/// The element types, at the crate root ([`crate::elements`]); here for the model's users.
pub use crate::elements;

pub use dof::Dof;
pub use elements::Element;
pub use outputs::{ChannelKind, Output, Term};
pub use state_space::{DiscreteStateSpace, StateSpace};

use crate::linalg::Matrix;
use crate::vehicle::Vehicle;

/// Assembled system matrices of a vehicle.
///
/// Rows of every matrix are DOFs in the order of [`Model::dof_ids`]; the
/// columns of `K_r` and `C_r` are road inputs at the stations, in the order of
/// [`Model::station_names`].
#[derive(Clone, Debug)]
pub struct Model {
    /// DOF machine names (`hull_bounce`, …, `wheel_L1`, …).
    pub dof_ids: Vec<String>,
    /// Station names in paper order (`L1`…`LN`, `R1`…`RN`).
    pub station_names: Vec<String>,
    /// Diagonal of M: kg for translations, kg·m² for rotations.
    pub mass_diag: Vec<f64>,
    /// Mass matrix M (diagonal).
    pub M: Matrix,
    /// Damping matrix C, N·s/m (rows/cols in DOF units).
    pub C: Matrix,
    /// Stiffness matrix K, N/m.
    pub K: Matrix,
    /// Road displacement input matrix: generalized force per metre of road under each station.
    pub K_r: Matrix,
    /// Road velocity input matrix: generalized force per m/s of road velocity under each station.
    pub C_r: Matrix,
    /// The elements the matrices were assembled from.
    pub elements: Vec<Element>,
    /// Gravity, m/s².
    pub gravity_m_per_s2: f64,
}

impl Model {
    /// Assemble M, C, K, K_r, C_r element by element (docs/model.md §2).
    ///
    /// Every element ([`elements`]) contributes through its relative
    /// coordinate `δ = Σ a_j q_j + b r_s`: `K += k a aᵀ`, `C += c a aᵀ`,
    /// `K_r[:, s] -= k b a`, `C_r[:, s] -= c b a`. No error cases: a validated
    /// [`Vehicle`] always assembles.
    pub fn from_vehicle(vehicle: &Vehicle) -> Self {
        assemble::assemble(vehicle)
    }

    /// Number of DOFs (2N + 4).
    pub fn n_dofs(&self) -> usize {
        self.mass_diag.len()
    }

    /// Every DOF of the model in the order of `q` (and of the rows of the
    /// matrices): hull bounce, pitch, roll, seat bounce, then the road
    /// wheels in the order of [`Model::station_names`].
    pub fn dofs(&self) -> impl Iterator<Item = Dof> + use<> {
        (0..self.n_dofs()).map(Dof::from_index)
    }

    /// Number of road-wheel stations (2N).
    pub fn n_stations(&self) -> usize {
        self.station_names.len()
    }

    /// Gravity load vector: `-m g` on every translational DOF, zero on pitch and roll
    /// (the hull CG is the origin), N.
    pub fn gravity_load(&self) -> Vec<f64> {
        let mut f = vec![0.0; self.n_dofs()];
        for d in self.dofs() {
            if !d.is_rotation() {
                f[d.index()] = -self.mass_diag[d.index()] * self.gravity_m_per_s2;
            }
        }
        f
    }
}
