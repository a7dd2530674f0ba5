//! A topology as data: a tree of blocks from the wheel and the auxiliary loads (leaves) to the
//! pantograph (root). Each block names the block it `feeds` (toward the supply) and the train
//! component that gives its data (`data`, defaulting to its `id`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TopologySpec {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Where the structure comes from.
    #[serde(default)]
    pub source: String,
    pub blocks: Vec<BlockSpec>,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BlockSpec {
    pub id: String,
    /// A component kind (`gearbox`, `motor`, `motor_inverter`, `transformer`, ...) or one of the
    /// structural kinds `dc_link` and `pantograph`.
    pub kind: String,
    /// The block this one feeds, toward the supply. Absent only for the pantograph.
    #[serde(default)]
    pub feeds: Option<String>,
    /// The train component holding this block's data; defaults to `id`.
    #[serde(default)]
    pub data: Option<String>,
}

/// What a block of a topology is: a component kind (its data in the train) or a structural node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NodeKind {
    Gearbox,
    Motor,
    MotorInverter,
    RheostatConverter,
    Rheostat,
    AbsorptionCircuit,
    LineConverter,
    Transformer,
    ETransformer,
    LineInductor,
    AuxiliaryConverter,
    AuxiliaryLoad,
    OnboardBatteryConverter,
    OnboardBatteryLoad,
    BatteryConverter,
    Battery,
    DlcConverter,
    Dlc,
    /// Structural: the DC link, where the control unit shares the power.
    DcLink,
    /// Structural: the root of the tree.
    Pantograph,
}

impl NodeKind {
    /// Every kind, the component kinds first.
    pub const ALL: [NodeKind; 20] = [
        NodeKind::Gearbox,
        NodeKind::Motor,
        NodeKind::MotorInverter,
        NodeKind::RheostatConverter,
        NodeKind::Rheostat,
        NodeKind::AbsorptionCircuit,
        NodeKind::LineConverter,
        NodeKind::Transformer,
        NodeKind::ETransformer,
        NodeKind::LineInductor,
        NodeKind::AuxiliaryConverter,
        NodeKind::AuxiliaryLoad,
        NodeKind::OnboardBatteryConverter,
        NodeKind::OnboardBatteryLoad,
        NodeKind::BatteryConverter,
        NodeKind::Battery,
        NodeKind::DlcConverter,
        NodeKind::Dlc,
        NodeKind::DcLink,
        NodeKind::Pantograph,
    ];

    /// The kind as files write it (`kind: motor_inverter`).
    pub const fn name(self) -> &'static str {
        match self {
            NodeKind::Gearbox => "gearbox",
            NodeKind::Motor => "motor",
            NodeKind::MotorInverter => "motor_inverter",
            NodeKind::RheostatConverter => "rheostat_converter",
            NodeKind::Rheostat => "rheostat",
            NodeKind::AbsorptionCircuit => "absorption_circuit",
            NodeKind::LineConverter => "line_converter",
            NodeKind::Transformer => "transformer",
            NodeKind::ETransformer => "e_transformer",
            NodeKind::LineInductor => "line_inductor",
            NodeKind::AuxiliaryConverter => "auxiliary_converter",
            NodeKind::AuxiliaryLoad => "auxiliary_load",
            NodeKind::OnboardBatteryConverter => "onboard_battery_converter",
            NodeKind::OnboardBatteryLoad => "onboard_battery_load",
            NodeKind::BatteryConverter => "battery_converter",
            NodeKind::Battery => "battery",
            NodeKind::DlcConverter => "dlc_converter",
            NodeKind::Dlc => "dlc",
            NodeKind::DcLink => "dc_link",
            NodeKind::Pantograph => "pantograph",
        }
    }

    /// The kind of that name.
    pub fn parse(name: &str) -> Option<NodeKind> {
        NodeKind::ALL.iter().copied().find(|k| k.name() == name)
    }

    /// A leaf of the tree: nothing may feed it.
    pub fn is_leaf(self) -> bool {
        matches!(self, NodeKind::Gearbox | NodeKind::AuxiliaryLoad | NodeKind::OnboardBatteryLoad | NodeKind::Rheostat | NodeKind::Battery | NodeKind::Dlc)
    }

    /// A storage unit, and the converter that may sit between it and the DC link.
    pub fn storage_converter(self) -> Option<NodeKind> {
        match self {
            NodeKind::Battery => Some(NodeKind::BatteryConverter),
            NodeKind::Dlc => Some(NodeKind::DlcConverter),
            _ => None,
        }
    }

    /// The kinds that take the AC supply.
    pub fn is_ac_input(self) -> bool {
        matches!(self, NodeKind::Transformer | NodeKind::ETransformer)
    }
}

impl std::fmt::Display for NodeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The names of the component kinds (the `kind` tag of a train's components).
pub const COMPONENT_KINDS: [&str; 18] = {
    let mut names = [""; 18];
    let mut i = 0;
    while i < 18 {
        names[i] = NodeKind::ALL[i].name();
        i += 1;
    }
    names
};

/// The names of every kind a block may have.
pub fn block_kinds() -> impl Iterator<Item = &'static str> {
    NodeKind::ALL.iter().map(|k| k.name())
}
