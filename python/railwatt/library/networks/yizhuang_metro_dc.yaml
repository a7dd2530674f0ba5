# yaml-language-server: $schema=../schemas/network.schema.json
# A 750 V DC supply for the library's yizhuang_metro line (two tracks, third rail); synthetic values.
name: yizhuang_metro_dc
description: 750 V DC third-rail supply of the yizhuang_metro line, 10 substations 2.0-3.6 km apart, two tracks
source: >-
  synthetic. Voltages: EN 50163 ranges for 750 V (Umin1 500 V, Umax1 900 V; recalled, unverified).
  Substations at every station of the library track that lies at least 1.5 km beyond the last one;
  825 V no-load (a 12-pulse diode rectifier's about 1.1 x nominal), 0.025 ohm internal resistance
  (a 2 x 2.5 MW group), its current limited at 10 MW / 825 V (a protection setting of twice the
  continuous rating: EN 50328 duty class VI allows 150 % for 2 h and 300 % for 1 min); contact 0.008 ohm/km (a steel-aluminium conductor rail), running rails
  0.016 ohm/km (two UIC 60 rails). Values typical of metros, not those of the real line.
system: dc
nominal_voltage_v: 750
max_voltage_v: 900
min_voltage_v: 500
tracks:
  - {name: up, contact_ohm_per_km: 0.008, rail_ohm_per_km: 0.016}
  - {name: down, contact_ohm_per_km: 0.008, rail_ohm_per_km: 0.016}
cross_bonds_km: []
substations:
  - {name: Songjiazhuang, position_km: 0.0, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
  - {name: km 2.6, position_km: 2.631, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
  - {name: km 6.3, position_km: 6.272, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
  - {name: km 8.3, position_km: 8.254, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
  - {name: km 10.8, position_km: 10.785, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
  - {name: km 13.4, position_km: 13.419, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
  - {name: km 15.8, position_km: 15.757, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
  - {name: km 18.0, position_km: 18.022, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
  - {name: km 20.1, position_km: 20.108, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
  - {name: Yizhuang, position_km: 22.728, no_load_voltage_v: 825, internal_resistance_ohm: 0.025, type: diode, max_power_kw: 10000}
