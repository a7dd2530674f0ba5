//! The general component block (report 2.2, Fig. 9; idle losses 2.4; cooling eq. 3).

use crate::map::EfficiencyMap;

/// `n` equal units sharing the block's power; each unit rated `p_max` (W), with an efficiency map over
/// normalised load power (and normalised motor speed for 2-D maps), idle losses `p_idle` (W per unit)
/// and a cooling demand `p_cool * |P_out|`.
#[derive(Debug, Clone)]
pub struct Block {
    pub n: f64,
    pub p_max: f64,
    pub map: EfficiencyMap,
    pub p_idle: f64,
    pub p_cool: f64,
    inv_p_max: f64,
    inv_n: f64,
}

impl Block {
    pub fn new(n: f64, p_max: f64, map: EfficiencyMap, p_idle: f64, p_cool: f64) -> Self {
        Block { n, p_max, map, p_idle, p_cool, inv_p_max: 1.0 / p_max, inv_n: 1.0 / n }
    }

    /// Power requested at the supply side for the power `p_in` (W, all units together) at the load
    /// side, at normalised motor speed `w_pu` (ignored by 1-D maps).
    ///
    /// Per unit `p = p_in / n`, `eta = map(|p| / P_max, w_pu)`. Motoring: `max(p / eta, P_idle)`;
    /// generating: `max(p * eta, p + P_idle)`. Both give `P_idle` at `p = 0`, so the block is
    /// continuous, and the loss `P_out - P_in` is never negative.
    #[inline(always)]
    pub fn eval(&self, p_in: f64, w_pu: f64) -> f64 {
        self.eval_unit(p_in * self.inv_n, w_pu) * self.n
    }

    /// Supply-side power of one unit loaded with `p` (W).
    #[inline(always)]
    pub fn eval_unit(&self, p: f64, w_pu: f64) -> f64 {
        let eta = self.map.eval(p.abs() * self.inv_p_max, w_pu);
        if p >= 0.0 {
            (p / eta).max(self.p_idle)
        } else {
            (p * eta).max(p + self.p_idle)
        }
    }

    /// The load-side power in `[lo, hi]` at which the block asks `target` at its supply side, by
    /// bisection (the block is monotone): the largest `p` found with `eval(p) <= target`, to 1e-10 of
    /// the target.
    pub fn invert(&self, target: f64, lo: f64, hi: f64, w_pu: f64) -> f64 {
        crate::numeric::bisect(lo, hi, 1e-10 * (1.0 + target.abs()), 200, |p| self.eval(p, w_pu) <= target)
    }

    /// Efficiency seen at this operating point (for reporting).
    pub fn efficiency_at(&self, p_in: f64, w_pu: f64) -> f64 {
        self.map.eval((p_in / self.n).abs() * self.inv_p_max, w_pu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Map1D;

    fn block(eta: f64, idle: f64) -> Block {
        Block::new(2.0, 100e3, EfficiencyMap::Curve(Map1D::constant(eta)), idle, 0.0)
    }

    #[test]
    fn motoring_and_generating_by_hand() {
        let b = block(0.9, 500.0);
        // 2 units, 90 kW in total: 45 kW each, 50 kW each out -> 100 kW.
        assert!((b.eval(90e3, 0.0) - 100e3).abs() < 1e-9);
        // regeneration: -90 kW -> -81 kW
        assert!((b.eval(-90e3, 0.0) + 81e3).abs() < 1e-9);
    }

    #[test]
    fn idle_rule_is_continuous_through_zero() {
        let b = block(0.9, 500.0);
        assert_eq!(b.eval(0.0, 0.0), 1000.0);
        let eps = 1e-6;
        assert!((b.eval(eps, 0.0) - 1000.0).abs() < 1e-5);
        assert!((b.eval(-eps, 0.0) - 1000.0).abs() < 1e-5);
        // low load, motoring: p/eta below idle -> idle
        assert_eq!(b.eval(800.0, 0.0), 1000.0);
        // low load, generating: loss never below the idle loss
        let out = b.eval(-800.0, 0.0);
        assert!((out - (-800.0 + 1000.0)).abs() < 1e-9);
        // the switch-over points are continuous as well
        let p_star = 2.0 * 500.0 * 0.9; // p/eta == idle per unit
        assert!((b.eval(p_star, 0.0) - 1000.0).abs() < 1e-9);
        let q_star = -2.0 * 500.0 / (1.0 - 0.9); // p*eta == p + idle per unit
        assert!((b.eval(q_star, 0.0) - q_star * 0.9).abs() < 1e-6);
        assert!((b.eval(q_star, 0.0) - (q_star + 1000.0)).abs() < 1e-6);
    }

    #[test]
    fn invert_finds_the_load_power() {
        let b = block(0.9, 500.0);
        for p in [-150e3, -20e3, 5e3, 90e3] {
            let q = b.invert(b.eval(p, 0.0), -300e3, 300e3, 0.0);
            assert!((q - p).abs() < 1e-4, "{p} -> {q}");
        }
    }

    #[test]
    fn losses_never_negative() {
        let b = Block::new(3.0, 50e3, EfficiencyMap::Curve(Map1D::new(vec![0.0, 0.2, 1.0], vec![0.5, 0.9, 0.97])), 200.0, 0.0);
        let mut p = -300e3;
        while p < 300e3 {
            assert!(b.eval(p, 0.0) - p >= 0.0, "loss negative at {p}");
            p += 977.0;
        }
    }
}
