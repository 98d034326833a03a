//! A belt span under the static track tension T between two wheels of a
//! side, or between an end wheel and the hull-mounted sprocket or idler hub
//! (the `belt` track-tension model, docs/model.md §2): stiffness `T / L` on the
//! span's transverse stretch, linear in every model.
//!
//! A span's stretch is the transverse displacement of its ends in the hull
//! frame: wheel i moves by its suspension travel `z_i − u(x_i, y_i)`, a
//! hull-mounted hub not at all. Measured in the world frame instead, a rigid
//! pitch of the whole vehicle would stretch the spans and the belt (an
//! internal element) would push on the vehicle with a net moment, e.g.
//! holding up a vehicle whose wheels are all behind its CG.

use super::{Couplings, Dof, LinearLaw, hull_point};
use crate::dof::Side;
use crate::output::{ChannelKind, Output, Term};

/// One end of a span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpanEnd<'a> {
    /// 0-based station index of the wheel, or `None` for a hub.
    pub station: Option<usize>,
    /// Name shown in the label (`L2`, `front hub`).
    pub name: &'a str,
    /// x of the wheel or hub, m.
    pub x_m: f64,
    /// y of the wheel (ignored for a hub), m.
    pub y_m: f64,
}

/// A belt span.
#[derive(Clone, Debug, PartialEq)]
pub struct BeltSpan {
    /// Side of the belt.
    pub side: Side,
    /// `belt left L2–L3`, `belt left front hub–L1`.
    pub label: String,
    /// Travel of the front end minus travel of the rear end.
    pub couplings: Couplings,
    /// Span length L, m.
    pub length_m: f64,
    /// Static belt tension T, N.
    pub tension_n: f64,
    /// Names of the front and rear ends (`L2`, `front hub`).
    pub ends: (String, String),
}

impl BeltSpan {
    /// The span of the `side` belt under tension `tension_n` (N) from
    /// `front` to `rear` (at least one of them a wheel).
    pub fn new(side: Side, tension_n: f64, front: SpanEnd<'_>, rear: SpanEnd<'_>) -> Self {
        let label = format!("belt {} {}–{}", side.as_str(), front.name, rear.name);
        let length_m = front.x_m - rear.x_m;
        let couplings = match (front.station, rear.station) {
            // travel(a) − travel(b): hull bounce cancels.
            (Some(a), Some(b)) => Couplings::new(&[
                (Dof::wheel(a), 1.0),
                (Dof::wheel(b), -1.0),
                (Dof::HULL_PITCH, rear.x_m - front.x_m),
                (Dof::HULL_ROLL, rear.y_m - front.y_m),
            ]),
            // A hub does not move in the hull frame: the travel of the wheel.
            (Some(w), None) => Self::travel(w, front),
            (None, Some(w)) => Self::travel(w, rear),
            (None, None) => panic!("a belt span needs a wheel at one end"),
        };
        Self {
            side,
            label,
            couplings,
            length_m,
            tension_n,
            ends: (front.name.to_string(), rear.name.to_string()),
        }
    }

    /// `belt_force_left_L2_L3` (`belt_force_left_front_hub_L1`): the
    /// transverse force `(T / L) δ` of model element `element` (this span),
    /// N, positive when the span is stretched (its front end travels more
    /// than its rear), the static equilibrium's stretch included.
    pub fn force_output(&self, element: usize) -> Output {
        let id = |name: &str| name.replace(' ', "_");
        Output::new(
            format!(
                "belt_force_{}_{}_{}",
                self.side.as_str(),
                id(&self.ends.0),
                id(&self.ends.1)
            ),
            format!(
                "transverse force of the {} (T/L times the difference of the end travels)",
                self.label
            ),
            ChannelKind::Force,
            vec![Term::Force {
                element,
                weight: 1.0,
                with_static: true,
            }],
        )
    }

    /// Suspension travel `z_i − u(x_i, y_i)` of wheel `station` at `end`.
    fn travel(station: usize, end: SpanEnd<'_>) -> Couplings {
        let [b, p, r] = hull_point(end.x_m, end.y_m, 1.0);
        let neg = |(j, a): (Dof, f64)| (j, -a);
        Couplings::new(&[(Dof::wheel(station), 1.0), neg(b), neg(p), neg(r)])
    }

    /// Span stiffness `T / L`, N/m.
    pub fn k_n_per_m(&self) -> f64 {
        self.tension_n / self.length_m
    }

    /// Linear spring of rate `T / L`.
    pub fn force_law(&self) -> LinearLaw {
        LinearLaw {
            k: self.k_n_per_m(),
            c: 0.0,
        }
    }
}
