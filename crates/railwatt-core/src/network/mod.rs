//! Traction power networks: many trains on one supply. `flow` solves one snapshot (the load flow
//! of a DC network with constant-power trains), `run` steps many trains and the network in time;
//! the network file is `spec::network`.
//!
//! The layer is built for DC first; an AC system is another circuit behind the same `Load` and
//! `Flow` (complex voltages, autotransformers), so that what drives it does not change.

mod band;
pub mod drive;
pub mod flow;
pub mod run;

pub use flow::{Flow, Load, LoadResult, LoadState, Network, SubstationResult};
pub use run::{run_network, Direction, NetworkResults, NetworkRunSpec, NetworkSummary, TrainEntry};

use crate::error::{Error, Result};
use crate::spec::network::NetworkSpec;
use serde::Serialize;

/// A power injected at a point of a named track, as the user gives it: kW drawn (> 0) or fed back.
#[derive(Debug, Clone)]
pub struct Injection {
    pub track: String,
    pub position_km: f64,
    pub power_kw: f64,
}

/// One snapshot's results in the user's units (the `network load-flow` output).
#[derive(Debug, Clone, Serialize)]
pub struct Snapshot {
    pub network: String,
    pub converged: bool,
    pub injections: Vec<InjectionOut>,
    pub substations: Vec<SubstationOut>,
    /// In the contact lines and rails.
    pub losses_kw: f64,
    pub contact_losses_kw: f64,
    pub rail_losses_kw: f64,
    pub substation_losses_kw: f64,
    pub newton_iterations: usize,
}

#[derive(Debug, Clone, Serialize)]
pub struct InjectionOut {
    pub track: String,
    pub position_km: f64,
    pub power_kw: f64,
    pub voltage_v: f64,
    pub current_a: f64,
    /// What the line takes or gives: the power asked, less what low voltage or the maximum
    /// voltage cut.
    pub accepted_kw: f64,
    /// `free`, `curtailed` (regeneration held at the maximum voltage) or `low_voltage`.
    pub state: &'static str,
}

#[derive(Debug, Clone, Serialize)]
pub struct SubstationOut {
    pub name: String,
    pub voltage_v: f64,
    pub current_a: f64,
    pub power_kw: f64,
    pub grid_power_kw: f64,
    pub loss_kw: f64,
    pub in_service: bool,
}

impl LoadState {
    pub fn name(self) -> &'static str {
        match self {
            LoadState::Free => "free",
            LoadState::Curtailed => "curtailed",
            LoadState::LowVoltage => "low_voltage",
        }
    }
}

/// Parses and checks a network document (JSON), every problem named with its field.
pub fn network_from_json(json: &str) -> Result<(NetworkSpec, Network)> {
    let spec: NetworkSpec = crate::spec::from_json("network", json)?;
    let net = Network::compile(&spec)?;
    Ok((spec, net))
}

/// The load flow of one snapshot: the network (JSON) with constant-power injections.
pub fn load_flow(json: &str, injections: &[Injection]) -> Result<Snapshot> {
    let (spec, net) = network_from_json(json)?;
    let mut issues = Vec::new();
    let mut loads = Vec::with_capacity(injections.len());
    for (k, inj) in injections.iter().enumerate() {
        let path = format!("injections[{k}]");
        let Some(track) = spec.track_index(&inj.track) else {
            let names: Vec<&str> = spec.tracks.iter().map(|t| t.name.as_str()).collect();
            issues.push(crate::SpecIssue::new("load-flow", &path, format!("no track '{}' in the network (its tracks: {})", inj.track, names.join(", "))));
            continue;
        };
        if !inj.position_km.is_finite() || !inj.power_kw.is_finite() || inj.power_kw.abs() > 1e6 {
            issues.push(crate::SpecIssue::new("load-flow", &path, format!("{} km, {} kW is not a usable injection", inj.position_km, inj.power_kw)));
            continue;
        }
        loads.push(Load { track, x_m: inj.position_km * 1e3, power_w: inj.power_kw * 1e3 });
    }
    if !issues.is_empty() {
        return Err(Error::Spec(issues));
    }
    let flow = net.solve(&loads)?;
    Ok(Snapshot {
        network: spec.name.clone(),
        converged: true,
        injections: injections
            .iter()
            .zip(&flow.loads)
            .map(|(i, r)| InjectionOut {
                track: i.track.clone(),
                position_km: i.position_km,
                power_kw: i.power_kw,
                voltage_v: r.voltage_v,
                current_a: r.current_a,
                accepted_kw: r.accepted_w / 1e3,
                state: r.state.name(),
            })
            .collect(),
        substations: spec
            .substations
            .iter()
            .zip(&flow.substations)
            .map(|(s, r)| SubstationOut {
                name: s.name.clone(),
                voltage_v: r.voltage_v,
                current_a: r.current_a,
                power_kw: r.power_w / 1e3,
                grid_power_kw: r.grid_power_w / 1e3,
                loss_kw: r.loss_w / 1e3,
                in_service: s.in_service,
            })
            .collect(),
        losses_kw: flow.conductor_loss_w() / 1e3,
        contact_losses_kw: flow.contact_loss_w / 1e3,
        rail_losses_kw: flow.rail_loss_w / 1e3,
        substation_losses_kw: flow.substations.iter().map(|s| s.loss_w).sum::<f64>() / 1e3,
        newton_iterations: flow.newton_iterations,
    })
}
