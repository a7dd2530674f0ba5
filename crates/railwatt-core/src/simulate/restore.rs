//! What the storage's change of state costs at the pantograph: after the run, the train stands
//! under a catenary that takes back all it is given, and each storage unit is brought back to its
//! start state through the chain, at the mean power (DC side) it had in the run while in use. The
//! cost is the pantograph energy of those steps less that of the same time standing with the
//! storage idle: positive for a storage that ended emptier (the energy to recharge it, with every
//! loss of the path on the way in), negative for one that ended fuller (what it gives back, with
//! every loss on the way out).

use super::Model;
use crate::chain::{Chain, State};

/// The length of a restoring step, s.
const DT: f64 = 1.0;
/// The most steps a restoration may take (about 23 days at [`DT`]).
const MAX_STEPS: usize = 2_000_000;
/// A unit is back at its start state within this much state of charge.
const TOLERANCE: f64 = 1e-7;

/// The pantograph energy (J) that brings every unit from its state in `end` back to its start
/// state, each at its rate `rates_w` (W, DC side); `None` when it cannot be brought back (its
/// limits let no power through, or it would take longer than [`MAX_STEPS`] steps).
pub(crate) fn restore_energy(model: &Model, end: &State, rates_w: &[f64]) -> Option<f64> {
    let mut ch = model.chain.clone();
    if ch.storages.is_empty() {
        return Some(0.0);
    }
    ch.receptivity_w = f64::INFINITY;
    let start: Vec<f64> = ch.storages.iter().map(|u| u.model.soc(&u.model.initial())).collect();
    let mut st = end.clone();
    st.storage_reference.copy_from_slice(&start);
    st.receptivity_w = f64::INFINITY;
    // the train standing with its storage idle
    ch.restoring = Some(vec![0.0; rates_w.len()]);
    let mut idle = st.clone();
    if !ch.solve(&mut idle, 0.0, 0.0, false, DT) {
        return None;
    }
    let p_idle = idle.p_out[ch.pantograph];
    ch.restoring = Some(rates_w.to_vec());
    let mut energy = 0.0;
    let mut now = socs(&ch, &st);
    for _ in 0..MAX_STEPS {
        if now.iter().zip(&start).all(|(a, b)| (a - b).abs() <= TOLERANCE) {
            return Some(energy);
        }
        if !ch.solve(&mut st, 0.0, 0.0, false, DT) {
            return None;
        }
        energy += (st.p_out[ch.pantograph] - p_idle) * DT;
        ch.commit_storage(&mut st);
        let next = socs(&ch, &st);
        if next == now {
            return None;
        }
        now = next;
    }
    None
}

fn socs(ch: &Chain, st: &State) -> Vec<f64> {
    ch.storages.iter().enumerate().map(|(u, unit)| unit.model.soc(&st.storage[u])).collect()
}
