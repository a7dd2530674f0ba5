# yaml-language-server: $schema=../schemas/network_scenario.schema.json
# One peak hour on the yizhuang_metro line: metro trains both ways every 150 s on a 750 V DC supply.
name: yizhuang_peak
description: one peak hour on the yizhuang_metro line, metro_750v trains both ways every 150 s, 750 V DC
source: >-
  synthetic: a 150 s peak headway both ways (a common metro peak; not the real line's timetable),
  the library's metro_750v train, yizhuang_metro line and yizhuang_metro_dc network
network: yizhuang_metro_dc
track: yizhuang_metro
general_inputs:
  trajectory_mode: coasting
  season: summer
time_step_s: 1
services:
  - {name: up, train: metro_750v, track: up, direction: forward, first_departure: "7:00", headway: "2:30", count: 24}
  - {name: down, train: metro_750v, track: down, direction: backward, first_departure: "7:01:15", headway: "2:30", count: 24}
