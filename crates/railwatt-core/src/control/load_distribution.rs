//! Partial switch-off and optimal load distribution between traction groups (report 2.5.16).
//!
//! A group is one motor inverter with its `r = n_mot / n_inv` motors (eq. 50); power can only be
//! shared between groups. Switch-off runs, equally loaded, between the fewest groups that deliver the
//! power and torque (eq. 51) and all of them, as many as lose least; inactive groups draw nothing,
//! and with no demand every group is off. (The fewest alone can lose more than all on where the
//! maps fall toward full load, e.g. the default train regenerating 1107 kW at 44 % speed: 94.5 kW
//! on one group against 92.0 kW on two; switch-off must never cost energy, so it does not do that.)
//! The optimal distribution chooses the number of active groups and the split factors (eq. 52) that
//! minimise motor plus inverter losses. For identical groups an optimal split loads the active groups
//! at no more than two distinct levels (at a stationary point every group's marginal loss is equal,
//! and a loss curve with one inflection meets a level at most twice), so a split is `m` groups at `a`
//! and `k - m` at `b`. The best such split is found by brute force on a table over speed and power
//! when the model is compiled; each step then tries the switch-off split, the splits with groups at
//! their limit and the configurations of the four surrounding table nodes, refines the best share by
//! golden section, and keeps the cheapest, so it is never worse than switch-off.

use crate::component::Block;

/// `k` active groups: `m` of them carry `a` W each at the shaft, the other `k - m` carry `b` W each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Split {
    pub k: u32,
    pub m: u32,
    pub a: f64,
    pub b: f64,
}

impl Split {
    pub const OFF: Split = Split { k: 0, m: 0, a: 0.0, b: 0.0 };
    fn equal(k: u32, p: f64) -> Split {
        let a = if k > 0 { p / k as f64 } else { 0.0 };
        Split { k, m: k, a, b: a }
    }
    /// Shaft power of group `i` (groups sorted: first the `m` at `a`, then the others, then the off).
    pub fn group_power(&self, i: u32) -> f64 {
        if i < self.m {
            self.a
        } else if i < self.k {
            self.b
        } else {
            0.0
        }
    }
}

/// A configuration as stored in the table: `m` groups take the share `alpha` of the power.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Config {
    k: u32,
    m: u32,
    alpha: f64,
}

impl Config {
    fn apply(&self, p: f64) -> Split {
        if self.k == 0 {
            return Split::OFF;
        }
        if self.m == self.k {
            return Split::equal(self.k, p);
        }
        let a = self.alpha * p / self.m as f64;
        let b = (1.0 - self.alpha) * p / (self.k - self.m) as f64;
        Split { k: self.k, m: self.m, a, b }
    }
}

const W_NODES: usize = 17;
const P_NODES: usize = 129; // per sign, including 0
const ALPHA_STEPS: usize = 48;
/// Golden-section steps refining the share at run time.
const REFINE_STEPS: usize = 14;
/// Shares scanned at run time for each number of active groups.
const SCAN_STEPS: usize = 8;

/// No demand: a shaft power below this share of the rated power of all groups.
pub const NO_DEMAND: f64 = 1e-6;

#[derive(Debug, Clone)]
pub struct TractionGroups {
    pub motor: usize,
    pub inverter: usize,
    pub groups: u32,
    pub motors_per_group: f64,
    /// Largest shaft power of one motor, W, and its largest torque, N m (if given).
    pub p_motor_max: f64,
    pub t_motor_max: Option<f64>,
    pub switch_off: bool,
    pub optimise: bool,
    /// Normalised motor speed per rad/s.
    pub w_pu_per_rad_s: f64,
    table: Vec<Config>,
    p_span: f64,
}

impl TractionGroups {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        motor: usize,
        inverter: usize,
        groups: u32,
        motors_per_group: f64,
        p_motor_max: f64,
        t_motor_max: Option<f64>,
        switch_off: bool,
        optimise: bool,
        w_pu_per_rad_s: f64,
        mb: &Block,
        ib: &Block,
    ) -> Self {
        let mut tg = TractionGroups {
            motor,
            inverter,
            groups,
            motors_per_group,
            p_motor_max,
            t_motor_max,
            switch_off,
            optimise,
            w_pu_per_rad_s,
            table: Vec::new(),
            p_span: groups as f64 * motors_per_group * p_motor_max,
        };
        if optimise {
            tg.build_table(mb, ib);
        }
        tg
    }

    /// Largest shaft power of one group, W.
    pub fn p_group_max(&self) -> f64 {
        self.motors_per_group * self.p_motor_max
    }

    /// Supply-side powers (motors out, inverter out) of one active group at shaft power `p`.
    #[inline(always)]
    fn group(&self, mb: &Block, ib: &Block, p: f64, w_pu: f64) -> (f64, f64) {
        let m_out = mb.eval_unit(p / self.motors_per_group, w_pu) * self.motors_per_group;
        (m_out, ib.eval_unit(m_out, w_pu))
    }

    /// (motors out, inverters out) of a split.
    #[inline(always)]
    pub fn outputs(&self, mb: &Block, ib: &Block, s: &Split, w_pu: f64) -> (f64, f64) {
        if s.k == 0 {
            return (0.0, 0.0);
        }
        let (ma, ia) = self.group(mb, ib, s.a, w_pu);
        let (mut mo, mut io) = (ma * s.m as f64, ia * s.m as f64);
        if s.k > s.m {
            let (mb_, ib_) = self.group(mb, ib, s.b, w_pu);
            mo += mb_ * (s.k - s.m) as f64;
            io += ib_ * (s.k - s.m) as f64;
        }
        (mo, io)
    }

    /// Whether shaft power `p` is no demand: below a millionth of the rated power (a planned
    /// coasting step carries a few nW of rounding, which must not keep a group on).
    pub fn no_demand(&self, p: f64) -> bool {
        p.abs() <= NO_DEMAND * self.p_span
    }

    /// Fewest groups for the power and torque of eq. (51) (0 without demand).
    pub fn fewest(&self, p: f64, w_pu: f64) -> u32 {
        if self.no_demand(p) {
            return 0;
        }
        let mut motors = (p.abs() / self.p_motor_max).ceil();
        if let Some(t) = self.t_motor_max {
            let w = w_pu / self.w_pu_per_rad_s;
            if w > 0.0 {
                motors = motors.max((p.abs() / w / t).ceil());
            }
        }
        ((motors / self.motors_per_group).ceil() as u32).clamp(1, self.groups)
    }

    /// Every active group within its power and torque.
    fn feasible(&self, s: &Split, w_pu: f64) -> bool {
        let lim = self.group_limit(w_pu) * (1.0 + 1e-9);
        s.a.abs() <= lim && s.b.abs() <= lim
    }

    /// The split of all groups on, equally loaded (the reference).
    pub fn all_on(&self, p: f64) -> Split {
        Split::equal(self.groups, p)
    }

    /// Switch-off: the equal split over the number of groups, from the fewest of eq. (51) to all,
    /// that loses least, and its cost (inverter output).
    fn best_equal(&self, mb: &Block, ib: &Block, p: f64, w_pu: f64, k_min: u32) -> (Split, f64) {
        let mut best = self.all_on(p);
        let mut best_cost = self.outputs(mb, ib, &best, w_pu).1;
        for k in k_min..self.groups {
            let s = Split::equal(k, p);
            let cost = self.outputs(mb, ib, &s, w_pu).1;
            if cost < best_cost {
                best = s;
                best_cost = cost;
            }
        }
        (best, best_cost)
    }

    /// The split this control chooses for shaft power `p` at normalised speed `w_pu`.
    pub fn choose(&self, mb: &Block, ib: &Block, p: f64, w_pu: f64) -> Split {
        // switching off and load distribution both choose among the numbers of active groups, so
        // that distributing the load never loses more than switching groups off
        let choose_groups = self.switch_off || self.optimise;
        if self.no_demand(p) {
            return if choose_groups { Split::OFF } else { self.all_on(p) };
        }
        let k_min = if choose_groups { self.fewest(p, w_pu) } else { self.groups };
        let (mut best, mut best_cost) = self.best_equal(mb, ib, p, w_pu, k_min);
        if !self.optimise {
            return best;
        }
        // the splits that put some groups at their limit and share the rest
        let lim = self.group_limit(w_pu).copysign(p);
        for k in k_min.max(2)..=self.groups {
            for full in 1..k {
                let rest = (p - full as f64 * lim) / (k - full) as f64;
                if rest * p <= 0.0 {
                    continue;
                }
                let s = Split { k, m: k - full, a: rest, b: lim };
                let cost = self.outputs(mb, ib, &s, w_pu).1;
                if self.feasible(&s, w_pu) && cost < best_cost {
                    best = s;
                    best_cost = cost;
                }
            }
        }
        let (iw, fw, ip, fp) = self.locate(p, w_pu);
        let mut best_config: Option<Config> = None;
        let consider = |c: Config, best: &mut Split, best_cost: &mut f64, best_config: &mut Option<Config>| {
            let s = c.apply(p);
            if self.feasible(&s, w_pu) {
                let cost = self.outputs(mb, ib, &s, w_pu).1;
                if cost < *best_cost {
                    *best = s;
                    *best_cost = cost;
                    *best_config = Some(c);
                }
            }
        };
        let mut tried = [Config { k: 0, m: 0, alpha: 0.0 }; 4];
        for k in k_min.max(2)..=self.groups {
            // the shares that were best at the four surrounding table nodes
            let mut n_tried = 0;
            for (dw, dp) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                if (dw == 1 && fw == 0.0) || (dp == 1 && fp == 0.0) {
                    continue;
                }
                let c = self.table[self.index(iw + dw, ip + dp, k)];
                if c.m == c.k || tried[..n_tried].contains(&c) {
                    continue;
                }
                tried[n_tried] = c;
                n_tried += 1;
                consider(c, &mut best, &mut best_cost, &mut best_config);
            }
            // and a coarse scan, for loss landscapes that change quickly with speed (torque limits)
            for m in 1..k {
                for j in 1..SCAN_STEPS {
                    let c = Config { k, m, alpha: j as f64 / SCAN_STEPS as f64 };
                    consider(c, &mut best, &mut best_cost, &mut best_config);
                }
            }
        }
        // the table's share was best at the neighbouring nodes: refine it here, by golden section
        if let Some(c) = best_config {
            let eval = |alpha: f64| -> (Split, f64) {
                let s = Config { alpha, ..c }.apply(p);
                if self.feasible(&s, w_pu) {
                    (s, self.outputs(mb, ib, &s, w_pu).1)
                } else {
                    (s, f64::INFINITY)
                }
            };
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let h = 1.0 / SCAN_STEPS as f64;
            let (mut lo, mut hi) = ((c.alpha - h).max(0.0), (c.alpha + h).min(1.0));
            let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            let (mut f1, mut f2) = (eval(x1), eval(x2));
            for _ in 0..REFINE_STEPS {
                if f1.1 <= f2.1 {
                    hi = x2;
                    x2 = x1;
                    f2 = f1;
                    x1 = hi - g * (hi - lo);
                    f1 = eval(x1);
                } else {
                    lo = x1;
                    x1 = x2;
                    f1 = f2;
                    x2 = lo + g * (hi - lo);
                    f2 = eval(x2);
                }
            }
            for (s, cost) in [f1, f2] {
                if cost < best_cost {
                    best = s;
                    best_cost = cost;
                }
            }
        }
        best
    }

    /// The group limit at this speed (power and torque), W.
    fn group_limit(&self, w_pu: f64) -> f64 {
        let mut lim = self.p_group_max();
        if let Some(t) = self.t_motor_max {
            lim = lim.min(t * self.motors_per_group * w_pu / self.w_pu_per_rad_s);
        }
        lim
    }

    fn index(&self, iw: usize, ip: usize, k: u32) -> usize {
        ((iw * (2 * P_NODES - 1)) + ip) * self.groups as usize + (k as usize - 1)
    }

    /// Table cell of (p, w): indices and weights of the upper nodes.
    fn locate(&self, p: f64, w_pu: f64) -> (usize, f64, usize, f64) {
        let xw = (w_pu.clamp(0.0, 1.0)) * (W_NODES - 1) as f64;
        let iw = (xw as usize).min(W_NODES - 2);
        let np = 2 * P_NODES - 1;
        let xp = ((p / self.p_span).clamp(-1.0, 1.0) + 1.0) * 0.5 * (np - 1) as f64;
        let ip = (xp as usize).min(np - 2);
        (iw, xw - iw as f64, ip, xp - ip as f64)
    }

    /// Losses (motor + inverter, W) of a split at shaft power `p`.
    pub fn losses(&self, mb: &Block, ib: &Block, s: &Split, p: f64, w_pu: f64) -> f64 {
        self.outputs(mb, ib, s, w_pu).1 - p
    }

    /// The best unequal configuration for each number of active groups at each table node, by
    /// brute force (equal splits are tried at every step anyway).
    fn build_table(&mut self, mb: &Block, ib: &Block) {
        let np = 2 * P_NODES - 1;
        let mut table = Vec::with_capacity(W_NODES * np * self.groups as usize);
        for iw in 0..W_NODES {
            let w_pu = iw as f64 / (W_NODES - 1) as f64;
            for ip in 0..np {
                let p = (ip as f64 / (np - 1) as f64 * 2.0 - 1.0) * self.p_span;
                for k in 1..=self.groups {
                    table.push(self.best_unequal(mb, ib, p, w_pu, k));
                }
            }
        }
        self.table = table;
    }

    /// Brute force over the number of groups at the first level and the share they take, refined
    /// by golden section around the best share of the grid.
    fn best_unequal(&self, mb: &Block, ib: &Block, p: f64, w_pu: f64, k: u32) -> Config {
        let cost = |c: Config| -> f64 {
            let s = c.apply(p);
            if self.feasible(&s, w_pu) {
                self.outputs(mb, ib, &s, w_pu).1
            } else {
                f64::INFINITY
            }
        };
        let mut best = Config { k, m: k, alpha: 1.0 };
        let mut best_cost = f64::INFINITY;
        for m in 1..k {
            let mut jb = 0;
            let mut cb = f64::INFINITY;
            for j in 0..=ALPHA_STEPS {
                let c = cost(Config { k, m, alpha: j as f64 / ALPHA_STEPS as f64 });
                if c < cb {
                    cb = c;
                    jb = j;
                }
            }
            if !cb.is_finite() {
                continue;
            }
            let h = 1.0 / ALPHA_STEPS as f64;
            let (mut lo, mut hi) = (((jb as f64 - 1.0) * h).max(0.0), ((jb as f64 + 1.0) * h).min(1.0));
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..30 {
                let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
                if cost(Config { k, m, alpha: x1 }) <= cost(Config { k, m, alpha: x2 }) {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            for alpha in [0.5 * (lo + hi), jb as f64 * h] {
                let c = Config { k, m, alpha };
                let v = cost(c);
                if v < best_cost {
                    best_cost = v;
                    best = c;
                }
            }
        }
        best
    }
}
