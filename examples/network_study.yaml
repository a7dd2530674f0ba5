# A network study (an example): the embedded metro peak (yizhuang_peak) at three headways, with
# every substation in service and with the one at km 10.8 out (an outage doubles the spacing
# there), every combination: what the substations deliver and their 15-minute peaks. Trains that
# meet low voltage draw less but are not slowed yet: energy_low_voltage_shortfall_kwh says how much.
#   railwatt sweep examples/network_study.yaml --in-process --out network_study_results
kind: network
base: yizhuang_peak
axes:
  - {path: "services[*].headway", values: [120, 150, 180]}
  - {path: "network.substations[4].in_service", values: [true, false]}
indicators: [energy_substations_kwh, energy_conductor_losses_kwh, energy_regeneration_curtailed_kwh,
             energy_low_voltage_shortfall_kwh,
             voltage_min_v, peak_power_15min_kw]
