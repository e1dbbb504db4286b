# Williams, "Four-bar mechanism inverse dynamics" (seeds/001): Term Example 1 with its masses,
# the crank at 20 rad/s from 30 deg. Every link is cut from one plate of areal density
# 10.555 kg/m^2:
#   crank   3 x 0.75 in bar:  m = 10.555 * 3*0.75 in^2,  I_G = m (3^2 + 0.75^2)/12 in^2, G at mid-length
#   coupler 8 x 6 in rectangle with A and B at two corners, G at its centre C (4, 3) in from A:
#           m = 10.555 * 48 in^2,  I_G = m (8^2 + 6^2)/12 in^2
#   rocker  7 x 0.75 in bar:  m = 10.555 * 7*0.75 in^2,  I_G = m (7^2 + 0.75^2)/12 in^2
# Gravity 9.81 m/s^2 in -y; no other loads.
name: Term Example 1 four-bar with masses
units: {length: in, angle: deg}
bodies:
  crank:   {mass: 0.01532174355 kg, inertia: 7.877090305e-06 kg*m^2, cg: [1.299038105675, 0.75]}
  coupler: {mass: 0.3268638624 kg,  inertia: 0.001757329079 kg*m^2,  cg: [2.53918716573, 6.499653196]}
  rocker:  {mass: 0.03575073495 kg, inertia: 9.526302458e-05 kg*m^2, cg: [9.16118265056, 4.97804478734]}
joints:
  O2: {type: revolute, links: [ground, crank], at: [0, 0]}
  O4: {type: revolute, links: [ground, rocker], at: [11, 2]}
  A:  {type: revolute, links: [crank, coupler], at: [2.59807621135, 1.5]}
  B:  {type: revolute, links: [coupler, rocker], at: [7.32236530112, 7.95608957468]}
points:
  C: {body: coupler, at: [2.53918716573, 6.499653196]}
drivers:
  crank:
    type: angle
    joint: O2
    motion: {type: constant_speed, speed: 20 rad/s}
gravity: [0 m/s^2, -9.81 m/s^2]
analysis: {steps: 361}
