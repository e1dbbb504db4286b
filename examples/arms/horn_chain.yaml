# Horn, Hirokawa & Vazirani, MIT AI Memo 478: the three-link chain with a 2 kg payload.
# The same model as kinematica.spatial.horn_chain() and examples/arms/horn_chain.urdf.
name: Horn's three-link chain with a 2 kg payload
convention: standard
gravity: [0, 0, -9.81 m/s^2]
joints:
  - name: waist
    dh: {a: 0, alpha: -90 deg, d: 0.5 m, theta: 0}
    link:
      name: column
      parts:
        - {type: solid_cylinder, mass: 10 kg, radius: 0.1 m, length: 0.5 m, centre: [0, 0.25 m, 0], axis: [0, 1, 0]}
  - name: shoulder
    dh: {a: 0.5 m, alpha: 0, d: 0, theta: -90 deg}
    link:
      name: upper arm
      parts:
        - {type: thin_rod, mass: 4 kg, start: [-0.5 m, 0, 0], end: [0, 0, 0]}
        - {type: point_mass, mass: 1 kg, at: [0, 0, 0]}
  - name: elbow
    dh: {a: 40 cm, alpha: 0, d: 0, theta: 0}
    link:
      name: forearm
      parts:
        - {type: thin_rod, mass: 3 kg, start: [-0.4 m, 0, 0], end: [0, 0, 0]}
        - {type: point_mass, mass: 2 kg, at: [0, 0, 0]}
