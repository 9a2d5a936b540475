# Channels of the example glove (deploy/glove/calibration.yaml) -> joints of the VDR four-finger
# hand (urdf/vdr_four_finger.urdf). A joint's target is the sum over the channels that drive it of
# scale * channel angle + offset_rad (docs/glove.md). The hand has no little finger: the glove's
# little_mcp, little_pip and ring_little_abd channels drive nothing (they are still calibrated).
# Its distal joints are actuated and the URDF does not couple them (no <mimic>): each DIP joint
# follows its finger's PIP channel with the human coupling 0.8 that deploy/models/vdr_hand.urdf
# writes as a <mimic>.
channels:
  thumb_rotate:
    - {joint: thumb_rotation_joint, scale: 1.0}
  thumb_cmc:
    - {joint: thumb_cmc_joint, scale: 1.0}
  thumb_mcp:
    - {joint: thumb_mcp_joint, scale: 1.0}
  thumb_ip:
    - {joint: thumb_ip_joint, scale: 1.0}
  index_mcp:
    - {joint: index_mcp_joint, scale: 1.0}
  index_pip:
    - {joint: index_pip_joint, scale: 1.0}
    - {joint: index_dip_joint, scale: 0.8}
  middle_mcp:
    - {joint: middle_mcp_joint, scale: 1.0}
  middle_pip:
    - {joint: middle_pip_joint, scale: 1.0}
    - {joint: middle_dip_joint, scale: 0.8}
  ring_mcp:
    - {joint: ring_mcp_joint, scale: 1.0}
  ring_pip:
    - {joint: ring_pip_joint, scale: 1.0}
    - {joint: ring_dip_joint, scale: 0.8}
  # The spread sensors, as deploy/glove/mapping.yaml shares them: index-middle turns the index,
  # middle-ring is split half and half (middle and index toward the thumb, ring away from it).
  index_middle_abd:
    - {joint: index_abduction_joint, scale: 1.0}
  middle_ring_abd:
    - {joint: middle_abduction_joint, scale: 0.5}
    - {joint: ring_abduction_joint, scale: -0.5}
    - {joint: index_abduction_joint, scale: 0.5}
# Every one of the 16 joints is driven above.
defaults_rad: {}
