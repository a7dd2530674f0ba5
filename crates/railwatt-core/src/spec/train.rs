//! The train: vehicle data (report 2.5.1), the components of the traction chain (Table 1, with the
//! parameters of Table 2) and the infrastructure it runs on (C30).

use super::efficiency::EfficiencySpec;
use super::topology::{NodeKind, COMPONENT_KINDS};
use crate::error::Issues;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrainSpec {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Where the values come from, or how synthetic values were derived.
    #[serde(default)]
    pub source: String,
    /// Topology used when none is given (`T01`, `T02`, `T03` or a file).
    #[serde(default)]
    pub topology: Option<String>,
    pub vehicle: VehicleSpec,
    /// Chain components by name; a topology block refers to one by name.
    pub components: BTreeMap<String, ComponentSpec>,
    pub infrastructure: InfrastructureSpec,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Total mass of the train as simulated (tare plus load).
    pub mass_t: f64,
    /// M_eff = M (1 + rotating_mass_factor).
    pub rotating_mass_factor: f64,
    pub length_m: f64,
    /// Mass on the driven axles, for the adhesion limit.
    pub traction_mass_t: f64,
    pub wheel_diameter_m: f64,
    pub max_speed_kmh: f64,
    pub resistance: ResistanceSpec,
    #[serde(default)]
    pub curve_resistance: CurveResistanceSpec,
    pub traction_effort: EffortSpec,
    /// Electrodynamic brake effort (magnitudes).
    pub brake_effort: EffortSpec,
    pub adhesion: AdhesionSpec,
    /// Largest total brake force, electrodynamic and friction together, kN (eq. 57): the planner
    /// brakes at the comfort deceleration or at what this force, the resistance and the gradient
    /// give, whichever is less. Absent: the brakes do not limit.
    #[serde(default)]
    pub max_brake_force_kn: Option<f64>,
    /// Comfort limits, used by the trajectory planner.
    #[serde(default)]
    pub comfort: Option<ComfortSpec>,
}

/// Running resistance. `form: davis` is eq. (7), `form: mass_separated` is eq. (8). The tunnel factor
/// multiplies the aerodynamic term inside tunnels (>= 1; 1 outside), the head wind adds to the speed in
/// the aerodynamic term.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(tag = "form", rename_all = "snake_case")]
pub enum ResistanceSpec {
    Davis(DavisSpec),
    MassSeparated(MassSeparatedSpec),
}

/// Eq. (7): `c0 + c1 v + c2 (v + v_w)^2 f_t`.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DavisSpec {
    pub c0_kn: f64,
    pub c1_kn_per_kmh: f64,
    pub c2_kn_per_kmh2: f64,
    #[serde(default)]
    pub head_wind_kmh: f64,
    #[serde(default = "one")]
    pub tunnel_factor: f64,
}

/// Eq. (8): the coefficients separated from the mass.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MassSeparatedSpec {
    pub k0_kn: f64,
    pub k1_kn_per_kmh: f64,
    pub k2_kn_per_t: f64,
    pub k3_kn_per_t_kmh: f64,
    pub k4_kn_per_kmh2: f64,
    pub k5_kn_per_t_kmh2: f64,
    #[serde(default)]
    pub head_wind_kmh: f64,
    #[serde(default = "one")]
    pub tunnel_factor: f64,
}

fn one() -> f64 {
    1.0
}

impl<'de> Deserialize<'de> for ResistanceSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use super::tagged::{nested, take_tag};
        let mut v = serde_json::Value::deserialize(d)?;
        let form = take_tag::<D::Error>(&mut v, "form", &["davis", "mass_separated"])?;
        Ok(if form == "davis" { ResistanceSpec::Davis(nested(v)?) } else { ResistanceSpec::MassSeparated(nested(v)?) })
    }
}

/// Curve resistance, eq. (10): `a / (R - b)` per mille of the weight between `min_radius_m` and
/// `max_radius_m`, the value at `min_radius_m` below it (unless `small_radius_permille` is given), zero
/// at and above `max_radius_m`. Defaults: Roeckl's a = 650 m, b = 55 m.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CurveResistanceSpec {
    #[serde(default = "roeckl_a")]
    pub a_permille_m: f64,
    #[serde(default = "roeckl_b")]
    pub b_m: f64,
    #[serde(default = "r_min")]
    pub min_radius_m: f64,
    #[serde(default = "r_max")]
    pub max_radius_m: f64,
    #[serde(default)]
    pub small_radius_permille: Option<f64>,
}

fn roeckl_a() -> f64 {
    650.0
}
fn roeckl_b() -> f64 {
    55.0
}
fn r_min() -> f64 {
    250.0
}
fn r_max() -> f64 {
    2000.0
}

impl Default for CurveResistanceSpec {
    fn default() -> Self {
        CurveResistanceSpec { a_permille_m: roeckl_a(), b_m: roeckl_b(), min_radius_m: r_min(), max_radius_m: r_max(), small_radius_permille: None }
    }
}

/// Effort at the wheel against speed: `form: parametric` is Fig. 14 (constant force up to
/// v1 = P / F, constant power up to `v2_kmh`, then force falling as 1/v^2), `form: table` a table
/// interpolated linearly (clamped at its ends).
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(tag = "form", rename_all = "snake_case", deny_unknown_fields)]
pub enum EffortSpec {
    Parametric {
        max_force_kn: f64,
        max_power_kw: f64,
        #[serde(default)]
        v2_kmh: Option<f64>,
    },
    Table {
        speed_kmh: Vec<f64>,
        force_kn: Vec<f64>,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParametricRepr {
    max_force_kn: f64,
    max_power_kw: f64,
    #[serde(default)]
    v2_kmh: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TableRepr {
    speed_kmh: Vec<f64>,
    force_kn: Vec<f64>,
}

impl<'de> Deserialize<'de> for EffortSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use super::tagged::{nested, take_tag};
        let mut v = serde_json::Value::deserialize(d)?;
        let form = take_tag::<D::Error>(&mut v, "form", &["parametric", "table"])?;
        Ok(if form == "parametric" {
            let r: ParametricRepr = nested(v)?;
            EffortSpec::Parametric { max_force_kn: r.max_force_kn, max_power_kw: r.max_power_kw, v2_kmh: r.v2_kmh }
        } else {
            let r: TableRepr = nested(v)?;
            EffortSpec::Table { speed_kmh: r.speed_kmh, force_kn: r.force_kn }
        })
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AdhesionSpec {
    pub traction_mu: f64,
    pub braking_mu: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ComfortSpec {
    pub max_acceleration_mps2: f64,
    /// Magnitude of the largest deceleration.
    pub max_deceleration_mps2: f64,
}

/// The per-block parameters of Table 2: number of units, rated power of one unit, efficiency, idle
/// losses of one unit, cooling demand as a fraction of the block's output power.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BlockParams {
    #[serde(default = "one_unit")]
    pub n: u32,
    pub p_max_kw: f64,
    pub efficiency: EfficiencySpec,
    #[serde(default)]
    pub p_idle_kw: f64,
    #[serde(default)]
    pub p_cool: f64,
    #[serde(default)]
    pub source: String,
}

fn one_unit() -> u32 {
    1
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MotorType {
    Induction,
    Synchronous,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Semiconductor {
    Si,
    Sic,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SeasonPower {
    pub summer: f64,
    pub winter: f64,
    pub autumn_spring: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GearboxSpec {
    pub ratio: f64,
    pub efficiency: f64,
    #[serde(default)]
    pub source: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    #[serde(rename = "type")]
    pub motor_type: MotorType,
    pub n: u32,
    pub p_max_kw: f64,
    pub speed_max_rpm: f64,
    #[serde(default)]
    pub torque_max_nm: Option<f64>,
    pub efficiency: EfficiencySpec,
    #[serde(default)]
    pub p_idle_kw: f64,
    #[serde(default)]
    pub p_cool: f64,
    #[serde(default)]
    pub source: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotorInverterSpec {
    pub semiconductor: Semiconductor,
    pub n: u32,
    pub p_max_kw: f64,
    pub efficiency: EfficiencySpec,
    #[serde(default)]
    pub p_idle_kw: f64,
    #[serde(default)]
    pub p_cool: f64,
    #[serde(default)]
    pub source: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RheostatSpec {
    pub p_max_kw: f64,
    #[serde(default)]
    pub source: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AuxiliaryLoadSpec {
    pub power_kw: SeasonPower,
    #[serde(default)]
    pub source: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OnboardBatteryLoadSpec {
    pub power_kw: f64,
    #[serde(default)]
    pub source: String,
}

/// A value given as a constant or as a table over state of charge (0..1).
#[derive(Debug, Clone, Serialize, PartialEq, JsonSchema)]
#[serde(untagged)]
pub enum SocCurve {
    Constant(f64),
    Table { soc: Vec<f64>, values: Vec<f64> },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SocTable {
    soc: Vec<f64>,
    values: Vec<f64>,
}

impl<'de> Deserialize<'de> for SocCurve {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let v = serde_json::Value::deserialize(d)?;
        match &v {
            serde_json::Value::Number(n) => Ok(SocCurve::Constant(n.as_f64().unwrap_or(f64::NAN))),
            serde_json::Value::Object(_) => {
                let t: SocTable = super::tagged::nested(v)?;
                Ok(SocCurve::Table { soc: t.soc, values: t.values })
            }
            other => Err(D::Error::custom(format!("expected a number or {{soc: [...], values: [...]}}, found {other}"))),
        }
    }
}

impl SocCurve {
    /// Checks the curve: values positive (or only finite with `positive == false`), the SoC axis
    /// strictly increasing within [0, 1], and, with `increasing`, values strictly increasing too.
    pub fn validate(&self, p: &str, is: &mut Issues, increasing: bool) {
        match self {
            SocCurve::Constant(v) => {
                is.positive(p, *v);
            }
            SocCurve::Table { soc, values } => {
                if is.axis(&format!("{p}.soc"), soc, 2) && (soc[0] < 0.0 || soc[soc.len() - 1] > 1.0) {
                    is.push(format!("{p}.soc"), "state of charge must lie within [0, 1]");
                }
                if values.len() != soc.len() {
                    is.push(format!("{p}.values"), format!("has {} values for {} SoC points", values.len(), soc.len()));
                }
                for (i, v) in values.iter().enumerate() {
                    is.positive(&format!("{p}.values[{i}]"), *v);
                }
                if increasing {
                    for i in 1..values.len() {
                        if values[i] <= values[i - 1] {
                            is.push(
                                format!("{p}.values[{i}]"),
                                format!("the open-circuit voltage must increase with the state of charge ({} after {})", values[i], values[i - 1]),
                            );
                            break;
                        }
                    }
                }
            }
        }
    }
}

/// C17: a battery of `n_series` x `n_parallel` equal cells, series-resistance model (2.5.13).
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BatterySpec {
    pub n_series: u32,
    pub n_parallel: u32,
    pub cell_capacity_ah: f64,
    /// Open-circuit voltage of a cell against state of charge.
    pub cell_ocv_v: SocCurve,
    pub cell_r_charge_ohm: SocCurve,
    pub cell_r_discharge_ohm: SocCurve,
    pub cell_i_max_charge_a: f64,
    pub cell_i_max_discharge_a: f64,
    pub cell_v_min: f64,
    pub cell_v_max: f64,
    pub soc_min: f64,
    pub soc_max: f64,
    pub soc_initial: f64,
    /// End-of-life factors: capacity times `k_eol_capacity` (<= 1), resistance times
    /// `k_eol_resistance` (>= 1).
    #[serde(default = "one")]
    pub k_eol_capacity: f64,
    #[serde(default = "one")]
    pub k_eol_resistance: f64,
    #[serde(default)]
    pub source: String,
}

/// C20: a double-layer capacitor bank of `n_series` x `n_parallel` equal modules (2.5.14).
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DlcSpec {
    pub n_series: u32,
    pub n_parallel: u32,
    pub module_capacitance_f: f64,
    pub module_esr_ohm: f64,
    /// Usable window of the module voltage (eq. 37: SoC 0 at `u_min`, 1 at `u_max`).
    pub module_u_min_v: f64,
    pub module_u_max_v: f64,
    pub module_i_max_a: f64,
    pub soc_initial: f64,
    #[serde(default)]
    pub source: String,
}

/// One component of the chain, tagged by `kind` (ids of Table 1 in the comments).
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ComponentSpec {
    /// C04: constant efficiency and a ratio.
    Gearbox(GearboxSpec),
    /// C05 (induction) / C06 (synchronous): map over load power and motor speed.
    Motor(MotorSpec),
    /// C07 (Si) / C08 (SiC): map over motor electrical power and motor speed.
    MotorInverter(MotorInverterSpec),
    /// C09
    RheostatConverter(BlockParams),
    /// C10: largest power the rheostat can dissipate.
    Rheostat(RheostatSpec),
    /// C11 (constant efficiency in the report; a curve is accepted).
    AbsorptionCircuit(BlockParams),
    /// C12
    LineConverter(BlockParams),
    /// C13
    Transformer(BlockParams),
    /// C14
    ETransformer(BlockParams),
    /// C15
    LineInductor(BlockParams),
    /// C22 / C24 (the topology decides where it is connected).
    AuxiliaryConverter(BlockParams),
    /// C23 / C25: constant base load per season. Cooling demand joins the first auxiliary load.
    AuxiliaryLoad(AuxiliaryLoadSpec),
    /// C26
    OnboardBatteryConverter(BlockParams),
    /// C27: constant consumption of the on-board (low-voltage) battery supply.
    OnboardBatteryLoad(OnboardBatteryLoadSpec),
    /// C16
    BatteryConverter(BlockParams),
    /// C17
    Battery(BatterySpec),
    /// C19
    DlcConverter(BlockParams),
    /// C20
    Dlc(DlcSpec),
}

// Deserialised by hand so that errors inside a component keep their field path (serde's internally
// tagged enums buffer their content and lose it).
impl<'de> Deserialize<'de> for ComponentSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use super::tagged::{nested, take_tag};
        let mut v = serde_json::Value::deserialize(d)?;
        let kind = take_tag::<D::Error>(&mut v, "kind", &COMPONENT_KINDS)?;
        Ok(match NodeKind::parse(&kind) {
            Some(NodeKind::Gearbox) => ComponentSpec::Gearbox(nested(v)?),
            Some(NodeKind::Motor) => ComponentSpec::Motor(nested(v)?),
            Some(NodeKind::MotorInverter) => ComponentSpec::MotorInverter(nested(v)?),
            Some(NodeKind::RheostatConverter) => ComponentSpec::RheostatConverter(nested(v)?),
            Some(NodeKind::Rheostat) => ComponentSpec::Rheostat(nested(v)?),
            Some(NodeKind::AbsorptionCircuit) => ComponentSpec::AbsorptionCircuit(nested(v)?),
            Some(NodeKind::LineConverter) => ComponentSpec::LineConverter(nested(v)?),
            Some(NodeKind::Transformer) => ComponentSpec::Transformer(nested(v)?),
            Some(NodeKind::ETransformer) => ComponentSpec::ETransformer(nested(v)?),
            Some(NodeKind::LineInductor) => ComponentSpec::LineInductor(nested(v)?),
            Some(NodeKind::AuxiliaryConverter) => ComponentSpec::AuxiliaryConverter(nested(v)?),
            Some(NodeKind::AuxiliaryLoad) => ComponentSpec::AuxiliaryLoad(nested(v)?),
            Some(NodeKind::OnboardBatteryConverter) => ComponentSpec::OnboardBatteryConverter(nested(v)?),
            Some(NodeKind::OnboardBatteryLoad) => ComponentSpec::OnboardBatteryLoad(nested(v)?),
            Some(NodeKind::BatteryConverter) => ComponentSpec::BatteryConverter(nested(v)?),
            Some(NodeKind::Battery) => ComponentSpec::Battery(nested(v)?),
            Some(NodeKind::DlcConverter) => ComponentSpec::DlcConverter(nested(v)?),
            Some(NodeKind::Dlc) => ComponentSpec::Dlc(nested(v)?),
            // take_tag admits the component kinds only
            Some(NodeKind::DcLink | NodeKind::Pantograph) | None => return Err(serde::de::Error::custom(format!("'{kind}' is not a component kind"))),
        })
    }
}

impl ComponentSpec {
    /// The parameters of a general block (Table 2), for the kinds that are one.
    pub fn block_params(&self) -> Option<&BlockParams> {
        match self {
            ComponentSpec::RheostatConverter(b)
            | ComponentSpec::AbsorptionCircuit(b)
            | ComponentSpec::LineConverter(b)
            | ComponentSpec::Transformer(b)
            | ComponentSpec::ETransformer(b)
            | ComponentSpec::LineInductor(b)
            | ComponentSpec::AuxiliaryConverter(b)
            | ComponentSpec::OnboardBatteryConverter(b)
            | ComponentSpec::BatteryConverter(b)
            | ComponentSpec::DlcConverter(b) => Some(b),
            _ => None,
        }
    }

    /// The component's kind (the `kind` tag as files write it: `kind().name()`).
    pub fn kind(&self) -> NodeKind {
        match self {
            ComponentSpec::Gearbox(_) => NodeKind::Gearbox,
            ComponentSpec::Motor(_) => NodeKind::Motor,
            ComponentSpec::MotorInverter(_) => NodeKind::MotorInverter,
            ComponentSpec::RheostatConverter(_) => NodeKind::RheostatConverter,
            ComponentSpec::Rheostat(_) => NodeKind::Rheostat,
            ComponentSpec::AbsorptionCircuit(_) => NodeKind::AbsorptionCircuit,
            ComponentSpec::LineConverter(_) => NodeKind::LineConverter,
            ComponentSpec::Transformer(_) => NodeKind::Transformer,
            ComponentSpec::ETransformer(_) => NodeKind::ETransformer,
            ComponentSpec::LineInductor(_) => NodeKind::LineInductor,
            ComponentSpec::AuxiliaryConverter(_) => NodeKind::AuxiliaryConverter,
            ComponentSpec::AuxiliaryLoad(_) => NodeKind::AuxiliaryLoad,
            ComponentSpec::OnboardBatteryConverter(_) => NodeKind::OnboardBatteryConverter,
            ComponentSpec::OnboardBatteryLoad(_) => NodeKind::OnboardBatteryLoad,
            ComponentSpec::BatteryConverter(_) => NodeKind::BatteryConverter,
            ComponentSpec::Battery(_) => NodeKind::Battery,
            ComponentSpec::DlcConverter(_) => NodeKind::DlcConverter,
            ComponentSpec::Dlc(_) => NodeKind::Dlc,
        }
    }
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, JsonSchema)]
pub enum Supply {
    #[serde(rename = "ac_15kv_16.7hz")]
    Ac15kV,
    #[serde(rename = "ac_25kv_50hz")]
    Ac25kV,
    #[serde(rename = "dc_750v")]
    Dc750V,
    #[serde(rename = "dc_1500v")]
    Dc1500V,
    #[serde(rename = "dc_3000v")]
    Dc3000V,
}

impl Supply {
    pub fn is_ac(self) -> bool {
        matches!(self, Supply::Ac15kV | Supply::Ac25kV)
    }
}

/// C30: the supply system and how much regenerated power the catenary accepts.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InfrastructureSpec {
    pub supply: Supply,
    /// Largest regenerated power fed back to the catenary (magnitude). Absent: unlimited; 0: the
    /// catenary is not receptive.
    #[serde(default)]
    pub receptivity_kw: Option<f64>,
}

impl TrainSpec {
    /// Checks every value that can be checked without the topology; collects every problem.
    pub fn validate(&self, is: &mut Issues) {
        if self.name.trim().is_empty() {
            is.push("name", "must not be empty");
        }
        self.vehicle.validate("vehicle", is);
        if self.components.is_empty() {
            is.push("components", "no components given");
        }
        for (name, c) in &self.components {
            validate_component(&format!("components.{name}"), c, is);
        }
        if let Some(r) = self.infrastructure.receptivity_kw {
            is.non_negative_upto("infrastructure.receptivity_kw", r, 1e6);
        }
    }
}

impl VehicleSpec {
    pub fn validate(&self, p: &str, is: &mut Issues) {
        let mass_ok = is.positive_upto(&format!("{p}.mass_t"), self.mass_t, 1e5);
        is.within(&format!("{p}.rotating_mass_factor"), self.rotating_mass_factor, 0.0, 1.0);
        is.positive_upto(&format!("{p}.length_m"), self.length_m, 1e4);
        if is.positive_upto(&format!("{p}.traction_mass_t"), self.traction_mass_t, 1e5) && mass_ok && self.traction_mass_t > self.mass_t {
            is.push(format!("{p}.traction_mass_t"), format!("{} t exceeds the train mass {} t", self.traction_mass_t, self.mass_t));
        }
        is.within(&format!("{p}.wheel_diameter_m"), self.wheel_diameter_m, 0.2, 2.0);
        is.positive_upto(&format!("{p}.max_speed_kmh"), self.max_speed_kmh, 1000.0);
        let r = format!("{p}.resistance");
        let coefficients: Vec<(&str, f64)>;
        let (head_wind, tunnel) = match &self.resistance {
            ResistanceSpec::Davis(d) => {
                coefficients = vec![("c0_kn", d.c0_kn), ("c1_kn_per_kmh", d.c1_kn_per_kmh), ("c2_kn_per_kmh2", d.c2_kn_per_kmh2)];
                (d.head_wind_kmh, d.tunnel_factor)
            }
            ResistanceSpec::MassSeparated(m) => {
                coefficients = vec![
                    ("k0_kn", m.k0_kn),
                    ("k1_kn_per_kmh", m.k1_kn_per_kmh),
                    ("k2_kn_per_t", m.k2_kn_per_t),
                    ("k3_kn_per_t_kmh", m.k3_kn_per_t_kmh),
                    ("k4_kn_per_kmh2", m.k4_kn_per_kmh2),
                    ("k5_kn_per_t_kmh2", m.k5_kn_per_t_kmh2),
                ];
                (m.head_wind_kmh, m.tunnel_factor)
            }
        };
        for (name, v) in coefficients {
            is.non_negative_upto(&format!("{r}.{name}"), v, 1e4);
        }
        is.within(&format!("{r}.head_wind_kmh"), head_wind, -200.0, 200.0);
        is.within(&format!("{r}.tunnel_factor"), tunnel, 1.0, 10.0);
        let c = &self.curve_resistance;
        let cp = format!("{p}.curve_resistance");
        is.non_negative_upto(&format!("{cp}.a_permille_m"), c.a_permille_m, 1e6);
        is.finite(&format!("{cp}.b_m"), c.b_m);
        if is.positive_upto(&format!("{cp}.min_radius_m"), c.min_radius_m, 1e6) && c.b_m.is_finite() && c.b_m >= c.min_radius_m {
            is.push(format!("{cp}.b_m"), format!("{} m must be below min_radius_m {} m", c.b_m, c.min_radius_m));
        }
        if is.positive_upto(&format!("{cp}.max_radius_m"), c.max_radius_m, 1e6) && c.max_radius_m < c.min_radius_m {
            is.push(format!("{cp}.max_radius_m"), "must not be below min_radius_m");
        }
        if let Some(s) = c.small_radius_permille {
            is.non_negative_upto(&format!("{cp}.small_radius_permille"), s, 1e6);
        }
        validate_effort(&format!("{p}.traction_effort"), &self.traction_effort, is);
        validate_effort(&format!("{p}.brake_effort"), &self.brake_effort, is);
        is.within(&format!("{p}.adhesion.traction_mu"), self.adhesion.traction_mu, 0.0, 1.0);
        is.within(&format!("{p}.adhesion.braking_mu"), self.adhesion.braking_mu, 0.0, 1.0);
        if let Some(f) = self.max_brake_force_kn {
            is.positive_upto(&format!("{p}.max_brake_force_kn"), f, 1e5);
        }
        if let Some(cf) = &self.comfort {
            is.positive_upto(&format!("{p}.comfort.max_acceleration_mps2"), cf.max_acceleration_mps2, 100.0);
            is.positive_upto(&format!("{p}.comfort.max_deceleration_mps2"), cf.max_deceleration_mps2, 100.0);
        }
    }
}

fn validate_effort(p: &str, e: &EffortSpec, is: &mut Issues) {
    match e {
        EffortSpec::Parametric { max_force_kn, max_power_kw, v2_kmh } => {
            let f_ok = is.positive_upto(&format!("{p}.max_force_kn"), *max_force_kn, 1e5);
            let p_ok = is.positive_upto(&format!("{p}.max_power_kw"), *max_power_kw, 1e6);
            if let Some(v2) = v2_kmh {
                if is.positive_upto(&format!("{p}.v2_kmh"), *v2, 1000.0) && f_ok && p_ok {
                    let v1_kmh = max_power_kw / max_force_kn * 3.6;
                    if *v2 < v1_kmh {
                        is.push(format!("{p}.v2_kmh"), format!("{v2} km/h is below v1 = max_power / max_force = {v1_kmh:.1} km/h"));
                    }
                }
            }
        }
        EffortSpec::Table { speed_kmh, force_kn } => {
            if is.axis(&format!("{p}.speed_kmh"), speed_kmh, 2) && speed_kmh[0] < 0.0 {
                is.push(format!("{p}.speed_kmh[0]"), "speed must not be negative");
            }
            if force_kn.len() != speed_kmh.len() {
                is.push(format!("{p}.force_kn"), format!("has {} values for {} speeds", force_kn.len(), speed_kmh.len()));
            }
            for (i, f) in force_kn.iter().enumerate() {
                is.non_negative_upto(&format!("{p}.force_kn[{i}]"), *f, 1e5);
            }
        }
    }
}

fn validate_block(p: &str, b: &BlockParams, is: &mut Issues) {
    if b.n == 0 {
        is.push(format!("{p}.n"), "must be at least 1");
    }
    is.positive_upto(&format!("{p}.p_max_kw"), b.p_max_kw, 1e6);
    b.efficiency.validate(&format!("{p}.efficiency"), false, is);
    is.non_negative_upto(&format!("{p}.p_idle_kw"), b.p_idle_kw, 1e6);
    is.within(&format!("{p}.p_cool"), b.p_cool, 0.0, 0.2);
}

fn validate_component(p: &str, c: &ComponentSpec, is: &mut Issues) {
    match c {
        ComponentSpec::Gearbox(GearboxSpec { ratio, efficiency, .. }) => {
            is.positive_upto(&format!("{p}.ratio"), *ratio, 100.0);
            is.efficiency(&format!("{p}.efficiency"), *efficiency);
        }
        ComponentSpec::Motor(MotorSpec { n, p_max_kw, speed_max_rpm, torque_max_nm, efficiency, p_idle_kw, p_cool, .. }) => {
            if *n == 0 {
                is.push(format!("{p}.n"), "must be at least 1");
            }
            is.positive_upto(&format!("{p}.p_max_kw"), *p_max_kw, 1e6);
            is.positive_upto(&format!("{p}.speed_max_rpm"), *speed_max_rpm, 1e5);
            if let Some(t) = torque_max_nm {
                is.positive_upto(&format!("{p}.torque_max_nm"), *t, 1e7);
            }
            efficiency.validate(&format!("{p}.efficiency"), true, is);
            is.non_negative_upto(&format!("{p}.p_idle_kw"), *p_idle_kw, 1e6);
            is.within(&format!("{p}.p_cool"), *p_cool, 0.0, 0.2);
        }
        ComponentSpec::MotorInverter(MotorInverterSpec { n, p_max_kw, efficiency, p_idle_kw, p_cool, .. }) => {
            if *n == 0 {
                is.push(format!("{p}.n"), "must be at least 1");
            }
            is.positive_upto(&format!("{p}.p_max_kw"), *p_max_kw, 1e6);
            efficiency.validate(&format!("{p}.efficiency"), true, is);
            is.non_negative_upto(&format!("{p}.p_idle_kw"), *p_idle_kw, 1e6);
            is.within(&format!("{p}.p_cool"), *p_cool, 0.0, 0.2);
        }
        ComponentSpec::Rheostat(RheostatSpec { p_max_kw, .. }) => {
            is.positive_upto(&format!("{p}.p_max_kw"), *p_max_kw, 1e6);
        }
        ComponentSpec::AuxiliaryLoad(AuxiliaryLoadSpec { power_kw, .. }) => {
            is.non_negative_upto(&format!("{p}.power_kw.summer"), power_kw.summer, 1e6);
            is.non_negative_upto(&format!("{p}.power_kw.winter"), power_kw.winter, 1e6);
            is.non_negative_upto(&format!("{p}.power_kw.autumn_spring"), power_kw.autumn_spring, 1e6);
        }
        ComponentSpec::OnboardBatteryLoad(OnboardBatteryLoadSpec { power_kw, .. }) => {
            is.non_negative_upto(&format!("{p}.power_kw"), *power_kw, 1e6);
        }
        ComponentSpec::Battery(b) => validate_battery(p, b, is),
        ComponentSpec::Dlc(d) => validate_dlc(p, d, is),
        other => {
            if let Some(b) = other.block_params() {
                validate_block(p, b, is)
            }
        }
    }
}

fn validate_battery(p: &str, b: &BatterySpec, is: &mut Issues) {
    for (name, n) in [("n_series", b.n_series), ("n_parallel", b.n_parallel)] {
        if n == 0 {
            is.push(format!("{p}.{name}"), "must be at least 1");
        }
    }
    is.positive_upto(&format!("{p}.cell_capacity_ah"), b.cell_capacity_ah, 1e4);
    b.cell_ocv_v.validate(&format!("{p}.cell_ocv_v"), is, true);
    b.cell_r_charge_ohm.validate(&format!("{p}.cell_r_charge_ohm"), is, false);
    b.cell_r_discharge_ohm.validate(&format!("{p}.cell_r_discharge_ohm"), is, false);
    is.positive_upto(&format!("{p}.cell_i_max_charge_a"), b.cell_i_max_charge_a, 1e5);
    is.positive_upto(&format!("{p}.cell_i_max_discharge_a"), b.cell_i_max_discharge_a, 1e5);
    if is.positive_upto(&format!("{p}.cell_v_min"), b.cell_v_min, 100.0)
        && is.positive_upto(&format!("{p}.cell_v_max"), b.cell_v_max, 100.0)
        && b.cell_v_min >= b.cell_v_max
    {
        is.push(format!("{p}.cell_v_min"), format!("{} V must be below cell_v_max {} V", b.cell_v_min, b.cell_v_max));
    }
    let lo = is.within(&format!("{p}.soc_min"), b.soc_min, 0.0, 1.0);
    let hi = is.within(&format!("{p}.soc_max"), b.soc_max, 0.0, 1.0);
    if lo && hi && b.soc_min >= b.soc_max {
        is.push(format!("{p}.soc_min"), format!("{} must be below soc_max {}", b.soc_min, b.soc_max));
    }
    if is.within(&format!("{p}.soc_initial"), b.soc_initial, 0.0, 1.0) && lo && hi && (b.soc_initial < b.soc_min || b.soc_initial > b.soc_max) {
        is.push(format!("{p}.soc_initial"), format!("{} is outside the SoC window [{}, {}]", b.soc_initial, b.soc_min, b.soc_max));
    }
    if is.positive(&format!("{p}.k_eol_capacity"), b.k_eol_capacity) && b.k_eol_capacity > 1.0 {
        is.push(format!("{p}.k_eol_capacity"), "ageing does not add capacity: use a factor <= 1");
    }
    if is.positive(&format!("{p}.k_eol_resistance"), b.k_eol_resistance) && b.k_eol_resistance < 1.0 {
        is.push(format!("{p}.k_eol_resistance"), "resistance grows with ageing: use a factor >= 1 (the report's 0 < k < 1 is a slip)");
    }
}

fn validate_dlc(p: &str, d: &DlcSpec, is: &mut Issues) {
    for (name, n) in [("n_series", d.n_series), ("n_parallel", d.n_parallel)] {
        if n == 0 {
            is.push(format!("{p}.{name}"), "must be at least 1");
        }
    }
    is.positive_upto(&format!("{p}.module_capacitance_f"), d.module_capacitance_f, 1e6);
    is.positive_upto(&format!("{p}.module_esr_ohm"), d.module_esr_ohm, 100.0);
    is.positive_upto(&format!("{p}.module_i_max_a"), d.module_i_max_a, 1e5);
    if is.non_negative_upto(&format!("{p}.module_u_min_v"), d.module_u_min_v, 1e4)
        && is.positive_upto(&format!("{p}.module_u_max_v"), d.module_u_max_v, 1e4)
        && d.module_u_min_v >= d.module_u_max_v
    {
        is.push(format!("{p}.module_u_min_v"), format!("{} V must be below module_u_max_v {} V", d.module_u_min_v, d.module_u_max_v));
    }
    is.within(&format!("{p}.soc_initial"), d.soc_initial, 0.0, 1.0);
}
