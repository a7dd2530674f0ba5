//! Energy-optimal driving: the least energy for a section's running time.
//!
//! Method: dynamic programming in the space domain on the section grid. The running time is priced
//! by a Lagrange multiplier, the *time price* `lambda` (W: the energy one more second of running
//! time saves), and the DP minimises `energy + lambda * time`; `lambda` is then fitted so that the
//! section takes its scheduled time (or, with a total running time, one `lambda` for the whole run,
//! which is what distributing the time over the sections for the least total energy means).
//!
//! The state at a grid point is the speed; a step's control is the speed at its end, anywhere
//! between what full braking and what full traction (the planner's own rules: the effort curve or
//! the brakes at the mean speed of the step, the comfort limits, the power cap off the wire) reach,
//! coasting and holding the speed included exactly. No structure is imposed: maximum traction,
//! cruising and partial traction, coasting and braking come out of the optimisation, on any mix of
//! gradients, curves, speed limits (with the train length), tunnels and neutral sections (no
//! traction there). The cost-to-go is interpolated between speed states by cubics, monotone
//! between the values of the cell (linear interpolation alone smears it a little at every step,
//! and over the hundreds of steps of a coasting arc that biases the choice by tenths of a
//! percent; [`Dp::piece`]). The states
//! span only the speeds from which the stop can still be reached. Speeds never exceed the all-out
//! run's, which is both the braking envelope of the limits and what the train can reach at all.
//!
//! Two levels keep it fast: a coarse DP (50 m steps, ~100 speed states) fits `lambda` and gives a
//! trajectory; the fine DP (the planner's grid, `speed_step_mps` states) then works in a band of
//! +-1 m/s around it, re-centred, widened or dropped where it binds or misleads. The costs of the
//! fine level's transitions do not depend on `lambda` and are computed once per band; each
//! `lambda` then costs one pass over stored numbers. What a step reaches from a speed state (full
//! traction, coasting, full braking) is computed once for a run of equal steps.
//!
//! The exact running time: the time falls with `lambda` in small jumps (the drives of a discrete
//! grid), and at some sections in large ones (two near-equivalent drives, such as taking a climb at
//! speed or not). Each time the fit holds new drives on either side of the target, however far
//! apart, it mixes them to the target time within the tolerance, in two ways, the better kept:
//! squared speeds interpolated point by point (so the accelerations interpolate too), kept within
//! what each step can reach; or spliced, the stretches between the points where the two drives'
//! speeds cross taken from one or the other, cheapest seconds first (two drives that differ in
//! structure mix badly point by point). In either, a step where the two drives accelerate
//! differently may switch inside, between its grid points, from one's acceleration to the other's,
//! where that is cheaper (coasting, then braking as the other drive does, regenerates more through
//! the chain than braking gently all the step). A mix counts when its energy is within 0.1 % of the
//! least any drive of that time can need by the two drives' time prices (a drive optimal at price
//! `lambda` with time `t` and energy `E` shows that none of time `T` needs less than
//! `E + lambda (t - T)`); within 0.005 %, or at the jump (the two prices within 0.1 % of each
//! other), it ends the search, else it is taken only where no drive of the search keeps the time.
//! A drive that comes early at every price (free braking on steep descents) is recognised by its
//! time, unchanged over three steps of the price, solved once more at the least price (where it is
//! the least energy of all, the bound of every slower drive; where it is late there after all, the
//! search goes on between), and held under a speed cap instead, braking alone where it had no
//! traction; failing that, a speed-capped DP, searched in a band around the early drive under the
//! cap (re-centred where it binds, the full range last).
//!
//! Where a drive changes inside a step between two of the train's own drives (full traction to
//! coasting, coasting to full braking), the step is driven as those two in turn, the switching
//! point between the grid points ([`pure_switch`], in the forward pass and in the mixes): on the
//! grid that step would run at constant acceleration, which at low speed is milliseconds slower
//! for the same energy at the wheel.
//!
//! Objectives: traction energy at the wheel (regeneration not credited, as other tools count it),
//! or net energy at the pantograph through the train's chain ([`PantographMap`]). The chain's
//! losses are not linear in the force, so there a step may also end at partial levels between
//! coasting and full traction or full braking ([`PARTIAL_LEVELS`]); and where the chain is poor at
//! light load, a steady partial force draws more than pulsing between two others of the same
//! average (coasting and the chain's best load): the DP prices each step at the better of the two
//! (the lower convex hull of the chain's table in the force, within the forces the train can have
//! there: [`StepCost::relaxed_energy`]), and the forward pass drives the pulses inside the steps
//! ([`pulse`]).

use super::line::{Line, SectionGrid};
use super::section::{step_acceleration, step_time, Drive, Driver, SectionRun, Split};
use crate::error::{Error, Result};
use crate::numeric::bisect;
use crate::simulate::Model;
use crate::vehicle::{Vehicle, G};

pub use crate::spec::plan_options::Objective;

/// Pantograph power (W, + drawn) of the train's chain over speed and wheel force, tabulated from
/// the chain's step solver (the same the simulation uses: efficiency maps, idle losses, cooling,
/// auxiliaries of the season, the electrodynamic brake up to its curve and what the DC link can
/// absorb, catenary receptivity, rheostat) and interpolated bilinearly. The force axis is
/// normalised by the traction and ED-brake curves at each speed, so that both kinks (zero force and
/// the ED limit, beyond which friction brakes take the rest) fall on grid lines.
///
/// Storage is left out of the table (its state of charge would make the cost depend on the past).
/// For a train with storage, energy drawn or regenerated off the wire counts as if the catenary
/// were there (the storage is the buffer that the catenary refills); for a train without, braking
/// off the wire is not credited.
#[derive(Debug, Clone)]
pub struct PantographMap {
    vehicle: Vehicle,
    dv: f64,
    nv: usize,
    p: Vec<f64>,
    /// The lower convex hull in the force of each speed's line of `p`, braking and traction apart
    /// (they meet at zero force): what pulsing between two forces of the line draws on average
    /// ([`PantographMap::relaxed_power`]).
    hull: Vec<f64>,
    /// The nodes that end the hull's segment over each cell of `p` (cell `j`: nodes `j`, `j + 1`).
    segment: Vec<[u8; 2]>,
    storage_off_wire: bool,
    /// The draw at standstill (auxiliaries, idle losses), W.
    standstill_w: f64,
}

const MAP_NX: usize = 41;
/// The node of zero force on the chain table's force axis.
const ZERO: usize = (MAP_NX - 1) / 2;
const MAP_DV: f64 = 1.0;

/// Where a speed and a wheel force fall in the chain's table: the speed line below and the weight
/// of the one above, the force cell and the position on the force axis in nodes (0 at full ED
/// braking, [`ZERO`] at zero force, beyond `MAP_NX - 1` above the traction curve), and the full
/// traction and ED-brake forces at that speed.
struct Cell {
    iv: usize,
    tv: f64,
    ix: usize,
    fx: f64,
    ft: f64,
    fb: f64,
}

/// The wheel force of node `i` of the chain table's force axis, `ft` and `fb` the full traction
/// and ED-brake forces at its speed, N.
#[inline]
fn node_force(i: usize, ft: f64, fb: f64) -> f64 {
    let x = i as f64 / ZERO as f64 - 1.0;
    x * if x >= 0.0 { ft } else { fb }
}

/// The vertices of the lower convex hull of the points `(i, y[i])` (ascending; their count),
/// keeping points within a millionth of the line's largest magnitude above a chord (so that a
/// hull segment over several nodes means a real gain).
fn lower_hull(y: &[f64]) -> ([usize; MAP_NX], usize) {
    let tol = 1e-6 * y.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (mut h, mut len) = ([0usize; MAP_NX], 0);
    for (c, &yc) in y.iter().enumerate() {
        while len >= 2 {
            let (a, b) = (h[len - 2], h[len - 1]);
            let chord = y[a] + (yc - y[a]) * (b - a) as f64 / (c - a) as f64;
            if y[b] > chord + tol {
                len -= 1;
            } else {
                break;
            }
        }
        h[len] = c;
        len += 1;
    }
    (h, len)
}

impl PantographMap {
    /// From a model compiled without storage; `storage_off_wire`: the train carries storage that
    /// serves it off the wire.
    pub fn new(model: &Model, storage_off_wire: bool) -> Result<PantographMap> {
        let veh = &model.vehicle;
        let ch = &model.chain;
        let nv = ((veh.max_speed / MAP_DV).ceil() as usize).max(1) + 1;
        let dv = veh.max_speed / (nv - 1) as f64;
        let mut p = Vec::with_capacity(nv * MAP_NX);
        let mut st = ch.new_state();
        for iv in 0..nv {
            let v = iv as f64 * dv;
            let (ft, fb) = (veh.traction_max(v), veh.ed_brake_max(v));
            for ix in 0..MAP_NX {
                let x = -1.0 + 2.0 * ix as f64 / (MAP_NX - 1) as f64;
                let f = if x >= 0.0 { x * ft } else { x * fb };
                let p_ed = f * v;
                if ch.solve_limited(&mut st, p_ed, v * ch.speed_pu_per_mps, false, 1.0).is_none() {
                    return Err(Error::Simulation(format!(
                        "energy-optimal planning at the pantograph: the chain cannot absorb even zero braking at {:.1} km/h",
                        v * 3.6
                    )));
                }
                p.push(st.p_out[ch.pantograph]);
            }
        }
        let standstill_w = p[ZERO];
        let mut hull = p.clone();
        let mut segment = vec![[0u8; 2]; p.len()];
        for ((line, out), seg) in p.chunks(MAP_NX).zip(hull.chunks_mut(MAP_NX)).zip(segment.chunks_mut(MAP_NX)) {
            for side in [0..ZERO + 1, ZERO..MAP_NX] {
                let at = side.start;
                let y = &line[side];
                let (h, len) = lower_hull(y);
                for w in h[..len].windows(2) {
                    for i in w[0]..w[1] {
                        let t = (i - w[0]) as f64 / (w[1] - w[0]) as f64;
                        out[at + i] = y[w[0]] + t * (y[w[1]] - y[w[0]]);
                        seg[at + i] = [(at + w[0]) as u8, (at + w[1]) as u8];
                    }
                }
            }
        }
        Ok(PantographMap { vehicle: veh.clone(), dv, nv, p, hull, segment, storage_off_wire, standstill_w })
    }

    /// Pantograph power at mean speed `v` and wheel force `f` under a catenary.
    #[inline]
    pub fn power(&self, v: f64, f: f64) -> f64 {
        self.interpolate(&self.p, &self.cell(v, f))
    }

    /// The least average pantograph power at mean speed `v` and wheel force `f` under a catenary,
    /// pulsing between two forces of the table's line at that speed: its lower convex hull in the
    /// force, braking and traction apart ([`PantographMap::pulse`]). Where the hull's segment there
    /// ends beyond the forces `lo..hi` the train can have (the comfort limits, the power off the
    /// wire), the plain power.
    #[inline]
    fn relaxed_power(&self, v: f64, f: f64, (lo, hi): (f64, f64)) -> f64 {
        let c = self.cell(v, f);
        let (first, last) = self.span(&c);
        let eps = 1e-9 * (c.ft + c.fb);
        // without branches: the transitions of a state cross cells of either kind unpredictably
        let within = (c.fx <= (MAP_NX - 1) as f64) & (node_force(first, c.ft, c.fb) >= lo - eps) & (node_force(last, c.ft, c.fb) <= hi + eps);
        self.interpolate(if within { &self.hull } else { &self.p }, &c)
    }

    /// Where speed `v` and wheel force `f` fall in the table.
    #[inline]
    fn cell(&self, v: f64, f: f64) -> Cell {
        let veh = &self.vehicle;
        let (ft, fb) = (veh.traction_max(v), veh.ed_brake_max(v));
        let x = if f >= 0.0 {
            if ft > 0.0 {
                f / ft
            } else {
                0.0
            }
        } else if fb > 0.0 {
            (f / fb).max(-1.0)
        } else {
            0.0
        };
        let fx = (x + 1.0) * ZERO as f64;
        // beyond the traction curve: linear extrapolation of the last cell
        let ix = (fx.max(0.0) as usize).min(MAP_NX - 2);
        let fv = (v / self.dv).clamp(0.0, (self.nv - 1) as f64);
        let iv = (fv as usize).min(self.nv - 2);
        Cell { iv, tv: fv - iv as f64, ix, fx, ft, fb }
    }

    /// Bilinear interpolation of `table` (laid out as `p`) in cell `c`.
    #[inline]
    fn interpolate(&self, table: &[f64], c: &Cell) -> f64 {
        let tx = c.fx - c.ix as f64;
        let at = |i: usize, j: usize| table[i * MAP_NX + j];
        let row = |i: usize| at(i, c.ix) + tx * (at(i, c.ix + 1) - at(i, c.ix));
        row(c.iv) + c.tv * (row(c.iv + 1) - row(c.iv))
    }

    /// The two forces to pulse between at speed `v` for the average wheel force `f` under a
    /// catenary, (lower, higher), N: the ends of the hull's segments that hold `f` on the table's
    /// lines either side of `v` ([`PantographMap::span`], the same that price the pulse in
    /// [`PantographMap::relaxed_power`]), where the table lies above its hull there (else `None`).
    fn pulse(&self, v: f64, f: f64) -> Option<(f64, f64)> {
        let c = self.cell(v, f);
        let p = self.interpolate(&self.p, &c);
        let (first, last) = self.span(&c);
        if c.fx > (MAP_NX - 1) as f64 || last - first < 2 || p - self.interpolate(&self.hull, &c) <= 1e-6 * p.abs() {
            return None;
        }
        Some((node_force(first, c.ft, c.fb), node_force(last, c.ft, c.fb)))
    }

    /// The nodes that end the hull's segments over cell `c` on its two speed lines, the outer of
    /// each: the forces a pulse there is driven between.
    #[inline]
    fn span(&self, c: &Cell) -> (usize, usize) {
        let [a, b] = self.segment[c.iv * MAP_NX + c.ix];
        let [d, e] = self.segment[(c.iv + 1) * MAP_NX + c.ix];
        (a.min(d) as usize, b.max(e) as usize)
    }

    /// Pantograph power of a step, above the standstill draw, braking `credited` or not
    /// ([`PantographMap::credits_braking`]); with `relaxed` forces the train can have, pulsing
    /// within them where that draws less ([`PantographMap::relaxed_power`]). The standstill draw
    /// runs the whole scheduled time whatever the driving (a train early at a station waits there
    /// with it), so it is a constant of the problem; counting only what driving adds keeps the
    /// time price positive (else arriving early could look cheaper).
    #[inline]
    fn step_power(&self, v: f64, f: f64, credited: bool, relaxed: Option<(f64, f64)>) -> f64 {
        let f = if credited { f } else { f.max(0.0) };
        let p = match relaxed {
            Some(within) => self.relaxed_power(v, f, within),
            None => self.power(v, f),
        };
        p - self.standstill_w
    }

    /// Whether braking is credited on step `k` (under a catenary, or off it with storage).
    #[inline]
    fn credits_braking(&self, g: &SectionGrid, k: usize) -> bool {
        (g.electrified[k] && !g.neutral[k]) || self.storage_off_wire
    }

    /// The draw at standstill, W.
    pub fn standstill_w(&self) -> f64 {
        self.standstill_w
    }
}

/// What a step costs besides its time.
#[derive(Clone, Copy)]
pub enum StepCost<'a> {
    Wheel,
    Pantograph(&'a PantographMap),
}

impl StepCost<'_> {
    /// The energy one more second of running saves at time price `lambda`, W: `lambda` less
    /// the standstill draw that the pantograph objective leaves out of the step costs.
    pub fn time_price(&self, lambda: f64) -> f64 {
        match self {
            StepCost::Wheel => lambda,
            StepCost::Pantograph(m) => lambda - m.standstill_w,
        }
    }

    /// Energy (J) and wheel force (N) of step `k` from `v0` to `v1` over `ds` metres in `dt`
    /// seconds, with the forces as the plan and the simulation count them.
    #[inline]
    #[allow(clippy::too_many_arguments)] // one step's state and grid
    pub fn energy(&self, veh: &Vehicle, g: &SectionGrid, k: usize, v0: f64, v1: f64, ds: f64, dt: f64) -> (f64, f64) {
        self.energy_as(None, veh, g, k, v0, v1, ds, dt)
    }

    /// [`StepCost::energy`] where the step may pulse between two forces inside it at the same
    /// average ([`PantographMap::relaxed_power`]), within the least and the greatest acceleration
    /// `within` that the step can have from `v0` (m/s^2, at its mean speed): what the DP prices its
    /// transitions at, the forward pass then driving the pulses ([`pulse`]).
    #[inline]
    #[allow(clippy::too_many_arguments)] // one step's state and grid
    pub fn relaxed_energy(&self, veh: &Vehicle, g: &SectionGrid, k: usize, v0: f64, v1: f64, ds: f64, dt: f64, within: (f64, f64)) -> (f64, f64) {
        self.energy_as(Some(within), veh, g, k, v0, v1, ds, dt)
    }

    #[inline(always)]
    #[allow(clippy::too_many_arguments)] // one step's state and grid
    fn energy_as(&self, within: Option<(f64, f64)>, veh: &Vehicle, g: &SectionGrid, k: usize, v0: f64, v1: f64, ds: f64, dt: f64) -> (f64, f64) {
        let a = step_acceleration(ds, v0, v1);
        let vm = 0.5 * (v0 + v1);
        let f: f64 = veh.step_forces(a, vm, g.tunnel[k], g.gradient_permille[k], g.radius[k]).iter().sum();
        let e = match self {
            StepCost::Wheel => f.max(0.0) * ds,
            StepCost::Pantograph(m) => {
                // the forces of those accelerations
                let forces = within.map(|(lo, hi)| (f + veh.mass_eff * (lo - a), f + veh.mass_eff * (hi - a)));
                m.step_power(vm, f, m.credits_braking(g, k), forces) * dt
            }
        };
        (e, f)
    }
}

/// The speeds step `k` can end at from `v0`: coasting, the lowest (full braking or coasting) and
/// the highest (full traction, coasting on a neutral section; under the all-out speed `u`).
#[derive(Clone, Copy)]
struct Reach {
    coast: f64,
    lowest: f64,
    highest: f64,
    /// The highest before the all-out cap: the end of the forces the train has.
    top: f64,
}

impl Reach {
    /// The least and the greatest acceleration of a step of `ds` metres from `v0` (m/s^2): the
    /// lowest and the top end speed.
    #[inline]
    fn accelerations(&self, v0: f64, ds: f64) -> (f64, f64) {
        (step_acceleration(ds, v0, self.lowest), step_acceleration(ds, v0, self.top))
    }
}

/// What step `k` reaches from `v0` before the all-out cap: (coasting, full braking, full traction).
#[inline]
fn raw_reach(driver: &Driver, g: &SectionGrid, k: usize, v0: f64) -> (f64, f64, f64) {
    let ds = g.s[k + 1] - g.s[k];
    (driver.coast_step(g, k, v0, ds), driver.brake_step(g, k, v0, ds), driver.traction_step(g, k, v0, ds, f64::INFINITY))
}

#[inline]
fn capped_reach(g: &SectionGrid, u: &[f64], k: usize, (coast, brake, traction): (f64, f64, f64)) -> Reach {
    let top = if g.neutral[k] { coast } else { traction };
    Reach { coast, lowest: brake.min(coast), highest: top.min(u[k + 1]), top }
}

#[inline]
fn reach(driver: &Driver, g: &SectionGrid, u: &[f64], k: usize, v0: f64) -> Reach {
    capped_reach(g, u, k, raw_reach(driver, g, k, v0))
}

/// Whether steps `a` and `b` have the same length and track, so that the same speeds reach the same.
/// The lengths agree to the rounding of the positions: the equal steps of a stretch of the grid
/// (`s[0] + i (s[n] - s[0]) / n`) differ in the last bits of their positions, and compared bit for
/// bit, on a section that starts at an odd position, the runs of alike steps were a step long: a
/// family section priced half its transitions afresh instead of an eighth.
fn same_step(g: &SectionGrid, a: usize, b: usize) -> bool {
    let rounding = 8.0 * f64::EPSILON * g.s[a + 1].abs().max(g.s[b + 1].abs());
    ((g.s[a + 1] - g.s[a]) - (g.s[b + 1] - g.s[b])).abs() <= rounding
        && g.f_static[a] == g.f_static[b]
        && g.gradient_permille[a] == g.gradient_permille[b]
        && g.radius[a] == g.radius[b]
        && g.tunnel[a] == g.tunnel[b]
        && g.electrified[a] == g.electrified[b]
        && g.neutral[a] == g.neutral[b]
}

/// The pantograph objective's partial levels: besides the speed states, a step may end at
/// `i / PARTIAL_LEVELS` (`0 < i < PARTIAL_LEVELS`) of the way from coasting to full traction, and
/// from coasting to the ED brake's limit or full braking ([`ed_share`]), in squared speed (so,
/// nearly, at that fraction of the effort curve or of the ED brake). The chain's losses are not
/// linear in the force, so a force the speed states cannot give is not as good as alternating
/// between two they can; and the finer the steps, the fewer forces the states give (a step of
/// `ds` metres from `v` to the next state needs `v dv / ds` of acceleration): without these
/// levels the energy rose as the grid was refined.
/// Twenty lie on every force line of the chain's table ([`MAP_NX`]: linear between its lines), so
/// that between two levels the losses are linear in the force as the table has them. With ten,
/// on every other line, the metro's section was 0.12 % above the reference on the planner's grid
/// (four for traction only: the regional sections up to 0.15 %), in 0.45-0.9 of the time. The
/// pulses ([`pulse`]) do not make them redundant: without levels, the regional section was 0.18 %
/// above the reference, since the speed states alone give forces only in steps of `v dv / ds`.
const PARTIAL_LEVELS: usize = (MAP_NX - 1) / 2;

/// How far the braking levels of [`PARTIAL_LEVELS`] reach, as a share of the way from coasting to
/// the full brake (step of `ds` metres from `v0`, ending at `coast` coasting and at `lowest` fully
/// braked): up to the ED brake's limit where the full brake is stronger, since beyond it the
/// friction brake takes the rest, which regenerates nothing and costs nothing at the pantograph.
/// Spread over the full brake, the freight train's (779 kN, its ED brake 150 kN) had four levels
/// inside the ED brake's range, and the benchmark family's freight and high-speed sections cost
/// 0.3-1.0 % more energy.
fn ed_share(veh: &Vehicle, ds: f64, v0: f64, coast: f64, lowest: f64) -> f64 {
    // the wheel force between coasting and the full brake (their mean speeds differ a little)
    let full = veh.mass_eff * (coast * coast - lowest * lowest) / (2.0 * ds);
    if full > 0.0 {
        (veh.ed_brake_max(0.5 * (v0 + coast)) / full).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// The least speed that counts as moving where a standstill would be a dead end, m/s.
const STALL_MPS: f64 = 1e-6;
/// The speed the brake must get down to in the last step for the stop, m/s.
const STOPPED_MPS: f64 = 1e-6;

/// The part of the speed bounds `lo..hi` (per grid point) from which the stop at the end can be
/// reached within them: backwards, the lowest speed whose full traction reaches the next point's
/// lowest, and the highest whose brake reaches the next point's highest (found by bisection
/// where the bounds bind). The DP's states start and end there: a state just outside that range
/// would have no way on, and the cost-to-go interpolated from it would be infinite, so that
/// through a long neutral section climbed by coasting the least speed seemingly needed would
/// creep up by a state at every step. Where nothing is feasible the bounds are kept (the DP then
/// finds no way). A standstill from which the train cannot start (on a neutral section, on a
/// climb too steep, one step before the stop) is a dead end: there the least speed is
/// [`STALL_MPS`].
fn feasible(driver: &Driver, g: &SectionGrid, u: &[f64], lo: &[f64], hi: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = g.steps();
    let mut a: Vec<f64> = lo.iter().map(|x| x.max(0.0)).collect();
    let mut b: Vec<f64> = hi.iter().map(|x| x.max(0.0)).collect();
    // the stop
    let (mut next_a, mut next_b) = (0.0, STOPPED_MPS);
    for k in (0..n).rev() {
        let (l, h) = (a[k], b[k].max(a[k]));
        let up = |v: f64| reach(driver, g, u, k, v).highest >= next_a;
        let down = |v: f64| reach(driver, g, u, k, v).lowest <= next_b;
        let width = 1e-10 * (1.0 + h);
        let fa = if up(l) {
            Some(l)
        } else if up(h) {
            Some(bisect(h, l, width, 80, up))
        } else {
            None
        };
        let fb = if down(h) {
            Some(h)
        } else if down(l) {
            Some(bisect(l, h, width, 80, down))
        } else {
            None
        };
        if let (Some(fa), Some(fb)) = (fa, fb) {
            if fa <= fb {
                (a[k], b[k]) = (fa, fb);
            }
        }
        // a standstill the train cannot start from (a neutral section, a climb too steep) is a
        // dead end, and so is one just before the stop: the train must keep moving there
        if k > 0 && a[k] <= 0.0 && b[k] >= STALL_MPS && (k + 1 == n || reach(driver, g, u, k, 0.0).highest <= 0.0) {
            a[k] = STALL_MPS;
        }
        (next_a, next_b) = (a[k], b[k]);
    }
    (a, b)
}

/// One transition of the DP's table. Energy and time in single precision: they only rank the
/// choices of the backward pass (the forward pass recomputes the chosen steps in double
/// precision), and half the memory traffic is the cost of a pass. Its four fields side by side,
/// since the pass reads them together.
#[derive(Clone, Copy)]
struct Transition {
    e: f32,
    dt: f32,
    /// Lower neighbour state at the next point and the weight of the upper one.
    j: u32,
    w: f32,
}

/// The transitions of the states of points `k0..k1` (states from `s0` on): those of state
/// `s0 + l` are where `spans[l]` says in `table`.
struct Chunk {
    k0: usize,
    k1: usize,
    s0: usize,
    spans: Vec<Span>,
    table: Vec<Transition>,
}

/// Where a state's transitions lie in its [`Chunk`]'s table: `first..between` end on a state,
/// `between..end` between two (the pass interpolates only these); a transition's `j` plus
/// `shift` (modulo 2^32) is the state index, since states of alike steps share their
/// transitions, kept once with `j` counted in multiples of the speed step ([`touched`]).
#[derive(Clone, Copy)]
struct Span {
    first: u32,
    between: u32,
    end: u32,
    shift: u32,
}

/// The points of a [`Chunk`], built apart and in parallel: each chunk starts what it keeps of its
/// alike steps ([`Alike`]) afresh, which costs about one step's pricing in a hundred at this
/// length, and short sections still give two cores work (the family's planning times were the
/// same with 512 within the machine's noise).
const CHUNK_POINTS: usize = 128;

/// What the steps of one kind ([`same_step`]) reach from one multiple of the speed step, and what
/// they cost to each end speed met so far ([`Kept`]): a run of such steps, most of a section, then
/// computes each once. What the run's first step computes, since a step's cost depends on its
/// kind, start and end speed alone; the run's other steps differ from it only in the rounding of
/// their lengths (about 1e-11 of them), far below the table's single precision.
#[derive(Default)]
struct Alike {
    /// The raw reach ([`raw_reach`]) and the braking levels' share ([`Dp::ed`]).
    reach: Option<((f64, f64, f64), f64)>,
    costs: Vec<Kept>,
    /// Where the run's transitions from this multiple are kept, once it is seen that they
    /// repeat ([`touched`]): their span, `shift` aside.
    repeat: Option<Span>,
}

/// The multiples of the speed step that the transitions of a step reaching `r` can touch (with
/// one to spare either side): where they are all states of the next point, its bounds clip
/// nothing and every end speed lies between two of them. Every point of a run of alike steps
/// then gives a multiple of the speed step the same transitions: the same end speeds, costs,
/// cells and weights, only the state indices move with the band. They are kept once
/// ([`Span::shift`]): the table is a fraction of its size and built in a fraction of the time.
fn touched(r: &Reach, dv: f64) -> (f64, f64) {
    ((r.lowest / dv).floor() - 1.0, (r.top / dv).ceil() + 1.0)
}

/// A step's cost to one end speed (its bits), as [`Transition`] keeps it, and where that speed
/// lies between two multiples of the speed step: the lower one's index and the weight of the
/// upper ([`Multiples`]; [`NO_CELL`] where it lies elsewhere).
#[derive(Clone, Copy)]
struct Kept {
    v1: u64,
    e: f32,
    dt: f32,
    cell: u32,
    w: f32,
}

/// [`Kept::cell`] of an end speed not strictly between two multiples of the speed step.
const NO_CELL: u32 = u32::MAX;

/// At most this many end speeds are kept per start speed: the usual ones number a dozen, or four
/// dozen with the pantograph's levels; the cap bounds the search where caps that move from step to
/// step make every end speed new.
const ALIKE_COSTS: usize = 96;

impl Alike {
    fn clear(&mut self) {
        self.reach = None;
        self.costs.clear();
        self.repeat = None;
    }

    /// What is kept for `v1`. The end speeds come in the same order from step to step, so the
    /// search starts at `next`, where the last one ended.
    #[inline]
    fn find(&self, next: &mut usize, v1: f64) -> Option<Kept> {
        let bits = v1.to_bits();
        let i = match self.costs.get(*next) {
            Some(c) if c.v1 == bits => *next,
            _ => self.costs.iter().position(|c| c.v1 == bits)?,
        };
        *next = i + 1;
        Some(self.costs[i])
    }

    /// Keeps `k` (up to [`ALIKE_COSTS`]); whether it did.
    fn keep(&mut self, next: &mut usize, k: Kept) -> bool {
        let room = self.costs.len() < ALIKE_COSTS;
        if room {
            self.costs.push(k);
            *next = self.costs.len();
        }
        room
    }
}

/// The multiples of the speed step among a point's states: the states between its two bounds
/// (`base` on) are the multiples `lo..=hi`, one after the other.
struct Multiples {
    base: usize,
    lo: u32,
    hi: u32,
}

impl Multiples {
    /// Those of point `k` of `dp`; `None` with fewer than two.
    fn of(dp: &Dp, k: usize) -> Option<Multiples> {
        let sp = dp.states(k);
        let inner = sp.len().checked_sub(2).filter(|&m| m >= 2)?;
        let lo = (sp[1] / dp.dv).round() as u32;
        Some(Multiples { base: dp.first[k] + 1, lo, hi: lo + inner as u32 - 1 })
    }

    /// The state of the multiple `m`, where it and the next one are both states here.
    #[inline]
    fn state(&self, m: u32) -> Option<usize> {
        (m >= self.lo && m < self.hi).then(|| self.base + (m - self.lo) as usize)
    }

    /// The multiple whose state is `j`, where `j` and `j + 1` are both multiples here.
    #[inline]
    fn multiple(&self, j: usize) -> Option<u32> {
        self.index(j).filter(|&i| i < self.hi - self.lo).map(|i| self.lo + i)
    }

    /// Where state `j` is among the multiples (counted from `lo`), if it is one.
    #[inline]
    fn index(&self, j: usize) -> Option<u32> {
        let i = j.checked_sub(self.base)?;
        (i <= (self.hi - self.lo) as usize).then_some(i as u32)
    }

    /// Whether the multiples `lo..=hi` ([`touched`]) are all states here.
    fn cover(&self, (lo, hi): (f64, f64)) -> bool {
        lo >= self.lo as f64 && hi <= self.hi as f64
    }

    /// The [`Span::shift`] of transitions whose `j` counts multiples here.
    fn shift(&self) -> u32 {
        (self.base as u32).wrapping_sub(self.lo)
    }
}

/// A section prepared for the DP at one resolution: its speed states, and the transitions of each
/// state with their energies and times (independent of `lambda`).
struct Dp<'a> {
    driver: &'a Driver<'a>,
    grid: &'a SectionGrid,
    /// All-out speeds at the grid points (the upper bound of every trajectory).
    u: &'a [f64],
    cost: StepCost<'a>,
    /// States of point `k`: `first[k]..first[k + 1]`, ascending speeds.
    first: Vec<usize>,
    speed: Vec<f64>,
    dv: f64,
    /// The transitions of every state, in runs of points ([`Chunk`]).
    chunks: Vec<Chunk>,
    /// Cost-to-go of every state for the last `lambda`.
    j: Vec<f64>,
    /// Whether the forward pass switches inside the steps where the drive changes
    /// ([`pure_switch`]): not on the coarse level, which only guides the fine one. On its 50 m
    /// steps a switch moves the time a hundred times as much as on the fine grid's, and the price
    /// it handed on led the pathological climb's fine level through 17 evaluations in two band
    /// rounds: 127 ms, 66 ms without (the family's figures the same either way).
    switch: bool,
}

/// The cost-to-go between two states of a point, in the weight `t` of the upper one ([`Dp::piece`]):
/// `a + t (c[0] + t (c[1] + t c[2]))` kept within `lo..=hi`, `b` at the upper state.
#[derive(Clone, Copy)]
struct Piece {
    a: f64,
    b: f64,
    c: [f64; 3],
    lo: f64,
    hi: f64,
}

impl Piece {
    /// At `t` in `(0, 1]`.
    #[inline]
    fn at(&self, t: f64) -> f64 {
        if t >= 1.0 {
            return self.b;
        }
        (self.a + t * (self.c[0] + t * (self.c[1] + t * self.c[2]))).clamp(self.lo, self.hi)
    }
}

/// The result of one DP solve: speeds at the grid points, the drive of each step, the objective's
/// energy (for the pantograph objective: above the standstill draw) and the time price it was
/// found with.
#[derive(Clone)]
pub struct Solution {
    pub run: SectionRun,
    pub energy_j: f64,
    pub lambda_w: f64,
}

/// The section driven through the speeds `v` at its grid points, switching inside the steps of
/// `split` ([`switch_in_steps`]): each step's drive, the time and the objective's energy
/// (`lambda`: the time price it was found with).
fn trace(veh: &Vehicle, g: &SectionGrid, cost: StepCost, v: Vec<f64>, mut split: Vec<Split>, lambda: f64) -> Solution {
    let f_tol = 1e-4 * veh.mass * G;
    let class = |v0: f64, v1: f64, f: f64| {
        if f > f_tol {
            if (v1 - v0).abs() <= 1e-9 * (1.0 + v0) {
                Drive::Cruise
            } else {
                Drive::Accelerate
            }
        } else if f < -f_tol {
            Drive::Brake
        } else {
            Drive::Coast
        }
    };
    let mut run = SectionRun { drive: Vec::with_capacity(g.steps()), ..Default::default() };
    let (mut t, mut e) = (0.0, 0.0);
    let mut piece = |k: usize, ds: f64, v0: f64, v1: f64| {
        let dt = step_time(ds, v0, v1);
        let (ek, f) = cost.energy(veh, g, k, v0, v1, ds, dt);
        t += dt;
        e += ek;
        class(v0, v1, f)
    };
    let mut next = 0;
    for k in 0..g.steps() {
        let (s0, s1) = (g.s[k], g.s[k + 1]);
        match split.get_mut(next).filter(|x| x.k == k) {
            Some(x) => {
                x.before = piece(k, x.s - s0, v[k], x.v);
                run.drive.push(piece(k, s1 - x.s, x.v, v[k + 1]));
                next += 1;
            }
            None => run.drive.push(piece(k, s1 - s0, v[k], v[k + 1])),
        }
    }
    run.v = v;
    run.split = split;
    run.time_s = t;
    Solution { run, energy_j: e, lambda_w: lambda }
}

/// The parts of constant acceleration of a drive through the speeds `v` at the grid points with
/// the switches inside steps `split` (in order of their steps): step, length (m), start and end
/// speed (m/s).
fn pieces<'a>(g: &'a SectionGrid, v: &'a [f64], split: &'a [Split]) -> impl Iterator<Item = (usize, f64, f64, f64)> + 'a {
    let mut sp = split.iter().peekable();
    (0..g.steps()).flat_map(move |k| {
        let (s0, s1) = (g.s[k], g.s[k + 1]);
        match sp.next_if(|x| x.k == k) {
            Some(x) => [Some((k, x.s - s0, v[k], x.v)), Some((k, s1 - x.s, x.v, v[k + 1]))],
            None => [Some((k, s1 - s0, v[k], v[k + 1])), None],
        }
        .into_iter()
        .flatten()
    })
}

/// The drive that goes for the speed `want(k)` at every grid point `k` after its first points
/// `start` (taken as they are, from the standstill at the start): each step kept within what the
/// train can reach from the speed it has (with traction only where `pull(k)`, else coasting at
/// most), and stopped at the end. `None` where it stalls or cannot stop.
fn follow(driver: &Driver, g: &SectionGrid, u: &[f64], start: &[f64], want: impl Fn(usize) -> f64, pull: impl Fn(usize) -> bool) -> Option<Vec<f64>> {
    let n = g.steps();
    let mut v = Vec::with_capacity(n + 1);
    v.extend_from_slice(start);
    for k in v.len() - 1..n - 1 {
        let r = reach(driver, g, u, k, v[k]);
        let highest = if pull(k) { r.highest } else { r.highest.min(r.coast) };
        let v1 = want(k + 1).min(highest).max(r.lowest);
        if v1 <= 0.0 {
            return None;
        }
        v.push(v1);
    }
    // the last step: the brake must reach the stop
    (reach(driver, g, u, n - 1, v[n - 1]).lowest <= STOPPED_MPS).then(|| {
        v.push(0.0);
        v
    })
}

/// The drive between two drives of a section, `a` at `theta = 0` and `b` at 1: the squared speeds
/// mixed at every grid point (so that the accelerations mix too), kept within reach ([`follow`]:
/// a mix of two feasible steps can exceed the effort curve a little where it is convex in the
/// squared speed).
fn blend(driver: &Driver, g: &SectionGrid, u: &[f64], a: &[f64], b: &[f64], theta: f64) -> Option<Vec<f64>> {
    follow(driver, g, u, &[0.0], |k| mixed_speed(a[k], b[k], theta), |_| true)
}

/// The speed between `a` (`theta = 0`) and `b` (1) in squared speed, m/s.
fn mixed_speed(a: f64, b: f64, theta: f64) -> f64 {
    ((1.0 - theta) * a * a + theta * b * b).sqrt()
}

/// Running time of the speeds `v` at the grid points with the switches inside steps `split`, s.
fn running_time(g: &SectionGrid, v: &[f64], split: &[Split]) -> f64 {
    pieces(g, v, split).map(|(_, ds, v0, v1)| step_time(ds, v0, v1)).sum()
}

/// Step `k` of the drive through the speeds `v` (at the grid points), where the drive changes inside
/// it between two of the train's own drives (full traction before it and coasting after, or
/// coasting before and full braking after), driven as those two in turn: the switching point
/// between the grid points placed so that the step ends at its speed. Returns the switch (its
/// distance into the step and its speed) where it saves more than [`SWITCH_GAIN`] of the step's
/// time, and each part is within what the train can do (under the step's limit and the all-out
/// speeds `u`).
///
/// On the grid, the step where a drive changes runs at constant acceleration. The same energy at
/// the wheel, spent as full traction and then coasting, gets there sooner, since the speed is
/// higher in between. At low speed that is a lot of time: a 5 m step that ended an acceleration at
/// 22 km/h took 7 ms longer than the switch, which the rest of the drive made up with more energy
/// (the 5 m grid 0.054 % above its halving on that section). A cruise keeps its steps whole.
fn pure_switch(driver: &Driver, g: &SectionGrid, u: &[f64], k: usize, v: &[f64]) -> Option<(f64, f64)> {
    let n = g.steps();
    let (v0, v1) = (v[k], v[k + 1]);
    let ds = g.s[k + 1] - g.s[k];
    let r = reach(driver, g, u, k, v0);
    // the most a switch saves: the step's change of squared speed between its drives, relative
    // to the squared speed, over 16
    let span = (r.highest * r.highest - r.lowest * r.lowest) / (16.0 * v0 * v0).max(STALL_MPS * STALL_MPS);
    if span < SWITCH_GAIN {
        return None;
    }
    let slope = |j: usize, a: f64, b: f64| step_acceleration(g.s[j + 1] - g.s[j], a, b);
    let need = slope(k, v0, v1);
    let coast = slope(k, v0, r.coast);
    let traction = need > coast;
    let (first, second) = if traction { (slope(k, v0, r.highest), coast) } else { (coast, slope(k, v0, r.lowest)) };
    let (len, m) = switch_point(driver, g, u, k, v0, v1, first, second)?;
    let plain = step_time(ds, v0, v1);
    if plain - step_time(len, v0, m) - step_time(ds - len, m, v1) <= SWITCH_GAIN * plain {
        return None;
    }
    // the drives either side: the first before the step (or the start), the second after it (or
    // the stop), each within a hundredth of the difference between the two
    let close = (first - second).abs() * 1e-2;
    let before = k == 0 || {
        let p = reach(driver, g, u, k - 1, v[k - 1]);
        let want = if traction { p.highest } else { p.coast };
        (slope(k - 1, v[k - 1], v[k]) - slope(k - 1, v[k - 1], want)).abs() <= close
    };
    let after = if k + 1 == n {
        !traction
    } else {
        let q = reach(driver, g, u, k + 1, v1);
        let want = if traction { q.coast } else { q.lowest };
        (slope(k + 1, v1, v[k + 2]) - slope(k + 1, v1, want)).abs() <= close
    };
    (before && after).then_some((len, m))
}

/// Step `k` from `v0` to `v1` pulsed, for the pantograph objective: driven at the higher and then
/// the lower of the two forces that its average force lies between on the lower convex hull of the
/// chain's table at its mean speed ([`PantographMap::pulse`]), switching so that the step ends at
/// `v1` ([`switch_point`]); the lower first where the higher would exceed a limit (a cruise at the
/// limit). The DP prices its steps so ([`StepCost::relaxed_energy`]): where the chain is poor at
/// light load, alternating between coasting and its best load draws less than a steady partial
/// force, and without the pulses inside the steps the grid could only alternate between whole
/// steps (the energy then fell by 0.03 % with every halving of the step or of the speed
/// resolution, on the metro). Returns the switch (its distance into the step and its speed).
fn pulse(driver: &Driver, g: &SectionGrid, u: &[f64], cost: StepCost, k: usize, v0: f64, v1: f64) -> Option<(f64, f64)> {
    let StepCost::Pantograph(m) = cost else {
        return None;
    };
    let veh = driver.veh;
    let ds = g.s[k + 1] - g.s[k];
    let (a, vm) = (step_acceleration(ds, v0, v1), 0.5 * (v0 + v1));
    if vm <= 0.0 {
        return None;
    }
    let f: f64 = veh.step_forces(a, vm, g.tunnel[k], g.gradient_permille[k], g.radius[k]).iter().sum();
    if f < 0.0 && !m.credits_braking(g, k) {
        return None;
    }
    let (lower, higher) = m.pulse(vm, f)?;
    let accel = |x: f64| a + (x - f) / veh.mass_eff;
    switch_point(driver, g, u, k, v0, v1, accel(higher), accel(lower)).or_else(|| switch_point(driver, g, u, k, v0, v1, accel(lower), accel(higher)))
}

/// Where step `k` from `v0` to `v1` switches from the acceleration `first` (squared speed per
/// metre) to `second` so that it ends at `v1`: the distance into the step and the speed there,
/// where each part is at least [`SWITCH_MIN`] of the step, within what the train can do, above a
/// standstill and under the step's limit and the all-out speeds `u`.
#[allow(clippy::too_many_arguments)] // one step's state and grid
fn switch_point(driver: &Driver, g: &SectionGrid, u: &[f64], k: usize, v0: f64, v1: f64, first: f64, second: f64) -> Option<(f64, f64)> {
    let ds = g.s[k + 1] - g.s[k];
    let need = step_acceleration(ds, v0, v1);
    if (first - second).abs() <= 1e-9 * (1.0 + need.abs()) {
        return None;
    }
    let x = (need - second) / (first - second);
    if !(SWITCH_MIN..=1.0 - SWITCH_MIN).contains(&x) {
        return None;
    }
    let len = x * ds;
    let m2 = v0 * v0 + 2.0 * len * first;
    let top = (u[k] * u[k] + x * (u[k + 1] * u[k + 1] - u[k] * u[k])).min(g.limit[k] * g.limit[k]);
    if m2 <= STALL_MPS * STALL_MPS || m2 > top {
        return None;
    }
    let m = m2.sqrt();
    (driver.can_drive(g, k, v0, m, len) && driver.can_drive(g, k, m, v1, ds - len)).then_some((len, m))
}

/// Energy and time of step `k` from `v0` to `v1` over `ds`, switching after `len` metres at the speed
/// `m` where `switch` ([`pure_switch`]).
#[allow(clippy::too_many_arguments)] // one step's state and grid
#[inline]
fn step_cost(veh: &Vehicle, g: &SectionGrid, cost: StepCost, k: usize, v0: f64, v1: f64, ds: f64, switch: Option<(f64, f64)>) -> (f64, f64) {
    let piece = |v0: f64, v1: f64, len: f64| {
        let dt = step_time(len, v0, v1);
        (cost.energy(veh, g, k, v0, v1, len, dt).0, dt)
    };
    match switch {
        None => piece(v0, v1, ds),
        Some((len, m)) => {
            let (a, b) = (piece(v0, m, len), piece(m, v1, ds - len));
            (a.0 + b.0, a.1 + b.1)
        }
    }
}

/// Where a mix of the drives `a` and `b` (speeds at the grid points) driven through the speeds `v`
/// is cheaper at the time price `lambda` with a switch inside one of the steps `steps` (ascending):
/// one acceleration (in squared speed per metre) for part of the step, then another, the switching
/// point between the grid points placed so that the step ends at `v`'s speed. Switched between:
/// the train's own drives ([`pure_switch`]: the sides' drives switch so, and a mix of their speeds
/// would lose it), and with `between`, the two drives' accelerations. The chain's losses are not
/// linear in the force: where one drive coasts through a step and the other brakes, the mix's
/// gentle braking regenerates less than coasting and braking in turn, which is what moving the
/// point where braking starts means. Each part stays within what the train reaches from its start
/// (and under the step's limit and the all-out speeds); the drives before the switches are filled
/// in by [`trace`].
#[allow(clippy::too_many_arguments)] // a mix's drives and its grid
fn switch_in_steps(
    driver: &Driver,
    g: &SectionGrid,
    u: &[f64],
    cost: StepCost,
    lambda: f64,
    v: &[f64],
    steps: impl IntoIterator<Item = usize>,
    between: Option<(&[f64], &[f64])>,
) -> Vec<Split> {
    let veh = driver.veh;
    let mut out = Vec::new();
    for k in steps {
        let ds = g.s[k + 1] - g.s[k];
        let (v0, v1) = (v[k], v[k + 1]);
        let price = |switch: Option<(f64, f64)>| {
            let (e, dt) = step_cost(veh, g, cost, k, v0, v1, ds, switch);
            e + lambda * dt
        };
        let mut best = (price(None), None);
        let mut consider = |switch: Option<(f64, f64)>| {
            if let Some(p) = switch.map(|sw| price(Some(sw))).filter(|&p| p < best.0) {
                best = (p, switch);
            }
        };
        consider(pure_switch(driver, g, u, k, v));
        consider(pulse(driver, g, u, cost, k, v0, v1));
        if let Some((a, b)) = between {
            let slope = |w: &[f64]| step_acceleration(ds, w[k], w[k + 1]);
            let (sa, sb) = (slope(a), slope(b));
            for (first, second) in [(sa, sb), (sb, sa)] {
                consider(switch_point(driver, g, u, k, v0, v1, first, second));
            }
        }
        out.extend(best.1.map(|(len, m)| Split { k, s: g.s[k] + len, v: m, before: Drive::Coast }));
    }
    out
}

/// The least part of a step that either drive of a switch inside it takes ([`switch_in_steps`]).
const SWITCH_MIN: f64 = 1e-3;

/// The least time a switch between the train's drives inside a step must save ([`pure_switch`]),
/// a fraction of the step's time.
const SWITCH_GAIN: f64 = 1e-4;

impl<'a> Dp<'a> {
    /// States between `lo[k]` and `hi[k]` (both included) every `dv`.
    fn new(driver: &'a Driver<'a>, grid: &'a SectionGrid, u: &'a [f64], cost: StepCost<'a>, lo: &[f64], hi: &[f64], dv: f64) -> Dp<'a> {
        let n = grid.steps();
        let (lo, hi) = feasible(driver, grid, u, lo, hi);
        let mut first = Vec::with_capacity(n + 2);
        let mut speed = Vec::new();
        for k in 0..=n {
            first.push(speed.len());
            let (a, b) = (lo[k], hi[k]);
            speed.push(a);
            let mut i = (a / dv).floor() as usize + 1;
            while (i as f64) * dv < b - 1e-3 * dv {
                if (i as f64) * dv > a + 1e-3 * dv {
                    speed.push(i as f64 * dv);
                }
                i += 1;
            }
            if b > a + 1e-9 {
                speed.push(b);
            }
        }
        first.push(speed.len());
        let mut dp = Dp { driver, grid, u, cost, first, speed, dv, chunks: Vec::new(), j: Vec::new(), switch: true };
        dp.tabulate();
        dp
    }

    fn states(&self, k: usize) -> &[f64] {
        &self.speed[self.first[k]..self.first[k + 1]]
    }

    /// Where `v` falls among the states of point `k`: (global index of the lower one, weight of the
    /// upper one, linear in `v`); `None` outside them. The states are the bounds and the
    /// multiples of `dv` between them, so the cell is found by arithmetic.
    #[inline]
    fn locate(&self, k: usize, v: f64) -> Option<(usize, f64)> {
        let sp = self.states(k);
        let last = sp.len() - 1;
        let (lo, hi) = (sp[0], sp[last]);
        let eps = 1e-9 * (1.0 + hi);
        if v < lo - eps || v > hi + eps {
            return None;
        }
        if last == 0 {
            return Some((self.first[k], 0.0));
        }
        // sp[1] is the first multiple of dv above lo: sp[i] = sp[1] + (i - 1) dv for 1 <= i < last
        let mut i = if v < sp[1] { 0 } else { (((v - sp[1]) / self.dv) as usize + 1).min(last - 1) };
        while i > 0 && v < sp[i] {
            i -= 1;
        }
        while i + 1 < last && v > sp[i + 1] {
            i += 1;
        }
        let (a, b) = (sp[i], sp[i + 1]);
        let w = ((v - a) / (b - a)).clamp(0.0, 1.0);
        Some((self.first[k] + i, w))
    }

    /// The share of the way to the full brake that step `k`'s braking levels reach from `v0`
    /// ([`ed_share`]; the wheel objective has none).
    fn ed(&self, k: usize, v0: f64, r: &Reach) -> f64 {
        match self.cost {
            StepCost::Wheel => 1.0,
            StepCost::Pantograph(_) => ed_share(self.driver.veh, self.grid.s[k + 1] - self.grid.s[k], v0, r.coast, r.lowest),
        }
    }

    /// The end speeds step `k` can reach from `v0` (`r`: its [`Reach`]), handed to `emit` with the
    /// global index of the state where the speed is one: full traction, the service brake,
    /// coasting, holding the speed, and every state of the next point in between; for the pantograph
    /// objective also the partial-traction levels ([`PARTIAL_LEVELS`]), the braking ones up to the
    /// share `ed` of the full brake ([`Dp::ed`]).
    fn transitions(&self, k: usize, v0: f64, r: Reach, ed: f64, mut emit: impl FnMut(f64, Option<usize>)) {
        let g = self.grid;
        let n = g.steps();
        let next = self.states(k + 1);
        let Reach { coast, lowest, highest, .. } = r;
        let hi = highest.min(next[next.len() - 1]);
        if k + 1 == n {
            // the stop: reachable when the brake gets there
            if lowest <= STOPPED_MPS && v0 > 0.0 {
                emit(0.0, Some(self.first[n]));
            }
            return;
        }
        let mut lo = lowest.min(hi).max(next[0]);
        if lo > hi + 1e-12 {
            return;
        }
        if v0 <= 0.0 {
            // from standstill the train must move
            lo = lo.max(next.iter().copied().find(|&x| x > 0.0).unwrap_or(hi).min(hi));
            if hi <= 0.0 {
                return;
            }
        }
        emit(hi, None);
        if lo < hi {
            emit(lo, None);
            for x in [coast, v0] {
                if x > lo && x < hi {
                    emit(x, None);
                }
            }
            if matches!(self.cost, StepCost::Pantograph(_)) {
                for (end, share) in [(highest, 1.0), (lowest, ed)] {
                    // the end itself is a transition of its own
                    let last = if share < 1.0 { PARTIAL_LEVELS } else { PARTIAL_LEVELS - 1 };
                    for i in 1..=last {
                        let f = share * i as f64 / PARTIAL_LEVELS as f64;
                        let x = (coast * coast + f * (end * end - coast * coast)).max(0.0).sqrt();
                        if x > lo && x < hi {
                            emit(x, None);
                        }
                    }
                }
            }
            let i0 = next.partition_point(|&x| x <= lo);
            for (i, &x) in next[i0..].iter().enumerate() {
                if x >= hi {
                    break;
                }
                emit(x, Some(self.first[k + 1] + i0 + i));
            }
        }
    }

    /// Stores the transitions of every state (they do not depend on `lambda`): runs of
    /// [`CHUNK_POINTS`] points apart, in parallel.
    fn tabulate(&mut self) {
        use rayon::prelude::*;
        let n = self.grid.steps();
        let runs: Vec<usize> = (0..n).step_by(CHUNK_POINTS).collect();
        let chunks = runs.into_par_iter().map(|k0| self.chunk(k0, (k0 + CHUNK_POINTS).min(n))).collect();
        self.chunks = chunks;
        self.j = vec![f64::INFINITY; self.speed.len()];
    }

    /// The transitions of the states of points `k0..k1`.
    fn chunk(&self, k0: usize, k1: usize) -> Chunk {
        let veh = self.driver.veh;
        let (s0, s1) = (self.first[k0], self.first[k1]);
        let states = s1 - s0;
        // room for the transitions a state has at 5 m and 0.05 m/s (about 9, and the pantograph's
        // levels), so that the table rarely grows and copies
        let per_state = match self.cost {
            StepCost::Wheel => 10,
            StepCost::Pantograph(_) => 10 + 2 * PARTIAL_LEVELS,
        };
        let mut c = Chunk { k0, k1, s0, spans: Vec::with_capacity(states), table: Vec::with_capacity(per_state * states) };
        let mut between = Vec::new();
        let n = self.grid.steps();
        // what a step reaches and costs from each multiple of `dv`, kept while the steps stay
        // alike (most of a section: equal steps on one gradient)
        let mut alike: Vec<Alike> = Vec::new();
        for k in k0..k1 {
            let ds = self.grid.s[k + 1] - self.grid.s[k];
            if k == k0 || !same_step(self.grid, k, k - 1) {
                alike.iter_mut().for_each(Alike::clear);
            }
            let multiples = Multiples::of(self, k + 1);
            for s in self.first[k]..self.first[k + 1] {
                let start = c.table.len();
                let v0 = self.speed[s];
                let i = (v0 / self.dv).round();
                let with_ed = |raw| (raw, self.ed(k, v0, &capped_reach(self.grid, self.u, k, raw)));
                // only the multiple itself: a bound a hair off it reaches and costs a hair
                // differently (and what is kept is the same however the points are run)
                let ((raw, ed), mut kept) = if v0 == i * self.dv {
                    let i = i as usize;
                    if alike.len() <= i {
                        alike.resize_with(i + 1, Alike::default);
                    }
                    let a = &mut alike[i];
                    (*a.reach.get_or_insert_with(|| with_ed(raw_reach(self.driver, self.grid, k, v0))), Some(a))
                } else {
                    (with_ed(raw_reach(self.driver, self.grid, k, v0)), None)
                };
                let r = capped_reach(self.grid, self.u, k, raw);
                // where the transitions repeat along the run: not to the stop, nor from
                // standstill, nor under the all-out cap
                let repeats = k + 1 < n && v0 > 0.0 && r.highest == r.top && multiples.as_ref().is_some_and(|m| m.cover(touched(&r, self.dv)));
                if let (true, Some(span), Some(m)) = (repeats, kept.as_deref().and_then(|a| a.repeat), &multiples) {
                    c.spans.push(Span { shift: m.shift(), ..span });
                    continue;
                }
                let within = r.accelerations(v0, ds);
                let mut next = 0;
                // whether every cost was kept, so that the steps after would find them all
                let mut all_kept = true;
                self.transitions(k, v0, r, ed, |v1, at| {
                    let found = kept.as_deref().and_then(|a| a.find(&mut next, v1));
                    // where the end speed lies: a state, the cell kept (where its multiples are
                    // states here too: the same cell and weight as located), or located
                    let held = found.and_then(|f| Some((multiples.as_ref()?.state(f.cell)?, f.w)));
                    let Some((j, w)) = at.map(|j| (j, 0.0)).or(held).or_else(|| self.locate(k + 1, v1).map(|(j, w)| (j, w as f32))) else {
                        return;
                    };
                    let (e, dt) = match found {
                        Some(f) => (f.e, f.dt),
                        None => {
                            let dt = step_time(ds, v0, v1);
                            let (e, _) = self.cost.relaxed_energy(veh, self.grid, k, v0, v1, ds, dt, within);
                            let (e, dt) = (e as f32, dt as f32);
                            if let Some(a) = kept.as_deref_mut() {
                                let inner = at.is_none() && w > 0.0 && w < 1.0;
                                let cell = multiples.as_ref().and_then(|m| m.multiple(j)).filter(|_| inner).unwrap_or(NO_CELL);
                                all_kept &= a.keep(&mut next, Kept { v1: v1.to_bits(), e, dt, cell, w });
                            }
                            (e, dt)
                        }
                    };
                    let t = Transition { e, dt, j: j as u32, w };
                    if t.w > 0.0 {
                        between.push(t);
                    } else {
                        c.table.push(t);
                    }
                });
                let mut span = Span { first: start as u32, between: c.table.len() as u32, end: 0, shift: 0 };
                c.table.append(&mut between);
                span.end = c.table.len() as u32;
                // the first of a run whose transitions repeat: counted in multiples from here on
                // (all of them end at multiples, since `touched` is covered)
                if let (true, true, Some(a), Some(m)) = (repeats, all_kept, kept, &multiples) {
                    let own = &mut c.table[start..];
                    debug_assert!(own.iter().all(|t| m.index(t.j as usize).is_some()), "a repeated transition ends off the multiples");
                    own.iter_mut().for_each(|t| t.j = t.j.wrapping_sub(m.shift()));
                    span.shift = m.shift();
                    a.repeat = Some(span);
                }
                c.spans.push(span);
            }
        }
        c
    }

    /// The cost-to-go at point `k` between its states `j` and `j + 1`, `w` the weight of `j + 1`
    /// (from [`Dp::locate`]): its [`Piece`].
    #[inline]
    fn interp(&self, k: usize, j: usize, w: f64) -> f64 {
        if w <= 0.0 {
            return self.j[j];
        }
        self.piece(k, j).at(w)
    }

    /// The cost-to-go of point `k` between its states `j` and `j + 1`. Where the cell and its two
    /// neighbours are equally spaced (away from the bounds): the cubic through the four values
    /// where it is monotone in the cell (its slopes at the cell's states of the cell's sign and
    /// at most three times its difference: Fritsch and Carlson's condition), else the monotone
    /// cubic of PCHIP (slopes the harmonic means of the differences either side, zero at an
    /// extremum); either stays between the cell's two values. Elsewhere linear. Linear alone
    /// averages neighbours at every step, a numerical diffusion that over the hundreds of steps of
    /// a coasting arc overrates it enough to choose a worse drive (seen at high time prices: 0.5 %
    /// more energy than coasting mode); the four-point cubic is exact for cubics. It used to be
    /// kept within the cell by a clamp alone, which failed next to a wall of the cost-to-go (below
    /// some speed the train only just crests a climb, at a crawl): there the cubic swings past the
    /// cell, and the clamp held it at the lower value over nearly all of it, so that a drive
    /// climbing along the wall seemed to lose a state's speed at every step for nothing, the more
    /// so the shorter the steps (a freight section: 11 % too much energy, rising with each
    /// halving). PCHIP everywhere cures that too, but its slopes are flatter wherever the
    /// cost-to-go curves, and it diffuses: 0.02 % above coasting mode on a graded section.
    fn piece(&self, k: usize, j: usize) -> Piece {
        let (a, b) = (self.j[j], self.j[j + 1]);
        let d = b - a;
        if j >= self.first[k] + 2 && j + 3 < self.first[k + 1] && d.is_finite() {
            let (m, p) = (self.j[j - 1], self.j[j + 2]);
            // the slopes of the cubic through the nodes -1, 0, 1, 2 at 0 and 1
            let (l0, l1) = ((-2.0 * m - 3.0 * a + 6.0 * b - p) / 6.0, (m - 6.0 * a + 3.0 * b + 2.0 * p) / 6.0);
            let monotone = |x: f64| x * d >= 0.0 && x.abs() <= 3.0 * d.abs();
            let harmonic = |x: f64, y: f64| if x * y > 0.0 { 2.0 * x * y / (x + y) } else { 0.0 };
            let (d0, d1) = if monotone(l0) && monotone(l1) { (l0, l1) } else { (harmonic(a - m, d), harmonic(d, p - b)) };
            let c = [d0, 3.0 * d - 2.0 * d0 - d1, d0 + d1 - 2.0 * d];
            if c.iter().all(|x| x.is_finite()) {
                return Piece { a, b, c, lo: a.min(b), hi: a.max(b) };
            }
        }
        Piece { a, b, c: [d, 0.0, 0.0], lo: f64::NEG_INFINITY, hi: f64::INFINITY }
    }

    /// The cost-to-go of every state for `lambda`.
    fn backward(&mut self, lambda: f64) {
        let n = self.grid.steps();
        let last = self.first[n];
        self.j[last] = 0.0;
        // the next point's pieces, for the transitions that end between its states
        let mut pieces = Vec::new();
        for c in self.chunks.iter().rev() {
            for k in (c.k0..c.k1).rev() {
                let (f1, f2) = (self.first[k + 1], self.first[k + 2]);
                pieces.clear();
                pieces.extend((f1..f2 - 1).map(|j| self.piece(k + 1, j)));
                for s in self.first[k]..self.first[k + 1] {
                    // the two kinds of transitions on chains of their own, which the processor
                    // runs side by side
                    let (mut on, mut off) = (f64::INFINITY, f64::INFINITY);
                    let Span { first, between, end, shift } = c.spans[s - c.s0];
                    for t in &c.table[first as usize..between as usize] {
                        on = least(on, t.e as f64 + lambda * t.dt as f64 + self.j[t.j.wrapping_add(shift) as usize]);
                    }
                    for t in &c.table[between as usize..end as usize] {
                        off = least(off, t.e as f64 + lambda * t.dt as f64 + pieces[t.j.wrapping_add(shift) as usize - f1].at(t.w as f64));
                    }
                    self.j[s] = least(on, off);
                }
            }
        }
    }

    /// Drives the section from standstill, choosing at the actual speed of every point the end
    /// speed of least `energy + lambda * time + cost-to-go`.
    fn forward(&self, lambda: f64) -> Result<Solution> {
        let g = self.grid;
        let veh = self.driver.veh;
        let n = g.steps();
        let mut v = Vec::with_capacity(n + 1);
        v.push(0.0);
        for k in 0..n {
            let v0 = v[k];
            let ds = g.s[k + 1] - g.s[k];
            let mut best = (f64::INFINITY, 0.0);
            let r = reach(self.driver, g, self.u, k, v0);
            let within = r.accelerations(v0, ds);
            self.transitions(k, v0, r, self.ed(k, v0, &r), |v1, at| {
                if let Some((j, w)) = at.map(|j| (j, 0.0)).or_else(|| self.locate(k + 1, v1)) {
                    let dt = step_time(ds, v0, v1);
                    let (ek, _) = self.cost.relaxed_energy(veh, g, k, v0, v1, ds, dt, within);
                    let val = ek + lambda * dt + self.interp(k + 1, j, w);
                    if val < best.0 {
                        best = (val, v1);
                    }
                }
            });
            if !best.0.is_finite() {
                return Err(Error::Simulation(format!("energy-optimal planning found no way on at km {:.3} (speed {:.1} km/h)", g.s[k] / 1e3, v0 * 3.6)));
            }
            v.push(best.1);
        }
        let split = if self.switch { switch_in_steps(self.driver, g, self.u, self.cost, lambda, &v, 0..n, None) } else { Vec::new() };
        Ok(trace(self.driver.veh, g, self.cost, v, split, lambda))
    }

    fn solve(&mut self, lambda: f64) -> Result<Solution> {
        self.backward(lambda);
        self.forward(lambda)
    }
}

/// The lesser of `a` and `b`, `a` where `b` is NaN (as `a.min(b)` where `a` is not NaN), by one
/// comparison: the backward pass's minima are chains of these, and `f64::min`'s handling of a NaN
/// on either side lengthens each link (with it, and the pass's two chains as they are, the pass
/// took 13-20 % longer at the wheel; the two chains in place of one gave about as much again).
#[inline]
fn least(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

/// The evaluations of a time price search closest to the target on either side, each
/// (time error, `lambda`, result): `late` above the target, `early` at or below it.
struct Fit<S> {
    late: Option<(f64, f64, S)>,
    early: Option<(f64, f64, S)>,
    /// The two sides' results mixed to the target, where that mix is as good as the optimum, and
    /// whether it is tight ([`MIX_TIGHT`]).
    mixed: Option<(bool, S)>,
}

impl<S> Fit<S> {
    /// Keeps an evaluation where it is the closest on its side, or as close within `tol` at a
    /// price nearer the other side's: the same drive, optimal at both prices, or one that differs
    /// from it by a switch inside a step ([`switch_in_steps`]: hundredths of a second). Nearer the
    /// jump of the time between the sides, it locates the jump and bounds the energy of the drives
    /// between more tightly (see [`mix_to_time`]). Returns whether it is kept.
    fn keep(&mut self, err: f64, lambda: f64, tol: f64, s: S) -> bool {
        let late = err > 0.0;
        let side = if late { &mut self.late } else { &mut self.early };
        let nearer = |x: f64| if late { lambda > x } else { lambda < x };
        let kept = side.as_ref().is_none_or(|x| err.abs() < x.0.abs() || (err.abs() <= x.0.abs() * (1.0 + KEEP_SLACK) + tol && nearer(x.1)));
        if kept {
            *side = Some((err, lambda, s));
        }
        kept
    }

    /// The time errors of the two sides, where both are known.
    fn bracket(&self) -> Option<(f64, f64)> {
        Some((self.late.as_ref()?.0, self.early.as_ref()?.0))
    }

    /// Whether the two sides' time prices are no more than [`JUMP_PRICE`] apart: the time jumps
    /// over the target between them, and prices between give one of the two drives again.
    fn at_jump(&self) -> bool {
        let (Some(l), Some(e)) = (&self.late, &self.early) else { return false };
        (l.1 / e.1).ln().abs() <= JUMP_PRICE
    }

    /// How the time error falls with `ln lambda` between the two sides, s: where they are known,
    /// in order, and farther apart than a jump ([`JUMP_PRICE`]), whose slope says nothing of the
    /// prices around it.
    fn slope(&self) -> Option<f64> {
        let (l, e) = (self.late.as_ref()?, self.early.as_ref()?);
        let dx = e.1.ln() - l.1.ln();
        let s = (e.0 - l.0) / dx;
        (dx > 10.0 * JUMP_PRICE && s < 0.0 && s.is_finite()).then_some(s)
    }

    /// The evaluation closest to the target: (time error, `lambda`, result).
    fn closest(self) -> Option<(f64, f64, S)> {
        match (self.late, self.early) {
            (Some(l), Some(e)) => Some(if l.0.abs() < e.0.abs() { l } else { e }),
            (l, e) => l.or(e),
        }
    }
}

/// Fits `lambda` so that `time(lambda)` (falling as `lambda` grows) meets `target` within `tol`:
/// bracketing from `start` by factors of `grow`, or first by what a known `slope` of the time in
/// `ln lambda` ([`Fit::slope`]) says is a little past the target ([`SLOPE_OVERSHOOT`]), doubling
/// up to `grow`, then regula falsi ([`crate::numeric::illinois`]) in `ln lambda`. Each time the
/// closest evaluation on either side changes, once both sides are known, `mix` is asked for their
/// mix at the target (and whether it is tight); the search ends with a tight one, and at a jump of
/// the time ([`JUMP_PRICE`]) with any. With the least time any drive takes (`floor`, the all-out
/// run's), regula falsi seeks the root of `ln((t - floor) / (target - floor))` instead of the time
/// error, of the same sign ([`toward_floor`]).
#[allow(clippy::too_many_arguments)] // a search's target, tolerance, start, slope, floor and two callbacks
fn fit_lambda<S>(
    target: f64,
    tol: f64,
    start: f64,
    grow: f64,
    slope: Option<f64>,
    floor: Option<f64>,
    max_iter: usize,
    mut eval: impl FnMut(f64) -> Result<(f64, S)>,
    mut mix: impl FnMut(&Fit<S>) -> Option<(bool, S)>,
) -> Result<Fit<S>> {
    let (lambda_min, lambda_max) = (1e-3, 1e13);
    let (x_min, x_max) = (f64::ln(lambda_min), f64::ln(lambda_max));
    let mut fit = Fit { late: None, early: None, mixed: None };
    let floor = floor.filter(|&f| target - f > tol);
    // the time error at `x` as regula falsi sees it, or 0 (a hit) once the search may end
    let mut try_x = |x: f64, fit: &mut Fit<S>| -> Result<f64> {
        let (t, s) = eval(x.exp())?;
        let g = t - target;
        let kept = fit.keep(g, x.exp(), tol, s);
        // new sides are mixed, however far apart: the mix's bound says whether it is as good
        let at_jump = fit.at_jump();
        if kept && g.abs() > tol && fit.bracket().is_some() {
            if let Some(m) = mix(fit) {
                fit.mixed = Some(m);
            }
        }
        // a tight mix ends the search, and so does any mix at a jump
        let mixed = fit.mixed.as_ref().is_some_and(|m| m.0 || at_jump);
        Ok(if g.abs() <= tol || mixed { 0.0 } else { floor.map_or(g, |f| toward_floor(t, target, f)) })
    };
    let x0 = start.clamp(lambda_min, lambda_max).ln();
    let g0 = try_x(x0, &mut fit)?;
    'search: {
        if g0 == 0.0 {
            break 'search;
        }
        // bracket from x0 by steps of ln(grow) until the time error changes sign (xa on x0's side);
        // with a slope, from a step just past the target, doubled up to ln(grow)
        let most = grow.ln();
        // (a slope is of the time error itself: not given with a floor)
        debug_assert!(slope.is_none() || floor.is_none(), "a slope of the time error with a floor");
        let first = slope.map_or(most, |s| (g0 / s * SLOPE_OVERSHOOT).abs().clamp(most / SLOPE_LEAST, most));
        let mut step = first * g0.signum();
        let (mut xa, mut ga) = (x0, g0);
        let (xb, gb);
        // steps in a row that left the time as it was: the same drive at every price from there
        // on (early at every price on a section that coasts down to its stop), so no sign change
        let mut same = 0;
        loop {
            let x = xa + step;
            if x > x_max || x < x_min {
                break 'search;
            }
            let g = try_x(x, &mut fit)?;
            if g == 0.0 {
                break 'search;
            }
            same = if (g - ga).abs() <= 1e-9 * (1.0 + g.abs()) { same + 1 } else { 0 };
            if same >= 3 {
                // early at every price, seemingly: the same drive at the least price is the
                // least energy of all, which bounds every slower drive's; where the drive there
                // is late after all (the time jumps between), that bracket is searched
                if step < 0.0 {
                    let g = try_x(x_min, &mut fit)?;
                    if g > 0.0 {
                        (xb, gb) = (x_min, g);
                        break;
                    }
                }
                break 'search;
            }
            if (g > 0.0) == (g0 > 0.0) {
                (xa, ga) = (x, g);
                step = (2.0 * step).clamp(-most, most);
            } else {
                (xb, gb) = (x, g);
                break;
            }
        }
        crate::numeric::illinois(xa, ga, xb, gb, 0.0, 1e-4, max_iter, |x| try_x(x, &mut fit))?;
    }
    Ok(fit)
}

/// How far a drive of time `t` is from `target` in the logarithm of its time above the least,
/// `floor`: `ln((t - floor) / (target - floor))`, of the sign of `t - target`. At high time
/// prices the time falls toward the all-out run's about as a power of the price, so that this is
/// nearly linear in `ln lambda` where the time error itself is steep at one end and flat at the
/// other, and regula falsi on it needs fewer evaluations (the coarse level's fits, from a start
/// that may be far off: a tenth less of their work over the first 60 sections of the benchmark
/// family). A time at the floor, or a hair below it, counts as that hair above.
fn toward_floor(t: f64, target: f64, floor: f64) -> f64 {
    let least = 1e-9 * (target - floor);
    ((t - floor).max(least) / (target - floor)).ln()
}

/// Fine-level speed resolution, coarse-level grid step and resolution, band half-width.
#[derive(Debug, Clone, Copy)]
pub struct Resolution {
    pub speed_step_mps: f64,
    pub coarse_step_m: f64,
    pub coarse_speed_step_mps: f64,
    pub band_mps: f64,
}

/// One section to plan: its fine grid, its all-out run on it and where it starts and ends.
pub struct Case<'a> {
    pub grid: &'a SectionGrid,
    pub all_out: &'a SectionRun,
    pub sa: f64,
    pub sb: f64,
}

/// The coarse level of a section: a grid of long steps, its all-out speeds, and zero lower bounds.
struct Coarse {
    grid: SectionGrid,
    u: Vec<f64>,
    zeros: Vec<f64>,
}

impl Coarse {
    fn new(driver: &Driver, line: &Line, c: &Case, res: &Resolution) -> Coarse {
        let grid = SectionGrid::new(line, driver.veh, c.sa, c.sb, res.coarse_step_m.max(c.grid.s[1] - c.grid.s[0]));
        let u = driver.all_out(&grid).1.v;
        let zeros = vec![0.0; u.len()];
        Coarse { grid, u, zeros }
    }

    fn dp<'a>(&'a self, driver: &'a Driver, cost: StepCost<'a>, res: &Resolution) -> Dp<'a> {
        // about 100 states up to the top speed, at most `coarse_speed_step_mps` apart: coarser,
        // the interpolation of the cost-to-go biases the choice toward cruising at a state's
        // speed over long coasting arcs (seen on long sections with large margins)
        let top = self.u.iter().copied().fold(0.0, f64::max);
        let dv = (top / 100.0).clamp(0.4 * res.coarse_speed_step_mps, res.coarse_speed_step_mps);
        Dp { switch: false, ..Dp::new(driver, &self.grid, &self.u, cost, &self.zeros, &self.u, dv) }
    }

    /// The coarse trajectory `vc` at the fine grid's points (`v^2` interpolated in `s` between
    /// coarse points, exact for constant acceleration).
    fn on_fine_grid(&self, c: &Case, vc: &[f64]) -> Vec<f64> {
        let gc = &self.grid;
        c.grid
            .s
            .iter()
            .map(|&s| {
                let j = gc.s.partition_point(|&x| x <= s).clamp(1, gc.s.len() - 1) - 1;
                let f = ((s - gc.s[j]) / (gc.s[j + 1] - gc.s[j])).clamp(0.0, 1.0);
                (vc[j] * vc[j] + f * (vc[j + 1] * vc[j + 1] - vc[j] * vc[j])).max(0.0).sqrt()
            })
            .collect()
    }
}

/// The fine level's speed bounds: a band of +-`w` around `center` (speeds at the fine grid's
/// points), under the upper bounds `u` (the all-out speeds, or those under a cap); the end points
/// hold the train at rest.
fn band(u: &[f64], center: &[f64], w: f64) -> (Vec<f64>, Vec<f64>) {
    let n = u.len();
    let lo = (0..n).map(|k| if k == 0 || k + 1 == n { 0.0 } else { (center[k] - w).max(0.0).min(u[k]) }).collect();
    let hi = (0..n).map(|k| if k == 0 || k + 1 == n { 0.0 } else { (center[k] + w).min(u[k]) }).collect();
    (lo, hi)
}

/// Whether a fine solution runs along an edge of its band that is not a bound of the problem
/// (zero speed or the upper bound `u` of [`band`]): the band, not the problem, held it there.
fn touches(u: &[f64], (lo, hi): &(Vec<f64>, Vec<f64>), v: &[f64]) -> bool {
    (1..v.len() - 1).any(|k| {
        let eps = 1e-9 * (1.0 + u[k]);
        (lo[k] > eps && v[k] <= lo[k] + eps) || (hi[k] < u[k] - eps && v[k] >= hi[k] - eps)
    })
}

/// The next band half-width when a band has no way through: four times as wide, then the full
/// range.
fn widen(w: f64, res: &Resolution) -> f64 {
    if w >= 16.0 * res.band_mps {
        f64::INFINITY
    } else {
        4.0 * w
    }
}

/// How good a solution is for its time target, lower is better: one within the tolerance `tol`
/// of the target beats one within a second, which beats one that is not; among the first two, the
/// energy moved to the target time with the time price (`dE = -lambda dT`); among the others, the
/// time error.
fn score(dt: f64, energy_j: f64, lambda: f64, tol: f64) -> (u8, f64) {
    if dt.abs() <= tol {
        (0, energy_j + lambda * dt)
    } else if dt.abs() <= tol.max(1.0) {
        (1, energy_j + lambda * dt)
    } else {
        (2, dt.abs())
    }
}

/// At most this many re-centrings of the band on the fine solution.
const BAND_ROUNDS: usize = 4;

/// A re-centring that improves the drive (its energy at the target time) by less than this share
/// ends the band rounds. In the family, the wheel sections that needed more than one round took
/// about 63 % of the wheel objective's planning time; the first re-centring gained a median 3.4e-5
/// (up to 0.55 on one section), the later ones a median 6e-7 and at most 1.4e-4, their drives
/// touching the band's edge at a few points among near-equivalent ones.
const ROUND_GAIN: f64 = 1e-5;

/// How near its time (a fraction of it, and at least a second) the coarse level's drive must come
/// to place the fine level's band: the fine level's time at the coarse level's price is off by
/// about as much (the two grids' drives differ: 1-5 s, up to 10 s on long sections), and the
/// coarse level's time is not smooth in the price (it moves by 1-3 s as the price moves by 1 %),
/// so a closer fit spent evaluations for nothing (at 1 s alone: a third more of the coarse
/// level's work over the first 60 sections of the benchmark family, the fine level's the same).
const COARSE_TOL: f64 = 5e-3;

/// Where the time price search starts: about 3 W per kg, typical of regional trains.
fn lambda_start(driver: &Driver) -> f64 {
    3.0 * driver.veh.mass.max(1.0)
}

/// Plans sections at the least energy, in parallel: each for its own time `targets[i]`, or all
/// together for one total running time `total` (one `lambda`). Returns a solution per section.
#[allow(clippy::too_many_arguments)]
pub fn plan_sections(
    driver: &Driver,
    line: &Line,
    cases: &[Case],
    targets: &[f64],
    total: Option<f64>,
    cost: StepCost,
    res: Resolution,
    tol: f64,
) -> Result<Vec<Solution>> {
    use rayon::prelude::*;
    match total {
        None => cases
            .par_iter()
            .zip(targets.par_iter())
            .map(|(c, &target)| {
                let mut one = plan_group(driver, line, std::slice::from_ref(c), target, cost, &res, tol)?;
                one.pop().ok_or_else(|| Error::Simulation("energy-optimal planning lost a section".into()))
            })
            .collect(),
        Some(total) => plan_group(driver, line, cases, total, cost, &res, tol),
    }
}

/// Plans sections that share one `lambda` for their total time `total` (one section: its own
/// time): the coarse level, then the fine level's band rounds.
fn plan_group(driver: &Driver, line: &Line, cases: &[Case], total: f64, cost: StepCost, res: &Resolution, tol: f64) -> Result<Vec<Solution>> {
    use rayon::prelude::*;
    if cases.is_empty() {
        return Ok(Vec::new());
    }
    let start = lambda_start(driver);
    // the coarse level places the band (within `COARSE_TOL` of the time); where it finds no way
    // (a neutral section climbed on its long steps) the fine level searches the full range
    let cos: Vec<Coarse> = cases.par_iter().map(|c| Coarse::new(driver, line, c, res)).collect();
    let mut cdps: Vec<Dp> = cos.par_iter().map(|co| co.dp(driver, cost, res)).collect();
    // the least time of the coarse drives: the all-out run's on the coarse grid (the DP's drives
    // keep under its speeds at every point, and a step's time falls with both its speeds)
    let floor = cos.iter().map(|co| running_time(&co.grid, &co.u, &[])).sum();
    let coarse_tol = tol.max(1.0).max(COARSE_TOL * total);
    let coarse = fit_all(&mut cdps, cases, total, coarse_tol, false, start, 4.0, None, Some(floor), 12);
    // how the time falls with the price: the coarse level's, then each round's
    let mut slope = coarse.as_ref().ok().and_then(Fit::slope);
    let coarse = coarse.map(Fit::closest);
    // whether the coarse level kept its time: only then does its price say where the fine one
    // should be
    let coarse_kept = coarse.as_ref().is_ok_and(|c| c.as_ref().is_some_and(|c| c.0.abs() <= coarse_tol));
    let (mut centers, mut lambda, mut w): (Vec<Vec<f64>>, f64, f64) = match coarse {
        Ok(Some((_, lam, cs))) => (cases.iter().zip(&cos).zip(&cs).map(|((c, co), s)| co.on_fine_grid(c, &s.run.v)).collect(), lam, res.band_mps),
        _ => (cases.iter().map(|c| c.all_out.v.clone()).collect(), start, f64::INFINITY),
    };
    let lambda_coarse = lambda;
    let mut round = 0;
    let mut best: Option<((u8, f64), Vec<Solution>)> = None;
    // the closest early drive of the fits (one section: what a slower drive may start from)
    let mut early: Option<(f64, Solution)> = None;
    loop {
        let bands: Vec<(Vec<f64>, Vec<f64>)> = cases.iter().zip(&centers).map(|(c, v)| band(&c.all_out.v, v, w)).collect();
        let mut fdps: Vec<Dp> =
            cases.par_iter().zip(bands.par_iter()).map(|(c, (lo, hi))| Dp::new(driver, c.grid, &c.all_out.v, cost, lo, hi, res.speed_step_mps)).collect();
        // later rounds start from a time price that is nearly right
        let grow = if round == 0 { 1.25 } else { 1.05 };
        match fit_all(&mut fdps, cases, total, tol, true, lambda, grow, slope, None, 20) {
            Ok(mut fit) => {
                round += 1;
                slope = fit.slope().or(slope);
                let mixed = fit.mixed.take();
                // without drives on both sides the price says nothing of the section
                let fitted = fit.bracket().is_some();
                if let (Some((err, _, e)), [_]) = (&fit.early, cases) {
                    if early.as_ref().is_none_or(|x| err.abs() < x.0.abs()) {
                        early = Some((*err, e[0].clone()));
                    }
                }
                let Some((_, lam, sols)) = fit.closest() else { break };
                let touching = cases.iter().zip(&bands).zip(&sols).any(|((c, b), s)| touches(&c.all_out.v, b, &s.run.v));
                lambda = lam;
                // a time price far from the coarse level's (where that kept its time): the band
                // held the fine level in another basin (near-equivalent drives on long sections
                // with large margins); the full range settles it
                let misled = fitted && coarse_kept && (lambda / lambda_coarse).ln().abs() > 1.5f64.ln();
                centers = sols.iter().map(|s| s.run.v.clone()).collect();
                // the drive to the time: the optimum itself where it keeps the time, else the two
                // nearest mixed
                let kept = (sols.iter().map(|s| s.run.time_s).sum::<f64>() - total).abs() <= tol;
                let sols = match mixed {
                    Some((_, m)) if !kept => m,
                    _ => sols,
                };
                let t: f64 = sols.iter().map(|s| s.run.time_s).sum();
                let e: f64 = sols.iter().map(|s| s.energy_j).sum();
                let sc = score(t - total, e, lambda, tol);
                // a re-centred band whose drive is not better by ROUND_GAIN than the best so far:
                // the drive only moves among near-equivalent ones along the band's edge
                let stalled = round > 1 && best.as_ref().is_some_and(|b| b.0 .0 == sc.0 && sc.0 < 2 && b.0 .1 - sc.1 < ROUND_GAIN * b.0 .1.abs());
                let done = round == BAND_ROUNDS || w.is_infinite() || !touching || stalled;
                if best.as_ref().is_none_or(|b| sc < b.0) {
                    best = Some((sc, sols));
                }
                if done && misled && w.is_finite() {
                    w = f64::INFINITY;
                    lambda = lambda_coarse;
                } else if done {
                    break;
                }
            }
            // no way through the band: a wider one, up to the full range
            Err(e) if w.is_infinite() => return Err(e),
            Err(_) => w = widen(w, res),
        }
    }
    let mut sols = best.map(|b| b.1).ok_or_else(|| Error::Simulation("energy-optimal planning found no solution".into()))?;
    // one section the time price could not bring to its time: its early drive held under a
    // speed cap, or else slowed down to it
    if let [c] = cases {
        let miss = (sols[0].run.time_s - total).abs();
        if miss > tol {
            if let Some(sol) = early.and_then(|e| capped_early(driver, c, cost, &e.1, total, tol)) {
                return Ok(vec![sol]);
            }
        }
        if miss > tol.max(1.0) {
            let closest = sols.remove(0);
            return Ok(vec![slow_down(driver, c, cost, res, total, tol, closest)?]);
        }
    }
    Ok(sols)
}

/// The drive `v` held under the speed `cap` from grid point `from` on, within reach and with
/// traction only where `pull(k)` ([`follow`]).
fn clip(driver: &Driver, g: &SectionGrid, u: &[f64], v: &[f64], cap: f64, from: usize, pull: impl Fn(usize) -> bool) -> Option<Vec<f64>> {
    follow(driver, g, u, &v[..=from.min(g.steps() - 1)], |k| v[k].min(cap), pull)
}

/// The early drive `early` held under the speed cap that brings it to `target` within `tol`
/// (bisection), where that is as good as the optimum: within [`MIX_SLACK`] of the least energy
/// that the early drive's time price allows at the target (see [`mix_to_time`]). Tried in turn:
/// the cap over the whole section with traction only on the steps where the early drive has it
/// (a descent rolled down without traction, held under the cap by braking alone, keeps what it
/// needs for the humps on the way by the cap's own rule: too low a cap stalls on them); the cap
/// over the whole section; and the cap only after the drive's last traction (where braking earlier
/// costs nothing at the wheel: the momentum kept would be braked away before the stop anyway).
fn capped_early(driver: &Driver, c: &Case, cost: StepCost, early: &Solution, target: f64, tol: f64) -> Option<Solution> {
    let (g, u) = (c.grid, &c.all_out.v);
    let v = &early.run.v;
    let pulls = |k: usize| matches!(early.run.drive[k], Drive::Accelerate | Drive::Cruise);
    let last_traction = (0..g.steps()).rposition(pulls).map_or(0, |k| k + 1);
    let mut starts = vec![(0, true), (0, false)];
    if last_traction > 0 {
        starts.push((last_traction, false));
    }
    starts.into_iter().find_map(|(from, own)| {
        let top = v[from..].iter().copied().fold(0.0, f64::max);
        // time error under a cap; a cap too low to get through counts as late
        let err = |cap: f64| clip(driver, g, u, v, cap, from, |k| !own || pulls(k)).map(|w| (running_time(g, &w, &[]) - target, w));
        let (mut lo, mut hi) = (0.0, top);
        let mut found = None;
        for _ in 0..60 {
            let cap = 0.5 * (lo + hi);
            match err(cap) {
                Some((e, w)) if e.abs() <= tol => {
                    found = Some(w);
                    break;
                }
                Some((e, _)) if e < 0.0 => hi = cap,
                _ => lo = cap,
            }
            if hi - lo <= 1e-9 * top {
                break;
            }
        }
        let sol = trace(driver.veh, g, cost, found?, Vec::new(), early.lambda_w);
        let bound = early.energy_j + early.lambda_w * (early.run.time_s - sol.run.time_s);
        as_good(sol.energy_j, bound, early.energy_j).then_some(sol)
    })
}

/// Brings a section's drive to its scheduled time where the time price cannot: the least energy
/// comes faster than the timetable asks (steep descents with a large margin: braking is free at
/// the wheel, so slower drives at that energy are as good, and no positive time price slows the
/// optimum down), or the time jumps over the target as the price changes, and neither the two
/// sides' mix ([`mix_to_time`]) nor the early drive under a cap ([`capped_early`]) is as good as
/// the optimum. From the closest drive's time price, raised until the drive is early, a speed cap
/// over the section, found by bisection, gives the drive of least `energy + lambda * time` under
/// it that takes the scheduled time (one band table per cap, re-centred where the band binds, the
/// full range last: the last resort). The cap gives way where the train needs more speed to reach
/// the stop at all (momentum for a neutral section on a climb). Returns the drive closest to the
/// time.
fn slow_down(driver: &Driver, c: &Case, cost: StepCost, res: &Resolution, target: f64, tol: f64, closest: Solution) -> Result<Solution> {
    let u = &c.all_out.v;
    let n = u.len();
    let lo_k = vec![0.0; n];
    let (needed, _) = feasible(driver, c.grid, u, &lo_k, u);
    let capped = |cap: f64| -> Vec<f64> { (0..n).map(|k| if k == 0 || k + 1 == n { 0.0 } else { u[k].min(cap.max(needed[k])) }).collect() };
    let miss = |s: &Solution| (s.run.time_s - target).abs();
    let top = u.iter().copied().fold(0.0, f64::max);
    // a small positive price at least: ties between drives of equal energy go to the faster
    let mut lambda = closest.lambda_w.max(1.0);
    let mut best = closest;
    // a late drive: the price raised until it is early (over the full range)
    if best.run.time_s > target {
        let mut dp = Dp::new(driver, c.grid, u, cost, &lo_k, &capped(top), res.speed_step_mps);
        let mut early = false;
        for _ in 0..40 {
            let Ok(sol) = dp.solve(lambda) else { return Ok(best) };
            early = sol.run.time_s <= target;
            if miss(&sol) < miss(&best) {
                best = sol;
            }
            if early {
                break;
            }
            lambda *= 1.05;
        }
        if !early || miss(&best) <= tol {
            return Ok(best);
        }
    }
    // the cap's drive searched in a band around the early drive held under the cap (the full
    // range where the band has no way through)
    let early = best.run.v.clone();
    let w = 2.0 * res.band_mps;
    let capped_dp = |cap: f64| -> Result<Solution> {
        let hi_k = capped(cap);
        let mut center = clip(driver, c.grid, u, &early, cap, 0, |_| true).unwrap_or_else(|| early.iter().zip(&hi_k).map(|(v, h)| v.min(*h)).collect());
        // re-centred where the band held the drive (an edge that is not the cap or the physics)
        for _ in 0..BAND_ROUNDS {
            let b = band(&hi_k, &center, w);
            let Ok(sol) = Dp::new(driver, c.grid, u, cost, &b.0, &b.1, res.speed_step_mps).solve(lambda) else { break };
            if !touches(&hi_k, &b, &sol.run.v) {
                return Ok(sol);
            }
            center = sol.run.v;
        }
        Dp::new(driver, c.grid, u, cost, &lo_k, &hi_k, res.speed_step_mps).solve(lambda)
    };
    let (mut lo, mut hi) = (0.0, top);
    for _ in 0..30 {
        let cap = 0.5 * (lo + hi);
        match capped_dp(cap) {
            Ok(sol) => {
                let dt = sol.run.time_s - target;
                if dt > 0.0 {
                    lo = cap;
                } else {
                    hi = cap;
                }
                if dt.abs() < miss(&best) {
                    best = sol;
                }
                if dt.abs() <= tol {
                    break;
                }
            }
            // too low a cap for the climbs: raise it
            Err(_) => lo = cap,
        }
        if hi - lo < 1e-6 {
            break;
        }
    }
    Ok(best)
}

/// Fits one `lambda` for all sections to their total time; `mix`: drives on either side of the
/// target mixed to it ([`mix_to_time`]), else none.
#[allow(clippy::too_many_arguments)] // the sections, their time, the search's tolerances, start, slope and floor
fn fit_all<'a>(
    dps: &mut [Dp<'a>],
    cases: &[Case],
    total: f64,
    tol: f64,
    mix: bool,
    start: f64,
    grow: f64,
    slope: Option<f64>,
    floor: Option<f64>,
    max_iter: usize,
) -> Result<Fit<Vec<Solution>>> {
    use rayon::prelude::*;
    let (driver, cost) = (dps[0].driver, dps[0].cost);
    fit_lambda(
        total,
        tol,
        start,
        grow,
        slope,
        floor,
        max_iter,
        |lam| {
            let sols: Vec<Solution> = dps.par_iter_mut().map(|dp| dp.solve(lam)).collect::<Result<_>>()?;
            let t = sols.iter().map(|s| s.run.time_s).sum();
            Ok((t, sols))
        },
        |fit| if mix { mix_to_time(driver, cases, cost, fit, total, tol) } else { None },
    )
}

/// How far past the target the first step of a fit goes where the slope of the time is known
/// ([`fit_lambda`]): the slope between the previous fit's sides is a chord, and a bracket whose
/// far end lies a little past the target leaves regula falsi little to do.
const SLOPE_OVERSHOOT: f64 = 1.25;
/// The least first step of a fit with a known slope, as a fraction of its largest (`ln grow`):
/// a slope that is too steep (a jump of the time just outside the chord) doubles its way up to
/// the largest in a few evaluations.
const SLOPE_LEAST: f64 = 8.0;

/// How near the two sides' time prices (the difference of their logarithms) locate a jump of the
/// time closely enough to mix its drives and end the search: bisecting further found the same two
/// drives again and again (a family section evaluated 53 prices over its band rounds, 41 with
/// this rule).
const JUMP_PRICE: f64 = 1e-3;

/// How much farther from the target (relative, besides the time tolerance) a drive at a price
/// nearer the other side may be and still be kept as its side ([`Fit::keep`]): a drive's time
/// varies a little from price to price as its switches inside steps move (the pathological climb's
/// early drive by 0.06 s in 4.7 s), and the jump is located only if such drives are kept.
const KEEP_SLACK: f64 = 0.05;
/// A mix is taken when its energy is within this fraction of the least any drive can need at the
/// target time (as the two sides' time prices bound it): 0.1 %, the accuracy asked of the planner
/// against an independent optimum. Wheel-objective mixes seen while building it came within
/// 0.01 % of the bound or below it (one near-zero-energy descent: +0.07 %); at the pantograph,
/// where the chain's efficiency is not convex in the force, 0.02-0.6 % (and often refused).
const MIX_SLACK: f64 = 1e-3;
/// A mix within this fraction of the bound ends the search at once; a looser one (up to
/// [`MIX_SLACK`]) is kept while the search goes on for a drive that keeps the time by itself.
/// Since sides however far apart are mixed, it is half the 0.01 % that a grid and its halving
/// agree within on a short accelerate-and-coast section: at 0.01 %, a mix of the halving's first
/// two sides ended its search 0.016 % above the grid's drive (now 0.005 %).
const MIX_TIGHT: f64 = 5e-5;

/// Whether energy `e` is within `slack` of the optimum whose lower bound is `bound`, J: within that
/// fraction of the energy `scale` of the drives that gave the bound, and a joule more (the rounding
/// of the sums where the energy is nil: a descent rolled down without traction).
fn within(e: f64, bound: f64, scale: f64, slack: f64) -> bool {
    e <= bound + slack * scale.abs() + 1.0
}

/// Whether energy `e` is as good as the optimum whose lower bound is `bound` ([`MIX_SLACK`]).
fn as_good(e: f64, bound: f64, scale: f64) -> bool {
    within(e, bound, scale, MIX_SLACK)
}

/// The sections' drives mixed between the late and the early side of a fit to the total time
/// `target` within `tol`, where the mix is as good as the optimum: no more than [`MIX_SLACK`]
/// above the lower bound that the sides' time prices give at the target (a drive optimal at price
/// `lambda` with time `t` and energy `E` shows that no drive of time `T` needs less than
/// `E + lambda (t - T)`). Of the two mixes, [`splice_to_time`] and [`blend_to_time`], the one
/// closest to the bound; first without switches inside steps, then, where neither is tight
/// ([`MIX_TIGHT`]), with them ([`switch_in_steps`]: a pass over the section's steps per mix).
fn mix_to_time(driver: &Driver, cases: &[Case], cost: StepCost, fit: &Fit<Vec<Solution>>, target: f64, tol: f64) -> Option<(bool, Vec<Solution>)> {
    let (_, la, a) = fit.late.as_ref()?;
    let (_, lb, b) = fit.early.as_ref()?;
    let total = |s: &[Solution]| -> (f64, f64) { (s.iter().map(|x| x.run.time_s).sum(), s.iter().map(|x| x.energy_j).sum()) };
    let ((ta, ea), (tb, eb)) = (total(a), total(b));
    // the time price between the sides' as the time lies between theirs
    let f = if ta > tb { ((ta - target) / (ta - tb)).clamp(0.0, 1.0) } else { 0.5 };
    let lambda = (1.0 - f) * la + f * lb;
    let scale = ea.abs().max(eb.abs());
    // a mix's energy and the bound at its time
    let judged = |s: &[Solution]| {
        let (t, e) = total(s);
        (e, (ea + la * (ta - t)).max(eb + lb * (tb - t)))
    };
    let above = |s: &Vec<Solution>| {
        let (e, bound) = judged(s);
        e - bound
    };
    let tight = |s: &[Solution]| {
        let (e, bound) = judged(s);
        within(e, bound, scale, MIX_TIGHT)
    };
    let closest = |mixes: [Option<Vec<Solution>>; 2]| mixes.into_iter().flatten().min_by(|x, y| above(x).total_cmp(&above(y)));
    let mixed = |switch: bool| {
        closest(
            [splice_to_time, blend_to_time]
                .map(|mix| mix(Mix { driver, cases, cost, lambda, switch, a, b, target, tol }))
                .map(|m| m.map(|v| cases.iter().zip(v).map(|(c, (v, split))| trace(driver.veh, c.grid, cost, v, split, lambda)).collect())),
        )
    };
    let sols = match mixed(false) {
        Some(s) if tight(&s) => s,
        plain => closest([plain, mixed(true)])?,
    };
    let (e, bound) = judged(&sols);
    as_good(e, bound, scale).then(|| (tight(&sols), sols))
}

/// A mix of two drives of a section: its speeds at the grid points and the switches inside steps.
type Path = (Vec<f64>, Vec<Split>);

/// What the two mixes work with: the sections, their late drives `a` and early ones `b`, the time
/// price `lambda` that switches inside steps are judged at and whether they may switch between the
/// two drives (`switch`), and the total time `target` within `tol`.
#[derive(Clone, Copy)]
struct Mix<'a> {
    driver: &'a Driver<'a>,
    cases: &'a [Case<'a>],
    cost: StepCost<'a>,
    lambda: f64,
    switch: bool,
    a: &'a [Solution],
    b: &'a [Solution],
    target: f64,
    tol: f64,
}

/// The mix `v` of the drives `a` and `b` of section `c` with its switches inside steps at the time
/// price `lambda` ([`switch_in_steps`]): between the two drives' accelerations in every step where
/// `switch`, and between the train's own in the steps where either drive switched.
#[allow(clippy::too_many_arguments)] // a mix, its two drives and its price
fn switched(driver: &Driver, c: &Case, cost: StepCost, lambda: f64, switch: bool, v: Vec<f64>, a: &Solution, b: &Solution) -> Path {
    let u = &c.all_out.v;
    let split = if switch {
        switch_in_steps(driver, c.grid, u, cost, lambda, &v, 0..c.grid.steps(), Some((&a.run.v, &b.run.v)))
    } else {
        let mut steps: Vec<usize> = a.run.split.iter().chain(&b.run.split).map(|x| x.k).collect();
        steps.sort_unstable();
        steps.dedup();
        switch_in_steps(driver, c.grid, u, cost, lambda, &v, steps, None)
    };
    (v, split)
}

/// The sections' speeds mixed between the late drives `a` and the early ones `b`: squared speeds
/// interpolated point by point (one `theta` for all, so that the accelerations interpolate too),
/// kept within reach ([`blend`]), switching inside steps where that is cheaper at the time price
/// ([`switched`]), to the total time `target` within `tol`.
fn blend_to_time(m: Mix) -> Option<Vec<Path>> {
    let Mix { driver, cases, cost, lambda, switch, a, b, target, tol } = m;
    // the time of the plain mix (squared speeds mixed, not yet kept within reach)
    let plain = |theta: f64| -> f64 {
        cases
            .iter()
            .zip(a.iter().zip(b))
            .map(|(c, (sa, sb))| {
                let m = |k: usize| mixed_speed(sa.run.v[k], sb.run.v[k], theta);
                let (mut t, mut m0) = (0.0, m(0));
                for k in 0..c.grid.steps() {
                    let m1 = m(k + 1);
                    t += step_time(c.grid.s[k + 1] - c.grid.s[k], m0, m1);
                    m0 = m1;
                }
                t
            })
            .sum()
    };
    // theta for the target less what keeping the steps within reach and the switches add, a few
    // times over
    let mut offset = 0.0;
    for _ in 0..4 {
        let want = target - offset;
        let (g0, g1) = (plain(0.0) - want, plain(1.0) - want);
        if g0 < 0.0 || g1 > 0.0 {
            return None;
        }
        let mut theta = 0.0;
        let _ = crate::numeric::illinois(0.0, g0, 1.0, g1, 1e-3 * tol, 1e-12, 60, |x| {
            theta = x;
            Ok::<_, std::convert::Infallible>(plain(x) - want)
        });
        let v: Vec<Path> = cases
            .iter()
            .zip(a.iter().zip(b))
            .map(|(c, (sa, sb))| blend(driver, c.grid, &c.all_out.v, &sa.run.v, &sb.run.v, theta).map(|v| switched(driver, c, cost, lambda, switch, v, sa, sb)))
            .collect::<Option<_>>()?;
        let t: f64 = cases.iter().zip(&v).map(|(c, (v, split))| running_time(c.grid, v, split)).sum();
        if (t - target).abs() <= tol {
            return Some(v);
        }
        offset = t - plain(theta);
    }
    None
}

/// A stretch of a section's grid points where the early drive's speeds lie on one side of the late
/// one's, with what driving it as the early drive does (the steps into and out of it from the late
/// drive included) changes: time (s) and energy (J).
struct Stretch {
    case: usize,
    first: usize,
    last: usize,
    dt: f64,
    de: f64,
}

/// The sections' speeds spliced from the late drives `a` and the early ones `b` to the total time
/// `target` within `tol`: the stretches between the points where their speeds cross
/// ([`Stretch`]) taken from one drive or the other, those that buy time cheapest (the least
/// energy per second) from the early one, and the last of them mixed in squared speed, switching
/// inside steps where that is cheaper at the time price ([`switched`]). Two drives
/// of one time price that differ in structure (a climb taken at speed or not) mix badly point by
/// point; spliced, they lie close to the straight line between them in time and energy, which is
/// the least energy at the times between them where both are optimal.
fn splice_to_time(m: Mix) -> Option<Vec<Path>> {
    let Mix { driver, cases, cost, lambda, switch, a, b, target, tol } = m;
    let veh = driver.veh;
    // time and energy of the steps `from..to` of case `i` through the speeds `v(k)`
    let local = |i: usize, from: usize, to: usize, v: &dyn Fn(usize) -> f64| -> (f64, f64) {
        let g = cases[i].grid;
        (from..to).fold((0.0, 0.0), |(t, e), k| {
            let (ek, dt) = step_cost(veh, g, cost, k, v(k), v(k + 1), g.s[k + 1] - g.s[k], None);
            (t + dt, e + ek)
        })
    };
    let mixed = |i: usize, st: (usize, usize), theta: f64| {
        let (va, vb) = (&a[i].run.v, &b[i].run.v);
        move |k: usize| {
            if k < st.0 || k > st.1 {
                va[k]
            } else {
                mixed_speed(va[k], vb[k], theta)
            }
        }
    };
    let mut stretches = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        let (va, vb) = (&a[i].run.v, &b[i].run.v);
        let side = |k: usize| {
            let d = vb[k] - va[k];
            if d.abs() <= 1e-9 * (1.0 + va[k]) {
                0
            } else {
                d.signum() as i8
            }
        };
        let n = c.grid.steps();
        let mut k = 1;
        while k < n {
            let s = side(k);
            if s == 0 {
                k += 1;
                continue;
            }
            let first = k;
            while k + 1 < n && side(k + 1) == s {
                k += 1;
            }
            let (t0, e0) = local(i, first - 1, k + 1, &|j| va[j]);
            let (t1, e1) = local(i, first - 1, k + 1, &mixed(i, (first, k), 1.0));
            stretches.push(Stretch { case: i, first, last: k, dt: t1 - t0, de: e1 - e0 });
            k += 1;
        }
    }
    // time price `mu` (>= 0) swept upward: a stretch is taken from the early drive where its
    // energy less `mu` times the time it saves is negative; each breakpoint takes a stretch that
    // saves time or gives back one that loses it, so the time falls stretch by stretch
    let taken_at_zero = |s: &Stretch| s.de < 0.0 || (s.de == 0.0 && s.dt < 0.0);
    let mut events: Vec<(f64, usize)> = stretches.iter().enumerate().filter(|(_, s)| s.dt * s.de < 0.0).map(|(j, s)| (-s.de / s.dt, j)).collect();
    events.sort_by(|x, y| x.0.total_cmp(&y.0));
    let t_a: f64 = a.iter().map(|s| s.run.time_s).sum();
    let t_zero = t_a + stretches.iter().filter(|s| taken_at_zero(s)).map(|s| s.dt).sum::<f64>();
    if t_zero < target - tol {
        return None;
    }
    // the time wanted of the stretches' sum, corrected by what keeping the steps within reach, the
    // steps two stretches share and the switches inside steps add, a few times over
    let at_zero: Vec<f64> = stretches.iter().map(|s| if taken_at_zero(s) { 1.0 } else { 0.0 }).collect();
    let mut want = target;
    for _ in 0..4 {
        // how much of each stretch is taken from the early drive: all or nothing, but for the
        // one at which the time reaches `want`
        let mut theta = at_zero.clone();
        let mut t = t_zero;
        for &(_, j) in &events {
            let s = &stretches[j];
            let (from, to) = (theta[j], 1.0 - theta[j]);
            if t - s.dt.abs() > want {
                theta[j] = to;
                t -= s.dt.abs();
                continue;
            }
            // this one partly: its own time down by what is left
            let st = (s.first, s.last);
            let lt = |x: f64| local(s.case, s.first - 1, s.last + 1, &mixed(s.case, st, x)).0;
            let goal = lt(from) - (t - want);
            let (g0, g1) = (lt(from) - goal, lt(to) - goal);
            let mut x = from;
            let _ = crate::numeric::illinois(from, g0, to, g1, 1e-3 * tol, 1e-12, 60, |y| {
                x = y;
                Ok::<_, std::convert::Infallible>(lt(y) - goal)
            });
            theta[j] = x;
            t = want;
            break;
        }
        if t > want + tol {
            return None;
        }
        let mut wanted: Vec<Vec<f64>> = a.iter().map(|s| s.run.v.clone()).collect();
        for (s, &x) in stretches.iter().zip(&theta) {
            if x > 0.0 {
                let m = mixed(s.case, (s.first, s.last), x);
                for (k, w) in (s.first..).zip(&mut wanted[s.case][s.first..=s.last]) {
                    *w = m(k);
                }
            }
        }
        let v: Vec<Path> = cases
            .iter()
            .zip(&wanted)
            .zip(a.iter().zip(b))
            .map(|((c, w), (sa, sb))| {
                follow(driver, c.grid, &c.all_out.v, &[0.0], |k| w[k], |_| true).map(|v| switched(driver, c, cost, lambda, switch, v, sa, sb))
            })
            .collect::<Option<_>>()?;
        let t: f64 = cases.iter().zip(&v).map(|(c, (v, split))| running_time(c.grid, v, split)).sum();
        if (t - target).abs() <= tol {
            return Some(v);
        }
        want -= t - target;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::{band, fit_lambda, lower_hull, reach, step_time, toward_floor, Alike, Dp, Fit, Kept, Multiples, StepCost, ALIKE_COSTS, NO_CELL};
    use crate::planner::line::{Line, SectionGrid};
    use crate::planner::section::Driver;
    use crate::spec::track::{TrackRow, TrackSpec};
    use crate::vehicle::Vehicle;

    #[test]
    fn the_transitions_alike_steps_share_are_those_each_state_has_priced_afresh() {
        let spec = r#"{"mass_t": 400, "rotating_mass_factor": 0.06, "length_m": 150, "traction_mass_t": 400,
            "wheel_diameter_m": 0.92, "max_speed_kmh": 160,
            "resistance": {"form": "davis", "c0_kn": 4.0, "c1_kn_per_kmh": 0.04, "c2_kn_per_kmh2": 0.0008},
            "traction_effort": {"form": "table", "speed_kmh": [0, 160], "force_kn": [300, 120]},
            "brake_effort": {"form": "parametric", "max_force_kn": 250, "max_power_kw": 6000},
            "adhesion": {"traction_mu": 1.0, "braking_mu": 1.0},
            "comfort": {"max_acceleration_mps2": 1.0, "max_deceleration_mps2": 0.6}}"#;
        let veh = Vehicle::from_spec(&serde_json::from_str(spec).expect("vehicle"));
        // a section from an odd position (its equal steps differ in the last bits), a climb, a
        // descent and a lower limit
        let row = |stop: Option<&str>, km: f64, limit: f64, height: f64| TrackRow {
            stop: stop.map(str::to_string),
            distance_km: km,
            speed_limit_kmh: limit,
            height_m: Some(height),
            ..Default::default()
        };
        let rows = vec![row(Some("A"), 1.2345, 140.0, 0.0), row(None, 2.9, 140.0, 20.0), row(None, 4.1, 100.0, 5.0), row(Some("B"), 5.6789, 100.0, 5.0)];
        let line = Line::new(&TrackSpec { name: "alike".into(), source: String::new(), rows });
        let grid = SectionGrid::new(&line, &veh, 1234.5, 5678.9, 5.0);
        let driver = Driver { veh: &veh, a_max: 1.0, b: 0.6, remotor_fraction: 0.9, p_max_unelectrified: f64::INFINITY };
        let u = driver.all_out(&grid).1.v;
        // a band of +-1 m/s around a speed that rises and falls by 2 m/s about 25 m/s, under the
        // all-out speeds, the ends at rest: its edges move from point to point
        let center: Vec<f64> = grid.s.iter().map(|s| 25.0 + 2.0 * (s / 400.0).sin()).collect();
        let (lo, hi) = band(&u, &center, 1.0);
        let dp = Dp::new(&driver, &grid, &u, StepCost::Wheel, &lo, &hi, 0.05);
        let (mut shared, mut states) = (0, 0);
        // a transition as (end state, weight, energy, time), one that ends at the upper state of a
        // cell as one at that state: where a speed on a state falls depends on the rounding of its
        // distance from the point's first multiple, which moves with the band (both give the same
        // cost-to-go); in order, since the split into ends on and between states moves with it
        let same = |(j, w, e, dt): (u32, f32, f32, f32)| if w >= 1.0 { (j + 1, 0.0, e, dt) } else { (j, w, e, dt) };
        let order = |a: &(u32, f32, f32, f32), b: &(u32, f32, f32, f32)| (a.0, a.1, a.3).partial_cmp(&(b.0, b.1, b.3)).expect("no NaN");
        for c in &dp.chunks {
            for k in c.k0..c.k1 {
                let ds = grid.s[k + 1] - grid.s[k];
                for s in dp.first[k]..dp.first[k + 1] {
                    let span = c.spans[s - c.s0];
                    states += 1;
                    shared += (span.shift != 0 && c.spans.iter().filter(|x| x.first == span.first).count() > 1) as usize;
                    // what the table holds for state s
                    let mut held: Vec<(u32, f32, f32, f32)> =
                        c.table[span.first as usize..span.end as usize].iter().map(|t| same((t.j.wrapping_add(span.shift), t.w, t.e, t.dt))).collect();
                    held.sort_by(order);
                    // the same priced afresh on this step, with its own length
                    let v0 = dp.speed[s];
                    let r = reach(&driver, &grid, &u, k, v0);
                    let within = r.accelerations(v0, ds);
                    let mut fresh = Vec::new();
                    dp.transitions(k, v0, r, dp.ed(k, v0, &r), |v1, at| {
                        let Some((j, w)) = at.map(|j| (j, 0.0)).or_else(|| dp.locate(k + 1, v1)) else { return };
                        let dt = step_time(ds, v0, v1);
                        let (e, _) = dp.cost.relaxed_energy(&veh, &grid, k, v0, v1, ds, dt, within);
                        fresh.push(same((j as u32, w as f32, e as f32, dt as f32)));
                    });
                    fresh.sort_by(order);
                    assert_eq!(held.len(), fresh.len(), "point {k}, state {s} at {v0} m/s");
                    for (h, f) in held.iter().zip(&fresh) {
                        assert_eq!((h.0, h.1), (f.0, f.1), "point {k}, state {s} at {v0} m/s");
                        let close = |a: f32, b: f32| (a - b).abs() <= 1e-6 * b.abs().max(1.0);
                        assert!(close(h.2, f.2) && close(h.3, f.3), "point {k}, state {s}: {h:?} against {f:?}");
                    }
                }
            }
        }
        // most states share their transitions with a state of another point (77 %: those near
        // the moving edges do not, since the edges clip their transitions differently at each)
        assert!(shared > states * 2 / 3, "{shared} of {states} states share their transitions");
    }

    /// A search of a time that falls linearly in `ln lambda` (100 s at a price of 1, 200 s less
    /// per unit of `ln lambda`) for 90 s within 0.01 s, without mixes: the `ln lambda` it
    /// evaluated, and its fit.
    fn linear_search(slope: Option<f64>) -> (Vec<f64>, Fit<f64>) {
        let mut xs = Vec::new();
        let fit = fit_lambda(
            90.0,
            0.01,
            1.0,
            1.25,
            slope,
            None,
            20,
            |l| {
                xs.push(l.ln());
                Ok((100.0 - 200.0 * l.ln(), l))
            },
            |_| None,
        )
        .expect("the search");
        (xs, fit)
    }

    #[test]
    fn a_known_slope_steps_a_quarter_past_the_target() {
        let near = |xs: &[f64], want: &[f64]| xs.len() == want.len() && xs.iter().zip(want).all(|(x, w)| (x - w).abs() <= 1e-9);
        // without a slope, the old step: ln 1.25
        let (xs, _) = linear_search(None);
        assert!(near(&xs, &[0.0, 1.25f64.ln(), 0.05]), "{xs:?}");
        // with the slope, 10 s late by 200 s per unit: a quarter past the target, then the hit
        let (xs, fit) = linear_search(Some(-200.0));
        assert!(near(&xs, &[0.0, 0.0625, 0.05]), "{xs:?}");
        let (err, _, _) = fit.closest().expect("a drive");
        assert!(err.abs() <= 0.01, "{err} s");
        // a slope far too steep (a jump's) starts at an eighth of the old step and doubles
        let eighth = 1.25f64.ln() / 8.0;
        let (xs, _) = linear_search(Some(-1e6));
        assert!(near(&xs, &[0.0, eighth, 3.0 * eighth, 0.05]), "{xs:?}");
        // one far too shallow is held to the old step
        let (xs, _) = linear_search(Some(-1.0));
        assert!(near(&xs, &[0.0, 1.25f64.ln(), 0.05]), "{xs:?}");
    }

    #[test]
    fn a_chord_across_a_jump_gives_no_slope() {
        let fit = |dx: f64| Fit { late: Some((5.0, 1.0, ())), early: Some((-5.0, dx.exp(), ())), mixed: None }.slope();
        assert_eq!(fit(0.5), Some(-20.0));
        assert_eq!(fit(super::JUMP_PRICE), None);
        // sides out of order (late at the higher price) say nothing either
        assert_eq!(fit(-0.5), None);
    }

    #[test]
    fn sides_far_apart_are_mixed_at_once() {
        // the time jumps by 20 s at a price of e: the first bracket (after one step, by a factor
        // of 4) is 10 s late and 10 s early, and a tight mix of it ends the search there, not
        // once regula falsi has narrowed the jump
        let (mut offered, mut evals) = (Vec::new(), 0);
        let fit = fit_lambda(
            90.0,
            0.01,
            1.0,
            4.0,
            None,
            None,
            20,
            |l| {
                evals += 1;
                Ok((if l < 1f64.exp() { 100.0 } else { 80.0 }, l))
            },
            |f: &Fit<f64>| {
                offered.push(f.bracket()?);
                Some((true, 0.0))
            },
        )
        .expect("the search");
        assert_eq!(offered, vec![(10.0, -10.0)]);
        assert!(fit.mixed.is_some());
        assert_eq!(evals, 2);
    }

    /// A search for 200 s of a time that falls toward 100 s as the price's -0.7th power (300 s
    /// above it at a price of 1, as the coarse level's times at high prices), within 0.1 s from a
    /// price 50 times too high: the number of evaluations, with and without the floor.
    fn evaluations_toward(floor: Option<f64>) -> usize {
        let mut evals = 0;
        let fit = fit_lambda(
            200.0,
            0.1,
            50.0 * 3f64.powf(1.0 / 0.7),
            4.0,
            None,
            floor,
            20,
            |l| {
                evals += 1;
                Ok((100.0 + 300.0 * l.powf(-0.7), l))
            },
            |_| None,
        )
        .expect("the search");
        let (err, _, _) = fit.closest().expect("a drive");
        assert!(err.abs() <= 0.1, "{err} s");
        evals
    }

    #[test]
    fn a_time_falling_toward_its_floor_is_fitted_in_its_logarithm() {
        assert!((toward_floor(150.0, 200.0, 100.0) - 0.5f64.ln()).abs() < 1e-12);
        // a time at or below the floor: far early, but finite
        let below = toward_floor(99.0, 200.0, 100.0);
        assert!(below < -20.0 && below.is_finite(), "{below}");
        // the power law is a straight line in the logarithms: bracketed in four, then hit at once
        let (with, without) = (evaluations_toward(Some(100.0)), evaluations_toward(None));
        assert_eq!(with, 5, "{with} evaluations with the floor");
        assert!(without > with + 1, "{without} evaluations without the floor");
    }

    #[test]
    fn a_kept_cost_is_found_by_its_end_speed() {
        let kept = |v1: f64| Kept { v1: v1.to_bits(), e: 2.0 * v1 as f32, dt: v1 as f32 + 1.0, cell: v1 as u32, w: 0.5 };
        let found = |a: &Alike, next: &mut usize, v1: f64| a.find(next, v1).map(|k| (k.e, k.dt, k.cell));
        let mut a = Alike::default();
        let mut next = 0;
        for v1 in [1.0, 2.0, 3.0] {
            assert!(a.find(&mut next, v1).is_none());
            a.keep(&mut next, kept(v1));
        }
        // the next step: the same speeds in order and out of order; a new one; one nearly equal
        let mut next = 0;
        assert_eq!(found(&a, &mut next, 1.0), Some((2.0, 2.0, 1)));
        assert_eq!(found(&a, &mut next, 3.0), Some((6.0, 4.0, 3)));
        assert_eq!(found(&a, &mut next, 2.0), Some((4.0, 3.0, 2)));
        assert_eq!(next, 2);
        assert!(a.find(&mut next, 4.0).is_none());
        assert!(a.find(&mut next, 2.0 + 1e-15).is_none());
        // up to the cap
        for i in 0..2 * ALIKE_COSTS {
            a.keep(&mut next, kept(10.0 + i as f64));
        }
        assert_eq!(a.costs.len(), ALIKE_COSTS);
        assert_eq!(found(&a, &mut next, 10.0), Some((20.0, 11.0, 10)));
        assert!(a.find(&mut next, 10.0 + ALIKE_COSTS as f64).is_none());
        a.clear();
        assert!(a.costs.is_empty() && a.reach.is_none());
    }

    #[test]
    fn the_multiples_among_a_points_states_are_found_by_arithmetic() {
        // the bounds 0.12 and 0.61 around the multiples 0.15 .. 0.60 of 0.05 (indices 3 ..= 12)
        let m = Multiples { base: 101, lo: 3, hi: 12 };
        assert_eq!(m.state(3), Some(101));
        assert_eq!(m.state(11), Some(109));
        // 12 is a state, but not with the next one: the cell above it reaches the bound
        assert_eq!(m.state(12), None);
        assert_eq!(m.state(2), None);
        assert_eq!(m.state(NO_CELL), None);
        assert_eq!(m.multiple(101), Some(3));
        assert_eq!(m.multiple(109), Some(11));
        assert_eq!(m.multiple(110), None);
        assert_eq!(m.multiple(100), None);
    }

    #[test]
    fn the_lower_hull_drops_the_points_above_its_chords() {
        // (1, 3) lies above the chord from (0, 0) to (2, 1); (2, 1) below that from (0, 0) to (3, 2)
        let (h, len) = lower_hull(&[0.0, 3.0, 1.0, 2.0]);
        assert_eq!(&h[..len], &[0, 2, 3]);
        // a convex line keeps every point, collinear ones too
        let (h, len) = lower_hull(&[4.0, 1.0, 0.0, 0.0, 1.0]);
        assert_eq!(&h[..len], &[0, 1, 2, 3, 4]);
        // a chain poor at light load: the hull spans from no load to the best load
        let (h, len) = lower_hull(&[10.0, 30.0, 45.0, 55.0, 80.0]);
        assert_eq!(&h[..len], &[0, 3, 4]);
    }
}
