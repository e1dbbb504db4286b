# written by kinematica.gears.planar.geared_five_bar_data(); solve with: kinematica analyze examples/gears/geared_five_bar.yaml -o out/
name: geared five-bar
description: five-bar linkage whose two cranks are geared together (one degree 
  of freedom)
units: {length: mm, angle: deg}
bodies: {crank2: null, link3: null, link4: null, crank5: null}
joints:
  O2:
    type: revolute
    links: [ground, crank2]
    at: [0.0, 0.0]
  O5:
    type: revolute
    links: [ground, crank5]
    at: [60.0, 0.0]
  A:
    type: revolute
    links: [crank2, link3]
    at: [10.000000000000002, 17.32050807568877]
  B:
    type: revolute
    links: [crank5, link4]
    at: [50.0, 17.320508075688775]
  C:
    type: revolute
    links: [link3, link4]
    at: [46.24999999999999, 77.2032059107062]
  G:
    type: gear
    links: [crank2, crank5]
    centres:
    - [0.0, 0.0]
    - [60.0, 0.0]
    radii: [24.0, 36.0]
    mesh: external
drivers:
  crank2:
    type: angle
    joint: O2
    motion: {type: constant_speed, speed: 60 rpm}
analysis: {method: newton, steps: 181}
