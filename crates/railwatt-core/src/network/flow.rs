//! The load flow of a DC traction network with constant-power trains: one snapshot.
//!
//! The circuit keeps the contact line and the return rail of each track apart. Its nodes are the
//! sites along the line: a bond site (a substation or a cross-bond, where the contact lines of all
//! tracks are joined, and so are the rails) has one contact and one rail node, shared by the
//! tracks; a train between bond sites has its own pair on its track. Between neighbouring sites
//! each conductor is a resistance. One rail node is the reference (the rails float: only
//! differences count).
//!
//! Unknowns are the node voltages and each train's current `J` (from the contact line through the
//! train to the rail). A train's equation is `J = P(U) / U`, with `U` its pantograph voltage and
//! `P` its power, reduced below the low-voltage threshold; a regenerating train that would lift
//! its voltage above `max_voltage_v` is held there instead (`U = max_voltage_v`, its fed-back
//! power a result): the voltage-source model of Jabr & Džafić (IEEE TPWRS 33(1), 2018). Which
//! trains are held is an active set, corrected after each solve. A substation is a monotone
//! characteristic: `(E - U) / R` within its limits, nothing back through a diode. Newton's method
//! (damped, with a continuation in the load if it fails from the flat start, and from inside the
//! low-voltage band where the continuation meets the fold of the full-voltage answer) solves each
//! set of held trains. The unknowns are ordered along the line, so the Jacobian is banded and each solve
//! costs time linear in the number of sites.

use super::band::Band;
use crate::error::{Error, Issues, Result};
use crate::spec::network::{NetworkSpec, SubstationType, DEFAULT_FEEDBACK_EFFICIENCY};

/// Two positions closer than this (m) are one site.
const SAME_SITE_M: f64 = 1e-3;
const MAX_NEWTON: usize = 60;
const MAX_STATE_ROUNDS: usize = 200;

/// A network compiled for solving: SI units, positions in m.
#[derive(Debug, Clone)]
pub struct Network {
    pub name: String,
    pub nominal_v: f64,
    pub max_v: f64,
    pub min_v: f64,
    pub threshold_v: f64,
    pub tracks: Vec<Track>,
    pub substations: Vec<Substation>,
    /// Bond sites (substations and cross-bonds), sorted, in m.
    bonds: Vec<f64>,
    /// Each substation's bond site.
    sub_site: Vec<usize>,
}

#[derive(Debug, Clone)]
pub struct Track {
    pub name: String,
    pub contact_ohm_per_m: f64,
    pub rail_ohm_per_m: f64,
}

#[derive(Debug, Clone)]
pub struct Substation {
    pub name: String,
    pub x_m: f64,
    pub e_v: f64,
    pub r_ohm: f64,
    pub reversible: bool,
    pub in_service: bool,
    /// Largest feeding current, A (infinite: unlimited).
    pub i_max: f64,
    /// Largest current taken back (reversible), A.
    pub i_back_max: f64,
    pub feedback_efficiency: f64,
}

impl Substation {
    /// The current it gives at busbar voltage `u` (negative: taken back) and its derivative in
    /// `-u`: `(E - u) / R` within its limits, none back through a diode, nothing out of service.
    /// A monotone, continuous characteristic, so that Newton's method sees every substation.
    fn current(&self, u: f64) -> (f64, f64) {
        if !self.in_service {
            return (0.0, 0.0);
        }
        let lo = if self.reversible { -self.i_back_max } else { 0.0 };
        let natural = (self.e_v - u) / self.r_ohm;
        if natural > self.i_max {
            (self.i_max, 0.0)
        } else if natural < lo {
            (lo, 0.0)
        } else {
            (natural, 1.0 / self.r_ohm)
        }
    }
}

/// How a Newton search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outcome {
    Converged,
    Failed,
    /// A free train feeding back went well above the maximum voltage.
    Overvoltage,
}

/// A free regenerating train this far above the maximum voltage stops the search (it is held).
const OVERVOLTAGE: f64 = 1.05;

/// A train (or any constant-power load) at a point of a track: `power_w` > 0 drawn, < 0 fed back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    pub track: usize,
    pub x_m: f64,
    pub power_w: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadState {
    /// Draws or feeds back what it asks.
    Free,
    /// Feeds back less than it offers: held at the maximum voltage.
    Curtailed,
    /// Draws less than it asks: the voltage is below the low-voltage threshold.
    LowVoltage,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadResult {
    pub voltage_v: f64,
    pub current_a: f64,
    /// The power exchanged with the line (the sign of the load's).
    pub accepted_w: f64,
    pub state: LoadState,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubstationResult {
    /// At its busbars (positive minus negative).
    pub voltage_v: f64,
    /// Out of the positive busbar (negative: taken back).
    pub current_a: f64,
    /// Into the line at the busbars.
    pub power_w: f64,
    /// Drawn from the grid (negative: returned to it, after the inverter).
    pub grid_power_w: f64,
    /// In the internal resistance and, when it takes power back, in the inverter.
    pub loss_w: f64,
}

#[derive(Debug, Clone)]
pub struct Flow {
    pub loads: Vec<LoadResult>,
    pub substations: Vec<SubstationResult>,
    /// Joule losses in the contact lines and in the rails.
    pub contact_loss_w: f64,
    pub rail_loss_w: f64,
    pub newton_iterations: usize,
    /// Along each track, the voltage between its contact line and its rail at each site it
    /// passes (bond sites and its trains), by position in m, in order.
    pub profiles: Vec<Vec<(f64, f64)>>,
}

impl Flow {
    pub fn conductor_loss_w(&self) -> f64 {
        self.contact_loss_w + self.rail_loss_w
    }

    /// The voltage along `track` at the positions `xs` (m, ascending) into `out`: linear between
    /// the sites (no current leaves a conductor between them), level beyond the last ones (a
    /// dead end carries no current).
    pub fn sample_voltage(&self, track: usize, xs: &[f64], out: &mut [f64]) {
        let sites = &self.profiles[track];
        let mut i = 0;
        for (x, o) in xs.iter().zip(out.iter_mut()) {
            while i + 1 < sites.len() && sites[i + 1].0 <= *x {
                i += 1;
            }
            *o = match (sites.get(i), sites.get(i + 1)) {
                (Some(&(x0, u0)), Some(&(x1, u1))) if *x > x0 => u0 + (u1 - u0) * (x - x0) / (x1 - x0).max(SAME_SITE_M),
                (Some(&(_, u0)), _) => u0,
                _ => f64::NAN,
            };
        }
    }
}

impl Network {
    /// Checks and compiles a network file (every problem is reported).
    pub fn compile(spec: &NetworkSpec) -> Result<Network> {
        let mut is = Issues::new("network");
        spec.validate(&mut is);
        is.into_result(())?;
        let mut bonds: Vec<f64> = spec.substations.iter().map(|s| s.position_km * 1e3).chain(spec.cross_bonds_km.iter().map(|x| x * 1e3)).collect();
        bonds.sort_by(f64::total_cmp);
        bonds.dedup_by(|a, b| (*a - *b).abs() < SAME_SITE_M);
        let site = |x: f64| bonds.iter().position(|b| (b - x).abs() < SAME_SITE_M).unwrap_or(0);
        let sub_site = spec.substations.iter().map(|s| site(s.position_km * 1e3)).collect();
        let substations = spec
            .substations
            .iter()
            .map(|s| Substation {
                name: s.name.clone(),
                x_m: s.position_km * 1e3,
                e_v: s.no_load_voltage_v,
                r_ohm: s.internal_resistance_ohm,
                reversible: s.kind == SubstationType::Reversible,
                in_service: s.in_service,
                i_max: s.max_power_kw.map_or(f64::INFINITY, |p| p * 1e3 / s.no_load_voltage_v),
                i_back_max: s.max_feedback_kw.map_or(f64::INFINITY, |p| p * 1e3 / s.no_load_voltage_v),
                feedback_efficiency: s.feedback_efficiency.unwrap_or(DEFAULT_FEEDBACK_EFFICIENCY),
            })
            .collect();
        let tracks = spec
            .tracks
            .iter()
            .map(|t| Track { name: t.name.clone(), contact_ohm_per_m: t.contact_ohm_per_km * 1e-3, rail_ohm_per_m: t.rail_ohm_per_km * 1e-3 })
            .collect();
        Ok(Network {
            name: spec.name.clone(),
            nominal_v: spec.nominal_voltage_v,
            max_v: spec.max_voltage_v,
            min_v: spec.min_voltage_v,
            threshold_v: spec.low_voltage_threshold(),
            tracks,
            substations,
            bonds,
            sub_site,
        })
    }

    /// The power a train asking for `p` (> 0) can draw at voltage `u`, and its derivative in `u`.
    fn drawable(&self, p: f64, u: f64) -> (f64, f64) {
        if u >= self.threshold_v {
            (p, 0.0)
        } else if u <= self.min_v {
            (0.0, 0.0)
        } else {
            let span = self.threshold_v - self.min_v;
            (p * (u - self.min_v) / span, p / span)
        }
    }

    /// Solves the network for these loads.
    pub fn solve(&self, loads: &[Load]) -> Result<Flow> {
        self.solve_from(loads, &[])
    }

    /// Solves the network for these loads, starting from a guess of which trains are held at the
    /// maximum voltage (`held[k]`, e.g. the last step's; shorter or empty: none). Only a train
    /// that feeds back is taken as held; the guess changes the way, not the answer.
    pub fn solve_from(&self, loads: &[Load], held: &[bool]) -> Result<Flow> {
        let guessed: Vec<bool> = loads.iter().enumerate().map(|(k, l)| l.power_w < 0.0 && held.get(k).copied().unwrap_or(false)).collect();
        match self.solve_states(loads, guessed.clone()) {
            // a guess that leads the search astray: again from none held
            Err(_) if guessed.contains(&true) => self.solve_states(loads, vec![false; loads.len()]),
            done => done,
        }
    }

    fn solve_states(&self, loads: &[Load], mut curtailed: Vec<bool>) -> Result<Flow> {
        for (k, l) in loads.iter().enumerate() {
            if l.track >= self.tracks.len() || !l.x_m.is_finite() || !l.power_w.is_finite() {
                return Err(Error::Simulation(format!("load {k}: track {} at {} m with {} W is not a valid load", l.track, l.x_m, l.power_w)));
            }
        }
        let c = Circuit::build(self, loads);
        let mut x = c.flat_start(self, loads);
        let mut iterations = 0;
        let mut seen: Vec<Vec<bool>> = Vec::new();
        let mut tried_all = false;
        // last of all: every train free, from inside the low-voltage band (braking trains among
        // trains the line cannot feed fully sit at a low voltage, nowhere near the maximum)
        let mut from_low = false;
        let no_solution = || {
            Error::Simulation(format!(
                "the load flow of the network '{}' found no solution for these loads ({:.0} kW drawn in all): more than it can carry, or too near its limit",
                self.name,
                loads.iter().map(|l| l.power_w.max(0.0)).sum::<f64>() / 1e3
            ))
        };
        for _ in 0..MAX_STATE_ROUNDS {
            let outcome = if from_low {
                c.newton_low(self, loads, &curtailed, &mut x, &mut iterations)
            } else {
                c.newton(self, loads, &curtailed, &mut x, &mut iterations)
            };
            let all_fed_back_held = |cur: &mut Vec<bool>| {
                for (k, l) in loads.iter().enumerate() {
                    if l.power_w < 0.0 {
                        cur[k] = true;
                    }
                }
            };
            if seen.contains(&curtailed) {
                // back in states already solved or tried: last, from every train that feeds back
                // held at the maximum voltage (releasing them one by one from there)
                if tried_all {
                    return Err(no_solution());
                }
                tried_all = true;
                all_fed_back_held(&mut curtailed);
                x = c.flat_start(self, loads);
                continue;
            }
            if outcome != Outcome::Overvoltage {
                seen.push(curtailed.clone());
            }
            if outcome != Outcome::Converged {
                // regeneration that nothing takes is held at the maximum voltage: the trains
                // above it where the search stopped, else every one that feeds back
                let before = curtailed.clone();
                let over: Vec<usize> = (0..loads.len()).filter(|&k| loads[k].power_w < 0.0 && !curtailed[k] && c.load_voltage(k, &x) > self.max_v).collect();
                if over.is_empty() {
                    all_fed_back_held(&mut curtailed);
                } else {
                    for k in over {
                        curtailed[k] = true;
                    }
                }
                if curtailed == before {
                    if from_low || self.threshold_v <= self.min_v {
                        return Err(no_solution());
                    }
                    from_low = true;
                    curtailed = vec![false; loads.len()];
                    seen.clear();
                    tried_all = false;
                    continue;
                }
                x = c.flat_start(self, loads);
                continue;
            }
            if !self.correct_states(&c, loads, &x, &mut curtailed) {
                return Ok(c.flow(self, loads, &curtailed, &x, iterations));
            }
        }
        Err(Error::Simulation(format!("the curtailment of the trains on the network '{}' did not settle in {MAX_STATE_ROUNDS} rounds", self.name)))
    }

    /// Corrects the trains' states; `false` when none was violated. Where some train must be held
    /// at the maximum voltage, only those change in this round: releasing others at the same
    /// time can make two trains swap their states forever.
    fn correct_states(&self, c: &Circuit, loads: &[Load], x: &[f64], curtailed: &mut [bool]) -> bool {
        let tol_v = 1e-9 * self.nominal_v;
        let tol_i = 1e-9 * (loads.iter().map(|l| l.power_w.abs()).sum::<f64>() / self.nominal_v + 1.0);
        let next: Vec<bool> = loads
            .iter()
            .enumerate()
            .map(|(k, l)| {
                let (u, j) = (c.load_voltage(k, x), x[c.load_j[k]]);
                if curtailed[k] {
                    // released when it would feed back more than it offers, or would draw
                    !(j * u < l.power_w || j > tol_i)
                } else {
                    l.power_w < 0.0 && u > self.max_v + tol_v
                }
            })
            .collect();
        let tightening = curtailed.iter().zip(&next).any(|(a, b)| !a && *b);
        let mut changed = false;
        for (k, n) in next.into_iter().enumerate() {
            if n != curtailed[k] && (!tightening || n) {
                curtailed[k] = n;
                changed = true;
            }
        }
        changed
    }
}

/// The circuit of one snapshot: nodes, conductors and the unknowns' order.
struct Circuit {
    n: usize,
    kl: usize,
    ku: usize,
    /// The reference rail node's unknown (held at 0 V).
    reference: usize,
    /// Conductors: (node a, node b, conductance, on the contact line).
    branches: Vec<(usize, usize, f64, bool)>,
    /// Each substation's (contact, rail) nodes.
    sub_nodes: Vec<(usize, usize)>,
    /// Each load's (contact, rail) nodes and current unknown.
    load_nodes: Vec<(usize, usize)>,
    load_j: Vec<usize>,
    /// Along each track, its sites in order: (position, contact node, rail node).
    track_sites: Vec<Vec<(f64, usize, usize)>>,
}

/// A site along the line in the unknowns' order: a bond site, or a train's point on one track.
#[derive(Clone, Copy)]
enum Site {
    Bond,
    Point { track: usize },
}

impl Circuit {
    fn build(net: &Network, loads: &[Load]) -> Circuit {
        // every site with its position; a load on a bond site joins it, loads at one point share it
        let mut sites: Vec<(f64, Site)> = net.bonds.iter().map(|&x| (x, Site::Bond)).collect();
        let mut load_site = vec![0usize; loads.len()];
        let mut point_of: Vec<(usize, f64, usize)> = Vec::new(); // (track, x, site)
        for (k, l) in loads.iter().enumerate() {
            if let Some(b) = net.bonds.iter().position(|b| (b - l.x_m).abs() < SAME_SITE_M) {
                load_site[k] = b;
            } else if let Some(&(_, _, s)) = point_of.iter().find(|(t, x, _)| *t == l.track && (x - l.x_m).abs() < SAME_SITE_M) {
                load_site[k] = s;
            } else {
                sites.push((l.x_m, Site::Point { track: l.track }));
                point_of.push((l.track, l.x_m, sites.len() - 1));
                load_site[k] = sites.len() - 1;
            }
        }
        let mut order: Vec<usize> = (0..sites.len()).collect();
        order.sort_by(|&a, &b| sites[a].0.total_cmp(&sites[b].0).then(a.cmp(&b)));
        // unknowns: per site its contact and rail nodes (one pair per track at a bond site, joined:
        // a bond site has one pair), then the currents of its loads
        let mut node_of = vec![(0usize, 0usize); sites.len()];
        let mut load_j = vec![0usize; loads.len()];
        let mut n = 0;
        for &s in &order {
            node_of[s] = (n, n + 1);
            n += 2;
            for (k, &ls) in load_site.iter().enumerate() {
                if ls == s {
                    load_j[k] = n;
                    n += 1;
                }
            }
        }
        // conductors: along each track, between the sites it passes in order
        let mut branches = Vec::new();
        let mut track_sites = vec![Vec::new(); net.tracks.len()];
        for (t, track) in net.tracks.iter().enumerate() {
            let mut prev: Option<(f64, usize)> = None;
            for &s in &order {
                let on_track = match sites[s].1 {
                    Site::Bond => true,
                    Site::Point { track } => track == t,
                };
                if !on_track {
                    continue;
                }
                track_sites[t].push((sites[s].0, node_of[s].0, node_of[s].1));
                if let Some((x0, p)) = prev {
                    let dx = (sites[s].0 - x0).max(SAME_SITE_M);
                    branches.push((node_of[p].0, node_of[s].0, 1.0 / (track.contact_ohm_per_m * dx), true));
                    branches.push((node_of[p].1, node_of[s].1, 1.0 / (track.rail_ohm_per_m * dx), false));
                }
                prev = Some((sites[s].0, s));
            }
        }
        let sub_nodes: Vec<(usize, usize)> = net.sub_site.iter().map(|&b| node_of[b]).collect();
        let load_nodes: Vec<(usize, usize)> = load_site.iter().map(|&s| node_of[s]).collect();
        let reference = net.substations.iter().zip(&sub_nodes).find(|(s, _)| s.in_service).map_or(1, |(_, n)| n.1);
        let (mut kl, mut ku) = (0usize, 0usize);
        let mut widen = |i: usize, j: usize| {
            if j > i {
                ku = ku.max(j - i);
                kl = kl.max(j - i);
            } else {
                kl = kl.max(i - j);
                ku = ku.max(i - j);
            }
        };
        for &(a, b, _, _) in &branches {
            widen(a, b);
        }
        for (k, &(c, r)) in load_nodes.iter().enumerate() {
            widen(c, load_j[k]);
            widen(r, load_j[k]);
        }
        for &(p, m) in &sub_nodes {
            widen(p, m);
        }
        Circuit { n, kl, ku, reference, branches, sub_nodes, load_nodes, load_j, track_sites }
    }

    fn sub_voltage(&self, k: usize, x: &[f64]) -> f64 {
        let (p, m) = self.sub_nodes[k];
        x[p] - x[m]
    }

    fn load_voltage(&self, k: usize, x: &[f64]) -> f64 {
        let (c, r) = self.load_nodes[k];
        x[c] - x[r]
    }

    /// Every contact node at the highest no-load voltage, the rails at 0, the currents at the
    /// nominal voltage.
    fn flat_start(&self, net: &Network, loads: &[Load]) -> Vec<f64> {
        let e = net.substations.iter().filter(|s| s.in_service).map(|s| s.e_v).fold(net.nominal_v, f64::max);
        self.start_at(net, loads, e)
    }

    /// Every contact node at `e`, the rails at 0, each train's current what it draws at `e`.
    fn start_at(&self, net: &Network, loads: &[Load], e: f64) -> Vec<f64> {
        let mut x = vec![0.0; self.n];
        for &(a, b, _, contact) in &self.branches {
            if contact {
                x[a] = e;
                x[b] = e;
            }
        }
        for (k, l) in loads.iter().enumerate() {
            x[self.load_nodes[k].0] = e;
            let p = if l.power_w > 0.0 { net.drawable(l.power_w, e).0 } else { l.power_w };
            x[self.load_j[k]] = p / e;
        }
        for &(p, _) in &self.sub_nodes {
            x[p] = e;
        }
        x
    }

    /// The residuals (KCL in A at the nodes, each load's equation) and, when `jac` is given, the
    /// Jacobian (with every substation's conducting slope if `conducting`), with the loads
    /// scaled by `lambda`.
    #[allow(clippy::too_many_arguments)]
    fn residual(&self, net: &Network, loads: &[Load], curtailed: &[bool], lambda: f64, x: &[f64], f: &mut [f64], mut jac: Option<&mut Band>, conducting: bool) {
        f.fill(0.0);
        if let Some(j) = jac.as_deref_mut() {
            j.clear();
        }
        let stamp = |jac: &mut Option<&mut Band>, i: usize, k: usize, v: f64| {
            if let Some(m) = jac.as_deref_mut() {
                m.add(i, k, v);
            }
        };
        for &(a, b, g, _) in &self.branches {
            let i = g * (x[a] - x[b]);
            f[a] += i;
            f[b] -= i;
            stamp(&mut jac, a, a, g);
            stamp(&mut jac, a, b, -g);
            stamp(&mut jac, b, a, -g);
            stamp(&mut jac, b, b, g);
        }
        for (k, s) in net.substations.iter().enumerate() {
            let (p, m) = self.sub_nodes[k];
            // the current out of the positive busbar into the line
            let (out, slope) = s.current(x[p] - x[m]);
            let g = if conducting && s.in_service { 1.0 / s.r_ohm } else { slope };
            if g != 0.0 {
                stamp(&mut jac, p, p, g);
                stamp(&mut jac, p, m, -g);
                stamp(&mut jac, m, p, -g);
                stamp(&mut jac, m, m, g);
            }
            f[p] -= out;
            f[m] += out;
        }
        for (k, l) in loads.iter().enumerate() {
            let (c, r) = self.load_nodes[k];
            let jk = self.load_j[k];
            let (u, cur) = (x[c] - x[r], x[jk]);
            f[c] += cur;
            f[r] -= cur;
            stamp(&mut jac, c, jk, 1.0);
            stamp(&mut jac, r, jk, -1.0);
            let p = l.power_w * lambda;
            // trains held at one site (one just behind the other) share what the line takes in
            // proportion to what they offer: the first holds the voltage, the others follow it
            let first = if curtailed[k] { (0..k).find(|&i| curtailed[i] && self.load_nodes[i] == self.load_nodes[k]) } else { None };
            if let Some(i) = first {
                let (ji, pi) = (self.load_j[i], loads[i].power_w);
                f[jk] = cur * pi - x[ji] * l.power_w;
                stamp(&mut jac, jk, jk, pi);
                stamp(&mut jac, jk, ji, -l.power_w);
            } else if curtailed[k] {
                f[jk] = u - net.max_v;
                stamp(&mut jac, jk, c, 1.0);
                stamp(&mut jac, jk, r, -1.0);
            } else if p == 0.0 {
                f[jk] = cur;
                stamp(&mut jac, jk, jk, 1.0);
            } else {
                // in current form (J = P(U) / U), so that below the minimum voltage no current
                // flows at all; a voltage at or below zero is a step overshooting: taken as tiny
                let (pe, dpe) = if p > 0.0 { net.drawable(p, u) } else { (p, 0.0) };
                let uu = u.max(1e-6 * net.nominal_v);
                f[jk] = cur - pe / uu;
                stamp(&mut jac, jk, jk, 1.0);
                let d = -(dpe * uu - pe) / (uu * uu);
                stamp(&mut jac, jk, c, d);
                stamp(&mut jac, jk, r, -d);
            }
        }
        // the reference rail node: its equation holds it at 0 V (its KCL follows from the others)
        let rf = self.reference;
        f[rf] = x[rf];
        if let Some(m) = jac {
            m.zero_row(rf);
            m.add(rf, rf, 1.0);
        }
    }

    /// Newton's method in the given states, from `x` (overwritten by the solution); `false` when
    /// it does not converge even by continuation in the load.
    fn newton(&self, net: &Network, loads: &[Load], curtailed: &[bool], x: &mut Vec<f64>, iterations: &mut usize) -> Outcome {
        let start = x.clone();
        match self.newton_at(net, loads, curtailed, 1.0, x, iterations) {
            Outcome::Failed => {}
            done => return done,
        }
        // continuation: from no load up to the full load, in steps that shrink where one fails
        *x = start;
        for &j in &self.load_j {
            x[j] = 0.0;
        }
        let (mut lambda, mut step) = (0.0f64, 0.25f64);
        while lambda < 1.0 {
            let target = (lambda + step).min(1.0);
            let mut trial = x.clone();
            match self.newton_at(net, loads, curtailed, target, &mut trial, iterations) {
                Outcome::Converged => {
                    *x = trial;
                    lambda = target;
                    step *= 2.0;
                }
                Outcome::Overvoltage => {
                    *x = trial;
                    return Outcome::Overvoltage;
                }
                Outcome::Failed => {
                    step *= 0.5;
                    if step < 1e-4 {
                        return self.newton_low(net, loads, curtailed, x, iterations);
                    }
                }
            }
        }
        Outcome::Converged
    }

    /// Newton's method from a start inside the low-voltage band, where the continuation in the load
    /// lost the full-voltage answer at its fold (two neighbouring substations at their limits, say):
    /// past the fold the only answers have the trains drawing less, below the threshold, and the
    /// low-voltage law always leaves one there, since a train draws nothing at the minimum voltage.
    fn newton_low(&self, net: &Network, loads: &[Load], curtailed: &[bool], x: &mut Vec<f64>, iterations: &mut usize) -> Outcome {
        if net.threshold_v <= net.min_v {
            return Outcome::Failed;
        }
        let mut best = Outcome::Failed;
        for share in [0.5, 0.25, 0.75, 0.1, 0.9] {
            let u = net.min_v + share * (net.threshold_v - net.min_v);
            let mut trial = self.start_at(net, loads, u);
            match self.newton_at(net, loads, curtailed, 1.0, &mut trial, iterations) {
                Outcome::Converged => {
                    *x = trial;
                    return Outcome::Converged;
                }
                Outcome::Overvoltage => {
                    *x = trial;
                    best = Outcome::Overvoltage;
                }
                Outcome::Failed => {}
            }
        }
        best
    }

    /// Newton's method at load scale `lambda`. Each step takes the Jacobian at `x`, damped until
    /// the residual falls. Where a substation is at a limit (blocked or at its largest current)
    /// its slope is zero, and if every one that could hold the line is there, the step cannot
    /// see them: then a step is tried as if each conducted (the residual stays exact).
    #[allow(clippy::too_many_arguments)]
    fn newton_at(&self, net: &Network, loads: &[Load], curtailed: &[bool], lambda: f64, x: &mut [f64], iterations: &mut usize) -> Outcome {
        let n = self.n;
        let mut f = vec![0.0; n];
        let mut trial = vec![0.0; n];
        let mut trial_f = vec![0.0; n];
        let mut dx = vec![0.0; n];
        let mut jac = Band::new(n, self.kl, self.ku);
        let scale_i = loads.iter().map(|l| l.power_w.abs()).sum::<f64>() / net.nominal_v + 1.0;
        let norm = |f: &[f64]| f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // the merit a step must lower: the sum of squares (Newton's direction descends on it)
        let merit = |f: &[f64]| f.iter().map(|v| v * v).sum::<f64>();
        // the aim, near the rounding of the currents' sums; where rounding stops the descent (very
        // short or stiff conductors: a voltage's last bit times their conductance), what is still
        // taken as converged
        let noise = 8.0 * f64::EPSILON * net.max_v * self.branches.iter().fold(0.0f64, |m, b| m.max(b.2));
        let (aim, enough) = ((1e-12 * scale_i).max(noise), (1e-9 * scale_i).max(10.0 * noise));
        self.residual(net, loads, curtailed, lambda, x, &mut f, None, false);
        let (mut r, mut m) = (norm(&f), merit(&f));
        let beyond = |x: &[f64]| loads.iter().enumerate().any(|(k, l)| l.power_w < 0.0 && !curtailed[k] && self.load_voltage(k, x) > OVERVOLTAGE * net.max_v);
        for _ in 0..MAX_NEWTON {
            if !r.is_finite() {
                return Outcome::Failed;
            }
            if r <= aim {
                return Outcome::Converged;
            }
            *iterations += 1;
            let mut improved = false;
            let mut bounded = false;
            for conducting in [false, true] {
                self.residual(net, loads, curtailed, lambda, x, &mut f, Some(&mut jac), conducting);
                dx.iter_mut().zip(&f).for_each(|(d, v)| *d = -v);
                if jac.solve(&mut dx).is_none() {
                    continue;
                }
                // damped: the step is halved until the residual falls
                let mut t = 1.0;
                while t >= 1e-6 {
                    for i in 0..n {
                        trial[i] = x[i] + t * dx[i];
                    }
                    // a free train feeding back is never above the maximum voltage in the answer
                    // (it is held there): steps that take one well above it are cut short, so
                    // that the search does not follow the constant-power law out to where the
                    // currents vanish (an infinite voltage, which nothing else holds)
                    if beyond(&trial) {
                        bounded = true;
                        t *= 0.5;
                        continue;
                    }
                    self.residual(net, loads, curtailed, lambda, &trial, &mut trial_f, None, false);
                    let mt = merit(&trial_f);
                    if mt < m {
                        x.copy_from_slice(&trial);
                        f.copy_from_slice(&trial_f);
                        (r, m) = (norm(&f), mt);
                        improved = true;
                        break;
                    }
                    t *= 0.5;
                }
                if improved {
                    break;
                }
            }
            if !improved {
                return if r <= enough {
                    Outcome::Converged
                } else if bounded {
                    Outcome::Overvoltage
                } else {
                    Outcome::Failed
                };
            }
        }
        if r <= enough {
            Outcome::Converged
        } else {
            Outcome::Failed
        }
    }

    /// The results at the solution.
    fn flow(&self, net: &Network, loads: &[Load], curtailed: &[bool], x: &[f64], newton_iterations: usize) -> Flow {
        let loads_out = loads
            .iter()
            .enumerate()
            .map(|(k, l)| {
                let (u, j) = (self.load_voltage(k, x), x[self.load_j[k]]);
                let accepted = j * u;
                let state = if curtailed[k] {
                    LoadState::Curtailed
                } else if l.power_w > 0.0 && u < net.threshold_v {
                    LoadState::LowVoltage
                } else {
                    LoadState::Free
                };
                LoadResult { voltage_v: u, current_a: j, accepted_w: accepted, state }
            })
            .collect();
        let substations = net
            .substations
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let u = self.sub_voltage(k, x);
                let i = s.current(u).0;
                let internal = (u + s.r_ohm * i) * i;
                let (grid, inverter_loss) =
                    if internal < 0.0 { (s.feedback_efficiency * internal, -(1.0 - s.feedback_efficiency) * internal) } else { (internal, 0.0) };
                SubstationResult { voltage_v: u, current_a: i, power_w: u * i, grid_power_w: grid, loss_w: s.r_ohm * i * i + inverter_loss }
            })
            .collect();
        let (mut contact, mut rail) = (0.0, 0.0);
        for &(a, b, g, on_contact) in &self.branches {
            let loss = g * (x[a] - x[b]).powi(2);
            if on_contact {
                contact += loss;
            } else {
                rail += loss;
            }
        }
        let profiles = self.track_sites.iter().map(|sites| sites.iter().map(|&(xs, c, r)| (xs, x[c] - x[r])).collect()).collect();
        Flow { loads: loads_out, substations, contact_loss_w: contact, rail_loss_w: rail, newton_iterations, profiles }
    }
}
