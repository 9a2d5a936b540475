# The paper's section 7.2 scene with the VDR four-finger hand (deploy/models/
# vdr_four_finger_description, a ROS-style description package) above the cylinder standing on
# the table. Frames as in cylinder_on_table.yaml.
hand: vdr_four_finger_description/urdf/vdr_four_finger.urdf
objects:
  - {name: cylinder, model: cylinder.urdf, position_m: [0.0, 0.0, 0.06]}
supports:
  - {name: table, model: table.urdf, position_m: [0.0, 0.0, 0.0]}
