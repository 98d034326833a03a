//! The hydropneumatic (hydrogas) suspension unit: a piston of area A on a
//! gas spring charged to the static pressure p₀ in the volume V₀, as the
//! spring of a suspension station (`spring.hydropneumatic` in a vehicle
//! file), wheel-referred through its motion ratio MR (piston travel per
//! wheel travel, default 1).
//!
//! Nonlinear law, polytropic about the static position: for a wheel
//! compression `c = −δ` (m) the piston moves `x = MR c` and the unit adds
//!
//! ```text
//! F(c) = MR p₀ A [(V₀ / (V₀ − A x))ⁿ − 1] = P [(L / (L − c))ⁿ − 1],
//! P = MR p₀ A (the static load the unit carries, N), L = V₀ / (MR A) (m),
//! ```
//!
//! to the static load (compression positive; the element's tension is
//! `N = −F(−δ)`). The gas volume would vanish at `c = L`: the law holds up
//! to `c = (1 − MIN_VOLUME_FRACTION) L` (the gas at a tenth of its static
//! volume) and continues beyond it along its tangent there, so the force is
//! finite and continuous in value and slope whatever the compression.
//! Validation refuses a unit without travel limits or whose bump travel
//! reaches that point: the bump stop engages first.
//!
//! Linear model: the tangent rate at the static position,
//! `k = dF/dc(0) = n P / L = n p₀ A² MR² / V₀`.

use super::{SpringCharacteristic, SpringCurveLaw, SpringParameter};
use crate::input::Quantity;

/// Smallest gas volume the polytropic law is followed to, as a fraction of V₀.
pub const MIN_VOLUME_FRACTION: f64 = 0.1;

/// Largest relative difference between the unit's static load `p₀ A MR`
/// and the static suspension load of its station before `vehicle check` warns.
pub const STATIC_LOAD_TOLERANCE: f64 = 0.10;

/// A hydropneumatic unit's parameters, as validated from the file.
#[derive(Clone, Debug, PartialEq)]
pub struct Hydropneumatic {
    /// Piston area A, m².
    pub piston_area_m2: Quantity,
    /// Gas volume at the static position V₀, m³.
    pub static_gas_volume_m3: Quantity,
    /// Gas pressure at the static position p₀, Pa.
    pub static_pressure_pa: Quantity,
    /// Polytropic index n (1 isothermal, 1.4 adiabatic nitrogen).
    pub polytropic_index: Quantity,
    /// Piston travel per wheel travel MR.
    pub motion_ratio: Quantity,
}

impl Hydropneumatic {
    /// Static load at the wheel `P = MR p₀ A`, N.
    pub fn static_load_n(&self) -> f64 {
        self.motion_ratio.value * self.static_pressure_pa.value * self.piston_area_m2.value
    }

    /// Wheel compression at which the gas volume would vanish, `L = V₀ / (MR A)`, m.
    pub fn collapse_compression_m(&self) -> f64 {
        self.static_gas_volume_m3.value / (self.motion_ratio.value * self.piston_area_m2.value)
    }

    /// Wheel compression beyond which the law continues along its tangent,
    /// `(1 − MIN_VOLUME_FRACTION) L`, m.
    pub fn limit_compression_m(&self) -> f64 {
        (1.0 - MIN_VOLUME_FRACTION) * self.collapse_compression_m()
    }
}

/// [`Hydropneumatic`] as the time simulation evaluates it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolytropicCurve {
    /// P = MR p₀ A, N.
    pub load_n: f64,
    /// L = V₀ / (MR A), m.
    pub length_m: f64,
    /// n.
    pub index: f64,
    /// Compression where the tangent continuation starts, m.
    pub c_limit_m: f64,
}

impl PolytropicCurve {
    /// `F(c)` and `dF/dc` on the polytropic branch (`c < L`).
    fn polytropic(&self, c: f64) -> (f64, f64) {
        let ratio = self.length_m / (self.length_m - c);
        let pow = ratio.powf(self.index);
        (
            self.load_n * (pow - 1.0),
            self.index * self.load_n / self.length_m * pow * ratio,
        )
    }

    /// Added compression force `F(c)` at wheel compression `c`, N
    /// (compression positive), with the tangent continuation past the limit.
    pub fn force_n(&self, c: f64) -> f64 {
        if c <= self.c_limit_m {
            self.polytropic(c).0
        } else {
            let (f, k) = self.polytropic(self.c_limit_m);
            f + k * (c - self.c_limit_m)
        }
    }

    /// `dF/dc` at `c`, N/m.
    pub fn rate_n_per_m(&self, c: f64) -> f64 {
        self.polytropic(c.min(self.c_limit_m)).1
    }
}

impl SpringCurveLaw for PolytropicCurve {
    fn tension_n(&self, d: f64) -> f64 {
        -self.force_n(-d)
    }

    fn stiffness_n_per_m(&self, d: f64) -> f64 {
        self.rate_n_per_m(-d)
    }
}

impl SpringCharacteristic for Hydropneumatic {
    type Curve = PolytropicCurve;

    fn tangent_rate_n_per_m(&self) -> f64 {
        self.polytropic_index.value * self.static_load_n() / self.collapse_compression_m()
    }

    fn curve(&self) -> PolytropicCurve {
        PolytropicCurve {
            load_n: self.static_load_n(),
            length_m: self.collapse_compression_m(),
            index: self.polytropic_index.value,
            c_limit_m: self.limit_compression_m(),
        }
    }

    fn parameters(&self) -> Vec<SpringParameter> {
        let given = |name: &str, q: &Quantity, unit| SpringParameter {
            name: format!("hydropneumatic.{name}"),
            value: q.value,
            unit,
            source: q.source.clone(),
        };
        let derived = |name: &str, value, unit, how: &str| SpringParameter {
            name: format!("hydropneumatic.{name}"),
            value,
            unit,
            source: Some(how.into()),
        };
        vec![
            given("piston_area_m2", &self.piston_area_m2, "m²"),
            given("static_gas_volume_m3", &self.static_gas_volume_m3, "m³"),
            given("static_pressure_pa", &self.static_pressure_pa, "Pa"),
            given("polytropic_index", &self.polytropic_index, ""),
            given("motion_ratio", &self.motion_ratio, ""),
            derived(
                "tangent_rate_n_per_m",
                self.tangent_rate_n_per_m(),
                "N/m",
                "derived: n p₀ A² MR² / V₀, the linear model's wheel rate",
            ),
            derived(
                "static_load_n",
                self.static_load_n(),
                "N",
                "derived: MR p₀ A, the load the unit carries at its static position",
            ),
        ]
    }

    fn static_load_warning(&self, static_load_n: f64) -> Option<String> {
        let carried = self.static_load_n();
        let off = (carried - static_load_n) / static_load_n;
        // A NaN difference (no load) warns too.
        (off.is_nan() || off.abs() > STATIC_LOAD_TOLERANCE).then(|| {
            format!(
                "the hydropneumatic unit carries MR p₀ A = {carried:.0} N at its static position, but the static equilibrium puts {static_load_n:.0} N on it ({:+.1} %, more than {:.0} %): charge it to p₀ = {:.4e} Pa",
                100.0 * off,
                100.0 * STATIC_LOAD_TOLERANCE,
                static_load_n / (self.motion_ratio.value * self.piston_area_m2.value)
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Hydropneumatic {
        let q = Quantity::bare;
        Hydropneumatic {
            piston_area_m2: q(0.005),
            static_gas_volume_m3: q(8.7e-4),
            static_pressure_pa: q(1.88e6),
            polytropic_index: q(1.4),
            motion_ratio: q(1.2),
        }
    }

    /// The curve is the closed form `MR p₀ A [(V₀/(V₀ − A MR c))ⁿ − 1]`
    /// up to the limit, and its tangent beyond it.
    #[test]
    fn the_law_is_the_polytropic_closed_form() {
        let u = unit();
        let curve = u.curve();
        let (a, v0, p0, n, mr): (f64, f64, f64, f64, f64) = (0.005, 8.7e-4, 1.88e6, 1.4, 1.2);
        for c in [-0.3, -0.1, -0.01, 0.0, 0.01, 0.05, 0.1, 0.12] {
            let want = mr * p0 * a * ((v0 / (v0 - a * mr * c)).powf(n) - 1.0);
            let got = curve.force_n(c);
            assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()), "{c}: {got} vs {want}");
            assert_eq!(curve.tension_n(-c), -got);
        }
        let k0 = n * p0 * a * a * mr * mr / v0;
        assert!((u.tangent_rate_n_per_m() - k0).abs() <= 1e-9 * k0);
        assert!((curve.rate_n_per_m(0.0) - k0).abs() <= 1e-9 * k0);
        // Past the limit: finite, continuous, along the tangent.
        let cl = u.limit_compression_m();
        let (f, k) = (curve.force_n(cl), curve.rate_n_per_m(cl));
        for c in [cl + 1e-9, 2.0 * cl, 10.0, 1e6] {
            let got = curve.force_n(c);
            assert!(got.is_finite());
            assert!((got - (f + k * (c - cl))).abs() <= 1e-9 * got.abs(), "{c}");
        }
        assert!(curve.force_n(u.collapse_compression_m()).is_finite());
    }

    /// Hardening: compression gives more force than the linear spring of
    /// the tangent rate, rebound less.
    #[test]
    fn the_unit_hardens_in_bump_and_softens_in_rebound() {
        let u = unit();
        let (curve, k) = (u.curve(), u.tangent_rate_n_per_m());
        for c in [0.01, 0.05, 0.1] {
            assert!(curve.force_n(c) > k * c, "bump {c}");
            assert!(curve.force_n(-c).abs() < k * c, "rebound {c}");
            assert!(curve.force_n(-c) > -u.static_load_n(), "never pulls");
        }
    }

    /// The static-load check warns beyond ±10 % only.
    #[test]
    fn static_load_warning_beyond_ten_percent() {
        let u = unit();
        let p = u.static_load_n();
        assert!(u.static_load_warning(p * 1.05).is_none());
        assert!(u.static_load_warning(p / 1.05).is_none());
        let w = u.static_load_warning(p * 1.2).unwrap();
        assert!(w.contains("hydropneumatic") && w.contains("p₀"), "{w}");
        assert!(u.static_load_warning(p * 0.8).is_some());
    }
}
