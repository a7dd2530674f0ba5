//! 1-D and 2-D lookup tables with linear interpolation, clamped at the grid edges (report 2.3).
//! Uniform axes use direct index arithmetic, others a binary search.

use crate::spec::EfficiencySpec;

#[derive(Debug, Clone)]
struct Axis {
    x: Vec<f64>,
    /// `Some((x0, 1/dx))` when the points are equally spaced.
    uniform: Option<(f64, f64)>,
    /// For other axes: the cell holding the left end of each of `LUT` equal buckets, so that a
    /// lookup is one index plus a step or two forward.
    lut: Vec<u32>,
    lut_x0: f64,
    lut_inv: f64,
    /// 1 / width of each cell.
    inv_width: Vec<f64>,
}

const LUT: usize = 64;

impl Axis {
    fn new(x: Vec<f64>) -> Self {
        let n = x.len();
        let inv_width = x.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        let mut axis = Axis { x, uniform: None, lut: Vec::new(), lut_x0: 0.0, lut_inv: 0.0, inv_width };
        if n < 2 {
            return axis;
        }
        let x = &axis.x;
        let (x0, xn) = (x[0], x[n - 1]);
        let dx = (xn - x0) / (n - 1) as f64;
        let equal = x.iter().enumerate().all(|(i, &xi)| (xi - (x0 + dx * i as f64)).abs() <= 1e-12 * (1.0 + xi.abs()));
        if equal && dx > 0.0 {
            axis.uniform = Some((x0, 1.0 / dx));
        } else {
            let width = (xn - x0) / LUT as f64;
            axis.lut = (0..LUT)
                .map(|b| {
                    let left = x0 + width * b as f64;
                    (x.partition_point(|&xi| xi <= left).saturating_sub(1)).min(n - 2) as u32
                })
                .collect();
            axis.lut_x0 = x0;
            axis.lut_inv = 1.0 / width;
        }
        axis
    }

    /// Index `i` of the cell and the weight `w` of point `i + 1`, clamped to the grid.
    #[inline(always)]
    fn locate(&self, v: f64) -> (usize, f64) {
        let n = self.x.len();
        if n == 1 {
            return (0, 0.0);
        }
        let last = n - 1;
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN too
        if !(v > self.x[0]) {
            return (0, 0.0);
        }
        if v >= self.x[last] {
            return (last - 1, 1.0);
        }
        let i = match self.uniform {
            Some((x0, inv)) => (((v - x0) * inv) as usize).min(last - 1),
            None => {
                let b = (((v - self.lut_x0) * self.lut_inv) as usize).min(LUT - 1);
                let mut i = self.lut[b] as usize;
                while i < last - 1 && self.x[i + 1] <= v {
                    i += 1;
                }
                i
            }
        };
        (i, (v - self.x[i]) * self.inv_width[i])
    }
}

/// y(x), linear between points, constant beyond the ends.
#[derive(Debug, Clone)]
pub struct Map1D {
    axis: Axis,
    y: Vec<f64>,
}

impl Map1D {
    /// `x` strictly increasing (validated by the caller), `y` of the same length, at least 1 point.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Self {
        debug_assert_eq!(x.len(), y.len());
        Map1D { axis: Axis::new(x), y }
    }
    pub fn constant(y: f64) -> Self {
        Map1D::new(vec![0.0], vec![y])
    }
    #[inline(always)]
    pub fn eval(&self, x: f64) -> f64 {
        if self.y.len() == 1 {
            return self.y[0];
        }
        let (i, w) = self.axis.locate(x);
        self.y[i] + w * (self.y[i + 1] - self.y[i])
    }
}

/// z(x, y), bilinear inside the grid, clamped at its edges. `z` is row-major over `x`.
#[derive(Debug, Clone)]
pub struct Map2D {
    ax: Axis,
    ay: Axis,
    z: Vec<f64>,
}

impl Map2D {
    pub fn new(x: Vec<f64>, y: Vec<f64>, rows: &[Vec<f64>]) -> Self {
        let z: Vec<f64> = rows.iter().flat_map(|r| r.iter().copied()).collect();
        debug_assert_eq!(z.len(), x.len() * y.len());
        Map2D { ax: Axis::new(x), ay: Axis::new(y), z }
    }
    #[inline(always)]
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        let ny = self.ay.x.len();
        let (i, wx) = self.ax.locate(x);
        let (j, wy) = self.ay.locate(y);
        let i1 = (i + 1).min(self.ax.x.len() - 1);
        let j1 = (j + 1).min(ny - 1);
        let z00 = self.z[i * ny + j];
        let z01 = self.z[i * ny + j1];
        let z10 = self.z[i1 * ny + j];
        let z11 = self.z[i1 * ny + j1];
        let a = z00 + wy * (z01 - z00);
        let b = z10 + wy * (z11 - z10);
        a + wx * (b - a)
    }
}

/// An efficiency characteristic in compiled form.
#[derive(Debug, Clone)]
pub enum EfficiencyMap {
    Curve(Map1D),
    Map(Map2D),
}

impl EfficiencyMap {
    /// From a validated spec.
    pub fn from_spec(s: &EfficiencySpec) -> Self {
        match s {
            EfficiencySpec::Constant(v) => EfficiencyMap::Curve(Map1D::constant(*v)),
            EfficiencySpec::Curve(c) => EfficiencyMap::Curve(Map1D::new(c.power_pu.clone(), c.values.clone())),
            EfficiencySpec::Map(m) => EfficiencyMap::Map(Map2D::new(m.power_pu.clone(), m.speed_pu.clone(), &m.values)),
        }
    }
    /// The highest normalised load power the map gives (beyond it the map holds its last value);
    /// infinite for a constant efficiency.
    pub fn max_power_pu(&self) -> f64 {
        let x = match self {
            EfficiencyMap::Curve(m) => &m.axis.x,
            EfficiencyMap::Map(m) => &m.ax.x,
        };
        if x.len() < 2 {
            f64::INFINITY
        } else {
            x[x.len() - 1]
        }
    }

    /// Efficiency at normalised load power `p_pu >= 0` and normalised speed `w_pu >= 0`.
    #[inline(always)]
    pub fn eval(&self, p_pu: f64, w_pu: f64) -> f64 {
        match self {
            EfficiencyMap::Curve(m) => m.eval(p_pu),
            EfficiencyMap::Map(m) => m.eval(p_pu, w_pu),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_d_interpolates_and_clamps() {
        let m = Map1D::new(vec![0.0, 0.5, 1.0], vec![0.8, 0.9, 0.95]);
        assert!((m.eval(0.25) - 0.85).abs() < 1e-15);
        assert!((m.eval(0.75) - 0.925).abs() < 1e-15);
        assert_eq!(m.eval(-1.0), 0.8);
        assert_eq!(m.eval(2.0), 0.95);
        assert_eq!(m.eval(0.5), 0.9);
    }

    #[test]
    fn non_uniform_axis_matches_hand_values() {
        let m = Map1D::new(vec![0.0, 0.1, 0.4, 1.0], vec![0.5, 0.8, 0.95, 0.97]);
        // between 0.1 and 0.4: 0.8 + (0.25-0.1)/0.3*0.15 = 0.875
        assert!((m.eval(0.25) - 0.875).abs() < 1e-14);
        // between 0.4 and 1.0: 0.95 + 0.5*0.02
        assert!((m.eval(0.7) - 0.96).abs() < 1e-14);
    }

    #[test]
    fn lookup_table_axis_agrees_with_a_search() {
        let x = vec![0.0, 0.001, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.25];
        let y: Vec<f64> = x.iter().map(|v| 0.5 + 0.3 * v).collect();
        let m = Map1D::new(x.clone(), y);
        let mut v = -0.1;
        while v < 1.4 {
            let i = x.partition_point(|&xi| xi <= v).saturating_sub(1).min(x.len() - 2);
            let want = if v <= 0.0 {
                0.5
            } else if v >= 1.25 {
                0.5 + 0.3 * 1.25
            } else {
                0.5 + 0.3 * (x[i] + (v - x[i]))
            };
            assert!((m.eval(v) - want).abs() < 1e-12, "at {v}");
            v += 0.000_7;
        }
    }

    #[test]
    fn two_d_bilinear_by_hand() {
        // z at (p, w): rows over p = [0, 1], columns over w = [0, 0.5, 1]
        let m = Map2D::new(vec![0.0, 1.0], vec![0.0, 0.5, 1.0], &[vec![0.6, 0.7, 0.8], vec![0.9, 0.92, 0.94]]);
        // at p = 0.5, w = 0.25: row0 at w .25 = 0.65, row1 = 0.91, mean 0.78
        assert!((m.eval(0.5, 0.25) - 0.78).abs() < 1e-14);
        // at p = 0.2, w = 0.75: row0 = 0.75, row1 = 0.93 -> 0.75 + 0.2*0.18 = 0.786
        assert!((m.eval(0.2, 0.75) - 0.786).abs() < 1e-14);
        // clamped outside
        assert!((m.eval(3.0, 9.0) - 0.94).abs() < 1e-15);
        assert!((m.eval(-1.0, -1.0) - 0.6).abs() < 1e-15);
        // on grid points exactly
        assert_eq!(m.eval(1.0, 0.5), 0.92);
    }
}
