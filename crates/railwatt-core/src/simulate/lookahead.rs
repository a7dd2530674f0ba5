//! The reference state of charge of each storage unit along the run (see
//! `Chain::control_storage`). Charge-sustaining, the reference is the start state (or the charge
//! target) and, before each stretch without catenary, at least what that stretch needs. What a
//! stretch needs is measured, not estimated: a first pass runs the trip with the base reference
//! and records, for each stretch, how far each unit's state of charge fell in it (and the demand
//! left unserved there once it ran empty); the run itself then holds the lowest allowed state plus
//! that fall, with a margin of [`MARGIN`], when it enters the stretch.

use super::Model;
use crate::chain::State;
use crate::profile::Trajectory;

/// The share added to what a stretch used in the first pass.
pub const MARGIN: f64 = 0.1;

/// What the first pass saw in one stretch without catenary, per unit.
#[derive(Debug, Clone)]
struct Seen {
    entry: Vec<f64>,
    lowest: Vec<f64>,
    unserved_j: f64,
}

#[derive(Debug, Clone)]
pub(crate) struct Lookahead {
    /// The reference without look-ahead (NaN: none), per unit.
    base: Vec<f64>,
    /// The stretches without catenary: first step and the step after the last.
    gaps: Vec<(usize, usize)>,
    /// The reference before each stretch, per unit (the base until measured).
    before: Vec<Vec<f64>>,
    seen: Vec<Seen>,
    /// The stretch that step `i` is in or comes before.
    next: usize,
}

impl Lookahead {
    pub fn new(model: &Model, traj: &Trajectory) -> Lookahead {
        let ch = &model.chain;
        let ctl = &ch.storage_control;
        let base: Vec<f64> = ch
            .storages
            .iter()
            .map(|u| match (ctl.charge_target_soc, ctl.charge_sustaining) {
                (Some(t), _) => t,
                (None, true) => u.model.soc(&u.model.initial()),
                (None, false) => f64::NAN,
            })
            .collect();
        let mut gaps = Vec::new();
        if ctl.charge_sustaining && !ch.storages.is_empty() {
            let off = |i: usize| traj.neutral_section[i] || !traj.electrified[i];
            let mut i = 0;
            while i < traj.steps() {
                if off(i) {
                    let start = i;
                    while i < traj.steps() && off(i) {
                        i += 1;
                    }
                    gaps.push((start, i));
                } else {
                    i += 1;
                }
            }
        }
        let units = base.len();
        let seen = vec![Seen { entry: vec![f64::NAN; units], lowest: vec![f64::INFINITY; units], unserved_j: 0.0 }; gaps.len()];
        Lookahead { before: vec![base.clone(); gaps.len()], base, gaps, seen, next: 0 }
    }

    /// Whether the run needs a first pass to measure the stretches without catenary.
    pub fn needs_measuring(&self) -> bool {
        !self.gaps.is_empty()
    }

    /// Sets the references for step `i` (steps come in order).
    pub fn set(&mut self, i: usize, st: &mut State) {
        while self.next < self.gaps.len() && self.gaps[self.next].1 <= i {
            self.next += 1;
        }
        let refs = self.before.get(self.next).unwrap_or(&self.base);
        st.storage_reference.copy_from_slice(refs);
    }

    /// Records solved step `i` (before its storage state is committed) in the first pass.
    pub fn observe(&mut self, i: usize, st: &State, model: &Model, dt: f64) {
        let Some(&(start, end)) = self.gaps.get(self.next) else {
            return;
        };
        if i < start || i >= end {
            return;
        }
        let seen = &mut self.seen[self.next];
        for (u, unit) in model.chain.storages.iter().enumerate() {
            if i == start {
                seen.entry[u] = unit.model.soc(&st.storage[u]);
            }
            seen.lowest[u] = seen.lowest[u].min(unit.model.soc(&st.storage_out[u].next));
        }
        seen.unserved_j += st.unserved_w * dt;
    }

    /// After the first pass: the reference before each stretch becomes what it needs (within the
    /// window), and the next pass starts again from the first step.
    pub fn settle(&mut self, model: &Model) {
        let ch = &model.chain;
        let first = ch.storage_order.first().copied();
        for (g, seen) in self.seen.iter().enumerate() {
            for (u, unit) in ch.storages.iter().enumerate() {
                let (lo, hi) = unit.model.soc_window();
                let mut used = (seen.entry[u] - seen.lowest[u]).max(0.0);
                // demand left unserved counts where the unit ran empty (not where its power fell short)
                if Some(u) == first && seen.lowest[u] <= lo + 1e-6 {
                    used += seen.unserved_j / unit.model.energy_per_soc_j();
                }
                let need = (lo + (1.0 + MARGIN) * used).min(hi);
                self.before[g][u] = self.base[u].max(need);
            }
        }
        self.next = 0;
    }
}
