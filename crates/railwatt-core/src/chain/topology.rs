//! Compiles a topology (a tree of blocks given as data) with the train's component data into a
//! [`Chain`]: checks the structure, resolves each block's data and fixes the evaluation order.

use super::StorageUnit;
use super::{Chain, Node, NodeModel, RheostatBranch};
use crate::component::{self, Compiled};
use crate::control::TractionGroups;
use crate::error::{Error, Issues, Result};
use crate::spec::topology::{block_kinds, BlockSpec, NodeKind};
use crate::spec::train::{ComponentSpec, Supply, TrainSpec};
use crate::spec::{AuxConnection, Season, SimulationOptions, StorageChoice, StoragePriority, TopologySpec};
use std::collections::HashMap;

/// Compiles `topology` with the data of `train` (validated by the caller) for `season`: the
/// structure is checked, each block's data resolved, and the evaluation order fixed.
pub fn compile(train: &TrainSpec, topology: &TopologySpec, season: Season) -> Result<Chain> {
    let tree = structure(&topology.blocks, train.infrastructure.supply)?;
    let data = resolve_blocks(train, &topology.blocks, &tree, season)?;
    Ok(order(train, topology, tree, data))
}

/// The tree of a topology, checked: each block's kind, parent and children, the nodes the chain
/// is built around, and the rheostat and storage branches (each with its converter, if any).
struct Tree {
    kinds: Vec<NodeKind>,
    parent: Vec<Option<usize>>,
    children: Vec<Vec<usize>>,
    gearbox: usize,
    motor: usize,
    dc_link: usize,
    pantograph: usize,
    rheostat: Option<(usize, Option<usize>)>,
    storage_branches: Vec<(usize, Option<usize>)>,
}

impl Tree {
    /// Whether `a` is above `i` (toward the pantograph).
    fn is_ancestor(&self, a: usize, i: usize) -> bool {
        Tree::is_ancestor_in(&self.parent, a, i)
    }

    fn is_ancestor_in(parent: &[Option<usize>], a: usize, mut i: usize) -> bool {
        while let Some(p) = parent[i] {
            if p == a {
                return true;
            }
            i = p;
        }
        false
    }
}

/// The structure checks: ids and kinds, parents, one of each of the nodes every chain has, no
/// cycle, the rules of each kind, the branches, and the supply against the topology.
fn structure(blocks: &[BlockSpec], supply: Supply) -> Result<Tree> {
    let mut is = Issues::new("topology");
    if blocks.is_empty() {
        is.push("blocks", "the topology has no blocks");
        return Err(Error::Spec(is.list));
    }

    // ids and kinds
    let mut index: HashMap<&str, usize> = HashMap::new();
    let mut given: Vec<Option<NodeKind>> = Vec::with_capacity(blocks.len());
    for (i, b) in blocks.iter().enumerate() {
        if b.id.trim().is_empty() {
            is.push(format!("blocks[{i}].id"), "must not be empty");
        }
        if index.insert(b.id.as_str(), i).is_some() {
            is.push(format!("blocks[{i}].id"), format!("duplicate block id '{}'", b.id));
        }
        let reserved = ["power_wheel", "power_electrodynamic", "power_friction_brake", "cooling", "auxiliary", "unserved", "rheostat", "pantograph"];
        if reserved.contains(&b.id.as_str()) && b.kind != b.id {
            is.push(format!("blocks[{i}].id"), format!("the id '{}' is reserved for a result column; choose another", b.id));
        }
        let kind = NodeKind::parse(&b.kind);
        if kind.is_none() {
            is.push(format!("blocks[{i}].kind"), format!("unknown block kind '{}' (known kinds: {})", b.kind, block_kinds().collect::<Vec<_>>().join(", ")));
        }
        given.push(kind);
    }
    // parents
    let mut parent: Vec<Option<usize>> = vec![None; blocks.len()];
    for (i, b) in blocks.iter().enumerate() {
        match (&b.feeds, given[i]) {
            (Some(_), Some(NodeKind::Pantograph)) => is.push(format!("blocks[{i}].feeds"), "the pantograph is the root and feeds no block"),
            (None, Some(NodeKind::Pantograph)) => {}
            (None, _) => is.push(format!("blocks[{i}].feeds"), format!("block '{}' feeds no block: only the pantograph may be the root", b.id)),
            (Some(f), _) => match index.get(f.as_str()) {
                Some(&j) if j == i => is.push(format!("blocks[{i}].feeds"), format!("block '{}' feeds itself", b.id)),
                Some(&j) => parent[i] = Some(j),
                None => is.push(format!("blocks[{i}].feeds"), format!("block '{}' feeds an unknown block '{f}'", b.id)),
            },
        }
    }
    let count = |k: NodeKind| given.iter().filter(|x| **x == Some(k)).count();
    for (k, what) in [(NodeKind::Pantograph, "a pantograph"), (NodeKind::DcLink, "a DC link"), (NodeKind::Gearbox, "a gearbox"), (NodeKind::Motor, "a motor")] {
        match count(k) {
            1 => {}
            0 => is.push("blocks", format!("the topology has no {k} block: it needs exactly one ({what})")),
            c => is.push("blocks", format!("the topology has {c} {k} blocks: it needs exactly one")),
        }
    }
    if count(NodeKind::Rheostat) > 1 {
        is.push("blocks", "at most one rheostat is possible");
    }
    let kinds: Vec<NodeKind> = given.iter().flatten().copied().collect();
    if !is.is_empty() || kinds.len() != blocks.len() {
        return Err(Error::Spec(is.list));
    }
    // cycles: every chain of parents must end at the pantograph
    for i in 0..blocks.len() {
        let mut seen = vec![false; blocks.len()];
        let mut j = i;
        let mut trail = vec![blocks[i].id.clone()];
        while let Some(p) = parent[j] {
            if seen[p] {
                is.push(format!("blocks[{i}].feeds"), format!("cycle in the topology: {}", trail.join(" -> ")));
                break;
            }
            seen[p] = true;
            trail.push(blocks[p].id.clone());
            j = p;
        }
    }
    if !is.is_empty() {
        return Err(Error::Spec(is.list));
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); blocks.len()];
    for (i, p) in parent.iter().enumerate() {
        if let Some(p) = p {
            children[*p].push(i);
        }
    }
    let find = |k: NodeKind| kinds.iter().position(|x| *x == k).unwrap_or(0);
    let mut tree = Tree {
        gearbox: find(NodeKind::Gearbox),
        motor: find(NodeKind::Motor),
        dc_link: find(NodeKind::DcLink),
        pantograph: find(NodeKind::Pantograph),
        kinds,
        parent,
        children,
        rheostat: None,
        storage_branches: Vec::new(),
    };
    let t = &tree;
    let (gearbox, motor, dc_link) = (t.gearbox, t.motor, t.dc_link);

    // structure rules per kind
    for (i, b) in blocks.iter().enumerate() {
        let k = t.kinds[i];
        let path = format!("blocks[{i}]");
        if k.is_leaf() && !t.children[i].is_empty() {
            is.push(&path, format!("a {k} is a leaf: no block may feed '{}'", b.id));
        }
        if !k.is_leaf() && t.children[i].is_empty() && k != NodeKind::DcLink {
            is.push(&path, format!("nothing feeds the {k} '{}'", b.id));
        }
    }
    if t.parent[gearbox] != Some(motor) {
        is.push(format!("blocks[{gearbox}].feeds"), "the gearbox must feed the motor");
    }
    if t.children[motor].len() != 1 || t.children[motor][0] != gearbox {
        is.push(format!("blocks[{motor}]"), "the motor must be fed by the gearbox alone");
    }
    if !t.is_ancestor(dc_link, motor) {
        is.push(format!("blocks[{motor}]"), "the motor must be below the DC link (motor -> inverter -> dc_link)");
    }
    // a branch from a sink or storage to the DC link, directly or through one converter of its own
    let branch = |i: usize, converter: NodeKind| -> Option<Option<usize>> {
        let p = t.parent[i].unwrap_or(dc_link);
        if p == dc_link {
            Some(None)
        } else if t.kinds[p] == converter && t.parent[p] == Some(dc_link) && t.children[p].len() == 1 {
            Some(Some(p))
        } else {
            None
        }
    };
    let mut rheostat = None;
    if let Some(r) = t.kinds.iter().position(|x| *x == NodeKind::Rheostat) {
        match branch(r, NodeKind::RheostatConverter) {
            Some(c) => rheostat = Some((r, c)),
            None => {
                is.push(format!("blocks[{r}].feeds"), "the rheostat must feed the DC link, directly or through one rheostat_converter that feeds nothing else")
            }
        }
    }
    for (i, k) in t.kinds.iter().enumerate() {
        if *k == NodeKind::RheostatConverter && rheostat.map(|(_, c)| c) != Some(Some(i)) {
            is.push(format!("blocks[{i}]"), "a rheostat_converter must sit between the rheostat and the DC link");
        }
        if *k == NodeKind::MotorInverter && !t.is_ancestor(dc_link, i) {
            is.push(format!("blocks[{i}]"), "the motor inverter must be below the DC link");
        }
    }
    // storage branches: battery -> battery_converter -> dc_link (or directly), dlc likewise
    let mut storage_branches: Vec<(usize, Option<usize>)> = Vec::new();
    for (i, k) in t.kinds.iter().enumerate() {
        let Some(conv_kind) = k.storage_converter() else { continue };
        match branch(i, conv_kind) {
            Some(c) => storage_branches.push((i, c)),
            None => is.push(format!("blocks[{i}].feeds"), format!("a {k} must feed the DC link, directly or through one {conv_kind} that feeds nothing else")),
        }
    }
    for (i, k) in t.kinds.iter().enumerate() {
        if matches!(*k, NodeKind::BatteryConverter | NodeKind::DlcConverter) && !storage_branches.iter().any(|(_, c)| *c == Some(i)) {
            is.push(format!("blocks[{i}]"), format!("a {k} must sit between its storage and the DC link"));
        }
    }
    // supply system against the topology
    let has_ac = t.kinds.iter().any(|k| k.is_ac_input());
    if supply.is_ac() && !has_ac {
        is.push("blocks", format!("the supply {:?} is AC but the topology has no transformer or e_transformer", supply));
    }
    if !supply.is_ac() && has_ac {
        is.push("blocks", format!("the supply {:?} is DC but the topology has a transformer", supply));
    }
    if !is.is_empty() {
        return Err(Error::Spec(is.list));
    }
    tree.rheostat = rheostat;
    tree.storage_branches = storage_branches;
    Ok(tree)
}

/// Each block's data from the train, compiled for the season.
struct BlockData {
    models: Vec<NodeModel>,
    storages: Vec<StorageUnit>,
    motor_speed_max: f64,
    gear_ratio: f64,
    /// The blocks with a cooling demand, and the auxiliary load that carries it.
    cooled: Vec<usize>,
    cooling_load: Option<usize>,
}

/// The block resolution: each block's component by name, of the block's kind, compiled; the
/// cooling demand given to the first auxiliary load.
fn resolve_blocks(train: &TrainSpec, blocks: &[BlockSpec], tree: &Tree, season: Season) -> Result<BlockData> {
    let mut is = Issues::new("topology");
    let mut models: Vec<Option<NodeModel>> = vec![None; blocks.len()];
    let mut storages: Vec<StorageUnit> = Vec::new();
    let mut motor_speed_max = 1.0;
    let mut gear_ratio = 1.0;
    for (i, b) in blocks.iter().enumerate() {
        let k = tree.kinds[i];
        if k == NodeKind::DcLink {
            models[i] = Some(NodeModel::DcLink);
            continue;
        }
        if k == NodeKind::Pantograph {
            models[i] = Some(NodeModel::Pantograph);
            continue;
        }
        let name = b.data.as_deref().unwrap_or(&b.id);
        let Some(c) = train.components.get(name) else {
            let have: Vec<&str> = train.components.keys().map(|s| s.as_str()).collect();
            is.push(format!("blocks[{i}].data"), format!("block '{}' has no data: the train has no component '{name}' (it has: {})", b.id, have.join(", ")));
            continue;
        };
        if c.kind() != k {
            is.push(format!("blocks[{i}].data"), format!("block '{}' is a {k} but the train's component '{name}' is a {}", b.id, c.kind()));
            continue;
        }
        match c {
            ComponentSpec::Motor(m) => motor_speed_max = m.speed_max_rpm * std::f64::consts::PI / 30.0,
            ComponentSpec::Gearbox(g) => gear_ratio = g.ratio,
            _ => {}
        }
        models[i] = Some(match component::compile(c, season) {
            Compiled::Block(bl) => NodeModel::Block(bl),
            Compiled::Load { power_w } => NodeModel::Load { power_w, cooling: false },
            Compiled::Rheostat { p_max_w } => NodeModel::Rheostat { p_max_w },
            Compiled::Storage(s) => {
                storages.push(StorageUnit { node: i, converter: None, id: b.id.clone(), model: s });
                NodeModel::Storage { unit: storages.len() - 1 }
            }
        });
    }
    let mut models: Vec<NodeModel> = models.into_iter().flatten().collect();
    if !is.is_empty() || models.len() != blocks.len() {
        return Err(Error::Spec(is.list));
    }
    // cooling demand joins the first auxiliary load
    let cooled: Vec<usize> = (0..blocks.len()).filter(|&i| matches!(&models[i], NodeModel::Block(b) if b.p_cool > 0.0)).collect();
    let cooling_load = tree.kinds.iter().position(|k| *k == NodeKind::AuxiliaryLoad);
    let p_cool_sum: f64 = cooled.iter().map(|&i| if let NodeModel::Block(b) = &models[i] { b.p_cool } else { 0.0 }).sum();
    if !cooled.is_empty() && cooling_load.is_none() {
        is.push("blocks", "some components have a cooling factor p_cool but the topology has no auxiliary_load to carry it");
    }
    if p_cool_sum >= 0.5 {
        is.push("blocks", format!("the cooling factors p_cool add up to {p_cool_sum}: at most 0.5 is accepted"));
    }
    if !is.is_empty() {
        return Err(Error::Spec(is.list));
    }
    if let Some(c) = cooling_load {
        if let NodeModel::Load { cooling, .. } = &mut models[c] {
            *cooling = !cooled.is_empty();
        }
    }
    Ok(BlockData { models, storages, motor_speed_max, gear_ratio, cooled, cooling_load })
}

/// The ordering: the nodes in evaluation order (children before parents), sorted into those fixed
/// below the DC link, those carrying the cooling demand, the side branches and the path to the
/// pantograph; the rheostat and storage branches, which the control sets, apart.
fn order(train: &TrainSpec, topology: &TopologySpec, tree: Tree, data: BlockData) -> Chain {
    let blocks = &topology.blocks;
    let Tree { kinds, parent, children, gearbox, motor, dc_link, pantograph, rheostat, ref storage_branches } = tree;
    let BlockData { models, mut storages, motor_speed_max, gear_ratio, cooled, cooling_load } = data;
    let nodes: Vec<Node> = blocks
        .iter()
        .zip(models)
        .enumerate()
        .map(|(i, (b, model))| Node { id: b.id.clone(), kind: kinds[i], parent: parent[i], children: children[i].clone(), model })
        .collect();

    // evaluation order: post-order from the root, children before parents
    let mut post = Vec::with_capacity(nodes.len());
    fn visit(i: usize, ch: &[Vec<usize>], out: &mut Vec<usize>) {
        for &c in &ch[i] {
            visit(c, ch, out);
        }
        out.push(i);
    }
    visit(pantograph, &children, &mut post);

    let mut rheo_nodes: Vec<usize> = match rheostat {
        Some((r, Some(c))) => vec![r, c],
        Some((r, None)) => vec![r],
        None => vec![],
    };
    // storage branches are set by the control, like the rheostat's
    for u in storages.iter_mut() {
        u.converter = storage_branches.iter().find(|(s, _)| *s == u.node).and_then(|(_, c)| *c);
        rheo_nodes.push(u.node);
        rheo_nodes.extend(u.converter);
    }
    let is_ancestor = |a: usize, i: usize| Tree::is_ancestor_in(&parent, a, i);
    let carries_cooling = |i: usize| cooling_load.map(|c| c == i || is_ancestor(i, c)).unwrap_or(false) && !cooled.is_empty();
    let mut below_fixed = Vec::new();
    let mut below_loop = Vec::new();
    let mut side = Vec::new();
    let mut path = Vec::new();
    let mut j = dc_link;
    while let Some(p) = parent[j] {
        path.push(p);
        j = p;
    }
    for &i in &post {
        if i == dc_link || rheo_nodes.contains(&i) || path.contains(&i) {
            continue;
        }
        if is_ancestor(dc_link, i) {
            if carries_cooling(i) {
                below_loop.push(i);
            } else {
                below_fixed.push(i);
            }
        } else {
            side.push(i);
        }
    }
    let storage_tops: Vec<usize> = storages.iter().map(|u| u.converter.unwrap_or(u.node)).collect();
    let rheostat_top = rheostat.map(|(r, c)| c.unwrap_or(r));
    let dc_traction_child = children[dc_link].iter().copied().find(|&c| c == motor || is_ancestor(c, motor));
    let dc_aux_children: Vec<usize> =
        children[dc_link].iter().copied().filter(|c| Some(*c) != dc_traction_child && Some(*c) != rheostat_top && !storage_tops.contains(c)).collect();
    let side_roots: Vec<usize> = side.iter().copied().filter(|&i| parent[i].map(|p| path.contains(&p)).unwrap_or(false)).collect();

    let p_cool_of = |i: usize| nodes[i].block().map(|b| b.p_cool).unwrap_or(0.0);
    type Cooled = Vec<(usize, f64)>;
    let (cooled_fixed, cooled_loop): (Cooled, Cooled) = cooled.iter().map(|&i| (i, p_cool_of(i))).partition(|(i, _)| below_fixed.contains(i));
    let rheostat_idle_w = match rheostat {
        Some((_, Some(c))) => nodes[c].block().map(|b| b.eval(0.0, 0.0)).unwrap_or(0.0),
        _ => 0.0,
    };
    let rheostat = rheostat.map(|(r, c)| {
        let p_max_w = match &nodes[r].model {
            NodeModel::Rheostat { p_max_w } => *p_max_w,
            _ => 0.0,
        };
        let excess_max_w = match c.and_then(|c| nodes[c].block()) {
            Some(b) => b.eval(p_max_w, 0.0) - b.eval(0.0, 0.0),
            None => p_max_w,
        };
        RheostatBranch { rheostat: r, converter: c, p_max_w, excess_max_w }
    });

    let receptivity_w = train.infrastructure.receptivity_kw.map(|r| r * 1e3).unwrap_or(f64::INFINITY);
    let wheel_d = train.vehicle.wheel_diameter_m;
    let motor_rad_s_per_mps = gear_ratio * 2.0 / wheel_d;
    Chain {
        name: topology.name.clone(),
        nodes,
        gearbox,
        motor,
        dc_link,
        pantograph,
        cooling_load: if cooled.is_empty() { None } else { cooling_load },
        rheostat,
        below_fixed,
        below_loop,
        side,
        side_roots,
        path,
        cooled_fixed,
        cooled_loop,
        rheostat_idle_w,
        receptivity_w,
        receptivity_at: Default::default(),
        speed_pu_per_mps: motor_rad_s_per_mps / motor_speed_max,
        motor_rad_s_per_mps,
        traction: None,
        storage_order: (0..storages.len()).collect(),
        storage_control: Default::default(),
        restoring: None,
        reuse_repeated_steps: true,
        storages,
        dc_traction_child,
        dc_aux_children,
        data_names: blocks.iter().map(|b| b.data.clone().unwrap_or_else(|| b.id.clone())).collect(),
    }
}

/// Enables partial switch-off and/or load distribution between the traction groups (one motor
/// inverter with its motors each).
pub fn configure_traction(chain: &mut Chain, train: &TrainSpec, switch_off: bool, optimise: bool) -> Result<()> {
    if !switch_off && !optimise {
        chain.traction = None;
        return Ok(());
    }
    let mut is = Issues::new("train");
    let motor = chain.motor;
    let Some(inverter) = chain.nodes[motor].parent.filter(|&p| chain.nodes[p].kind == NodeKind::MotorInverter) else {
        return Err(Error::spec("topology", "blocks", "load distribution needs the motor to feed a motor_inverter directly"));
    };
    if chain.nodes[inverter].children.len() != 1 {
        return Err(Error::spec("topology", "blocks", "load distribution needs the motor inverter to be fed by the motor alone"));
    }
    let (Some(mb), Some(ib)) = (chain.nodes[motor].block().cloned(), chain.nodes[inverter].block().cloned()) else {
        return Err(Error::spec("topology", "blocks", "the motor and the motor inverter need their data"));
    };
    let (n_mot, n_inv) = (mb.n, ib.n);
    let r = n_mot / n_inv;
    let mname = topology_data_name(chain, motor);
    if r.fract() != 0.0 || r < 1.0 {
        is.push(format!("components.{mname}.n"), format!("{n_mot} motors on {n_inv} inverters: load distribution needs a whole number of motors per inverter"));
        return Err(Error::Spec(is.list));
    }
    let t_max = match train.components.get(&mname) {
        Some(ComponentSpec::Motor(m)) => m.torque_max_nm,
        _ => None,
    };
    let w_pu_per_rad_s = chain.speed_pu_per_mps / chain.motor_rad_s_per_mps;
    chain.traction = Some(TractionGroups::new(motor, inverter, n_inv as u32, r, mb.p_max, t_max, switch_off, optimise, w_pu_per_rad_s, &mb, &ib));
    Ok(())
}

/// The train component a node takes its data from.
fn topology_data_name(chain: &Chain, node: usize) -> String {
    chain.data_names.get(node).cloned().unwrap_or_else(|| chain.nodes[node].id.clone())
}

/// The topology as this run uses it: the storage branches of the options' choice added or removed,
/// and the auxiliary converters moved where the options say.
pub fn specialise(topology: &TopologySpec, train: &TrainSpec, options: &SimulationOptions) -> Result<TopologySpec> {
    let mut t = topology.clone();
    let has_component = |kind: NodeKind| train.components.values().any(|c| c.kind() == kind);
    let find_data = |kind: NodeKind| train.components.iter().find(|(_, c)| c.kind() == kind).map(|(k, _)| k.clone());
    let is = |b: &BlockSpec, kind: NodeKind| b.kind == kind.name();
    let wanted = options.storage.kinds();
    for (kind, conv) in [(NodeKind::Battery, NodeKind::BatteryConverter), (NodeKind::Dlc, NodeKind::DlcConverter)] {
        let want = wanted.contains(&kind);
        let present = t.blocks.iter().any(|b| is(b, kind));
        if !want {
            if options.storage != StorageChoice::Auto {
                t.blocks.retain(|b| !is(b, kind) && !is(b, conv));
            }
            continue;
        }
        if present {
            continue;
        }
        if !has_component(kind) {
            if options.storage == StorageChoice::Auto {
                continue;
            }
            return Err(Error::spec("options", "storage", format!("the train has no {kind} component for the storage asked for")));
        }
        let Some(dc) = t.blocks.iter().find(|b| is(b, NodeKind::DcLink)).map(|b| b.id.clone()) else {
            continue; // compile reports the missing DC link
        };
        let feeds = if has_component(conv) { conv.name().to_string() } else { dc.clone() };
        t.blocks.push(BlockSpec { id: kind.name().to_string(), kind: kind.name().to_string(), feeds: Some(feeds), data: find_data(kind) });
        if has_component(conv) {
            t.blocks.push(BlockSpec { id: conv.name().to_string(), kind: conv.name().to_string(), feeds: Some(dc), data: find_data(conv) });
        }
    }
    match options.auxiliary_connection {
        AuxConnection::Topology => {}
        AuxConnection::DcLink | AuxConnection::Transformer => {
            let target = if options.auxiliary_connection == AuxConnection::DcLink {
                t.blocks.iter().find(|b| is(b, NodeKind::DcLink))
            } else {
                t.blocks.iter().find(|b| NodeKind::parse(&b.kind).is_some_and(NodeKind::is_ac_input))
            }
            .map(|b| b.id.clone());
            let Some(target) = target else {
                return Err(Error::spec(
                    "options",
                    "auxiliary_connection",
                    "this topology has no transformer to connect the auxiliaries to (DC topologies connect them to the DC link)",
                ));
            };
            for b in t.blocks.iter_mut().filter(|b| b.kind == NodeKind::AuxiliaryConverter.name()) {
                b.feeds = Some(target.clone());
            }
        }
    }
    Ok(t)
}

/// Storage units in the order they serve and charge.
pub fn storage_order(chain: &Chain, priority: StoragePriority) -> Vec<usize> {
    let first = match priority {
        StoragePriority::Dlc => NodeKind::Dlc,
        StoragePriority::Battery => NodeKind::Battery,
    };
    let mut order: Vec<usize> = (0..chain.storages.len()).collect();
    order.sort_by_key(|&u| if chain.nodes[chain.storages[u].node].kind == first { 0 } else { 1 });
    order
}
