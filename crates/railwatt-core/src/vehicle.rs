//! Longitudinal dynamics of the train (report 2.5.1): resistance, gradient, curves, effort curves,
//! adhesion. SI units throughout.

use crate::map::Map1D;
use crate::spec::train::{EffortSpec, ResistanceSpec, VehicleSpec};

pub const G: f64 = 9.80665;
const KMH: f64 = 1.0 / 3.6;

/// Running resistance in the mass-separated form of eq. (8), to which the Davis form converts exactly
/// once the mass is known: `F = r0 + r1 v + r2 (v + v_w)^2 f_t` with `f_t` the tunnel factor inside
/// tunnels and 1 outside.
#[derive(Debug, Clone)]
pub struct Resistance {
    pub r0: f64,
    pub r1: f64,
    pub r2: f64,
    pub head_wind: f64,
    pub tunnel_factor: f64,
}

impl Resistance {
    fn from_spec(s: &ResistanceSpec, mass_t: f64) -> Self {
        // kN -> N, per km/h -> per m/s (x 3.6), per (km/h)^2 -> per (m/s)^2 (x 3.6^2)
        match s {
            ResistanceSpec::Davis(d) => Resistance {
                r0: d.c0_kn * 1e3,
                r1: d.c1_kn_per_kmh * 1e3 * 3.6,
                r2: d.c2_kn_per_kmh2 * 1e3 * 3.6 * 3.6,
                head_wind: d.head_wind_kmh * KMH,
                tunnel_factor: d.tunnel_factor,
            },
            ResistanceSpec::MassSeparated(m) => Resistance {
                r0: (m.k0_kn + m.k2_kn_per_t * mass_t) * 1e3,
                r1: (m.k1_kn_per_kmh + m.k3_kn_per_t_kmh * mass_t) * 1e3 * 3.6,
                r2: (m.k4_kn_per_kmh2 + m.k5_kn_per_t_kmh2 * mass_t) * 1e3 * 3.6 * 3.6,
                head_wind: m.head_wind_kmh * KMH,
                tunnel_factor: m.tunnel_factor,
            },
        }
    }

    #[inline(always)]
    pub fn force(&self, v: f64, in_tunnel: bool) -> f64 {
        let va = v + self.head_wind;
        let ft = if in_tunnel { self.tunnel_factor } else { 1.0 };
        self.r0 + self.r1 * v + self.r2 * va * va * ft
    }
}

/// Effort against speed (magnitudes, N).
#[derive(Debug, Clone)]
pub enum Effort {
    /// Fig. 14: constant force, then constant power up to `v2`, then force as 1/v^2.
    Parametric {
        f_max: f64,
        p_max: f64,
        v1: f64,
        v2: f64,
    },
    Table(Map1D),
}

impl Effort {
    fn from_spec(s: &EffortSpec) -> Self {
        match s {
            EffortSpec::Parametric { max_force_kn, max_power_kw, v2_kmh } => {
                let f_max = max_force_kn * 1e3;
                let p_max = max_power_kw * 1e3;
                Effort::Parametric { f_max, p_max, v1: p_max / f_max, v2: v2_kmh.map(|v| v * KMH).unwrap_or(f64::INFINITY) }
            }
            EffortSpec::Table { speed_kmh, force_kn } => {
                Effort::Table(Map1D::new(speed_kmh.iter().map(|v| v * KMH).collect(), force_kn.iter().map(|f| f * 1e3).collect()))
            }
        }
    }

    #[inline(always)]
    pub fn force(&self, v: f64) -> f64 {
        match self {
            Effort::Parametric { f_max, p_max, v1, v2 } => {
                if v <= *v1 {
                    *f_max
                } else if v <= *v2 {
                    p_max / v
                } else {
                    p_max * v2 / (v * v)
                }
            }
            Effort::Table(m) => m.eval(v),
        }
    }
}

/// The compiled vehicle.
#[derive(Debug, Clone)]
pub struct Vehicle {
    pub mass: f64,
    pub mass_eff: f64,
    pub traction_mass: f64,
    pub length: f64,
    pub wheel_diameter: f64,
    pub max_speed: f64,
    pub resistance: Resistance,
    curve_a: f64,
    curve_b: f64,
    curve_r_min: f64,
    curve_r_max: f64,
    curve_small: f64,
    pub traction: Effort,
    pub brake: Effort,
    pub adhesion_traction: f64,
    pub adhesion_braking: f64,
    /// Largest total brake force (electrodynamic and friction), N; infinite where not given.
    pub brake_force_max: f64,
    /// Comfort limits (magnitudes), if given.
    pub comfort: Option<(f64, f64)>,
}

impl Vehicle {
    /// From a validated spec.
    pub fn from_spec(s: &VehicleSpec) -> Self {
        let c = &s.curve_resistance;
        let small = c.small_radius_permille.unwrap_or(c.a_permille_m / (c.min_radius_m - c.b_m));
        Vehicle {
            mass: s.mass_t * 1e3,
            mass_eff: s.mass_t * 1e3 * (1.0 + s.rotating_mass_factor),
            traction_mass: s.traction_mass_t * 1e3,
            length: s.length_m,
            wheel_diameter: s.wheel_diameter_m,
            max_speed: s.max_speed_kmh * KMH,
            resistance: Resistance::from_spec(&s.resistance, s.mass_t),
            curve_a: c.a_permille_m,
            curve_b: c.b_m,
            curve_r_min: c.min_radius_m,
            curve_r_max: c.max_radius_m,
            curve_small: small,
            traction: Effort::from_spec(&s.traction_effort),
            brake: Effort::from_spec(&s.brake_effort),
            adhesion_traction: s.adhesion.traction_mu,
            adhesion_braking: s.adhesion.braking_mu,
            brake_force_max: s.max_brake_force_kn.map_or(f64::INFINITY, |f| f * 1e3),
            comfort: s.comfort.as_ref().map(|c| (c.max_acceleration_mps2, c.max_deceleration_mps2)),
        }
    }

    /// Gradient force; `gradient_permille` is the height gained per metre of track, in per mille
    /// (so `sin(gamma) = gradient / 1000`).
    #[inline(always)]
    pub fn gradient_force(&self, gradient_permille: f64) -> f64 {
        self.mass * G * gradient_permille * 1e-3
    }

    /// Curve resistance of eq. (10).
    #[inline(always)]
    pub fn curve_force(&self, radius_m: f64) -> f64 {
        let permille = if radius_m >= self.curve_r_max {
            0.0
        } else if radius_m < self.curve_r_min {
            self.curve_small
        } else {
            self.curve_a / (radius_m - self.curve_b)
        };
        self.mass * G * permille * 1e-3
    }

    /// The forces of a constant-acceleration step evaluated at its mean speed (N): inertia,
    /// running resistance, gradient, curve; their sum is the force at the wheel (eq. 6). A train at
    /// standstill is held by its brakes: no forces.
    #[inline(always)]
    pub fn step_forces(&self, a: f64, v_mean: f64, tunnel: bool, gradient_permille: f64, radius_m: f64) -> [f64; 4] {
        if v_mean > 0.0 {
            [self.mass_eff * a, self.resistance.force(v_mean, tunnel), self.gradient_force(gradient_permille), self.curve_force(radius_m)]
        } else {
            [0.0; 4]
        }
    }

    /// The force at the wheel of a step from `v0` to `v1` in `dt` (N): the sum of
    /// [`Vehicle::step_forces`] (eq. 6).
    #[inline(always)]
    pub fn wheel_force(&self, v0: f64, v1: f64, dt: f64, tunnel: bool, gradient_permille: f64, radius_m: f64) -> f64 {
        let [f_in, f_res, f_grad, f_cur] = self.step_forces((v1 - v0) / dt, 0.5 * (v0 + v1), tunnel, gradient_permille, radius_m);
        f_in + f_res + f_grad + f_cur
    }

    /// Largest traction force at the wheel: the effort curve, capped by adhesion.
    #[inline(always)]
    pub fn traction_max(&self, v: f64) -> f64 {
        self.traction.force(v).min(self.adhesion_traction * self.traction_mass * G)
    }

    /// Largest electrodynamic braking force at the wheel (magnitude): the brake effort curve, capped
    /// by adhesion on the driven axles.
    #[inline(always)]
    pub fn ed_brake_max(&self, v: f64) -> f64 {
        self.brake.force(v).min(self.adhesion_braking * self.traction_mass * G)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::train::{DavisSpec, MassSeparatedSpec};

    #[test]
    fn parametric_effort_regions() {
        let e = Effort::Parametric { f_max: 200e3, p_max: 2.0e6, v1: 10.0, v2: 40.0 };
        assert_eq!(e.force(5.0), 200e3);
        assert!((e.force(20.0) - 100e3).abs() < 1e-9);
        assert!((e.force(40.0) - 50e3).abs() < 1e-9);
        // above v2: P v2 / v^2 -> at 80 m/s: 2e6*40/6400 = 12.5 kN
        assert!((e.force(80.0) - 12.5e3).abs() < 1e-9);
    }

    #[test]
    fn davis_and_mass_separated_agree() {
        let d = Resistance::from_spec(
            &ResistanceSpec::Davis(DavisSpec { c0_kn: 2.0, c1_kn_per_kmh: 0.01, c2_kn_per_kmh2: 0.0005, head_wind_kmh: 0.0, tunnel_factor: 1.5 }),
            100.0,
        );
        let m = Resistance::from_spec(
            &ResistanceSpec::MassSeparated(MassSeparatedSpec {
                k0_kn: 1.0,
                k1_kn_per_kmh: 0.005,
                k2_kn_per_t: 0.01,
                k3_kn_per_t_kmh: 0.00005,
                k4_kn_per_kmh2: 0.0003,
                k5_kn_per_t_kmh2: 0.000002,
                head_wind_kmh: 0.0,
                tunnel_factor: 1.5,
            }),
            100.0,
        );
        for v in [0.0, 10.0, 33.3] {
            assert!((d.force(v, false) - m.force(v, false)).abs() < 1e-9);
            assert!((d.force(v, true) - m.force(v, true)).abs() < 1e-9);
        }
        // 100 km/h: 2 + 1 + 5 kN = 8 kN
        assert!((d.force(100.0 / 3.6, false) - 8000.0).abs() < 1e-9);
    }
}
