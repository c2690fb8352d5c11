# A test cell: the Denso VS060 on a floor with a pistol-grip drill and a plate behind the holes (a simple
# scene of boxes and cylinders, where a mesh fin between two holes is easy to reason about).
name: vs060_pistol_plate
robot: {name: denso_vs060, home: [0.0, -0.2286, 1.7323, 0.0, 1.8997, 3.1416]}  # the drill pointing at the plate
base: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
tool:
  name: pistol_drill
  # TCP in the flange (J6) frame: the drill tip, 0.16 m up the grip and 0.18 m along the drilling axis,
  # which leans 15° towards the flange; the TCP's x axis is the drilling axis
  tcp: {xyz: [0.17386664873203228, 0, 0.11341257188154627], rpy: [0, 0.2617993877991494, 0]}
  reference_angle: 1.5707963267948966   # free-DoF angle 0 puts the grip horizontal, to the robot's right
  shapes:                               # cylinders: [radius, length] along their z axis
    - {name: grip, cylinder: [0.03, 0.16], xyz: [0, 0, 0.08]}
    - {name: body, cylinder: [0.035, 0.18], xyz: [-0.02897777478867205, 0, 0.16776457135307563],
       rpy: [0, 1.8325957145940461, 0]}
    - {name: chuck, cylinder: [0.02, 0.04], xyz: [0.07727406610312547, 0, 0.13929447639179834],
       rpy: [0, 1.8325957145940461, 0]}
    - {name: bit, cylinder: [0.004, 0.08], xyz: [0.13522961568046957, 0, 0.1237653336856471],
       rpy: [0, 1.8325957145940461, 0]}
obstacles:
  # the floor's top face is z = 0 (an obstacle named floor is not checked against the links standing on it)
  - {name: floor, box: [4, 4, 0.1], xyz: [0, 0, -0.05]}
  # the panel: 1 cm thick behind the holes, covering them with a 5 cm margin
  - {name: panel, box: [0.01, 0.55, 0.65], xyz: [0.575, 0, 0.445]}
standoff: 0.01     # the drill tip stops 1 cm before each hole, back along the drilling direction
free_dof: true     # drilling: the rotation about the drilling axis is free
clearance: 0       # obstacles as they are (the paper's set-up; 0.005 keeps motions provably off them)
