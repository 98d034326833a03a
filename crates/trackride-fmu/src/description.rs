//! `modelDescription.xml` (FMI 3.0 §2.4) of an exported vehicle: the
//! co-simulation interface, the units, the variables of the [`Layout`] and
//! the model structure (each output's direct dependencies on the inputs,
//! the same for the initial unknowns).

use std::fmt::Write;

use crate::layout::{Layout, Role};

/// The shared library's name without its extension, the FMU's `modelIdentifier`.
pub const MODEL_IDENTIFIER: &str = "trackride_fmu";

/// Log categories the FMU reports under (FMI 3.0 §2.4.4).
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "errors: a bad call, a file that cannot be read, a step that fails",
    ),
    ("logStatusWarning", "warnings about the vehicle file"),
    (
        "logEvents",
        "each communication step and the solver's work in it (debug logging)",
    ),
];

/// A unit of `UnitDefinitions`: its name, SI base-unit exponents
/// `(kg, m, s, rad)`, the factor to SI, and a display unit `(name, factor)`.
struct UnitDef {
    name: &'static str,
    exponents: [i32; 4],
    factor: f64,
    display: Option<(&'static str, f64)>,
}

const UNITS: [UnitDef; 7] = [
    UnitDef {
        name: "s",
        exponents: [0, 0, 1, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "m",
        exponents: [0, 1, 0, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "m/s",
        exponents: [0, 1, -1, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "m/s^2",
        exponents: [0, 1, -2, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "rad/s",
        exponents: [0, 0, -1, 1],
        factor: 1.0,
        display: Some(("deg/s", 180.0 / std::f64::consts::PI)),
    },
    UnitDef {
        name: "N",
        exponents: [1, 1, -2, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "km/h",
        exponents: [0, 1, -1, 0],
        factor: 1.0 / 3.6,
        display: None,
    },
];

/// What the description says besides the variables.
pub struct Header<'a> {
    /// The vehicle's name (`modelName`).
    pub model_name: &'a str,
    /// `instantiationToken`, checked by the binary against its resources.
    pub token: &'a str,
    /// The vehicle's name and hash (the String constants).
    pub vehicle_name: &'a str,
    /// See `vehicle_name`.
    pub vehicle_hash: &'a str,
    /// The speed parameter's start value, km/h.
    pub speed_kmh: f64,
    /// `linear` or `nonlinear`, for the description.
    pub solver: &'a str,
}

/// The text of `modelDescription.xml` for `layout`.
pub fn model_description(layout: &Layout, h: &Header) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{}\" instantiationToken=\"{}\" description=\"{}\" generationTool=\"trackride {}\" variableNamingConvention=\"flat\">",
        esc(h.model_name),
        esc(h.token),
        esc(&format!(
            "Ride dynamics of the tracked vehicle {}: road height, road rate and an added suspension force per station in, ride channels out ({} solver)",
            h.model_name, h.solver
        )),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"false\" providesDirectionalDerivatives=\"false\" providesAdjointDerivatives=\"false\" hasEventMode=\"false\" providesIntermediateUpdate=\"false\" mightReturnEarlyFromDoStep=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\"/>"
    );
    x.push_str("  <UnitDefinitions>\n");
    for u in &UNITS {
        let _ = write!(x, "    <Unit name=\"{}\">\n      <BaseUnit", esc(u.name));
        for (exp, base) in u.exponents.iter().zip(["kg", "m", "s", "rad"]) {
            if *exp != 0 {
                let _ = write!(x, " {base}=\"{exp}\"");
            }
        }
        if u.factor != 1.0 {
            let _ = write!(x, " factor=\"{}\"", u.factor);
        }
        x.push_str("/>\n");
        if let Some((name, factor)) = u.display {
            let _ = writeln!(
                x,
                "      <DisplayUnit name=\"{}\" factor=\"{factor}\"/>",
                esc(name)
            );
        }
        x.push_str("    </Unit>\n");
    }
    x.push_str("  </UnitDefinitions>\n  <LogCategories>\n");
    for (name, what) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            esc(what)
        );
    }
    x.push_str("  </LogCategories>\n");
    x.push_str("  <DefaultExperiment startTime=\"0\" stepSize=\"0.001\"/>\n");
    x.push_str("  <ModelVariables>\n");
    for (vr, v) in layout.variables.iter().enumerate() {
        let unit = v
            .unit
            .map(|u| {
                let display = if u == "rad/s" {
                    " displayUnit=\"deg/s\""
                } else {
                    ""
                };
                format!(" unit=\"{}\"{display}", esc(u))
            })
            .unwrap_or_default();
        let head = format!(
            "name=\"{}\" valueReference=\"{vr}\" description=\"{}\"",
            esc(&v.name),
            esc(&v.description)
        );
        let line = match v.role {
            Role::Time => {
                format!(
                    "<Float64 {head} causality=\"independent\" variability=\"continuous\"{unit}/>"
                )
            }
            Role::VehicleName | Role::VehicleHash => {
                let value = if v.role == Role::VehicleName {
                    h.vehicle_name
                } else {
                    h.vehicle_hash
                };
                format!(
                    "<String {head} causality=\"local\" variability=\"constant\" initial=\"exact\">\n      <Start value=\"{}\"/>\n    </String>",
                    esc(value)
                )
            }
            Role::SpeedKmh => format!(
                "<Float64 {head} causality=\"parameter\" variability=\"fixed\" initial=\"exact\"{unit} start=\"{}\"/>",
                h.speed_kmh
            ),
            Role::Road(_) | Role::RoadVelocity(_) | Role::Force(_) => format!(
                "<Float64 {head} causality=\"input\" variability=\"continuous\"{unit} start=\"0\"/>"
            ),
            Role::Output(_) => format!(
                "<Float64 {head} causality=\"output\" variability=\"continuous\" initial=\"calculated\"{unit}/>"
            ),
        };
        let _ = writeln!(x, "    {line}");
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    for tag in ["Output", "InitialUnknown"] {
        for (vr, v) in layout.variables.iter().enumerate() {
            if let Role::Output(i) = v.role {
                let deps: Vec<String> = layout.dependencies[i].iter().map(u32::to_string).collect();
                let _ = writeln!(
                    x,
                    "    <{tag} valueReference=\"{vr}\" dependencies=\"{}\"/>",
                    deps.join(" ")
                );
            }
        }
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// `s` with the XML special characters escaped for an attribute value.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\t' => out.push_str("&#9;"),
            '\r' => out.push_str("&#13;"),
            c if (c as u32) < 0x20 => {}
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::esc;

    #[test]
    fn attribute_values_are_escaped() {
        assert_eq!(esc("a<b>&\"c'\n"), "a&lt;b&gt;&amp;&quot;c&apos;&#10;");
        assert_eq!(esc("x\u{1}y"), "xy");
    }
}
