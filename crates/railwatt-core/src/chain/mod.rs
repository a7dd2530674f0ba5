//! The traction chain: a topology (data) compiled into an evaluation order, and the solver of one
//! time step (report Fig. 7-8, 2.5.2-2.5.12, DC-link control 2.5.15 without storage).

mod solve;
mod topology;

pub use crate::spec::topology::NodeKind;
pub use solve::State;
pub use topology::{compile, configure_traction, specialise, storage_order};

use crate::component::Block;
use crate::control::TractionGroups;

/// What a node of the compiled chain does.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // a chain has a few nodes, each looked up in the time loop
pub enum NodeModel {
    /// A converting block (gearbox, motor, inverter, converter, transformer, ...).
    Block(Block),
    /// A constant demand in W; `cooling` marks the load that also carries the cooling demand.
    Load { power_w: f64, cooling: bool },
    /// The rheostat (a sink): its largest dissipated power, W.
    Rheostat { p_max_w: f64 },
    /// The DC link: where traction, auxiliaries and rheostat meet; the control unit decides its output.
    DcLink,
    /// An energy storage unit (battery or double-layer capacitor); `unit` indexes `Chain::storages`.
    Storage { unit: usize },
    /// The pantograph: the root, where power is drawn from or fed to the catenary.
    Pantograph,
}

#[derive(Debug, Clone)]
pub struct Node {
    pub id: String,
    pub kind: NodeKind,
    pub parent: Option<usize>,
    pub children: Vec<usize>,
    pub model: NodeModel,
}

impl Node {
    pub fn block(&self) -> Option<&Block> {
        match &self.model {
            NodeModel::Block(b) => Some(b),
            _ => None,
        }
    }
}

/// The rheostat and the converter in front of it, if any.
#[derive(Debug, Clone)]
pub struct RheostatBranch {
    pub rheostat: usize,
    pub converter: Option<usize>,
    pub p_max_w: f64,
    /// Largest extra DC-link power the branch takes above its idle demand.
    pub excess_max_w: f64,
}

/// A storage unit with the converter in front of it, if any.
#[derive(Debug, Clone)]
pub struct StorageUnit {
    pub node: usize,
    pub converter: Option<usize>,
    pub id: String,
    pub model: crate::storage::Storage,
}

/// A compiled chain.
#[derive(Debug, Clone)]
pub struct Chain {
    pub name: String,
    pub nodes: Vec<Node>,
    pub gearbox: usize,
    pub motor: usize,
    pub dc_link: usize,
    pub pantograph: usize,
    pub cooling_load: Option<usize>,
    pub rheostat: Option<RheostatBranch>,
    /// Below the DC link, independent of the cooling demand (the traction path, most loads).
    below_fixed: Vec<usize>,
    /// Below the DC link, carrying the cooling demand.
    below_loop: Vec<usize>,
    /// Nodes feeding the path from the DC link to the pantograph from the side (e.g. auxiliaries at
    /// the transformer), in evaluation order.
    side: Vec<usize>,
    /// Side nodes directly attached to the path: in a neutral section what they demand is unserved.
    side_roots: Vec<usize>,
    /// From the DC link's parent up to the pantograph.
    path: Vec<usize>,
    /// Blocks with a cooling factor, with it: those whose power does not depend on the cooling
    /// demand (evaluated once per solve) and the others (evaluated in every pass of the loop).
    cooled_fixed: Vec<(usize, f64)>,
    cooled_loop: Vec<(usize, f64)>,
    /// DC-side demand of the rheostat branch at zero dissipation (its converter's idle losses).
    rheostat_idle_w: f64,
    /// Largest regenerated power the catenary accepts (W, magnitude; infinite when unlimited): the
    /// train's, where the track gives none; and where it caps.
    pub receptivity_w: f64,
    pub receptivity_at: crate::spec::ReceptivityAt,
    /// Normalised motor speed per m/s of train speed.
    pub speed_pu_per_mps: f64,
    /// Motor speed in rad/s per m/s of train speed.
    pub motor_rad_s_per_mps: f64,
    /// Partial switch-off / load distribution between traction groups, when enabled.
    pub traction: Option<TractionGroups>,
    /// The train component behind each node.
    pub data_names: Vec<String>,
    /// Storage units at the DC link.
    pub storages: Vec<StorageUnit>,
    /// The DC link's input carrying the traction, and those carrying auxiliaries (for the split
    /// factors of eq. 48).
    pub dc_traction_child: Option<usize>,
    pub dc_aux_children: Vec<usize>,
    /// Storage units in order of priority, and the control of eqs. 44-49.
    pub storage_order: Vec<usize>,
    pub storage_control: crate::spec::StorageControl,
    /// Restoring the storage after a run (see `simulate::restore`): each unit moves toward its
    /// reference at most at its rate (W, DC side), whatever the demand; `None` in a run.
    pub restoring: Option<Vec<f64>>,
    /// A step with the same inputs as the last one keeps its solution where solving it again
    /// would give the same (see [`Chain::solve_limited`]); off only to check that claim.
    pub reuse_repeated_steps: bool,
}

impl Chain {
    /// Total number of motors.
    pub fn motors(&self) -> f64 {
        self.nodes[self.motor].block().map(|b| b.n).unwrap_or(0.0)
    }

    pub fn node_index(&self, id: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.id == id)
    }
}
