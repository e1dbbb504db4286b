# A grid of offset slider-cranks: stroke and quick-return ratio (kinematic metrics only).
name: slider-crank grid
units: {length: mm, angle: deg}
mechanism: {type: slider_crank, crank: 40, rod: 150, offset: 0, speed: 3000 rpm}
parameters:
  crank: {min: 20, max: 60, steps: 21}
  rod: {min: 100, max: 250, steps: 16}
  offset: {values: [0, 10, 20, 30]}
sampling: {method: grid}
metrics: [crank_turns_fully, stroke, time_ratio, transmission_min, peak_slider_acceleration]
filters: [{metric: transmission_min, min: 45 deg}]
pareto: {maximize: [stroke, time_ratio], minimize: [peak_slider_acceleration]}
chunk_size: 500
