# yaml-language-server: $schema=../schemas/topology.schema.json
name: T01
description: >
  Electric traction chain for an AC supply (report Fig. 4): wheel, gearbox, motor, motor inverter,
  DC link with auxiliaries, on-board battery supply and rheostat, absorption circuit, line converter,
  transformer, pantograph. Auxiliaries at the DC link.
source: the OPEUS methodology report, topology T01 (Fig. 4) and its block definitions (Table 1)
blocks:
  - {id: gearbox, kind: gearbox, feeds: motor}
  - {id: motor, kind: motor, feeds: motor_inverter}
  - {id: motor_inverter, kind: motor_inverter, feeds: dc_link}
  - {id: auxiliary_load, kind: auxiliary_load, feeds: auxiliary_converter}
  - {id: auxiliary_converter, kind: auxiliary_converter, feeds: dc_link}
  - {id: onboard_battery_load, kind: onboard_battery_load, feeds: onboard_battery_converter}
  - {id: onboard_battery_converter, kind: onboard_battery_converter, feeds: dc_link}
  - {id: rheostat, kind: rheostat, feeds: rheostat_converter}
  - {id: rheostat_converter, kind: rheostat_converter, feeds: dc_link}
  - {id: dc_link, kind: dc_link, feeds: absorption_circuit}
  - {id: absorption_circuit, kind: absorption_circuit, feeds: line_converter}
  - {id: line_converter, kind: line_converter, feeds: transformer}
  - {id: transformer, kind: transformer, feeds: pantograph}
  - {id: pantograph, kind: pantograph}
