name: polynomial ramps matched to a constant-velocity stroke (knife edge)
units: {length: mm, angle: deg}
speed: 2 rad/s
follower: {type: knife_edge, base_radius: 50, offset: 5}
segments:
  - name: speed-up
    law: polynomial
    duration: 60
    start: {s: 0, v: 0, a: 0}
    end: {s: 10, v: 0.25 mm/deg, a: 0}
  - {name: stroke, law: uniform_velocity, rise: 15, duration: 60}
  - name: slow-down
    law: polynomial
    duration: 60
    start: {v: 0.25 mm/deg, a: 0}
    end: {s: 35, v: 0, a: 0}
  - {name: return, law: cycloidal, fall: 35, duration: 120}
  - {name: bottom, law: dwell, duration: 60}
