name: cycloidal rise, 3-4-5 return (translating roller)
units: {length: in, angle: deg, time: s}
speed: 60 rpm
follower: {type: roller, base_radius: 2, roller_radius: 0.5, offset: 0.25, rotation: ccw}
segments:
  - {name: rise, law: cycloidal, rise: 1, duration: 90}
  - {name: top, law: dwell, duration: 90}
  - {name: return, law: polynomial_345, fall: 1, duration: 90}
  - {name: bottom, law: dwell, duration: 90}
export: {tolerance: 0.0005 in}
