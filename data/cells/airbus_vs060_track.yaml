# The Denso VS060 on a 2 m linear track along y (robots/denso_vs060/vs060_track.urdf: a prismatic joint
# before the arm, meshes relative to the URDF, no SRDF), drilling four Airbus panels side by side
# (airbus_four_panels.csv: 980 holes in the plane x = 0.57 m, drilled along +x, panels centred at
# y = -0.825, -0.275, 0.275, 0.825 m and lifted by the carriage's 0.15 m). Nothing here is specific to a
# track: its positions are tried every 0.25 m (robotsp.robot_registry.DEFAULT_TRACK_STEP), its velocity is
# the URDF's and the pairs left unchecked are derived from the URDF.
name: airbus_vs060_track
robot:
  urdf: ../robots/denso_vs060/vs060_track.urdf
  flange: J6
  home: [0.0, 0.0, -0.2286, 1.7323, 0.0, 1.8997, 3.1416]
tool: pistol_drill
obstacles:
  - {name: floor, box: [4, 4, 0.1], xyz: [0, 0, -0.05]}
  - {name: panel_1, box: [0.01, 0.55, 0.65], xyz: [0.575, -0.825, 0.595]}
  - {name: panel_2, box: [0.01, 0.55, 0.65], xyz: [0.575, -0.275, 0.595]}
  - {name: panel_3, box: [0.01, 0.55, 0.65], xyz: [0.575, 0.275, 0.595]}
  - {name: panel_4, box: [0.01, 0.55, 0.65], xyz: [0.575, 0.825, 0.595]}
standoff: 0.01
free_dof: true
clearance: 0
