//! The signal recorder: one column per signal, one row per step (units in the names). Without
//! recording it makes no column (nor its name) and records nothing.

use super::Step;
use crate::chain::{Chain, NodeModel, State};
use crate::profile::Trajectory;
use crate::results::Columns;

/// Every signal a run records, with its meaning (units are in the names): the data dictionary.
/// In a template, `{block}`, `{dc_link}`, `{load}` and `{storage}` stand for the id of a block, the
/// DC link, a load or a storage unit of the chain, `{group}` for a traction group's number. Power
/// is positive toward the wheel (drawn at the pantograph), negative in regeneration. A debug build
/// checks every column it makes against this list.
pub const SIGNALS: &[(&str, &str)] = &[
    ("time_s", "time at the step's start"),
    ("duration_s", "the step's length"),
    ("position_m", "position at the step's start, along the line"),
    ("distance_m", "distance covered in the step"),
    ("speed_start_kmh", "speed at the step's start"),
    ("speed_end_kmh", "speed at the step's end"),
    ("speed_kmh", "the step's mean speed (the forces are taken at it)"),
    ("acceleration_mps2", "the step's constant acceleration"),
    ("gradient_permille", "gradient: height per track length, per mille (positive uphill)"),
    ("curve_radius_m", "curve radius (10 000 m or more: straight)"),
    ("tunnel", "1 in a tunnel"),
    ("neutral_section", "1 in a neutral section (no power from the catenary)"),
    ("electrified", "1 under catenary, 0 off the wire"),
    ("force_wheel_kn", "force at the wheel: inertia + resistance + gradient + curve (negative in braking)"),
    ("force_inertia_kn", "effective mass times acceleration"),
    ("force_resistance_kn", "running resistance (zero at standstill)"),
    ("force_gradient_kn", "gradient force (positive uphill)"),
    ("force_curve_kn", "curve resistance"),
    ("force_electrodynamic_kn", "the motors' part of the wheel force (negative in electrodynamic braking)"),
    ("force_friction_kn", "the friction brakes' part of the wheel force (negative or zero)"),
    ("force_traction_max_kn", "largest traction force at this speed: the effort curve, capped by adhesion"),
    ("force_ed_brake_max_kn", "largest electrodynamic braking force at this speed (magnitude)"),
    ("power_wheel_kw", "power at the wheel: force times mean speed"),
    ("power_electrodynamic_kw", "the motors' power at the wheel (negative in electrodynamic braking)"),
    ("power_friction_brake_kw", "power taken by the friction brakes (negative or zero)"),
    ("adhesion_utilisation", "electrodynamic force over the adhesion limit (1: at the limit)"),
    ("motor_speed_rpm", "motor speed"),
    ("motor_torque_nm", "torque of one motor"),
    ("{block}_p_in_kw", "power at the block's wheel side"),
    ("{block}_p_out_kw", "power at the block's supply side"),
    ("{block}_loss_kw", "the block's loss: supply side less wheel side (never negative)"),
    ("{dc_link}_in_kw", "power into the DC link from the traction side"),
    ("{dc_link}_out_kw", "power out of the DC link toward the supply"),
    ("{load}_kw", "an auxiliary load's demand"),
    ("cooling_kw", "cooling demand of the chain's blocks"),
    ("auxiliary_kw", "all auxiliary demand"),
    ("rheostat_kw", "power burnt in the braking rheostat"),
    ("pantograph_kw", "power at the pantograph: drawn positive, fed back negative"),
    ("unserved_kw", "demand that could not be served (no catenary, and the storage could not)"),
    ("active_motors", "motors switched on"),
    ("group_{group}_power_kw", "power of a traction group (load distribution)"),
    ("{storage}_power_kw", "the storage's power at the DC link (positive: charging)"),
    ("{storage}_voltage_v", "the storage's terminal voltage"),
    ("{storage}_current_a", "the storage's current (positive: charging)"),
    ("{storage}_soc", "state of charge at the step's end (by charge)"),
    ("{storage}_soc_by_energy", "state of charge at the step's end (by stored energy)"),
    ("{storage}_limit", "1 when a limit of the storage (power, current, state of charge) held it"),
    ("{storage}_internal_loss_kw", "the storage's internal loss"),
];

/// Whether `name` is a signal of [`SIGNALS`] for the chain `ch` (its ids in the templates).
fn is_signal(name: &str, ch: &Chain) -> bool {
    let ids = |kind: &str| -> Vec<String> {
        match kind {
            "storage" => ch.storages.iter().map(|u| u.id.clone()).collect(),
            "group" => (1..=ch.traction.as_ref().map_or(0, |t| t.groups)).map(|g| g.to_string()).collect(),
            _ => ch
                .nodes
                .iter()
                .filter(|n| matches!((&n.model, kind), (NodeModel::Block(_), "block") | (NodeModel::DcLink, "dc_link") | (NodeModel::Load { .. }, "load")))
                .map(|n| n.id.clone())
                .collect(),
        }
    };
    SIGNALS.iter().any(|(t, _)| match (t.find('{'), t.find('}')) {
        (Some(a), Some(b)) => ids(&t[a + 1..b]).iter().any(|id| name == format!("{}{id}{}", &t[..a], &t[b + 1..])),
        _ => name == *t,
    })
}

/// Column indices of a node's signals.
struct NodeCols {
    node: usize,
    p_in: usize,
    p_out: usize,
    loss: Option<usize>,
    load: bool,
}

/// Column indices of a storage unit's signals.
struct StorageCols {
    power: usize,
    voltage: usize,
    current: usize,
    soc: usize,
    soc_wh: usize,
    limit: usize,
    loss: usize,
}

/// Column indices of the vehicle's and the chain's signals.
struct Cols {
    time: usize,
    dt: usize,
    pos: usize,
    ds: usize,
    v0: usize,
    v1: usize,
    vm: usize,
    acc: usize,
    grad: usize,
    rad: usize,
    tun: usize,
    neu: usize,
    fw: usize,
    fin: usize,
    fres: usize,
    fgrad: usize,
    fcur: usize,
    fed: usize,
    ffr: usize,
    ftmax: usize,
    fbmax: usize,
    pw: usize,
    ped: usize,
    pfr: usize,
    adh: usize,
    rpm: usize,
    torque: usize,
    nodes: Vec<NodeCols>,
    cool: usize,
    aux: usize,
    rheo: usize,
    pant: usize,
    uns: usize,
    active: usize,
    groups: Vec<usize>,
    elec: usize,
    storage: Vec<StorageCols>,
}

pub(crate) struct Recorder {
    columns: Columns,
    cols: Option<Cols>,
}

impl Recorder {
    /// The columns of a run of `n` steps through `ch`; none when `record` is false.
    pub fn new(ch: &Chain, n: usize, record: bool) -> Recorder {
        let mut columns = Columns::default();
        if !record {
            return Recorder { columns, cols: None };
        }
        let mut col = |name: String| {
            debug_assert!(is_signal(&name, ch), "the signal {name} is not in the data dictionary (SIGNALS)");
            columns.add(name, n)
        };
        let (time, dt, pos, ds) = (col("time_s".into()), col("duration_s".into()), col("position_m".into()), col("distance_m".into()));
        let (v0, v1, vm, acc) = (col("speed_start_kmh".into()), col("speed_end_kmh".into()), col("speed_kmh".into()), col("acceleration_mps2".into()));
        let (grad, rad, tun, neu) = (col("gradient_permille".into()), col("curve_radius_m".into()), col("tunnel".into()), col("neutral_section".into()));
        let (fw, fin, fres) = (col("force_wheel_kn".into()), col("force_inertia_kn".into()), col("force_resistance_kn".into()));
        let (fgrad, fcur, fed) = (col("force_gradient_kn".into()), col("force_curve_kn".into()), col("force_electrodynamic_kn".into()));
        let (ffr, ftmax, fbmax) = (col("force_friction_kn".into()), col("force_traction_max_kn".into()), col("force_ed_brake_max_kn".into()));
        let (pw, ped, pfr) = (col("power_wheel_kw".into()), col("power_electrodynamic_kw".into()), col("power_friction_brake_kw".into()));
        let (adh, rpm, torque) = (col("adhesion_utilisation".into()), col("motor_speed_rpm".into()), col("motor_torque_nm".into()));
        let mut nodes = Vec::new();
        for (i, node) in ch.nodes.iter().enumerate() {
            let id = &node.id;
            match &node.model {
                NodeModel::Block(_) => nodes.push(NodeCols {
                    node: i,
                    p_in: col(format!("{id}_p_in_kw")),
                    p_out: col(format!("{id}_p_out_kw")),
                    loss: Some(col(format!("{id}_loss_kw"))),
                    load: false,
                }),
                NodeModel::DcLink => {
                    nodes.push(NodeCols { node: i, p_in: col(format!("{id}_in_kw")), p_out: col(format!("{id}_out_kw")), loss: None, load: false })
                }
                NodeModel::Load { .. } => {
                    let c = col(format!("{id}_kw"));
                    nodes.push(NodeCols { node: i, p_in: c, p_out: c, loss: None, load: true })
                }
                // their signals are the storage, rheostat and pantograph columns
                NodeModel::Storage { .. } | NodeModel::Rheostat { .. } | NodeModel::Pantograph => {}
            }
        }
        let (cool, aux, rheo, pant) = (col("cooling_kw".into()), col("auxiliary_kw".into()), col("rheostat_kw".into()), col("pantograph_kw".into()));
        let (uns, active) = (col("unserved_kw".into()), col("active_motors".into()));
        let n_groups = ch.traction.as_ref().map(|t| t.groups).unwrap_or(0);
        let groups = (0..n_groups).map(|g| col(format!("group_{}_power_kw", g + 1))).collect();
        let elec = col("electrified".into());
        let storage = ch
            .storages
            .iter()
            .map(|u| StorageCols {
                power: col(format!("{}_power_kw", u.id)),
                voltage: col(format!("{}_voltage_v", u.id)),
                current: col(format!("{}_current_a", u.id)),
                soc: col(format!("{}_soc", u.id)),
                soc_wh: col(format!("{}_soc_by_energy", u.id)),
                limit: col(format!("{}_limit", u.id)),
                loss: col(format!("{}_internal_loss_kw", u.id)),
            })
            .collect();
        let cols = Cols {
            time,
            dt,
            pos,
            ds,
            v0,
            v1,
            vm,
            acc,
            grad,
            rad,
            tun,
            neu,
            fw,
            fin,
            fres,
            fgrad,
            fcur,
            fed,
            ffr,
            ftmax,
            fbmax,
            pw,
            ped,
            pfr,
            adh,
            rpm,
            torque,
            nodes,
            cool,
            aux,
            rheo,
            pant,
            uns,
            active,
            groups,
            elec,
            storage,
        };
        Recorder { columns, cols: Some(cols) }
    }

    /// Records the signals of a solved step (before its storage state is committed).
    pub fn record(&mut self, s: &Step, st: &State, ch: &Chain, traj: &Trajectory) {
        let Some(k) = &self.cols else { return };
        let c = &mut self.columns.data;
        let i = s.i;
        // a trajectory that grows as it goes (a train the line slows down) grows the columns
        if c.first().is_some_and(|col| col.len() <= i) {
            for col in c.iter_mut() {
                col.resize(i + 1, 0.0);
            }
        }
        for (col, v) in [
            (k.time, traj.time_s[i]),
            (k.dt, s.dt),
            (k.pos, traj.position_m[i]),
            (k.ds, s.ds),
            (k.v0, s.v0 * 3.6),
            (k.v1, s.v1 * 3.6),
            (k.vm, s.vm * 3.6),
            (k.acc, s.a),
            (k.grad, s.grad),
            (k.rad, s.radius),
            (k.tun, s.tunnel as u8 as f64),
            (k.neu, s.neutral as u8 as f64),
            (k.fw, s.f_w * 1e-3),
            (k.fin, s.f_in * 1e-3),
            (k.fres, s.f_res * 1e-3),
            (k.fgrad, s.f_grad * 1e-3),
            (k.fcur, s.f_cur * 1e-3),
            (k.fed, s.f_ed * 1e-3),
            (k.ffr, s.f_fr * 1e-3),
            (k.ftmax, s.f_tmax * 1e-3),
            (k.fbmax, s.f_bmax * 1e-3),
            (k.pw, s.p_w * 1e-3),
            (k.ped, s.p_ed * 1e-3),
            (k.pfr, s.f_fr * s.vm * 1e-3),
            (k.adh, s.adhesion),
        ] {
            c[col][i] = v;
        }
        let w_mot = s.vm * ch.motor_rad_s_per_mps;
        c[k.rpm][i] = w_mot * 30.0 / std::f64::consts::PI;
        // per motor, like the motor's torque_max_nm
        let motors = ch.motors();
        c[k.torque][i] = if w_mot > 0.0 && motors > 0.0 { st.p_in[ch.motor] / (w_mot * motors) } else { 0.0 };
        let mut aux_now = 0.0;
        for nc in &k.nodes {
            let n = nc.node;
            c[nc.p_in][i] = st.p_in[n] * 1e-3;
            c[nc.p_out][i] = st.p_out[n] * 1e-3;
            if let Some(l) = nc.loss {
                c[l][i] = (st.p_out[n] - st.p_in[n]) * 1e-3;
            }
            if nc.load {
                aux_now += st.p_out[n];
            }
        }
        c[k.cool][i] = s.cooling_w * 1e-3;
        c[k.aux][i] = aux_now * 1e-3;
        c[k.rheo][i] = st.rheostat_w * 1e-3;
        c[k.pant][i] = s.p_pant * 1e-3;
        c[k.uns][i] = st.unserved_w * 1e-3;
        c[k.elec][i] = traj.electrified[i] as u8 as f64;
        match &ch.traction {
            Some(tg) => {
                c[k.active][i] = st.split.k as f64 * tg.motors_per_group;
                for (g, &col) in k.groups.iter().enumerate() {
                    c[col][i] = st.split.group_power(g as u32) * 1e-3;
                }
            }
            None => c[k.active][i] = ch.motors(),
        }
        for (u, sc) in k.storage.iter().enumerate() {
            let o = &st.storage_out[u];
            let model = &ch.storages[u].model;
            c[sc.power][i] = st.p_out[ch.storages[u].node] * 1e-3;
            c[sc.voltage][i] = o.voltage_v;
            c[sc.current][i] = o.current_a;
            c[sc.soc][i] = model.soc(&o.next);
            c[sc.soc_wh][i] = model.soc_wh(&o.next);
            c[sc.limit][i] = o.limit as u8 as f64;
            c[sc.loss][i] = o.loss_w * 1e-3;
        }
    }

    pub fn into_columns(self) -> Columns {
        self.columns
    }
}
