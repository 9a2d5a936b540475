# The VDR hand's description (vdr_hand.urdf): what the services need beyond the URDF.
# Format: docs/hand_model.md, "Hand description".
palm: palm                     # the link a grasped object is attached to
fingertips:                    # push_axis: link frame, the way the tip pushes (its +z)
  - {link: thumb_tip, finger: thumb, push_axis: [0, 0, 1]}
  - {link: index_tip, finger: index, push_axis: [0, 0, 1]}
  - {link: middle_tip, finger: middle, push_axis: [0, 0, 1]}
  - {link: ring_tip, finger: ring, push_axis: [0, 0, 1]}
  - {link: little_tip, finger: little, push_axis: [0, 0, 1]}
# contact_links is absent: every link with a collision element may touch the object.
glove_mapping: ../glove/mapping.yaml   # the example glove's channels -> this hand's joints
