//! The energy ledger: every energy of a run booked step by step (J, each sum on its own), the peaks
//! and the counts, and the summary made from it, with the two balance identities.

use super::{Model, Step};
use crate::chain::{Chain, NodeModel, State};
use crate::profile::Trajectory;
use crate::results::{Overload, StorageSummary, Summary, UnservedEvent};
use crate::spec::topology::NodeKind;
use crate::spec::Season;

const J_PER_KWH: f64 = 3.6e6;
/// A wheel force above the effort curve by less than this fraction of it is rounding, not an excess.
const FORCE_ROUNDING: f64 = 1e-9;
/// Smoothing that may take more than this from the real accelerations is named in the warnings, %.
const SMOOTHING_BIAS_WARNING_PERCENT: f64 = 3.0;
/// A change of a unit's state of charge above this is named in the warnings.
const SOC_CHANGE_WARNING: f64 = 0.01;

/// What the steps booked, J unless named otherwise.
pub(crate) struct Ledger {
    /// Loss of every node (blocks only), and the nodes whose losses are the traction losses.
    loss_j: Vec<f64>,
    /// Per node (blocks only): the load beyond which its map holds its last value (W, all units),
    /// the steps loaded beyond it, and the highest load seen (W).
    map_end_w: Vec<f64>,
    over_steps: Vec<usize>,
    peak_load_w: Vec<f64>,
    blocks: Vec<usize>,
    traction_nodes: Vec<usize>,
    /// The constant loads, W: base auxiliaries of the season and the on-board battery supply.
    p_aux_base: f64,
    p_obb: f64,
    pant_pos: f64,
    pant_neg: f64,
    wheel_traction: f64,
    wheel_braking: f64,
    ed_brake: f64,
    friction: f64,
    aux_base: f64,
    cooling: f64,
    obb: f64,
    rheostat: f64,
    unserved: f64,
    /// Of which on stretches without catenary (the rest in neutral sections).
    unserved_unelectrified: f64,
    ed: f64,
    traction_loss: f64,
    traction_loss_all_on: f64,
    /// Storage: at the terminals, charged, discharged, internal losses, stored.
    st_terminal: f64,
    st_charged: f64,
    st_discharged: f64,
    st_loss: f64,
    st_stored: f64,
    /// Per unit: the DC-side energy through it and the time it was in use (J, s).
    st_use: Vec<(f64, f64)>,
    soc0: Option<f64>,
    soc_min: f64,
    /// Work of the wheel force, of its magnitude, and of gradient, resistance and curves.
    w_wheel: f64,
    w_abs: f64,
    w_grad: f64,
    w_res: f64,
    w_curve: f64,
    peak_drawn_w: f64,
    peak_fed_back_w: f64,
    max_adhesion: f64,
    max_excess_n: f64,
    traction_limit_exceeded_steps: usize,
    ed_brake_limited_steps: usize,
    cooling_unconverged_steps: usize,
    /// The unserved run in progress (start time, start position, energy) and those closed.
    unserved_run: Option<(f64, f64, f64)>,
    unserved_events: Vec<UnservedEvent>,
}

impl Ledger {
    pub fn new(ch: &Chain) -> Ledger {
        let (mut p_aux_base, mut p_obb) = (0.0, 0.0);
        for node in &ch.nodes {
            if let NodeModel::Load { power_w, .. } = &node.model {
                if node.kind == NodeKind::OnboardBatteryLoad {
                    p_obb += power_w;
                } else {
                    p_aux_base += power_w;
                }
            }
        }
        // motor + inverter losses (the traction losses of 2.5.16)
        let inverter = ch.nodes[ch.motor].parent.filter(|&p| ch.nodes[p].kind == NodeKind::MotorInverter);
        let soc0 = ch.storages.first().map(|u| u.model.soc(&u.model.initial()));
        Ledger {
            loss_j: vec![0.0; ch.nodes.len()],
            map_end_w: ch.nodes.iter().map(|n| n.block().map_or(f64::INFINITY, |b| b.n * b.p_max * b.map.max_power_pu())).collect(),
            over_steps: vec![0; ch.nodes.len()],
            peak_load_w: vec![0.0; ch.nodes.len()],
            blocks: (0..ch.nodes.len()).filter(|&i| ch.nodes[i].block().is_some()).collect(),
            traction_nodes: std::iter::once(ch.motor).chain(inverter).collect(),
            p_aux_base,
            p_obb,
            pant_pos: 0.0,
            pant_neg: 0.0,
            wheel_traction: 0.0,
            wheel_braking: 0.0,
            ed_brake: 0.0,
            friction: 0.0,
            aux_base: 0.0,
            cooling: 0.0,
            obb: 0.0,
            rheostat: 0.0,
            unserved: 0.0,
            unserved_unelectrified: 0.0,
            ed: 0.0,
            traction_loss: 0.0,
            traction_loss_all_on: 0.0,
            st_terminal: 0.0,
            st_charged: 0.0,
            st_discharged: 0.0,
            st_loss: 0.0,
            st_stored: 0.0,
            st_use: vec![(0.0, 0.0); ch.storages.len()],
            soc0,
            soc_min: soc0.unwrap_or(0.0),
            w_wheel: 0.0,
            w_abs: 0.0,
            w_grad: 0.0,
            w_res: 0.0,
            w_curve: 0.0,
            peak_drawn_w: 0.0,
            peak_fed_back_w: 0.0,
            max_adhesion: 0.0,
            max_excess_n: 0.0,
            traction_limit_exceeded_steps: 0,
            ed_brake_limited_steps: 0,
            cooling_unconverged_steps: 0,
            unserved_run: None,
            unserved_events: Vec::new(),
        }
    }

    /// Books a solved step (before its storage state is committed).
    pub fn book(&mut self, s: &Step, st: &State, ch: &Chain, traj: &Trajectory) {
        let (i, dt) = (s.i, s.dt);
        // a planned step at full traction meets the curve at its mean speed: rounding aside
        if s.f_w > s.f_tmax * (1.0 + FORCE_ROUNDING) {
            self.traction_limit_exceeded_steps += 1;
            self.max_excess_n = self.max_excess_n.max(s.f_w - s.f_tmax);
        }
        self.ed_brake_limited_steps += usize::from(s.ed_limited);
        self.cooling_unconverged_steps += usize::from(!st.converged);
        for &k in &self.blocks {
            self.loss_j[k] += (st.p_out[k] - st.p_in[k]) * dt;
            let load = st.p_in[k].abs();
            self.peak_load_w[k] = self.peak_load_w[k].max(load);
            self.over_steps[k] += usize::from(load > self.map_end_w[k] * (1.0 + 1e-9));
        }
        for (u, unit) in ch.storages.iter().enumerate() {
            let o = &st.storage_out[u];
            let p_t = st.p_out[unit.node];
            self.st_terminal += p_t * dt;
            if p_t > 0.0 {
                self.st_charged += p_t * dt;
            } else {
                self.st_discharged -= p_t * dt;
            }
            if p_t != 0.0 {
                let dc = unit.converter.map_or(p_t, |c| st.p_out[c]);
                self.st_use[u].0 += dc.abs() * dt;
                self.st_use[u].1 += dt;
            }
            self.st_loss += o.loss_w * dt;
            self.st_stored += o.stored_j;
            if u == 0 {
                self.soc_min = self.soc_min.min(unit.model.soc(&o.next));
            }
        }
        // unserved demand, as runs of steps with where and when
        if st.unserved_w > 0.0 {
            let run = self.unserved_run.get_or_insert((traj.time_s[i], traj.position_m[i], 0.0));
            run.2 += st.unserved_w * dt;
        } else {
            self.close_unserved(traj, i);
        }
        let trac_loss: f64 = self.traction_nodes.iter().map(|&k| st.p_out[k] - st.p_in[k]).sum();
        self.traction_loss += trac_loss * dt;
        self.traction_loss_all_on += if ch.traction.is_some() { st.traction_loss_all_on_w } else { trac_loss } * dt;
        self.cooling += s.cooling_w * dt;
        self.aux_base += self.p_aux_base * dt;
        self.obb += self.p_obb * dt;
        self.rheostat += st.rheostat_w * dt;
        self.unserved += st.unserved_w * dt;
        if !traj.electrified[i] {
            self.unserved_unelectrified += st.unserved_w * dt;
        }
        self.ed += s.p_ed * dt;
        if s.p_pant >= 0.0 {
            self.pant_pos += s.p_pant * dt;
        } else {
            self.pant_neg -= s.p_pant * dt;
        }
        if s.p_w >= 0.0 {
            self.wheel_traction += s.p_w * dt;
        } else {
            self.wheel_braking -= s.p_w * dt;
        }
        if s.p_ed < 0.0 {
            self.ed_brake -= s.p_ed * dt;
        }
        self.friction -= s.f_fr * s.ds;
        self.w_wheel += s.f_w * s.vm * dt;
        self.w_abs += (s.f_w * s.vm * dt).abs();
        self.w_grad += s.f_grad * s.ds;
        self.w_res += s.f_res * s.ds;
        self.w_curve += s.f_cur * s.ds;
        self.peak_drawn_w = self.peak_drawn_w.max(s.p_pant);
        self.peak_fed_back_w = self.peak_fed_back_w.max(-s.p_pant);
        self.max_adhesion = self.max_adhesion.max(s.adhesion);
    }

    /// Each storage unit's mean DC-side power while in use, W (0 for one never used).
    pub fn storage_rates_w(&self) -> Vec<f64> {
        self.st_use.iter().map(|&(e, t)| if t > 0.0 { e / t } else { 0.0 }).collect()
    }

    /// Ends the unserved run in progress, if any, at sample `i`.
    fn close_unserved(&mut self, traj: &Trajectory, i: usize) {
        if let Some((t0, x0, e)) = self.unserved_run.take() {
            self.unserved_events.push(UnservedEvent { start_s: t0, end_s: traj.time_s[i], start_m: x0, end_m: traj.position_m[i], energy_kwh: e / J_PER_KWH });
        }
    }
}

impl Summary {
    /// The summary of a run from its ledger: totals in kWh, indicators, the balance residuals and
    /// the warnings. `st`: the chain's state after the last step; `restore_j`: the pantograph energy
    /// that brings the storage back to its start state (`None`: it cannot be brought back).
    pub(crate) fn from_ledger(mut l: Ledger, model: &Model, traj: &Trajectory, st: &State, restore_j: Option<f64>) -> Summary {
        let (veh, ch) = (&model.vehicle, &model.chain);
        let n = traj.steps();
        l.close_unserved(traj, n);
        let k = 1.0 / J_PER_KWH;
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
            traction_limit_exceeded_steps: l.traction_limit_exceeded_steps,
            ed_brake_limited_steps: l.ed_brake_limited_steps,
            cooling_unconverged_steps: l.cooling_unconverged_steps,
            unserved_events: std::mem::take(&mut l.unserved_events),
            ..Default::default()
        };
        if let Some(s0) = l.soc0 {
            s.soc_start = Some(s0);
            s.soc_end = Some(ch.storages[0].model.soc(&st.storage[0]));
            s.soc_min = Some(l.soc_min);
        }
        s.energy_storage_charged_kwh = l.st_charged * k;
        s.energy_storage_discharged_kwh = l.st_discharged * k;
        s.storage_losses_kwh = l.st_loss * k;
        let rates = l.storage_rates_w();
        s.storage = ch
            .storages
            .iter()
            .enumerate()
            .map(|(u, unit)| StorageSummary {
                id: unit.id.clone(),
                soc_start: unit.model.soc(&unit.model.initial()),
                soc_end: unit.model.soc(&st.storage[u]),
                mean_power_kw: rates[u] * 1e-3,
            })
            .collect();
        let (v_first, v_last) = (traj.speed_mps[0], traj.speed_mps[n]);
        let de_kin = 0.5 * veh.mass_eff * (v_last * v_last - v_first * v_first);
        let distance = traj.position_m[n] - traj.position_m[0];
        s.distance_km = distance * 1e-3;
        s.duration_s = traj.time_s[n] - traj.time_s[0];
        s.energy_pantograph_consumed_kwh = l.pant_pos * k;
        s.energy_pantograph_regenerated_kwh = l.pant_neg * k;
        s.energy_pantograph_net_kwh = (l.pant_pos - l.pant_neg) * k;
        s.energy_wheel_traction_kwh = l.wheel_traction * k;
        s.energy_wheel_braking_kwh = l.wheel_braking * k;
        s.energy_electrodynamic_brake_kwh = l.ed_brake * k;
        s.energy_friction_brake_kwh = l.friction.max(0.0) * k;
        s.energy_rheostat_kwh = l.rheostat * k;
        s.energy_auxiliary_base_kwh = l.aux_base * k;
        s.energy_cooling_kwh = l.cooling * k;
        s.energy_onboard_battery_kwh = l.obb * k;
        s.energy_auxiliary_kwh = (l.aux_base + l.cooling + l.obb) * k;
        s.energy_unserved_kwh = l.unserved * k;
        s.energy_unserved_unelectrified_kwh = l.unserved_unelectrified * k;
        let mut loss_total = 0.0;
        for &i in &l.blocks {
            s.losses_kwh.insert(ch.nodes[i].id.clone(), l.loss_j[i] * k);
            loss_total += l.loss_j[i];
        }
        s.losses_total_kwh = loss_total * k;
        s.overloads = l
            .blocks
            .iter()
            .filter(|&&i| l.over_steps[i] > 0)
            .map(|&i| {
                let rating = ch.nodes[i].block().map_or(f64::INFINITY, |b| b.n * b.p_max);
                Overload { id: ch.nodes[i].id.clone(), steps: l.over_steps[i], peak_load_pu: l.peak_load_w[i] / rating }
            })
            .collect();
        s.traction_losses_kwh = l.traction_loss * k;
        s.traction_losses_all_on_kwh = l.traction_loss_all_on * k;
        s.traction_loss_saving_kwh = (l.traction_loss_all_on - l.traction_loss) * k;
        if !ch.storages.is_empty() {
            s.energy_storage_change_kwh = Some(l.st_stored * k);
            s.energy_pantograph_net_corrected_kwh = restore_j.map(|e| s.energy_pantograph_net_kwh + e * k);
        }
        let net = s.energy_pantograph_net_corrected_kwh.unwrap_or(s.energy_pantograph_net_kwh);
        s.wh_per_km = if distance > 0.0 { net * 1e3 / s.distance_km } else { 0.0 };
        s.wh_per_tkm = if distance > 0.0 { s.wh_per_km / (veh.mass * 1e-3) } else { 0.0 };
        s.peak_pantograph_power_kw = l.peak_drawn_w * 1e-3;
        s.peak_regenerated_power_kw = l.peak_fed_back_w * 1e-3;
        s.max_adhesion_utilisation = l.max_adhesion;
        s.max_traction_excess_kn = l.max_excess_n * 1e-3;

        // the two balance identities, each side summed independently
        let lhs = l.pant_pos - l.pant_neg;
        let loads = l.aux_base + l.cooling + l.obb;
        // the storage takes at its terminals what it stores plus its internal losses
        let rhs = l.ed + loss_total + loads + l.rheostat - l.unserved + l.st_terminal;
        let scale = l.pant_pos + l.pant_neg + l.ed.abs() + loss_total + loads + l.rheostat + l.unserved + l.st_charged + l.st_discharged;
        s.energy_balance_residual = if scale > 0.0 { (lhs - rhs).abs() / scale } else { 0.0 };
        let rhs_v = de_kin + l.w_grad + l.w_res + l.w_curve;
        let scale_v = l.w_abs + de_kin.abs() + l.w_grad.abs() + l.w_res + l.w_curve;
        s.vehicle_balance_residual = if scale_v > 0.0 { (l.w_wheel - rhs_v).abs() / scale_v } else { 0.0 };
        s.warnings = warnings(&s, distance);
        s.chain = ch
            .nodes
            .iter()
            .map(|n| crate::results::ChainNode { id: n.id.clone(), kind: n.kind.name().to_string(), feeds: n.parent.map(|p| ch.nodes[p].id.clone()) })
            .collect();
        s
    }
}

/// What a run's summary must say beside its figures.
fn warnings(s: &Summary, distance_m: f64) -> Vec<String> {
    let mut w = Vec::new();
    if s.traction_limit_exceeded_steps > 0 {
        w.push(format!(
            "the profile asks for more traction than the effort curve and adhesion allow in {} steps (by up to {:.1} kN): the train cannot drive it as given",
            s.traction_limit_exceeded_steps, s.max_traction_excess_kn
        ));
    }
    if s.energy_unserved_kwh > 0.0 {
        let (off, neutral) = (s.energy_unserved_unelectrified_kwh, s.energy_unserved_kwh - s.energy_unserved_unelectrified_kwh);
        let mut where_ = Vec::new();
        if off > 0.0 {
            where_.push(format!("{off:.3} kWh on unelectrified stretches"));
        }
        if neutral > 0.0 {
            where_.push(format!("{neutral:.3} kWh in neutral sections"));
        }
        w.push(format!(
            "{:.3} kWh of demand could not be served where there is no catenary ({}): the net pantograph energy leaves it out (see column unserved_kw and unserved_events)",
            s.energy_unserved_kwh,
            where_.join(", ")
        ));
    }
    for u in &s.storage {
        if (u.soc_end - u.soc_start).abs() > SOC_CHANGE_WARNING {
            w.push(match s.energy_pantograph_net_corrected_kwh {
                Some(c) => format!(
                    "the state of charge of {} went from {:.3} to {:.3}: the net pantograph energy leaves that change out; energy_pantograph_net_corrected_kwh ({c:.2} kWh) brings the storage back through the chain, and Wh/km and Wh/(t km) use it",
                    u.id, u.soc_start, u.soc_end
                ),
                None => format!(
                    "the state of charge of {} went from {:.3} to {:.3}, and the storage cannot be brought back to its start state through the chain: the net pantograph energy and Wh/km leave that change out",
                    u.id, u.soc_start, u.soc_end
                ),
            });
        }
    }
    for o in &s.overloads {
        w.push(format!(
            "{} ran beyond its efficiency map in {} steps, at up to {:.2} times its rated power (p_max_kw): its efficiency there is held at the map's last point",
            o.id, o.steps, o.peak_load_pu
        ));
    }
    if s.cooling_unconverged_steps > 0 {
        w.push(format!("the cooling loop did not converge in {} steps", s.cooling_unconverged_steps));
    }
    let sm = &s.smoothing;
    if sm.applied && sm.estimated_bias_percent < -SMOOTHING_BIAS_WARNING_PERCENT {
        w.push(format!(
            "smoothing over {:.0} s may take about {:.1} % from the trace's real accelerations (estimated_bias_percent): the energy is likely underestimated; a cleaner trace or a narrower --smoothing window bounds it",
            sm.window_s, -sm.estimated_bias_percent
        ));
    }
    if let Some(d) = s.position_deviation_max_m {
        if d > 1.0 + 0.01 * distance_m {
            w.push(format!("the given positions differ from those integrated from the speed by up to {d:.1} m: positions are taken from the speed"));
        }
    }
    w
}
