# yaml-language-server: $schema=../schemas/topology.schema.json
name: T03
description: >
  Electric traction chain for a DC supply (report Fig. 6): the line inductor connects the DC link to
  the pantograph; no absorption circuit. Auxiliaries at the DC link.
source: the OPEUS methodology report, topology T03 (Fig. 6) and its block definitions (Table 1)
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
  - {id: dc_link, kind: dc_link, feeds: line_inductor}
  - {id: line_inductor, kind: line_inductor, feeds: pantograph}
  - {id: pantograph, kind: pantograph}
