name: cam-driven rocker and slider
description: >
  A disk cam (rocker_cam.yaml) drives an oscillating roller follower; the rocker's
  second arm drives a slider through a coupler. Solved by the general (Newton) solver.
units: {length: mm, angle: deg}
bodies: {cam: null, rocker: null, coupler: null, slider: null}
joints:
  O: {type: revolute, links: [ground, cam], at: [0, 0]}
  pivot: {type: revolute, links: [ground, rocker], at: [100, 0]}
  contact:
    type: cam
    links: [cam, rocker]
    profile: rocker_cam.yaml
    centre: [0, 0]
    follower_point: [30.5, 39.62007067]
  B: {type: revolute, links: [rocker, coupler], at: [143.4375, -24.7625441696]}
  C: {type: revolute, links: [coupler, slider], at: [291.379435928, 0]}
  way: {type: prismatic, links: [ground, slider], at: [291.379435928, 0], axis: 0}
drivers:
  cam: {type: angle, joint: O, motion: {type: constant_speed, speed: 60 rpm, start: 0}}
analysis: {steps: 361, method: newton}
