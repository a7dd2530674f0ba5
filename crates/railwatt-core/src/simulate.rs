//! The backward energy simulation: a trajectory pushed from the wheel through the chain to the
//! pantograph, step by step. A pure function of (model, trajectory).

use crate::chain::{self, Chain, NodeModel};
use crate::error::{Error, Issues, Result};
use crate::profile::Trajectory;
use crate::results::{Columns, Results, StorageSummary, Summary, UnservedEvent};
use crate::spec::{ProfileSpec, Season, SimulationOptions, TopologySpec, TrainSpec};
use crate::vehicle::Vehicle;

const J_PER_KWH: f64 = 3.6e6;

/// A train compiled with a topology for one season: everything the time loop needs, in SI units.
#[derive(Debug, Clone)]
pub struct Model {
    pub train_name: String,
    pub vehicle: Vehicle,
    pub chain: Chain,
    pub season: Season,
}

impl Model {
    /// Validates the train (every problem is reported) and compiles it with the topology.
    pub fn compile(train: &TrainSpec, topology: &TopologySpec, options: &SimulationOptions) -> Result<Model> {
        let mut is = Issues::new("train");
        train.validate(&mut is);
        let mut io = Issues::new("options");
        options.validate(&mut io);
        is.list.extend(io.list);
        if !is.is_empty() {
            return Err(Error::Spec(is.list));
        }
        let topology = chain::specialise(topology, train, options)?;
        let mut chain = chain::compile(train, &topology, options.season)?;
        chain.storage_control = options.storage_control.clone();
        chain.storage_order = chain::storage_order(&chain, options.storage_control.priority);
        chain::configure_traction(&mut chain, train, options.partial_switch_off, options.load_distribution)?;
        Ok(Model { train_name: train.name.clone(), vehicle: Vehicle::from_spec(&train.vehicle), chain, season: options.season })
    }
}

/// Column indices of the per-node signals.
struct NodeCols {
    node: usize,
    p_in: usize,
    p_out: usize,
    loss: Option<usize>,
}

/// Simulates a profile as given in a spec (checked and smoothed first).
pub fn simulate_profile(model: &Model, profile: &ProfileSpec, options: &SimulationOptions) -> Result<Results> {
    let traj = Trajectory::from_spec(profile, options.smoothing)?;
    simulate(model, &traj)
}

/// Simulates a prepared trajectory.
pub fn simulate(model: &Model, traj: &Trajectory) -> Result<Results> {
    simulate_recorded(model, traj, true)
}

/// Simulates a prepared trajectory; with `record == false` only the summary is kept (the time
/// series are not stored: for parameter studies).
pub fn simulate_recorded(model: &Model, traj: &Trajectory, record: bool) -> Result<Results> {
    let n = traj.steps();
    if n == 0 {
        return Err(Error::spec("profile", "time_s", "a profile needs at least 2 samples"));
    }
    let veh = &model.vehicle;
    let ch = &model.chain;
    let mut cols = Columns::default();
    // a column of n rows, named as by format!; without recording none is made (nor its name), and
    // the index is never used
    macro_rules! col {
        ($($name:tt)+) => {
            if record { cols.add(format!($($name)+), n) } else { 0 }
        };
    }
    let c_time = col!("time_s");
    let c_dt = col!("duration_s");
    let c_pos = col!("position_m");
    let c_ds = col!("distance_m");
    let c_v0 = col!("speed_start_kmh");
    let c_v1 = col!("speed_end_kmh");
    let c_vm = col!("speed_kmh");
    let c_acc = col!("acceleration_mps2");
    let c_grad = col!("gradient_permille");
    let c_rad = col!("curve_radius_m");
    let c_tun = col!("tunnel");
    let c_neu = col!("neutral_section");
    let c_fw = col!("force_wheel_kn");
    let c_fin = col!("force_inertia_kn");
    let c_fres = col!("force_resistance_kn");
    let c_fgrad = col!("force_gradient_kn");
    let c_fcur = col!("force_curve_kn");
    let c_fed = col!("force_electrodynamic_kn");
    let c_ffr = col!("force_friction_kn");
    let c_ftmax = col!("force_traction_max_kn");
    let c_fbmax = col!("force_ed_brake_max_kn");
    let c_pw = col!("power_wheel_kw");
    let c_ped = col!("power_electrodynamic_kw");
    let c_pfr = col!("power_friction_brake_kw");
    let c_adh = col!("adhesion_utilisation");
    let c_rpm = col!("motor_speed_rpm");
    let c_torque = col!("motor_torque_nm");
    let mut node_cols = Vec::new();
    for (i, node) in ch.nodes.iter().enumerate() {
        match &node.model {
            NodeModel::Block(_) => node_cols.push(NodeCols {
                node: i,
                p_in: col!("{}_p_in_kw", node.id),
                p_out: col!("{}_p_out_kw", node.id),
                loss: Some(col!("{}_loss_kw", node.id)),
            }),
            NodeModel::DcLink => node_cols.push(NodeCols { node: i, p_in: col!("{}_in_kw", node.id), p_out: col!("{}_out_kw", node.id), loss: None }),
            // its signals are the storage columns below
            NodeModel::Storage { .. } => {}
            NodeModel::Load { .. } => {
                let c = col!("{}_kw", node.id);
                node_cols.push(NodeCols { node: i, p_in: c, p_out: c, loss: None })
            }
            // their powers are the columns rheostat_kw and pantograph_kw
            NodeModel::Rheostat { .. } | NodeModel::Pantograph => {}
        }
    }
    let c_cool = col!("cooling_kw");
    let c_aux = col!("auxiliary_kw");
    let c_rheo = col!("rheostat_kw");
    let c_pant = col!("pantograph_kw");
    let c_uns = col!("unserved_kw");
    let c_active = col!("active_motors");
    let groups = ch.traction.as_ref().map(|t| t.groups).unwrap_or(0);
    let c_groups: Vec<usize> = (0..groups).map(|g| col!("group_{}_power_kw", g + 1)).collect();
    // motor + inverter losses (the traction losses of 2.5.16)
    let inverter = ch.nodes[ch.motor].parent.filter(|&p| ch.nodes[p].kind == "motor_inverter");
    let traction_nodes: Vec<usize> = std::iter::once(ch.motor).chain(inverter).collect();
    let (mut e_trac_loss, mut e_trac_loss_all_on) = (0.0, 0.0);
    let c_elec = col!("electrified");
    struct StorageCols {
        power: usize,
        voltage: usize,
        current: usize,
        soc: usize,
        soc_wh: usize,
        limit: usize,
        loss: usize,
    }
    let s_cols: Vec<StorageCols> = ch
        .storages
        .iter()
        .map(|u| StorageCols {
            power: col!("{}_power_kw", u.id),
            voltage: col!("{}_voltage_v", u.id),
            current: col!("{}_current_a", u.id),
            soc: col!("{}_soc", u.id),
            soc_wh: col!("{}_soc_wh", u.id),
            limit: col!("{}_limit", u.id),
            loss: col!("{}_internal_loss_kw", u.id),
        })
        .collect();
    let (mut e_st_term, mut e_st_ch, mut e_st_dis, mut e_st_loss, mut e_st_stored) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let soc0 = ch.storages.first().map(|u| u.model.soc(&u.model.initial()));
    let mut soc_min = soc0.unwrap_or(0.0);
    let mut uns_run: Option<(f64, f64, f64)> = None; // start time, start position, energy

    let mut st = ch.new_state();
    let mut s = Summary {
        train: model.train_name.clone(),
        topology: ch.name.clone(),
        season: match model.season {
            Season::Summer => "summer",
            Season::Winter => "winter",
            Season::AutumnSpring => "autumn-spring",
        }
        .to_string(),
        steps: n,
        smoothing: traj.smoothing.clone(),
        position_deviation_max_m: traj.position_deviation_max_m,
        ..Default::default()
    };
    let mut loss_j = vec![0.0; ch.nodes.len()];
    let (mut e_pant_pos, mut e_pant_neg, mut e_wt, mut e_wb, mut e_ed_brake, mut e_fric) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut e_aux_base, mut e_cool, mut e_obb, mut e_rheo, mut e_uns, mut e_ed) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut w_fw, mut w_abs, mut w_grad, mut w_res, mut w_cur) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut peak_p, mut peak_r, mut max_adh, mut max_excess) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    // the constant loads: base auxiliaries of the season and the on-board battery supply
    let (mut p_aux_base, mut p_obb) = (0.0, 0.0);
    for node in &ch.nodes {
        if let NodeModel::Load { power_w, .. } = &node.model {
            if node.kind == "onboard_battery_load" {
                p_obb += power_w;
            } else {
                p_aux_base += power_w;
            }
        }
    }
    let g_adh_t = veh.adhesion_traction * veh.traction_mass * crate::vehicle::G;
    let g_adh_b = veh.adhesion_braking * veh.traction_mass * crate::vehicle::G;

    for i in 0..n {
        let dt = traj.time_s[i + 1] - traj.time_s[i];
        let (v0, v1) = (traj.speed_mps[i], traj.speed_mps[i + 1]);
        let vm = 0.5 * (v0 + v1);
        let a = (v1 - v0) / dt;
        let ds = vm * dt;
        let grad = traj.gradient_permille[i];
        let radius = traj.curve_radius_m[i];
        let tunnel = traj.tunnel[i];
        // no catenary: a neutral section or a stretch without one
        let neutral = traj.neutral_section[i] || !traj.electrified[i];
        let [f_in, f_res, f_grad, f_cur] = veh.step_forces(a, vm, tunnel, grad, radius);
        let f_w = f_in + f_res + f_grad + f_cur;
        let f_tmax = veh.traction_max(vm);
        let f_bmax = veh.ed_brake_max(vm);
        let mut f_ed = if f_w >= 0.0 { f_w } else { f_w.max(-f_bmax) };
        if f_w > f_tmax {
            s.traction_limit_exceeded_steps += 1;
            max_excess = max_excess.max(f_w - f_tmax);
        }
        let w_pu = vm * ch.speed_pu_per_mps;
        let p_wanted = f_ed * vm;
        let Some(p_ed) = ch.solve_limited(&mut st, p_wanted, w_pu, neutral, dt) else {
            return Err(Error::Simulation(format!("step {i} at t = {} s: the DC link cannot absorb even zero electrodynamic braking", traj.time_s[i])));
        };
        if p_ed != p_wanted {
            f_ed = if vm > 0.0 { p_ed / vm } else { 0.0 };
            s.ed_brake_limited_steps += 1;
        }
        if !st.converged {
            s.cooling_unconverged_steps += 1;
        }
        let f_fr = f_w - f_ed;
        let p_w = f_w * vm;

        let c = &mut cols.data;
        let adh = if f_ed >= 0.0 {
            if g_adh_t > 0.0 {
                f_ed / g_adh_t
            } else {
                0.0
            }
        } else if g_adh_b > 0.0 {
            -f_ed / g_adh_b
        } else {
            0.0
        };
        let cool = if ch.cooling_load.is_some() { st.cooling_w } else { 0.0 };
        let p_pant = st.p_out[ch.pantograph];
        for nc in &node_cols {
            if nc.loss.is_some() {
                loss_j[nc.node] += (st.p_out[nc.node] - st.p_in[nc.node]) * dt;
            }
        }
        if record {
            c[c_time][i] = traj.time_s[i];
            c[c_dt][i] = dt;
            c[c_pos][i] = traj.position_m[i];
            c[c_ds][i] = ds;
            c[c_v0][i] = v0 * 3.6;
            c[c_v1][i] = v1 * 3.6;
            c[c_vm][i] = vm * 3.6;
            c[c_acc][i] = a;
            c[c_grad][i] = grad;
            c[c_rad][i] = radius;
            c[c_tun][i] = tunnel as u8 as f64;
            c[c_neu][i] = neutral as u8 as f64;
            c[c_fw][i] = f_w * 1e-3;
            c[c_fin][i] = f_in * 1e-3;
            c[c_fres][i] = f_res * 1e-3;
            c[c_fgrad][i] = f_grad * 1e-3;
            c[c_fcur][i] = f_cur * 1e-3;
            c[c_fed][i] = f_ed * 1e-3;
            c[c_ffr][i] = f_fr * 1e-3;
            c[c_ftmax][i] = f_tmax * 1e-3;
            c[c_fbmax][i] = f_bmax * 1e-3;
            c[c_pw][i] = p_w * 1e-3;
            c[c_ped][i] = p_ed * 1e-3;
            c[c_pfr][i] = f_fr * vm * 1e-3;
            c[c_adh][i] = adh;
            let w_mot = vm * ch.motor_rad_s_per_mps;
            c[c_rpm][i] = w_mot * 30.0 / std::f64::consts::PI;
            c[c_torque][i] = if w_mot > 0.0 { st.p_in[ch.motor] / w_mot } else { 0.0 };
            let mut aux_now = 0.0;
            for nc in &node_cols {
                let k = nc.node;
                c[nc.p_in][i] = st.p_in[k] * 1e-3;
                c[nc.p_out][i] = st.p_out[k] * 1e-3;
                if let Some(l) = nc.loss {
                    c[l][i] = (st.p_out[k] - st.p_in[k]) * 1e-3;
                }
                if let NodeModel::Load { .. } = &ch.nodes[k].model {
                    aux_now += st.p_out[k];
                }
            }
            c[c_cool][i] = cool * 1e-3;
            c[c_aux][i] = aux_now * 1e-3;
            c[c_rheo][i] = st.rheostat_w * 1e-3;
            c[c_pant][i] = p_pant * 1e-3;
            c[c_uns][i] = st.unserved_w * 1e-3;
            c[c_elec][i] = traj.electrified[i] as u8 as f64;
            match &ch.traction {
                Some(tg) => {
                    c[c_active][i] = st.split.k as f64 * tg.motors_per_group;
                    for (g, &col) in c_groups.iter().enumerate() {
                        c[col][i] = st.split.group_power(g as u32) * 1e-3;
                    }
                }
                None => c[c_active][i] = ch.motors(),
            }
        }
        for (u, sc) in s_cols.iter().enumerate() {
            let o = &st.storage_out[u];
            let p_t = st.p_out[ch.storages[u].node];
            let soc = ch.storages[u].model.soc(&o.next);
            if record {
                c[sc.power][i] = p_t * 1e-3;
                c[sc.voltage][i] = o.voltage_v;
                c[sc.current][i] = o.current_a;
                c[sc.soc][i] = soc;
                c[sc.soc_wh][i] = ch.storages[u].model.soc_wh(&o.next);
                c[sc.limit][i] = o.limit as u8 as f64;
                c[sc.loss][i] = o.loss_w * 1e-3;
            }
            e_st_term += p_t * dt;
            if p_t > 0.0 {
                e_st_ch += p_t * dt;
            } else {
                e_st_dis -= p_t * dt;
            }
            e_st_loss += o.loss_w * dt;
            e_st_stored += o.stored_j;
            if u == 0 {
                soc_min = soc_min.min(soc);
            }
        }
        ch.commit_storage(&mut st);
        // unserved demand, as runs of steps with where and when
        if st.unserved_w > 0.0 {
            let run = uns_run.get_or_insert((traj.time_s[i], traj.position_m[i], 0.0));
            run.2 += st.unserved_w * dt;
        } else if let Some((t0, x0, e)) = uns_run.take() {
            s.unserved_events.push(UnservedEvent { start_s: t0, end_s: traj.time_s[i], start_m: x0, end_m: traj.position_m[i], energy_kwh: e / J_PER_KWH });
        }
        let trac_loss: f64 = traction_nodes.iter().map(|&k| st.p_out[k] - st.p_in[k]).sum();
        e_trac_loss += trac_loss * dt;
        e_trac_loss_all_on += if ch.traction.is_some() { st.traction_loss_all_on_w } else { trac_loss } * dt;
        e_cool += cool * dt;
        e_aux_base += p_aux_base * dt;
        e_obb += p_obb * dt;
        e_rheo += st.rheostat_w * dt;
        e_uns += st.unserved_w * dt;
        e_ed += p_ed * dt;
        if p_pant >= 0.0 {
            e_pant_pos += p_pant * dt;
        } else {
            e_pant_neg -= p_pant * dt;
        }
        if p_w >= 0.0 {
            e_wt += p_w * dt;
        } else {
            e_wb -= p_w * dt;
        }
        if p_ed < 0.0 {
            e_ed_brake -= p_ed * dt;
        }
        e_fric -= f_fr * ds;
        w_fw += f_w * vm * dt;
        w_abs += (f_w * vm * dt).abs();
        w_grad += f_grad * ds;
        w_res += f_res * ds;
        w_cur += f_cur * ds;
        peak_p = peak_p.max(p_pant);
        peak_r = peak_r.max(-p_pant);
        max_adh = max_adh.max(adh);
    }

    if let Some((t0, x0, e)) = uns_run.take() {
        s.unserved_events.push(UnservedEvent { start_s: t0, end_s: traj.time_s[n], start_m: x0, end_m: traj.position_m[n], energy_kwh: e / J_PER_KWH });
    }
    // totals
    let k = 1.0 / J_PER_KWH;
    if let Some(s0) = soc0 {
        s.soc_start = Some(s0);
        s.soc_end = Some(ch.storages[0].model.soc(&st.storage[0]));
        s.soc_min = Some(soc_min);
    }
    s.energy_storage_charged_kwh = e_st_ch * k;
    s.energy_storage_discharged_kwh = e_st_dis * k;
    s.storage_stored_change_kwh = e_st_stored * k;
    let conv_loss: f64 = ch.storages.iter().filter_map(|u| u.converter).map(|c| loss_j[c]).sum();
    s.storage_losses_kwh = (e_st_loss + conv_loss) * k;
    s.storage = ch.storages.iter().enumerate().map(|(u, unit)| StorageSummary { id: unit.id.clone(), soc_end: unit.model.soc(&st.storage[u]) }).collect();
    let v_first = traj.speed_mps[0];
    let v_last = traj.speed_mps[n];
    let de_kin = 0.5 * veh.mass_eff * (v_last * v_last - v_first * v_first);
    let distance = traj.position_m[n] - traj.position_m[0];
    s.distance_km = distance * 1e-3;
    s.duration_s = traj.time_s[n] - traj.time_s[0];
    s.energy_pantograph_consumed_kwh = e_pant_pos * k;
    s.energy_pantograph_regenerated_kwh = e_pant_neg * k;
    s.energy_pantograph_net_kwh = (e_pant_pos - e_pant_neg) * k;
    s.energy_wheel_traction_kwh = e_wt * k;
    s.energy_wheel_braking_kwh = e_wb * k;
    s.energy_electrodynamic_brake_kwh = e_ed_brake * k;
    s.energy_friction_brake_kwh = e_fric.max(0.0) * k;
    s.energy_rheostat_kwh = e_rheo * k;
    s.energy_auxiliary_base_kwh = e_aux_base * k;
    s.energy_cooling_kwh = e_cool * k;
    s.energy_onboard_battery_kwh = e_obb * k;
    s.energy_auxiliary_kwh = (e_aux_base + e_cool + e_obb) * k;
    s.energy_unserved_kwh = e_uns * k;
    let mut loss_total = 0.0;
    for (i, node) in ch.nodes.iter().enumerate() {
        if node.block().is_some() {
            s.losses_kwh.insert(node.id.clone(), loss_j[i] * k);
            loss_total += loss_j[i];
        }
    }
    s.losses_total_kwh = loss_total * k;
    s.traction_losses_kwh = e_trac_loss * k;
    s.traction_losses_all_on_kwh = e_trac_loss_all_on * k;
    s.traction_loss_saving_kwh = (e_trac_loss_all_on - e_trac_loss) * k;
    s.wh_per_km = if distance > 0.0 { s.energy_pantograph_net_kwh * 1e3 / s.distance_km } else { 0.0 };
    s.wh_per_tkm = if distance > 0.0 { s.wh_per_km / (veh.mass * 1e-3) } else { 0.0 };
    s.peak_pantograph_power_kw = peak_p * 1e-3;
    s.peak_regenerated_power_kw = peak_r * 1e-3;
    s.max_adhesion_utilisation = max_adh;
    s.max_traction_excess_kn = max_excess * 1e-3;

    // the two balance identities, each side summed independently
    let lhs = e_pant_pos - e_pant_neg;
    let loads = e_aux_base + e_cool + e_obb;
    // the storage takes at its terminals what it stores plus its internal losses
    let rhs = e_ed + loss_total + loads + e_rheo - e_uns + e_st_term;
    let scale = e_pant_pos + e_pant_neg + e_ed.abs() + loss_total + loads + e_rheo + e_uns + e_st_ch + e_st_dis;
    s.energy_balance_residual = if scale > 0.0 { (lhs - rhs).abs() / scale } else { 0.0 };
    let rhs_v = de_kin + w_grad + w_res + w_cur;
    let scale_v = w_abs + de_kin.abs() + w_grad.abs() + w_res + w_cur;
    s.vehicle_balance_residual = if scale_v > 0.0 { (w_fw - rhs_v).abs() / scale_v } else { 0.0 };

    if s.traction_limit_exceeded_steps > 0 {
        s.warnings.push(format!(
            "the profile asks for more traction than the effort curve and adhesion allow in {} steps (by up to {:.1} kN): the train cannot drive it as given",
            s.traction_limit_exceeded_steps, s.max_traction_excess_kn
        ));
    }
    if s.energy_unserved_kwh > 0.0 {
        s.warnings.push(format!("{:.3} kWh of demand could not be served in neutral sections (see column unserved_kw)", s.energy_unserved_kwh));
    }
    if s.cooling_unconverged_steps > 0 {
        s.warnings.push(format!("the cooling loop did not converge in {} steps", s.cooling_unconverged_steps));
    }
    if let Some(d) = s.position_deviation_max_m {
        if d > 1.0 + 0.01 * distance {
            s.warnings.push(format!("the given positions differ from those integrated from the speed by up to {d:.1} m: positions are taken from the speed"));
        }
    }
    Ok(Results { columns: cols, summary: s })
}
