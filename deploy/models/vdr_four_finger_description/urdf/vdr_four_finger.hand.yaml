# Hand description of the VDR four-finger hand (vdr_four_finger.urdf beside this file): what the
# services need to know of a hand that its URDF does not say. Format: docs/hand_model.md.
palm: base_link
fingertips:
  # push_axis: unit vector in the tip link's frame, the way the tip pushes. The thumb's tip frame
  # is turned (+z along its distal phalanx); the fingers' tips keep their distal link's axes.
  - {link: thumb_tip_link, finger: thumb, push_axis: [0, 0, 1]}
  - {link: index_tip_link, finger: index, push_axis: [1, 0, 0]}
  - {link: middle_tip_link, finger: middle, push_axis: [1, 0, 0]}
  - {link: ring_tip_link, finger: ring, push_axis: [1, 0, 0]}
# Every link with a collision element.
contact_links: [base_link,
                thumb_metacarpal_link, thumb_proximal_link, thumb_distal_link, thumb_tip_link,
                index_proximal_link, index_middle_link, index_distal_link, index_tip_link,
                middle_proximal_link, middle_middle_link, middle_distal_link, middle_tip_link,
                ring_proximal_link, ring_middle_link, ring_distal_link, ring_tip_link]
glove_mapping: ../config/vdr_four_finger_mapping.yaml
