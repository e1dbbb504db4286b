name: cam-driven rocker (oscillating roller)
units: {length: mm, angle: deg}
speed: 60 rpm
follower: {type: oscillating_roller, base_radius: 40, roller_radius: 10, pivot_distance: 100, arm_length: 80}
segments:
  - {name: rise, law: cycloidal, rise: 15, duration: 120}
  - {name: top, law: dwell, duration: 60}
  - {name: return, law: polynomial_4567, fall: 15, duration: 120}
  - {name: bottom, law: dwell, duration: 60}
