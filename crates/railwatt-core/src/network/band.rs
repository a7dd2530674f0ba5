//! A banded linear system solved by Gaussian elimination with partial pivoting. The network's
//! unknowns are ordered along the line, so that each couples only with a few neighbours: the cost
//! is linear in the number of unknowns.

// elimination reads best with the indices of the textbook
#![allow(clippy::needless_range_loop)]

/// A square matrix of order `n` with `kl` sub- and `ku` superdiagonals, stored by rows with room
/// for the fill-in that row exchanges bring (`kl` more superdiagonals).
#[derive(Debug, Clone)]
pub struct Band {
    n: usize,
    kl: usize,
    width: usize,
    a: Vec<f64>,
}

impl Band {
    pub fn new(n: usize, kl: usize, ku: usize) -> Band {
        let width = 2 * kl + ku + 1;
        Band { n, kl, width, a: vec![0.0; n * width] }
    }

    /// Empties the matrix, keeping its shape.
    pub fn clear(&mut self) {
        self.a.fill(0.0);
    }

    /// Zeroes row `i` (to replace its equation).
    pub fn zero_row(&mut self, i: usize) {
        let lo = i * self.width;
        self.a[lo..lo + self.width].fill(0.0);
    }

    fn at(&self, i: usize, j: usize) -> usize {
        // column j of row i, stored from column i - kl on
        i * self.width + (j + self.kl - i)
    }

    /// Adds `v` to element (i, j), which must lie inside the band.
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(j + self.kl >= i && j <= i + self.width - 1 - self.kl, "({i}, {j}) outside the band");
        let k = self.at(i, j);
        self.a[k] += v;
    }

    /// Solves `A x = b` in place (`b` becomes `x`); the matrix is overwritten by its factors.
    /// `None` when a pivot vanishes: the system is singular (a part of the network that nothing
    /// holds to a voltage).
    pub fn solve(&mut self, b: &mut [f64]) -> Option<()> {
        let (n, kl) = (self.n, self.kl);
        let last_col = |i: usize| (i + self.width - 1 - kl).min(n - 1);
        let scale = self.a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if n == 0 {
            return Some(());
        }
        for k in 0..n {
            let rows = (k + kl).min(n - 1);
            let mut p = k;
            let mut best = self.a[self.at(k, k)].abs();
            for i in k + 1..=rows {
                let v = self.a[self.at(i, k)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best.is_nan() || best <= scale * 1e-14 {
                return None;
            }
            if p != k {
                for j in k..=last_col(k) {
                    let (x, y) = (self.at(k, j), self.at(p, j));
                    self.a.swap(x, y);
                }
                b.swap(k, p);
            }
            let pivot = self.a[self.at(k, k)];
            for i in k + 1..=rows {
                let l = self.a[self.at(i, k)] / pivot;
                if l == 0.0 {
                    continue;
                }
                for j in k..=last_col(k) {
                    let v = self.a[self.at(k, j)];
                    let x = self.at(i, j);
                    self.a[x] -= l * v;
                }
                b[i] -= l * b[k];
            }
        }
        for k in (0..n).rev() {
            let mut s = b[k];
            for j in k + 1..=last_col(k) {
                s -= self.a[self.at(k, j)] * b[j];
            }
            b[k] = s / self.a[self.at(k, k)];
        }
        Some(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dense solve, written apart, for comparison.
    fn dense(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
        let n = b.len();
        for k in 0..n {
            let p = (k..n).max_by(|&x, &y| a[x][k].abs().total_cmp(&a[y][k].abs())).unwrap();
            a.swap(k, p);
            b.swap(k, p);
            for i in k + 1..n {
                let l = a[i][k] / a[k][k];
                for j in k..n {
                    a[i][j] -= l * a[k][j];
                }
                b[i] -= l * b[k];
            }
        }
        let mut x = vec![0.0; n];
        for k in (0..n).rev() {
            x[k] = (b[k] - (k + 1..n).map(|j| a[k][j] * x[j]).sum::<f64>()) / a[k][k];
        }
        x
    }

    #[test]
    fn agrees_with_a_dense_solve_on_random_band_matrices_that_need_pivoting() {
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for (n, kl, ku) in [(1, 0, 0), (5, 1, 1), (12, 2, 3), (30, 4, 2), (40, 3, 3)] {
            let mut band = Band::new(n, kl, ku);
            let mut full = vec![vec![0.0; n]; n];
            for i in 0..n {
                for j in i.saturating_sub(kl)..=(i + ku).min(n - 1) {
                    // small diagonals force row exchanges
                    let v = if i == j { 0.01 * rnd() } else { rnd() };
                    band.add(i, j, v);
                    full[i][j] = v;
                }
            }
            let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
            let mut x = b.clone();
            band.solve(&mut x).expect("regular");
            let want = dense(full, b);
            for (u, w) in x.iter().zip(&want) {
                assert!((u - w).abs() <= 1e-9 * w.abs().max(1.0), "{u} vs {w}");
            }
        }
    }

    #[test]
    fn a_singular_system_is_refused() {
        let mut band = Band::new(3, 1, 1);
        for (i, j, v) in [(0, 0, 1.0), (0, 1, -1.0), (1, 0, -1.0), (1, 1, 2.0), (1, 2, -1.0), (2, 1, -1.0), (2, 2, 1.0)] {
            band.add(i, j, v);
        }
        assert!(band.solve(&mut [1.0, 0.0, -1.0]).is_none());
    }
}
