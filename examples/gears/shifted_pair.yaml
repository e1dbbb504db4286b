name: profile-shifted spur pair (KHK example)
description: module 3, 12 and 24 teeth, shifts 0.6 and 0.36, 20 deg; working pressure angle 26.0886 deg, a_w = 56.50 mm, contact ratio 1.202
units: {length: mm, angle: deg}
gears:
  pinion: {teeth: 12, module: 3, shift: 0.6, pressure_angle: 20}
  wheel: {teeth: 24, module: 3, shift: 0.36, pressure_angle: 20}
  standard_20: {teeth: 20, module: 3}
  standard_40: {teeth: 40, module: 3}
pairs:
  shifted: {gears: [pinion, wheel]}
  standard: {gears: [standard_20, standard_40]}
