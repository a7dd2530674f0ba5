//! On-board energy storage: the battery of report 2.5.13 and the double-layer capacitor of 2.5.14.
//! Sign: terminal power positive while charging. Each model gives its power limits for a step from
//! its state at the start of the step, and the outcome of a step at a given power; the simulation
//! commits the outcome once the step is solved.

mod battery;
mod dlc;

pub use battery::Battery;
pub use dlc::Dlc;

/// Which constraint limited the storage in a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Limit {
    #[default]
    None = 0,
    Current = 1,
    Voltage = 2,
    Soc = 3,
    /// The most power the internal resistance lets through (no real root beyond it).
    Power = 4,
}

/// The state of a storage unit between steps.
#[derive(Debug, Clone, Copy, Default)]
pub struct UnitState {
    /// Battery: state of charge by charge (Ah), and by energy (Wh), as fractions. DLC: internal
    /// voltage in `u`, SoC from it.
    pub soc_ah: f64,
    pub soc_wh: f64,
    pub u: f64,
}

/// Terminal power limits for a step, W (both >= 0), and what set them.
#[derive(Debug, Clone, Copy, Default)]
pub struct Limits {
    pub discharge_w: f64,
    pub charge_w: f64,
    pub discharge_by: Limit,
    pub charge_by: Limit,
}

/// The outcome of a step at terminal power `power_w`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Outcome {
    pub power_w: f64,
    /// Positive while discharging.
    pub current_a: f64,
    pub voltage_v: f64,
    /// Ohmic losses inside, W.
    pub loss_w: f64,
    /// Change of the stored energy over the step, J.
    pub stored_j: f64,
    pub next: UnitState,
    pub limit: Limit,
}

#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one or two per train
pub enum Storage {
    Battery(Battery),
    Dlc(Dlc),
}

impl Storage {
    pub fn initial(&self) -> UnitState {
        match self {
            Storage::Battery(b) => b.initial(),
            Storage::Dlc(d) => d.initial(),
        }
    }
    pub fn limits(&self, s: &UnitState, dt: f64) -> Limits {
        match self {
            Storage::Battery(b) => b.limits(s, dt),
            Storage::Dlc(d) => d.limits(s, dt),
        }
    }
    /// The step at terminal power `p` (W, + charging), which must lie within the limits.
    pub fn step(&self, s: &UnitState, p: f64, dt: f64) -> Outcome {
        match self {
            Storage::Battery(b) => b.step(s, p, dt),
            Storage::Dlc(d) => d.step(s, p, dt),
        }
    }
    /// The state of charge reported and controlled on (Ah-based for the battery).
    pub fn soc(&self, s: &UnitState) -> f64 {
        match self {
            Storage::Battery(_) => s.soc_ah,
            Storage::Dlc(d) => d.soc(s.u),
        }
    }
    pub fn soc_wh(&self, s: &UnitState) -> f64 {
        match self {
            Storage::Battery(_) => s.soc_wh,
            Storage::Dlc(d) => d.soc(s.u),
        }
    }
    /// The terminal power (W, + charging) that brings the controlled state of charge from `s` to
    /// `soc` in one step of `dt` seconds (before the step's limits are applied).
    pub fn power_to_reach(&self, s: &UnitState, soc: f64, dt: f64) -> f64 {
        match self {
            Storage::Battery(b) => b.power_to_reach(s, soc, dt),
            Storage::Dlc(d) => d.power_to_reach(s, soc, dt),
        }
    }
    /// Stored energy per unit of state of charge, J (battery: at nominal capacity; DLC: its usable
    /// window).
    pub fn energy_per_soc_j(&self) -> f64 {
        match self {
            Storage::Battery(b) => b.energy_j(),
            Storage::Dlc(d) => d.usable_j(),
        }
    }
    pub fn soc_window(&self) -> (f64, f64) {
        match self {
            Storage::Battery(b) => (b.soc_min, b.soc_max),
            Storage::Dlc(_) => (0.0, 1.0),
        }
    }
}

/// The current of a source of open-circuit voltage `v` and resistance `r` delivering `p` (W) at its
/// terminals: the smaller root of `r i^2 - v i + p = 0` (negative `p` charges, negative current).
/// `None` where there is no real root (more than `v^2 / 4r` asked).
pub fn current_for_power(v: f64, r: f64, p: f64) -> Option<f64> {
    if r <= 0.0 {
        return Some(p / v);
    }
    let disc = v * v - 4.0 * r * p;
    if disc < 0.0 {
        return None;
    }
    // the numerically stable form of (v - sqrt(disc)) / 2r
    Some(2.0 * p / (v + disc.sqrt()))
}
