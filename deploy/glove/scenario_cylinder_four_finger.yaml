# The section 7.2 grasp (scenario_cylinder.yaml) with the VDR four-finger hand
# (deploy/models/vdr_four_finger_description): a side grasp of the cylinder
# standing on the table with the tips of thumb, index and middle finger, a
# lift, a carry of 10 cm along +x, putting it down where it was carried,
# opening the hand and moving it away. The ring finger stays open.
#
# World: the table top is the plane z = 0; the cylinder (deploy/models/
# cylinder.urdf, radius 25 mm, length 120 mm) stands upright with its centre
# at (0, 0, 0.06). The wrist is the hand's root link (base_link), turned on
# its side: its +y (toward the thumb) points up, its palmar side (-z) faces
# the cylinder. At the grasp pose the index and middle tips press on the
# cylinder's -y side, 26 mm apart along the axis, and the thumb tip on its +y
# side, opposite them. Every joint is set: the distal joints of this hand are
# actuated (no <mimic>).
#
# The design: tests/integration/grasp/grasp_pose_design.cpp
# (`grasp_pose_design --hand four_finger`: the closed hand and the wrist
# pose); the check of all of it against forward kinematics and the exact
# sphere-cylinder overlap, and the figures (overlaps, angles, margins,
# clearances): tests/integration/grasp/scenario_geometry_four_finger_test.cpp.
# Format: docs/glove.md.
profile: minimum_jerk

hand:
  open:
    thumb_rotation_joint: 1.5740
    thumb_cmc_joint: -0.2670
    thumb_mcp_joint: 0.1500
    thumb_ip_joint: 0.2000
    index_abduction_joint: 0.0722
    index_mcp_joint: -0.1363
    index_pip_joint: 0.3000
    index_dip_joint: 0.2000
    middle_abduction_joint: 0.0714
    middle_mcp_joint: -0.1190
    middle_pip_joint: 0.3000
    middle_dip_joint: 0.2000
    ring_abduction_joint: 0.0
    ring_mcp_joint: 0.05
    ring_pip_joint: 0.05
    ring_dip_joint: 0.05
  closed:
    thumb_rotation_joint: 1.5740
    thumb_cmc_joint: -0.2670
    thumb_mcp_joint: 0.1500
    thumb_ip_joint: 1.3510
    index_abduction_joint: 0.0722
    index_mcp_joint: -0.1363
    index_pip_joint: 1.3132
    index_dip_joint: 1.4803
    middle_abduction_joint: 0.0714
    middle_mcp_joint: -0.1190
    middle_pip_joint: 1.2818
    middle_dip_joint: 1.4717
    ring_abduction_joint: 0.0
    ring_mcp_joint: 0.05
    ring_pip_joint: 0.05
    ring_dip_joint: 0.05

# The grasp pose of the wrist is position [-0.091550, 0.074888, 0.066637],
# rpy [1.511296, 0.037000, -1.056641]; every pose below is it plus an offset.
initial:
  wrist: {position_m: [-0.191550, 0.124888, 0.266637], rpy_rad: [1.511296, 0.037000, -1.056641]}
  closure: 0.0

segments:
  # Over the cylinder, open.
  - segment: move
    duration_s: 2.0
    wrist: {position_m: [-0.091550, 0.074888, 0.186637]}
  # Straight down, open, to the grasp pose.
  - segment: approach
    duration_s: 1.5
    wrist: {position_m: [-0.091550, 0.074888, 0.066637]}
  # Thumb, index and middle close onto the cylinder, then hold still while
  # the grasp service sees the conditions hold (timing.hold_s) and attaches it.
  - segment: grasp
    duration_s: 1.5
    closure: 1.0
  - segment: grasp
    duration_s: 0.5
  # Lift 35 mm (beyond place_distance_m + place_exit_margin_m = 30 mm), then
  # carry 100 mm along +x.
  - segment: translate
    duration_s: 1.0
    wrist: {position_m: [-0.091550, 0.074888, 0.101637]}
  - segment: translate
    duration_s: 3.0
    wrist: {position_m: [0.008450, 0.074888, 0.101637]}
  # Down by the same 35 mm: the cylinder's bottom back on the table top.
  - segment: place
    duration_s: 1.0
    wrist: {position_m: [0.008450, 0.074888, 0.066637]}
  # The hand opens: the conditions fail and the cylinder is released.
  - segment: release
    duration_s: 1.0
    closure: 0.0
  # Straight up, open, clear of the cylinder.
  - segment: move
    duration_s: 1.5
    wrist: {position_m: [0.008450, 0.074888, 0.186637]}
