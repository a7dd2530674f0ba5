# yaml-language-server: $schema=../schemas/scenario.schema.json
# The embedded default scenario, in the layout of the manual's input workbook (3.2.1).
general_inputs:
  train: regional_emu_15kv
  track: regional_140
  trajectory_mode: coasting
  season: autumn-spring
  partial_switch_off: false
  load_distribution: false
topology_specification:
  storage: auto
  auxiliary_connection: topology
output_specification:
  # signals of the Standard_Output sheet; every other signal goes to Additional_Outputs
  standard_output: [time_s, position_m, speed_kmh, acceleration_mps2, force_wheel_kn, power_wheel_kw,
                    pantograph_kw, auxiliary_kw, rheostat_kw, force_friction_kn, adhesion_utilisation]
  # formats: [xlsx, html, csv, json] are the defaults (html only where railwatt[report] is installed)
