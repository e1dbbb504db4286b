name: modified sine rise and fall (translating flat face)
units: {length: mm, angle: deg}
speed: 100 rpm
follower: {type: flat_face, base_radius: 40}
segments:
  - {name: rise, law: modified_sine, rise: 20, duration: 120}
  - {name: top, law: dwell, duration: 60}
  - {name: fall, law: modified_trapezoid, fall: 20, duration: 120}
  - {name: bottom, law: dwell, duration: 60}
export: {points: 720}
