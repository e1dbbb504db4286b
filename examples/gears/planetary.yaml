# written by kinematica.gears.planar.planetary_data(); solve with: kinematica analyze examples/gears/planetary.yaml -o out/
name: planetary train
description: 'planetary train: sun 32, planets 20 (x1), ring 72, module 2 mm, ring
  fixed, arm driven'
units: {length: mm, angle: deg}
bodies:
  arm:
    line: [O_arm, P]
  sun:
    line: [O_sun, mark_sun]
  planet:
    line: [P, mark_planet]
joints:
  O_arm:
    type: revolute
    links: [ground, arm]
    at: [0.0, 0.0]
  O_sun:
    type: revolute
    links: [ground, sun]
    at: [0.0, 0.0]
  P:
    type: revolute
    links: [arm, planet]
    at: [52.0, 0.0]
  sun_planet:
    type: gear
    links: [sun, planet]
    centres:
    - [0.0, 0.0]
    - [52.0, 0.0]
    radii: [32.0, 20.0]
    mesh: external
  planet_ring:
    type: gear
    links: [planet, ground]
    centres:
    - [52.0, 0.0]
    - [0.0, 0.0]
    radii: [20.0, 72.0]
    mesh: internal
points:
  mark_planet:
    body: planet
    at: [72.0, 0.0]
  mark_sun:
    body: sun
    at: [32.0, 0.0]
drivers:
  arm:
    type: angle
    joint: O_arm
    motion: {type: constant_speed, speed: 18 rpm}
analysis: {method: newton, steps: 181}
