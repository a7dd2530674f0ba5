# A train of your own: a three-car suburban EMU on 1.5 kV DC, every value synthetic (made up for
# this example, of the order of such trains). Run it with:
#   railwatt run --train examples/my_train.yaml --track examples/my_line.csv
# Units are in the key names; the README's "Files" section and `railwatt library show` describe the
# fields. Efficiencies here are constants; a component may instead carry a 1-D curve over
# normalised power or a 2-D map over power and speed (see the library trains).
name: my_suburban_emu
description: Three-car suburban EMU on 1.5 kV DC (an example, synthetic values).
source: 'synthetic: examples/my_train.yaml'
topology: T03                    # DC: line inductor between pantograph and DC link
vehicle:
  mass_t: 150.0                  # as simulated: tare plus passengers
  rotating_mass_factor: 0.08     # M_eff = M (1 + 0.08)
  length_m: 75.0                 # speed limits hold until the tail has passed
  traction_mass_t: 100.0         # on the driven axles, for the adhesion limit
  wheel_diameter_m: 0.85
  max_speed_kmh: 140.0
  resistance:                    # Davis: c0 + c1 v + c2 v^2 (v in km/h, forces in kN)
    form: davis
    c0_kn: 2.0
    c1_kn_per_kmh: 0.02
    c2_kn_per_kmh2: 0.0005
    tunnel_factor: 1.4           # on the aerodynamic term inside tunnels
  traction_effort: {form: parametric, max_force_kn: 150.0, max_power_kw: 1800.0}
  brake_effort: {form: parametric, max_force_kn: 150.0, max_power_kw: 2200.0}   # electrodynamic
  adhesion: {traction_mu: 0.3, braking_mu: 0.2}
  max_brake_force_kn: 220.0      # electrodynamic and friction together (0.15 of the weight)
  comfort: {max_acceleration_mps2: 1.0, max_deceleration_mps2: 0.9}
components:
  gearbox: {kind: gearbox, ratio: 6.0, efficiency: 0.975}
  motor:
    kind: motor
    type: induction
    n: 4                         # four motors, each of p_max_kw
    p_max_kw: 450.0
    speed_max_rpm: 5500.0
    torque_max_nm: 2400.0
    efficiency: 0.93
    p_idle_kw: 0.5               # the least loss of a running unit (report 2.4)
  motor_inverter: {kind: motor_inverter, semiconductor: si, n: 2, p_max_kw: 950.0, efficiency: 0.975, p_idle_kw: 0.3}
  line_inductor: {kind: line_inductor, n: 1, p_max_kw: 2000.0, efficiency: 0.995, p_idle_kw: 1.0}
  auxiliary_converter: {kind: auxiliary_converter, n: 2, p_max_kw: 80.0, efficiency: 0.92, p_idle_kw: 0.8}
  auxiliary_load:
    kind: auxiliary_load
    power_kw: {summer: 70, winter: 95, autumn_spring: 35}   # by season
  onboard_battery_converter: {kind: onboard_battery_converter, n: 1, p_max_kw: 15.0, efficiency: 0.9, p_idle_kw: 0.1}
  onboard_battery_load: {kind: onboard_battery_load, power_kw: 5.0}
  rheostat_converter: {kind: rheostat_converter, n: 1, p_max_kw: 2200.0, efficiency: 0.99}
  rheostat: {kind: rheostat, p_max_kw: 2200.0}              # takes what the catenary does not
infrastructure:
  supply: dc_1500v
  receptivity_kw: 1500.0         # the most the catenary takes back (a track column can say more)
