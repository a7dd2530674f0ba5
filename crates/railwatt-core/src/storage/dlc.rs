//! Double-layer capacitor (eqs. 35-40): charge from the integrated current, terminal voltage with the
//! ESR, state of charge over the usable window `U_min..U_max`, power limited by the current within
//! the window. Over a step at constant current the internal voltage changes linearly, so the
//! terminal power is `u0 i - (R + dt / 2C) i^2` exactly and the stored energy `C u^2 / 2` balances.

use super::{current_for_power, Limit, Limits, Outcome, UnitState};
use crate::spec::train::DlcSpec;

#[derive(Debug, Clone)]
pub struct Dlc {
    c: f64,
    r: f64,
    u_min: f64,
    u_max: f64,
    i_max: f64,
    soc_initial: f64,
}

impl Dlc {
    pub fn new(s: &DlcSpec) -> Dlc {
        let (ns, np) = (s.n_series as f64, s.n_parallel as f64);
        Dlc {
            c: s.module_capacitance_f * np / ns,
            r: s.module_esr_ohm * ns / np,
            u_min: s.module_u_min_v * ns,
            u_max: s.module_u_max_v * ns,
            i_max: s.module_i_max_a * np,
            soc_initial: s.soc_initial,
        }
    }

    /// SoC of eq. (37) at internal voltage `u`.
    pub fn soc(&self, u: f64) -> f64 {
        (u * u - self.u_min * self.u_min) / (self.u_max * self.u_max - self.u_min * self.u_min)
    }

    pub fn initial(&self) -> UnitState {
        let u = (self.u_min * self.u_min + self.soc_initial * (self.u_max * self.u_max - self.u_min * self.u_min)).sqrt();
        UnitState { soc_ah: self.soc(u), soc_wh: self.soc(u), u }
    }

    /// Usable energy from `U_min` to `U_max`, J.
    pub fn usable_j(&self) -> f64 {
        0.5 * self.c * (self.u_max * self.u_max - self.u_min * self.u_min)
    }

    /// Terminal power (W, + charging) that brings the internal voltage to that of `soc` in `dt`:
    /// the constant current `(u0 - u1) C / dt` (positive discharging), eq. (35); a discharge beyond
    /// the most power the resistance lets through gives that power.
    pub fn power_to_reach(&self, s: &UnitState, soc: f64, dt: f64) -> f64 {
        let u1 = (self.u_min * self.u_min + soc.max(0.0) * (self.u_max * self.u_max - self.u_min * self.u_min)).sqrt();
        let r_eff = self.r + dt / (2.0 * self.c);
        let i = ((s.u - u1) * self.c / dt).min(s.u / (2.0 * r_eff));
        -(s.u * i - r_eff * i * i)
    }

    pub fn limits(&self, s: &UnitState, dt: f64) -> Limits {
        let r_eff = self.r + dt / (2.0 * self.c);
        let u = s.u;
        let (mut i, mut by) = (self.i_max, Limit::Current);
        let i_window = ((u - self.u_min) * self.c / dt).max(0.0);
        if i_window < i {
            i = i_window;
            by = Limit::Voltage;
        }
        if u / (2.0 * r_eff) < i {
            i = u / (2.0 * r_eff);
            by = Limit::Power;
        }
        let (mut ic, mut cby) = (self.i_max, Limit::Current);
        let ic_window = ((self.u_max - u) * self.c / dt).max(0.0);
        if ic_window < ic {
            ic = ic_window;
            cby = Limit::Voltage;
        }
        Limits { discharge_w: (u * i - r_eff * i * i).max(0.0), charge_w: u * ic + r_eff * ic * ic, discharge_by: by, charge_by: cby }
    }

    pub fn step(&self, s: &UnitState, p: f64, dt: f64) -> Outcome {
        let r_eff = self.r + dt / (2.0 * self.c);
        let u0 = s.u;
        let (i, limit) = match current_for_power(u0, r_eff, -p) {
            Some(i) => (i, Limit::None),
            None => (u0 / (2.0 * r_eff), Limit::Power),
        };
        let u1 = u0 - i * dt / self.c;
        let stored = 0.5 * self.c * (u1 * u1 - u0 * u0);
        let loss = i * i * self.r;
        let next = UnitState { soc_ah: self.soc(u1), soc_wh: self.soc(u1), u: u1 };
        Outcome { power_w: stored / dt + loss, current_a: i, voltage_v: 0.5 * (u0 + u1) - i * self.r, loss_w: loss, stored_j: stored, next, limit }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bank() -> Dlc {
        Dlc { c: 100.0, r: 0.01, u_min: 200.0, u_max: 400.0, i_max: 500.0, soc_initial: 0.0 }
    }

    #[test]
    fn constant_current_charge_follows_q_over_c_plus_i_r() {
        let d = bank();
        let mut s = UnitState { u: 200.0, ..Default::default() };
        let i_c = 100.0; // charging current
        let dt = 1.0;
        for k in 0..50 {
            // the power that makes the current exactly -i_c at this state
            let r_eff = d.r + dt / (2.0 * d.c);
            let p = s.u * i_c + r_eff * i_c * i_c;
            let o = d.step(&s, p, dt);
            assert!((o.current_a + i_c).abs() < 1e-9, "step {k}: current {}", o.current_a);
            // internal voltage Q / C after the step, and the terminal voltage u_c + i R
            let q = 200.0 * d.c + i_c * dt * (k + 1) as f64;
            assert!((o.next.u - q / d.c).abs() < 1e-9);
            assert!((o.voltage_v - (0.5 * (s.u + o.next.u) + i_c * d.r)).abs() < 1e-9);
            // energy: terminal = stored change + losses
            assert!((p * dt - o.stored_j - o.loss_w * dt).abs() < 1e-6);
            s = o.next;
        }
    }

    #[test]
    fn the_power_to_reach_a_state_of_charge_reaches_it_in_one_step() {
        let d = bank();
        let s = UnitState { u: 300.0, soc_ah: d.soc(300.0), soc_wh: d.soc(300.0) };
        for target in [0.3, d.soc(300.0), 0.5] {
            let p = d.power_to_reach(&s, target, 2.0);
            assert!((d.step(&s, p, 2.0).next.soc_ah - target).abs() < 1e-12, "{target}");
        }
    }
}
