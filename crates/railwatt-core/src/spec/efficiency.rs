//! Efficiency characteristics as written in the files: a constant, a 1-D curve over normalised load
//! power, or a 2-D map over normalised load power and normalised motor speed (report 2.3).

use crate::error::Issues;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// `efficiency: 0.97`, or `{power_pu: [...], values: [...]}`, or
/// `{power_pu: [...], speed_pu: [...], values: [[...], ...]}` with `values[i][j]` at `power_pu[i]`,
/// `speed_pu[j]`. Efficiencies lie in (0, 1]; axes are strictly increasing and non-negative.
#[derive(Debug, Clone, Serialize, PartialEq, JsonSchema)]
#[serde(untagged)]
pub enum EfficiencySpec {
    Constant(f64),
    Curve(CurveSpec),
    Map(MapSpec),
}

// By hand: an untagged enum would only say that nothing matched.
impl<'de> Deserialize<'de> for EfficiencySpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let v = serde_json::Value::deserialize(d)?;
        match &v {
            serde_json::Value::Number(n) => Ok(EfficiencySpec::Constant(n.as_f64().unwrap_or(f64::NAN))),
            serde_json::Value::Object(m) if m.contains_key("speed_pu") => super::tagged::nested(v).map(EfficiencySpec::Map),
            serde_json::Value::Object(_) => super::tagged::nested(v).map(EfficiencySpec::Curve),
            other => Err(D::Error::custom(format!(
                "expected an efficiency: a number in (0, 1], {{power_pu, values}} or {{power_pu, speed_pu, values}}; found {other}"
            ))),
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CurveSpec {
    pub power_pu: Vec<f64>,
    pub values: Vec<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    pub power_pu: Vec<f64>,
    pub speed_pu: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

impl EfficiencySpec {
    pub fn is_2d(&self) -> bool {
        matches!(self, EfficiencySpec::Map(_))
    }

    pub fn validate(&self, path: &str, allow_2d: bool, is: &mut Issues) {
        match self {
            EfficiencySpec::Constant(v) => {
                is.efficiency(path, *v);
            }
            EfficiencySpec::Curve(c) => {
                let ax = format!("{path}.power_pu");
                if is.axis(&ax, &c.power_pu, 2) && c.power_pu[0] < 0.0 {
                    is.push(format!("{ax}[0]"), "normalised power must not be negative");
                }
                if c.values.len() != c.power_pu.len() {
                    is.push(format!("{path}.values"), format!("has {} values for {} power points", c.values.len(), c.power_pu.len()));
                }
                for (i, v) in c.values.iter().enumerate() {
                    is.efficiency(&format!("{path}.values[{i}]"), *v);
                }
            }
            EfficiencySpec::Map(m) => {
                if !allow_2d {
                    is.push(path, "a 2-D map (power_pu x speed_pu) is only possible for the motor and the motor inverter; give a constant or a 1-D curve");
                    return;
                }
                let ax = format!("{path}.power_pu");
                if is.axis(&ax, &m.power_pu, 2) && m.power_pu[0] < 0.0 {
                    is.push(format!("{ax}[0]"), "normalised power must not be negative");
                }
                let ax = format!("{path}.speed_pu");
                if is.axis(&ax, &m.speed_pu, 2) && m.speed_pu[0] < 0.0 {
                    is.push(format!("{ax}[0]"), "normalised speed must not be negative");
                }
                if m.values.len() != m.power_pu.len() {
                    is.push(format!("{path}.values"), format!("has {} rows for {} power points", m.values.len(), m.power_pu.len()));
                }
                for (i, row) in m.values.iter().enumerate() {
                    if row.len() != m.speed_pu.len() {
                        is.push(format!("{path}.values[{i}]"), format!("has {} values for {} speed points", row.len(), m.speed_pu.len()));
                    }
                    for (j, v) in row.iter().enumerate() {
                        is.efficiency(&format!("{path}.values[{i}][{j}]"), *v);
                    }
                }
            }
        }
    }
}
