//! Every parameter of a vehicle with its unit and provenance, for tables.

use super::{Quantity, TrackTension, Vehicle};

/// One row of the parameter listing.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterRow {
    /// Field path (`hull.mass_kg`, `stations.L1.x_m`).
    pub path: String,
    /// Value in `unit`.
    pub value: f64,
    /// Unit (`kg`, `N/m`, `deg`, …).
    pub unit: &'static str,
    /// Provenance note, if any.
    pub source: Option<String>,
}

impl ParameterRow {
    /// Whether the provenance note marks the value as an assumption.
    pub fn is_assumed(&self) -> bool {
        self.source
            .as_deref()
            .is_some_and(|s| s.trim_start().to_lowercase().starts_with("assumed"))
    }
}

impl Vehicle {
    /// Every parameter that enters the model, with unit and provenance
    /// (angles in degrees, everything else SI).
    pub fn parameters(&self) -> Vec<ParameterRow> {
        let mut rows = Vec::new();
        let mut push = |path: String, q: &Quantity, unit: &'static str| {
            rows.push(ParameterRow {
                path,
                value: q.value,
                unit,
                source: q.source.clone(),
            });
        };
        push("gravity_m_per_s2".into(), &self.gravity_m_per_s2, "m/s²");
        push("hull.mass_kg".into(), &self.hull.mass_kg, "kg");
        push(
            "hull.pitch_inertia_kg_m2".into(),
            &self.hull.pitch_inertia_kg_m2,
            "kg·m²",
        );
        push(
            "hull.roll_inertia_kg_m2".into(),
            &self.hull.roll_inertia_kg_m2,
            "kg·m²",
        );
        push("seat.mass_kg".into(), &self.seat.mass_kg, "kg");
        push(
            "seat.stiffness_n_per_m".into(),
            &self.seat.stiffness_n_per_m,
            "N/m",
        );
        push(
            "seat.damping_n_s_per_m".into(),
            &self.seat.damping_n_s_per_m,
            "N·s/m",
        );
        push("seat.x_m".into(), &self.seat.x_m, "m");
        push("seat.y_m".into(), &self.seat.y_m, "m");
        match &self.track_tension {
            TrackTension::None => {}
            TrackTension::Parallel { stiffness_n_per_m } => {
                push(
                    "track_tension.stiffness_n_per_m".into(),
                    stiffness_n_per_m,
                    "N/m",
                );
            }
            TrackTension::Belt {
                tension_n,
                sprocket_x_m,
                idler_x_m,
            } => {
                push("track_tension.tension_n".into(), tension_n, "N");
                push("track_tension.sprocket_x_m".into(), sprocket_x_m, "m");
                push("track_tension.idler_x_m".into(), idler_x_m, "m");
            }
        }
        for s in &self.stations {
            let p = format!("stations.{}", s.name);
            push(format!("{p}.x_m"), &s.x_m, "m");
            push(format!("{p}.y_m"), &s.y_m, "m");
            push(format!("{p}.wheel_mass_kg"), &s.wheel_mass_kg, "kg");
            push(
                format!("{p}.spring.wheel_rate_n_per_m"),
                &s.spring.wheel_rate_n_per_m,
                "N/m",
            );
            // A nonlinear spring's own parameters, as its file lists them.
            for sp in s.spring.law.parameters() {
                let q = Quantity {
                    value: sp.value,
                    source: sp.source,
                };
                push(format!("{p}.spring.{}", sp.name), &q, sp.unit);
            }
            if let Some(d) = &s.damper {
                push(
                    format!("{p}.damper.compression_n_s_per_m"),
                    &d.compression_n_s_per_m,
                    "N·s/m",
                );
                push(
                    format!("{p}.damper.rebound_n_s_per_m"),
                    &d.rebound_n_s_per_m,
                    "N·s/m",
                );
            }
            if let Some(t) = &s.travel {
                push(format!("{p}.travel.bump_m"), &t.bump_m, "m");
                push(format!("{p}.travel.rebound_m"), &t.rebound_m, "m");
                push(
                    format!("{p}.travel.stop_stiffness_n_per_m"),
                    &t.stop_stiffness_n_per_m,
                    "N/m",
                );
            }
            push(
                format!("{p}.ground.stiffness_n_per_m"),
                &s.ground.stiffness_n_per_m,
                "N/m",
            );
            push(
                format!("{p}.ground.damping_n_s_per_m"),
                &s.ground.damping_n_s_per_m,
                "N·s/m",
            );
        }
        for s in &self.sensors {
            push(format!("sensors.{}.x_m", s.name), &s.x_m, "m");
            push(format!("sensors.{}.y_m", s.name), &s.y_m, "m");
        }
        rows
    }
}
