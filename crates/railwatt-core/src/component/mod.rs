//! Component models: the general block of report 2.2-2.4 and the conversion of each component spec
//! (Table 1) into its compiled form.

mod block;

pub use block::Block;

use crate::map::EfficiencyMap;
use crate::spec::train::{AuxiliaryLoadSpec, BlockParams, ComponentSpec, GearboxSpec, MotorInverterSpec, MotorSpec, OnboardBatteryLoadSpec, RheostatSpec};
use crate::spec::Season;

/// What a component becomes once compiled.
#[derive(Debug, Clone)]
pub enum Compiled {
    /// A power-converting block (gearbox, motor, inverter, converters, transformer, ...).
    Block(Block),
    /// A constant demand (auxiliary base load, on-board battery consumption), in W.
    Load { power_w: f64 },
    /// The rheostat and the largest power it dissipates, in W.
    Rheostat { p_max_w: f64 },
    /// An energy storage unit.
    Storage(crate::storage::Storage),
}

fn block_from_params(b: &BlockParams) -> Block {
    Block::new(b.n as f64, b.p_max_kw * 1e3, EfficiencyMap::from_spec(&b.efficiency), b.p_idle_kw * 1e3, b.p_cool)
}

/// Compiles a validated component for a season.
pub fn compile(spec: &ComponentSpec, season: Season) -> Compiled {
    match spec {
        ComponentSpec::Gearbox(GearboxSpec { efficiency, .. }) => {
            // no rating: a constant efficiency at any load
            Compiled::Block(Block::new(1.0, f64::INFINITY, EfficiencyMap::from_spec(&crate::spec::EfficiencySpec::Constant(*efficiency)), 0.0, 0.0))
        }
        ComponentSpec::Motor(MotorSpec { n, p_max_kw, efficiency, p_idle_kw, p_cool, .. })
        | ComponentSpec::MotorInverter(MotorInverterSpec { n, p_max_kw, efficiency, p_idle_kw, p_cool, .. }) => {
            Compiled::Block(Block::new(*n as f64, p_max_kw * 1e3, EfficiencyMap::from_spec(efficiency), p_idle_kw * 1e3, *p_cool))
        }
        ComponentSpec::Battery(b) => Compiled::Storage(crate::storage::Storage::Battery(crate::storage::Battery::new(b))),
        ComponentSpec::Dlc(d) => Compiled::Storage(crate::storage::Storage::Dlc(crate::storage::Dlc::new(d))),
        ComponentSpec::Rheostat(RheostatSpec { p_max_kw, .. }) => Compiled::Rheostat { p_max_w: p_max_kw * 1e3 },
        ComponentSpec::AuxiliaryLoad(AuxiliaryLoadSpec { power_kw, .. }) => Compiled::Load {
            power_w: 1e3
                * match season {
                    Season::Summer => power_kw.summer,
                    Season::Winter => power_kw.winter,
                    Season::AutumnSpring => power_kw.autumn_spring,
                },
        },
        ComponentSpec::OnboardBatteryLoad(OnboardBatteryLoadSpec { power_kw, .. }) => Compiled::Load { power_w: power_kw * 1e3 },
        ComponentSpec::RheostatConverter(b)
        | ComponentSpec::AbsorptionCircuit(b)
        | ComponentSpec::LineConverter(b)
        | ComponentSpec::Transformer(b)
        | ComponentSpec::ETransformer(b)
        | ComponentSpec::LineInductor(b)
        | ComponentSpec::AuxiliaryConverter(b)
        | ComponentSpec::OnboardBatteryConverter(b)
        | ComponentSpec::BatteryConverter(b)
        | ComponentSpec::DlcConverter(b) => Compiled::Block(block_from_params(b)),
    }
}
