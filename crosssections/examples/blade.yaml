# A composite wind-turbine blade section: NACA 4418, chord 1.5 m, origin at the pitch axis
# (30 % chord). Biax skins (+-20 deg), unidirectional spar caps between 15 % and 45 % chord,
# a balsa-cored trailing-edge panel and one sandwich shear web at 30 %. Materials of the
# PreVABS MH104 example. Units: SI (N, m, kg).
name: blade_naca4418
description: "wind-turbine blade section, NACA 4418, chord 1.5 m: biax skins, UD spar caps, balsa-cored trailing edge, one sandwich web (anisotropic)"
units: {length: m, force: N, mass: kg}
materials:
  uni: {orthotropic: {E1: 37.0e9, E2: 9.0e9, E3: 9.0e9, G12: 4.0e9, G13: 4.0e9, G23: 4.0e9,
                      nu12: 0.28, nu13: 0.28, nu23: 0.28}, rho: 1860.0}
  biax: {orthotropic: {E1: 10.3e9, E2: 10.3e9, E3: 10.3e9, G12: 8.0e9, G13: 8.0e9, G23: 8.0e9,
                       nu12: 0.3, nu13: 0.3, nu23: 0.3}, rho: 1830.0}
  balsa: {orthotropic: {E1: 0.01e9, E2: 0.01e9, E3: 0.01e9, G12: 2.0e5, G13: 2.0e5, G23: 2.0e5,
                        nu12: 0.3, nu13: 0.3, nu23: 0.3}, rho: 128.0}
layups:
  le: [{material: biax, thickness: 0.0026, angle: 20}, {material: biax, thickness: 0.0026, angle: -20}]
  cap: [{material: biax, thickness: 0.0026, angle: 20}, {material: uni, thickness: 0.016, angle: 0},
        {material: biax, thickness: 0.0026, angle: -20}]
  te: [{material: biax, thickness: 0.0026, angle: 20}, {material: balsa, thickness: 0.01},
       {material: biax, thickness: 0.0026, angle: -20}]
  web: [{material: biax, thickness: 0.002, angle: 45}, {material: balsa, thickness: 0.012},
        {material: biax, thickness: 0.002, angle: -45}]
regions:
  - shape: airfoil
    airfoil: "4418"
    chord: 1.5
    pitch_axis: 0.3
    skin:
      - {from: 0.0, to: 0.15, side: both, layup: le}
      - {from: 0.15, to: 0.45, side: upper, layup: cap}
      - {from: 0.15, to: 0.45, side: lower, layup: cap}
      - {from: 0.45, to: 1.0, side: both, layup: te}
    webs:
      - {at: 0.3, layup: web}
mesh: {size: 0.005, order: 2}   # mesher: layered meshes the plies in layers, about 7 times faster
