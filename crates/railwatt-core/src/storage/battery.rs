//! Battery: open-circuit voltage and resistance as functions of the state of charge, separate charge
//! and discharge resistance, `n_series` x `n_parallel` cells (eqs. 26-34), end-of-life factors.

use super::{current_for_power, Limit, Limits, Outcome, UnitState};
use crate::map::Map1D;
use crate::spec::train::{BatterySpec, SocCurve};

#[derive(Debug, Clone)]
pub struct Battery {
    ocv: Map1D,
    r_ch: Map1D,
    r_dis: Map1D,
    /// Capacity, A s.
    capacity_as: f64,
    /// Energy at nominal capacity from SoC 0 to 1 (integral of the OCV), J.
    energy_j: f64,
    i_max_ch: f64,
    i_max_dis: f64,
    u_min: f64,
    u_max: f64,
    pub soc_min: f64,
    pub soc_max: f64,
    soc_initial: f64,
}

fn curve(c: &SocCurve, scale: f64) -> Map1D {
    match c {
        SocCurve::Constant(v) => Map1D::constant(v * scale),
        SocCurve::Table { soc, values } => Map1D::new(soc.clone(), values.iter().map(|v| v * scale).collect()),
    }
}

impl Battery {
    /// From a validated spec: pack values from cell values (eqs. 29-32).
    pub fn new(s: &BatterySpec) -> Battery {
        let (ns, np) = (s.n_series as f64, s.n_parallel as f64);
        let ocv = curve(&s.cell_ocv_v, ns);
        let r_scale = ns / np * s.k_eol_resistance;
        let capacity_as = np * s.cell_capacity_ah * s.k_eol_capacity * 3600.0;
        // integral of the OCV over SoC, by the trapezoid rule on a fine grid
        let n = 1000;
        let mut mean = 0.0;
        for i in 0..n {
            let (a, b) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
            mean += 0.5 * (ocv.eval(a) + ocv.eval(b)) / n as f64;
        }
        Battery {
            ocv,
            r_ch: curve(&s.cell_r_charge_ohm, r_scale),
            r_dis: curve(&s.cell_r_discharge_ohm, r_scale),
            capacity_as,
            energy_j: capacity_as * mean,
            i_max_ch: np * s.cell_i_max_charge_a,
            i_max_dis: np * s.cell_i_max_discharge_a,
            u_min: ns * s.cell_v_min,
            u_max: ns * s.cell_v_max,
            soc_min: s.soc_min,
            soc_max: s.soc_max,
            soc_initial: s.soc_initial,
        }
    }

    pub fn initial(&self) -> UnitState {
        UnitState { soc_ah: self.soc_initial, soc_wh: self.soc_initial, u: self.ocv.eval(self.soc_initial) }
    }

    pub fn capacity_ah(&self) -> f64 {
        self.capacity_as / 3600.0
    }

    pub fn energy_j(&self) -> f64 {
        self.energy_j
    }

    /// Terminal power (W, + charging) that moves the SoC by charge to `soc` in `dt`: the current
    /// `(soc_ah - soc) C / dt` (positive discharging) through the resistance of its direction; a
    /// discharge beyond the most power the resistance lets through (`v / 2r`) gives that power.
    pub fn power_to_reach(&self, s: &UnitState, soc: f64, dt: f64) -> f64 {
        let v = self.ocv.eval(s.soc_ah);
        let i = (s.soc_ah - soc) * self.capacity_as / dt;
        let r = if i > 0.0 { self.r_dis.eval(s.soc_ah) } else { self.r_ch.eval(s.soc_ah) };
        let i = if r > 0.0 { i.min(v / (2.0 * r)) } else { i };
        -(v * i - r * i * i)
    }

    pub fn limits(&self, s: &UnitState, dt: f64) -> Limits {
        let v = self.ocv.eval(s.soc_ah);
        let (rd, rc) = (self.r_dis.eval(s.soc_ah), self.r_ch.eval(s.soc_ah));
        // discharge: current, terminal voltage, SoC, and the no-real-root bound v / 2r
        let mut by = Limit::Current;
        let mut i = self.i_max_dis;
        for (lim, what) in
            [((v - self.u_min) / rd, Limit::Voltage), ((s.soc_ah - self.soc_min) * self.capacity_as / dt, Limit::Soc), (v / (2.0 * rd), Limit::Power)]
        {
            if lim < i {
                i = lim;
                by = what;
            }
        }
        let i = i.max(0.0);
        let discharge_w = v * i - rd * i * i;
        let mut cby = Limit::Current;
        let mut ic = self.i_max_ch;
        for (lim, what) in [((self.u_max - v) / rc, Limit::Voltage), ((self.soc_max - s.soc_ah) * self.capacity_as / dt, Limit::Soc)] {
            if lim < ic {
                ic = lim;
                cby = what;
            }
        }
        let ic = ic.max(0.0);
        Limits { discharge_w: discharge_w.max(0.0), charge_w: v * ic + rc * ic * ic, discharge_by: by, charge_by: cby }
    }

    pub fn step(&self, s: &UnitState, p: f64, dt: f64) -> Outcome {
        let v = self.ocv.eval(s.soc_ah);
        let r = if p < 0.0 { self.r_dis.eval(s.soc_ah) } else { self.r_ch.eval(s.soc_ah) };
        let (i, limit) = match current_for_power(v, r, -p) {
            Some(i) => (i, Limit::None),
            None => (v / (2.0 * r), Limit::Power),
        };
        let loss = i * i * r;
        let stored = -v * i * dt;
        let next = UnitState { soc_ah: s.soc_ah - i * dt / self.capacity_as, soc_wh: s.soc_wh + stored / self.energy_j, u: v };
        Outcome { power_w: stored / dt + loss, current_a: i, voltage_v: v - i * r, loss_w: loss, stored_j: stored, next, limit }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell() -> BatterySpec {
        BatterySpec {
            n_series: 200,
            n_parallel: 4,
            cell_capacity_ah: 20.0,
            cell_ocv_v: SocCurve::Table { soc: vec![0.0, 0.5, 1.0], values: vec![2.0, 2.3, 2.6] },
            cell_r_charge_ohm: SocCurve::Constant(0.0012),
            cell_r_discharge_ohm: SocCurve::Constant(0.001),
            cell_i_max_charge_a: 100.0,
            cell_i_max_discharge_a: 160.0,
            cell_v_min: 1.7,
            cell_v_max: 2.8,
            soc_min: 0.1,
            soc_max: 0.9,
            soc_initial: 0.5,
            k_eol_capacity: 1.0,
            k_eol_resistance: 1.0,
            source: String::new(),
        }
    }

    #[test]
    fn constant_power_discharge_matches_the_quadratic_by_hand() {
        let b = Battery::new(&cell());
        let s = b.initial();
        // pack: V = 200 * 2.3 = 460 V, R = 200 * 0.001 / 4 = 0.05 ohm; 100 kW out:
        // I = (460 - sqrt(460^2 - 4 * 0.05 * 1e5)) / (2 * 0.05) = 227.49... A
        let want = (460.0 - (460.0f64 * 460.0 - 4.0 * 0.05 * 1e5).sqrt()) / 0.1;
        let o = b.step(&s, -1e5, 1.0);
        assert!((o.current_a - want).abs() < 1e-9, "{} vs {want}", o.current_a);
        assert!((o.voltage_v - (460.0 - want * 0.05)).abs() < 1e-9);
        assert!((o.voltage_v * o.current_a - 1e5).abs() < 1e-6);
        // SoC by charge: 20 Ah x 4 = 80 Ah
        assert!((o.next.soc_ah - (0.5 - want / (80.0 * 3600.0))).abs() < 1e-15);
        assert!((o.loss_w - want * want * 0.05).abs() < 1e-9);
    }

    #[test]
    fn limits_by_current_voltage_and_soc() {
        let b = Battery::new(&cell());
        let s = b.initial();
        let l = b.limits(&s, 1.0);
        // 640 A discharge current limit: P = 460 * 640 - 0.05 * 640^2
        assert_eq!(l.discharge_by, Limit::Current);
        assert!((l.discharge_w - (460.0 * 640.0 - 0.05 * 640.0 * 640.0)).abs() < 1e-9);
        // near the bottom of the window the SoC limits
        let low = UnitState { soc_ah: 0.1 + 1e-4, ..s };
        let l = b.limits(&low, 10.0);
        assert_eq!(l.discharge_by, Limit::Soc);
        let o = b.step(&low, -l.discharge_w, 10.0);
        assert!((o.next.soc_ah - 0.1).abs() < 1e-12);
    }

    #[test]
    fn the_power_to_reach_a_state_of_charge_reaches_it_in_one_step() {
        let b = Battery::new(&cell());
        let s = b.initial();
        for target in [0.45, 0.5, 0.55] {
            let p = b.power_to_reach(&s, target, 10.0);
            assert!((b.step(&s, p, 10.0).next.soc_ah - target).abs() < 1e-12, "{target}");
            assert_eq!(p > 0.0, target > 0.5);
        }
    }
}
