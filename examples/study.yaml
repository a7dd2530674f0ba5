# A parameter study (an example): the default scenario (Regional 140, coasting) over the train's
# mass and the season, every combination, plus a random draw of the transformer's idle loss.
#   railwatt sweep examples/study.yaml --in-process --out study_results
base: default
axes:
  - {path: train.vehicle.mass_t, values: [110, 122, 140]}
  - {path: general_inputs.season, values: [summer, winter]}
  - {path: train.components.transformer.p_idle_kw, random: {low: 15, high: 35, n: 2, seed: 1}}
combine: grid                      # or zip: the axes side by side
indicators: [energy_pantograph_net_kwh, wh_per_km, traction_losses_kwh]
