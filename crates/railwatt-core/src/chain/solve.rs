//! One time step of the chain: from the electrodynamic power at the wheel to the pantograph.
//!
//! Order of work: the blocks below the DC link that do not depend on the cooling demand; then, in a
//! loop on the cooling demand (secant iteration on `c = F(c)`), the blocks carrying it, the DC-link
//! control (catenary receptivity first, rheostat for the rest; nothing crosses a neutral section) and
//! the path to the pantograph. No allocation: all state lives in [`State`].

use super::{Chain, NodeModel};
use crate::control::{Split, TractionGroups};
use crate::spec::{ReceptivityAt, StorageControl};
use crate::storage::{Limits, Outcome, UnitState};

/// Working state of one chain, reused from step to step.
#[derive(Debug, Clone)]
pub struct State {
    pub p_in: Vec<f64>,
    pub p_out: Vec<f64>,
    /// Cooling demand used in the last solve (W); the next solve starts from it.
    pub cooling_w: f64,
    /// Demand that could not be served (neutral section), W.
    pub unserved_w: f64,
    /// The catenary's receptivity for the step being solved, W (infinite: unlimited), set by the
    /// caller (the track's, else the chain's own).
    pub receptivity_w: f64,
    /// Power dissipated in the rheostat, W.
    pub rheostat_w: f64,
    /// Slope dF/dc of the cooling fixed point seen last, to start the next solve.
    pub cooling_slope: f64,
    /// Cooling demand of the solve before the last one (W): with the last one, the trend that
    /// starts the next solve.
    cooling_before_w: f64,
    /// Inputs of the last solve (see [`Inputs`]).
    last_inputs: Option<Inputs>,
    /// Iterations of the cooling loop in the last solve.
    pub iterations: u32,
    /// Whether the cooling loop met its tolerance in the last solve.
    pub converged: bool,
    /// Fixed-point residual `F(c) - c` of the last pass, W.
    cooling_residual: f64,
    /// Whether the last solve was [`Chain::solve_limited`]'s, without reducing the braking.
    unlimited: bool,
    /// The split between traction groups (with load distribution or switch-off).
    pub split: Split,
    /// Motor + inverter losses the same step would have with all groups on, W.
    pub traction_loss_all_on_w: f64,
    /// Storage: the committed state of each unit, its limits for the step being solved, and the
    /// outcome of the step as solved (committed by [`Chain::commit_storage`]).
    pub storage: Vec<UnitState>,
    pub storage_limits: Vec<Limits>,
    pub storage_out: Vec<Outcome>,
    /// The reference state of charge of each unit under the catenary for the step (NaN: none),
    /// set by the caller (see [`Chain::control_storage`]).
    pub storage_reference: Vec<f64>,
    /// DC-link side power of each storage branch (+ charging), W.
    storage_dc: Vec<f64>,
}

/// Cooling loop tolerance: 1e-9 of the power through the chain (W), plus a floor.
const COOL_TOL_ABS: f64 = 1e-6;
const COOL_TOL_REL: f64 = 1e-9;
const COOL_MAX_ITER: u32 = 60;

/// The inputs of a solve: the bits of `p_ed`, `w_pu`, `dt` and the receptivity, and `neutral`.
type Inputs = (u64, u64, u64, u64, bool);

fn inputs(p_ed: f64, w_pu: f64, dt: f64, receptivity_w: f64, neutral: bool) -> Inputs {
    (p_ed.to_bits(), w_pu.to_bits(), dt.to_bits(), receptivity_w.to_bits(), neutral)
}

/// The cooling loop's tolerance for a solve at `p_ed` started from the cooling demand `c0`.
#[inline(always)]
fn cooling_tolerance(p_ed: f64, c0: f64) -> f64 {
    COOL_TOL_ABS + COOL_TOL_REL * (p_ed.abs() + c0)
}

/// The DC link could not absorb the regenerated power at this electrodynamic braking power.
#[derive(Debug)]
struct Overload;

impl Chain {
    pub fn new_state(&self) -> State {
        State {
            p_in: vec![0.0; self.nodes.len()],
            p_out: vec![0.0; self.nodes.len()],
            cooling_w: 0.0,
            cooling_slope: 0.0,
            cooling_before_w: 0.0,
            last_inputs: None,
            unserved_w: 0.0,
            receptivity_w: self.receptivity_w,
            rheostat_w: 0.0,
            iterations: 0,
            converged: true,
            cooling_residual: 0.0,
            unlimited: false,
            split: Split::OFF,
            traction_loss_all_on_w: 0.0,
            storage: self.storages.iter().map(|u| u.model.initial()).collect(),
            storage_limits: vec![Limits::default(); self.storages.len()],
            storage_out: vec![Outcome::default(); self.storages.len()],
            storage_reference: vec![f64::NAN; self.storages.len()],
            storage_dc: vec![0.0; self.storages.len()],
        }
    }

    #[inline(always)]
    fn eval_node(&self, st: &mut State, i: usize, w_pu: f64) {
        let node = &self.nodes[i];
        let (pin, pout) = match &node.model {
            NodeModel::Block(b) => {
                let mut s = 0.0;
                for &c in &node.children {
                    s += st.p_out[c];
                }
                (s, b.eval(s, w_pu))
            }
            NodeModel::Load { power_w, cooling } => {
                let d = if *cooling { power_w + st.cooling_w } else { *power_w };
                (d, d)
            }
            NodeModel::Pantograph => {
                let mut s = 0.0;
                for &c in &node.children {
                    s += st.p_out[c];
                }
                (s, s)
            }
            // set by the control
            NodeModel::DcLink | NodeModel::Rheostat { .. } | NodeModel::Storage { .. } => (st.p_in[i], st.p_out[i]),
        };
        st.p_in[i] = pin;
        st.p_out[i] = pout;
    }

    /// Pantograph power when the DC link delivers `x` upward.
    #[inline(always)]
    fn upstream(&self, st: &mut State, x: f64, w_pu: f64) -> f64 {
        st.p_out[self.dc_link] = x;
        for &i in &self.path {
            self.eval_node(st, i, w_pu);
        }
        st.p_out[self.pantograph]
    }

    /// Sum of the DC link's inputs.
    #[inline(always)]
    fn dc_inputs(&self, st: &State) -> f64 {
        let mut s = 0.0;
        for &c in &self.nodes[self.dc_link].children {
            s += st.p_out[c];
        }
        s
    }

    /// As [`Chain::solve`], reducing the electrodynamic braking to the largest the DC link can
    /// absorb when it cannot take `p_ed` (bisection). Returns the electrodynamic power solved for,
    /// or `None` when not even zero braking can be absorbed.
    ///
    /// A step with exactly the inputs of the last one (a dwell, a cruise) keeps the state as it is
    /// when the chain carries no storage (whose state moves on) and the last solve converged with a
    /// residual within the tolerance this solve would have: solving again would start from that
    /// cooling demand, pass once through the same blocks with the same values and stop there, so
    /// the result is the same to the bit.
    pub fn solve_limited(&self, st: &mut State, p_ed: f64, w_pu: f64, neutral: bool, dt: f64) -> Option<f64> {
        let key = inputs(p_ed, w_pu, dt, st.receptivity_w, neutral);
        if self.reuse_repeated_steps
            && st.unlimited
            && st.last_inputs == Some(key)
            && self.storages.is_empty()
            && st.converged
            && st.cooling_residual.abs() <= cooling_tolerance(p_ed, st.cooling_w)
        {
            // what a solve would leave besides the passes' values
            st.iterations = 1;
            st.cooling_before_w = st.cooling_w;
            return Some(p_ed);
        }
        if self.solve(st, p_ed, w_pu, neutral, dt) {
            st.unlimited = true;
            return Some(p_ed);
        }
        let p = crate::numeric::bisect(0.0, p_ed, 1e-9 * p_ed.abs(), 200, |p| self.solve(st, p, w_pu, neutral, dt));
        self.solve(st, p, w_pu, neutral, dt).then_some(p)
    }

    /// Solves the step for the electrodynamic power `p_ed` (W) at the wheel at normalised motor speed
    /// `w_pu`, over `dt` seconds; `neutral`: no catenary (a neutral section or a stretch without
    /// one). Returns `false`, leaving the state unusable, when the DC link cannot absorb the
    /// regenerated power (no receptive catenary, storage full, rheostat missing or saturated): the
    /// caller must reduce the electrodynamic braking.
    pub fn solve(&self, st: &mut State, p_ed: f64, w_pu: f64, neutral: bool, dt: f64) -> bool {
        st.unlimited = false;
        let key = inputs(p_ed, w_pu, dt, st.receptivity_w, neutral);
        let repeat = st.last_inputs == Some(key);
        st.last_inputs = Some(key);
        for (u, unit) in self.storages.iter().enumerate() {
            st.storage_limits[u] = unit.model.limits(&st.storage[u], dt);
        }
        st.p_in[self.gearbox] = p_ed;
        for &i in &self.below_fixed {
            if i == self.gearbox {
                let out = match &self.nodes[i].model {
                    NodeModel::Block(b) => b.eval(p_ed, w_pu),
                    _ => p_ed,
                };
                st.p_out[i] = out;
            } else if let Some(tg) = &self.traction {
                if i == tg.motor {
                    self.drive_groups(st, tg, w_pu);
                } else if i != tg.inverter {
                    self.eval_node(st, i, w_pu);
                }
            } else {
                self.eval_node(st, i, w_pu);
            }
        }
        if self.cooled_fixed.is_empty() && self.cooled_loop.is_empty() {
            st.cooling_w = 0.0;
            st.cooling_residual = 0.0;
            st.iterations = 1;
            st.converged = true;
            return self.pass(st, w_pu, neutral, 0.0, dt).is_ok();
        }
        let mut cool_fixed = 0.0;
        for &(i, p) in &self.cooled_fixed {
            cool_fixed += p * st.p_out[i].abs();
        }
        // started from the trend of the last two solves (the last one's value for the same inputs
        // again): on a ramp of braking or traction this meets the tolerance in two passes where the
        // last value alone needs three. Where the trend's demand is too low for the DC link to
        // absorb the braking, from the last value.
        let tol = cooling_tolerance(p_ed, st.cooling_w);
        let last = st.cooling_w;
        let trend = if repeat { last } else { (2.0 * last - st.cooling_before_w).max(0.0) };
        st.cooling_before_w = last;
        if self.cooling_loop(st, trend, cool_fixed, tol, w_pu, neutral, dt).is_ok() {
            return true;
        }
        trend != last.max(0.0) && self.cooling_loop(st, last.max(0.0), cool_fixed, tol, w_pu, neutral, dt).is_ok()
    }

    /// Secant iteration on r(c) = F(c) - c from `c`, the first update with the slope dF/dc seen
    /// last. Converged or not, the state holds the last pass, consistent with the cooling demand it
    /// used.
    #[allow(clippy::too_many_arguments)]
    fn cooling_loop(&self, st: &mut State, mut c: f64, cool_fixed: f64, tol: f64, w_pu: f64, neutral: bool, dt: f64) -> Result<(), Overload> {
        let mut prev: Option<(f64, f64)> = None;
        st.converged = false;
        for it in 1..=COOL_MAX_ITER {
            st.cooling_w = c;
            let f = self.pass(st, w_pu, neutral, cool_fixed, dt)?;
            st.iterations = it;
            let r = f - c;
            st.cooling_residual = r;
            // slope of F from the secant, kept for the next step
            if let Some((cp, rp)) = prev {
                let slope = 1.0 + (r - rp) / (c - cp);
                if slope.is_finite() && slope < 1.0 {
                    st.cooling_slope = slope;
                }
            }
            if r.abs() <= tol {
                st.converged = true;
                break;
            }
            let next = match prev {
                Some((cp, rp)) if (r - rp).abs() > 0.0 => c - r * (c - cp) / (r - rp),
                _ => c + r / (1.0 - st.cooling_slope),
            };
            prev = Some((c, r));
            c = if next.is_finite() && next >= 0.0 { next } else { f };
        }
        Ok(())
    }

    /// Motors and inverters as traction groups: the control's split, and the all-on reference.
    fn drive_groups(&self, st: &mut State, tg: &TractionGroups, w_pu: f64) {
        let (Some(mb), Some(ib)) = (self.nodes[tg.motor].block(), self.nodes[tg.inverter].block()) else {
            return;
        };
        let p = st.p_out[self.gearbox];
        let split = tg.choose(mb, ib, p, w_pu);
        let (mo, io) = tg.outputs(mb, ib, &split, w_pu);
        // all groups off: no demand, the shaft power is the rounding of a coasting step (nW),
        // which the motors neither take nor lose
        st.p_in[tg.motor] = if split.k == 0 { 0.0 } else { p };
        st.p_out[tg.motor] = mo;
        st.p_in[tg.inverter] = mo;
        st.p_out[tg.inverter] = io;
        st.split = split;
        st.traction_loss_all_on_w = tg.losses(mb, ib, &tg.all_on(p), p, w_pu);
    }

    /// One pass at the current cooling demand; returns the cooling demand this pass implies
    /// (`cool_fixed` is the part of it that does not depend on the pass).
    fn pass(&self, st: &mut State, w_pu: f64, neutral: bool, cool_fixed: f64, dt: f64) -> Result<f64, Overload> {
        for &i in &self.below_loop {
            self.eval_node(st, i, w_pu);
        }
        // rheostat branch at zero dissipation (its idle demand, if any)
        if let Some(r) = &self.rheostat {
            st.p_in[r.rheostat] = 0.0;
            st.p_out[r.rheostat] = 0.0;
            if let Some(c) = r.converter {
                st.p_in[c] = 0.0;
                st.p_out[c] = self.rheostat_idle_w;
            }
        }
        // storage branches idle (their converters' idle demand, if any)
        for (u, unit) in self.storages.iter().enumerate() {
            let idle = self.storage_dc(unit, 0.0, w_pu);
            self.set_storage(st, u, 0.0, idle, dt);
        }
        for &i in &self.side {
            self.eval_node(st, i, w_pu);
        }
        if !self.storages.is_empty() {
            let dc_in = self.dc_inputs(st);
            self.control_storage(st, dc_in, neutral, w_pu, dt);
        }
        let dc_in = self.dc_inputs(st);
        st.unserved_w = 0.0;
        st.rheostat_w = 0.0;
        let excess;
        if neutral {
            // nothing is exchanged with the catenary: the path is de-energised
            for &i in &self.path {
                st.p_in[i] = 0.0;
                st.p_out[i] = 0.0;
            }
            for &i in &self.side_roots {
                st.unserved_w += st.p_out[i];
            }
            excess = (-dc_in).max(0.0);
        } else {
            let mut x = dc_in;
            if dc_in < 0.0 && st.receptivity_w.is_finite() {
                let target = -st.receptivity_w;
                match self.receptivity_at {
                    ReceptivityAt::Pantograph => {
                        if self.upstream(st, dc_in, w_pu) < target {
                            x = self.solve_receptivity(st, dc_in, target, w_pu);
                        }
                    }
                    // eq. (42): the DC link gives the catenary at most the receptivity
                    ReceptivityAt::DcLink => x = dc_in.max(target),
                }
            }
            excess = x - dc_in;
        }
        if excess > 0.0 {
            self.dissipate(st, excess, w_pu)?;
        }
        let dc_in = self.dc_inputs(st);
        st.p_in[self.dc_link] = dc_in;
        if neutral {
            // what the DC link was asked for is not served; after dissipation it balances
            st.p_out[self.dc_link] = 0.0;
            // (what storage covered leaves rounding behind, not demand)
            if dc_in > 1e-6 {
                st.unserved_w += dc_in;
            }
        } else {
            self.upstream(st, dc_in, w_pu);
        }
        let mut cool = cool_fixed;
        for &(i, p) in &self.cooled_loop {
            cool += p * st.p_out[i].abs();
        }
        Ok(cool)
    }

    /// DC-link side power of a storage branch at terminal power `p`.
    #[inline]
    fn storage_dc(&self, unit: &super::StorageUnit, p: f64, w_pu: f64) -> f64 {
        match unit.converter.and_then(|c| self.nodes[c].block()) {
            Some(b) => b.eval(p, w_pu),
            None => p,
        }
    }

    /// Sets storage unit `u` to terminal power `p` with DC-side power `s`, and works out the step.
    fn set_storage(&self, st: &mut State, u: usize, p: f64, s: f64, dt: f64) {
        let unit = &self.storages[u];
        st.p_in[unit.node] = p;
        st.p_out[unit.node] = p;
        if let Some(c) = unit.converter {
            st.p_in[c] = p;
            st.p_out[c] = s;
        }
        st.storage_dc[u] = s;
        let mut out = unit.model.step(&st.storage[u], p, dt);
        let lim = &st.storage_limits[u];
        if out.limit == crate::storage::Limit::None {
            let tol = 1e-9 * (1.0 + p.abs());
            if p < 0.0 && -p >= lim.discharge_w - tol {
                out.limit = lim.discharge_by;
            } else if p > 0.0 && p >= lim.charge_w - tol {
                out.limit = lim.charge_by;
            }
        }
        st.storage_out[u] = out;
    }

    /// Storage's share of the DC link (eqs. 44-49): regeneration charges it up to its limits; a
    /// demand under the catenary is covered in the shares `a_split` of the auxiliaries and `t_split`
    /// of the traction; without catenary it covers all it can. Under the catenary a unit with a
    /// reference state of charge spends only what lies above it and charges from the catenary
    /// (within the charging power) only up to it: the step is sized to land on the reference, never
    /// beyond, so the control settles there without a limit cycle. Units in order of priority.
    /// When restoring (see [`Chain::restoring`]), each unit moves toward its reference at its rate.
    fn control_storage(&self, st: &mut State, dc_in: f64, neutral: bool, w_pu: f64, dt: f64) {
        let ctl: &StorageControl = &self.storage_control;
        let mut dc = dc_in;
        let mut want = 0.0;
        if dc > 0.0 {
            want = if neutral {
                dc
            } else {
                let aux: f64 = self.dc_aux_children.iter().map(|&c| st.p_out[c]).sum();
                let trac = self.dc_traction_child.map(|c| st.p_out[c]).unwrap_or(0.0);
                (ctl.a_split * aux.max(0.0) + ctl.t_split * trac.max(0.0)).min(dc)
            };
        }
        let mut budget = if neutral { 0.0 } else { ctl.charge_max_power_kw * 1e3 };
        for &u in &self.storage_order {
            let unit = &self.storages[u];
            let s0 = st.storage_dc[u];
            let lim = st.storage_limits[u];
            let (p_lo, p_hi) = (-lim.discharge_w, lim.charge_w);
            let s_max = self.storage_dc(unit, p_hi, w_pu);
            let s_min = self.storage_dc(unit, p_lo, w_pu);
            // the DC-side power that lands on the reference in this step
            let r = st.storage_reference[u];
            let reach = (!neutral && r.is_finite()).then(|| {
                let p = unit.model.power_to_reach(&st.storage[u], r, dt).clamp(p_lo, p_hi);
                self.storage_dc(unit, p, w_pu)
            });
            let mut s = s0;
            if let (Some(rates), Some(reach)) = (&self.restoring, reach) {
                s = reach.clamp(s0 - rates[u], s0 + rates[u]);
            } else if dc < 0.0 {
                let take = (-dc).min(s_max - s0).max(0.0);
                s = s0 + take;
                dc += take;
            } else if want > 0.0 {
                let floor = reach.map_or(s_min, |x| x.max(s_min));
                let give = want.min(s0 - floor).max(0.0);
                s = s0 - give;
                want -= give;
                dc -= give;
            }
            if let Some(reach) = reach {
                if self.restoring.is_none() && budget > 0.0 && s >= s0 && reach > s {
                    let extra = budget.min(reach - s).min(s_max - s).max(0.0);
                    s += extra;
                    budget -= extra;
                }
            }
            if s != s0 {
                let p = self.invert_storage(unit, s, p_lo, p_hi, w_pu);
                self.set_storage(st, u, p, s, dt);
            }
        }
    }

    /// Terminal power `p` in `[lo, hi]` whose DC-side power is `s` (the converter is monotone).
    fn invert_storage(&self, unit: &super::StorageUnit, s: f64, lo: f64, hi: f64, w_pu: f64) -> f64 {
        match unit.converter.and_then(|c| self.nodes[c].block()) {
            Some(b) => b.invert(s, lo, hi, w_pu),
            None => s.clamp(lo, hi),
        }
    }

    /// The largest electrodynamic power at the wheel (W) that the storage serves without a
    /// catenary from its start state, at normalised motor speed `w_pu` over a step of `dt`, with
    /// nothing left unserved (0 without storage, or when the auxiliaries alone are too much).
    pub fn off_wire_power(&self, w_pu: f64, dt: f64) -> f64 {
        if self.storages.is_empty() {
            return 0.0;
        }
        let mut st = self.new_state();
        let mut served = |p: f64| self.solve(&mut st, p, w_pu, true, dt) && st.unserved_w <= 1e-6 * (1.0 + p);
        let hi: f64 = self.storages.iter().map(|u| u.model.limits(&u.model.initial(), dt).discharge_w).sum();
        if !served(0.0) {
            return 0.0;
        }
        if served(hi) {
            return hi;
        }
        crate::numeric::bisect(0.0, hi, 1e-6 * hi, 100, served)
    }

    /// Makes the storage outcome of the solved step the new state.
    pub fn commit_storage(&self, st: &mut State) {
        for u in 0..self.storages.len() {
            st.storage[u] = st.storage_out[u].next;
        }
    }

    /// Finds the DC-link output `x` in `[dc_in, 0]` for which the pantograph feeds back exactly the
    /// catenary's receptivity (`upstream(x) = target < 0`), by the Illinois variant of false position.
    fn solve_receptivity(&self, st: &mut State, dc_in: f64, target: f64, w_pu: f64) -> f64 {
        let fa = self.upstream(st, dc_in, w_pu) - target;
        let fb = self.upstream(st, 0.0, w_pu) - target;
        if fb <= 0.0 {
            return 0.0;
        }
        let width = 1e-9 * (1.0 + dc_in.abs());
        let x = crate::numeric::illinois(dc_in, fa, 0.0, fb, 1e-6, width, 100, |x| Ok::<_, std::convert::Infallible>(self.upstream(st, x, w_pu) - target));
        x.unwrap_or_else(|e| match e {})
    }

    /// Sends `excess` W of the DC link into the rheostat branch.
    fn dissipate(&self, st: &mut State, excess: f64, w_pu: f64) -> Result<(), Overload> {
        let Some(r) = &self.rheostat else {
            return Err(Overload);
        };
        if excess > r.excess_max_w {
            return Err(Overload);
        }
        match r.converter.and_then(|c| self.nodes[c].block().map(|b| (c, b))) {
            None => {
                st.p_in[r.rheostat] = excess;
                st.p_out[r.rheostat] = excess;
                st.rheostat_w = excess;
            }
            Some((c, b)) => {
                // the converter's DC-side power becomes its idle demand plus the excess; the heat h
                // solves b(h) = target
                let target = st.p_out[c] + excess;
                let h = b.invert(target, 0.0, target.max(0.0), w_pu).min(r.p_max_w);
                st.p_in[r.rheostat] = h;
                st.p_out[r.rheostat] = h;
                st.p_in[c] = h;
                st.p_out[c] = target;
                st.rheostat_w = h;
            }
        }
        Ok(())
    }
}
