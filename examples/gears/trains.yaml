name: gear trains of seeds/001
units: {length: mm, angle: deg, angular_velocity: rpm}
trains:
  idlers:
    gears:
      A: {teeth: 20, shaft: in}
      B: {teeth: 50, shaft: idler1}
      C: {teeth: 35, shaft: idler2}
      D: {teeth: 40, shaft: out}
    meshes: [{gears: [A, B]}, {gears: [B, C]}, {gears: [C, D]}]
    input: in
    output: out
    speed: 1000
  compound_with_belt:
    gears:
      p1: {teeth: 100, shaft: motor}
      p2: {teeth: 250, shaft: s1}
      g2: {teeth: 18, shaft: s1}
      g3: {teeth: 54, shaft: s2}
      g4: {teeth: 15, shaft: s2}
      r5: {teeth: 60, shaft: out}
    meshes:
      - {gears: [p1, p2], kind: belt}
      - {gears: [g2, g3]}
      - {gears: [g4, r5], kind: internal}
    input: motor
    output: out
    speed: 1500
planetary:
  ring_fixed:
    sun: 32
    planet: 20
    ring: 72
    n_planets: 2
    module: 2
    speeds: {ring: 0, arm: 18}
bicycles:
  schwinn_sierra: {chainrings: [48, 38, 28], sprockets: [14, 16, 18, 22, 26, 30]}
  bike_e: {chainrings: [34], sprockets: [11, 13, 15, 18, 21, 24, 28], hubs: [1.2913, 1.0, 0.7]}
design:
  reduction_12: {kind: reverted, target: 12, teeth: [12, 60], count: 5}
  planetary_4_25: {kind: planetary, target: 4.25, teeth: [12, 60], n_planets: 3, count: 5}
