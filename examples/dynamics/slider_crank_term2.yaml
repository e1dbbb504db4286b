# Williams, "Slider-crank mechanism inverse dynamics" (seeds/001): Term Example 2 (crank 4 in,
# rod 8 in, slider line 3 in above O2), the crank at pi/2 rad/s from 30 deg. Links from the
# same 10.555 kg/m^2 plate: crank and rod 0.75 in wide bars (I_G = m (L^2 + w^2)/12, G at
# mid-length), the slider a 3 in piece of the same bar with its mass at the pin B.
# An external force (-1, 0) N on the slider, Coulomb friction mu = 0.2 at its guide,
# gravity 9.81 m/s^2 in -y.
name: Term Example 2 slider-crank with masses and friction
units: {length: in, angle: deg}
bodies:
  crank:  {mass: 0.0204289914 kg,  inertia: 1.819110179e-05 kg*m^2, cg: [1.732050807569, 1.0]}
  rod:    {mass: 0.0408579828 kg,  inertia: 0.0001418219483 kg*m^2, cg: [7.43272858173, 2.5]}
  slider: {mass: 0.01532174355 kg, inertia: 7.877090305e-06 kg*m^2, cg: [11.4013555483315, 3.0]}
joints:
  O2: {type: revolute, links: [ground, crank], at: [0.0, 0.0]}
  A:  {type: revolute, links: [crank, rod], at: [3.46410161513775, 2.0]}
  B:  {type: revolute, links: [rod, slider], at: [11.4013555483315, 3.0]}
  slide: {type: prismatic, links: [ground, slider], at: [11.4013555483315, 3.0], axis: 0.0}
drivers:
  crank:
    type: angle
    joint: O2
    motion: {type: constant_speed, speed: 1.5707963267948966 rad/s}
gravity: [0 m/s^2, -9.81 m/s^2]
loads:
  load:     {type: force, body: slider, at: B, value: [-1 N, 0 N]}
  friction: {type: friction, joint: slide, coefficient: 0.2}
analysis: {steps: 361}
