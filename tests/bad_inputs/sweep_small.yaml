# a small crank-rocker search (LHS, 40 designs): cheap enough for a valid run in the tests
name: small crank-rocker search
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
sampling: {method: lhs, samples: 40, seed: 7}
angles: 12
metrics: [grashof, crank_turns_fully, rocker_swing, transmission_min, peak_input_torque]
filters:
  - {metric: transmission_min, min: 30 deg}
pareto:
  minimize: [peak_input_torque]
  maximize: [rocker_swing]
chunk_size: 20
