# A search for crank-rockers with a good transmission angle and a low driving torque.
name: crank-rocker search
description: four-bars of ground 100 mm, crank 15-35 mm, at 120 rpm with slender steel-like links
units: {length: mm, angle: deg, mass: kg}
mechanism:
  type: four_bar
  ground: 100
  crank: 25
  coupler: 90
  rocker: 70
  coupler_distance: 40
  coupler_angle: 30
  branch: open
  speed: 120 rpm
  linear_density: 1.5 kg/m
  gravity: 9.81 m/s^2
parameters:
  crank: {min: 15, max: 35}
  coupler: {min: 60, max: 130}
  rocker: {min: 40, max: 110}
  coupler_angle: {min: -90, max: 90}
  ground: {nominal: 100, tolerance: 0.05}     # +-0.05 mm, uniform
sampling: {method: lhs, samples: 20000, seed: 7}
angles: 72
metrics: [grashof, crank_turns_fully, rocker_swing, time_ratio, transmission_min, transmission_max,
          coupler_travel_x, coupler_travel_y, peak_input_torque, peak_joint_force, peak_shaking_force]
filters:
  - {metric: grashof, in: [GCRR]}
  - {metric: transmission_min, min: 40 deg}
  - {metric: transmission_max, max: 140 deg}
pareto:
  minimize: [peak_input_torque]
  maximize: [rocker_swing]
chunk_size: 5000
