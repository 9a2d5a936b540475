# A closed-loop operator grasping the cylinder of the paper's section 7.2:
# the glove source `vdr-glove --source operator --operator <this file>`.
# The model and every key: docs/operator_model.md. Every key is required
# except profile and reaction_time_s; unknown keys are refused.
#
# The hand poses, the initial pose and the grasp pose are those of
# scenario_cylinder.yaml (the side grasp of the cylinder standing at
# (0, 0, 0.06) m with thumb, index and middle tips). Unlike the script, the
# operator does not know when the fingers touch: it closes at a constant rate
# until it perceives the target force, holds until it perceives the attach,
# and only then carries the cylinder.

profile: minimum_jerk            # time scaling of the scripted motions: minimum_jerk | smoothstep

# Joint targets at closure 0 (open) and 1 (closed), rad; a joint's target is
# open + c (closed - open), c > 1 extrapolates (the kinematics clamps at the
# joint limits: the thumb's IP stops at c = 1.03).
hand:
  open:
    thumb_cmc_abduction: 1.3768
    thumb_cmc_flexion: -0.2952
    thumb_mcp: 0.0195
    thumb_ip: 0.2000
    index_abduction: -0.0461
    index_mcp: 0.0000
    index_pip: 0.3000
    middle_abduction: -0.0216
    middle_mcp: 0.0000
    middle_pip: 0.3000
    ring_abduction: -0.05
    ring_mcp: 0.05
    ring_pip: 0.05
    little_abduction: -0.15
    little_mcp: 0.05
    little_pip: 0.05
  closed:
    thumb_cmc_abduction: 1.3768
    thumb_cmc_flexion: -0.2952
    thumb_mcp: 0.0195
    thumb_ip: 1.3634
    index_abduction: -0.0461
    index_mcp: 0.0168
    index_pip: 1.3523
    middle_abduction: -0.0216
    middle_mcp: 0.0310
    middle_pip: 1.4695
    ring_abduction: -0.05
    ring_mcp: 0.05
    ring_pip: 0.05
    little_abduction: -0.15
    little_mcp: 0.05
    little_pip: 0.05

# Wrist (the palm) in the world: position m, rpy rad (URDF: Rz Ry Rx); closure 0..1.
initial:
  wrist: {position_m: [-0.194460, 0.120182, 0.256858], rpy_rad: [1.494696, -0.068200, -1.104816]}
  closure: 0.0

# Reach: scripted steps like scenario segments (segment move | approach,
# duration_s > 0, optional wrist and closure targets), minimum-jerk profile.
# The grasp pose is position [-0.094460, 0.070182, 0.056858].
reach:
  - segment: move                # over the cylinder, the whole hand 14 mm above its top face
    duration_s: 2.0
    wrist: {position_m: [-0.094460, 0.070182, 0.176858]}
  - segment: approach            # straight down, open, to the grasp pose
    duration_s: 1.5
    wrist: {position_m: [-0.094460, 0.070182, 0.056858]}
  - segment: approach            # preshape: close in free space to just before the first touch
    duration_s: 0.5              # (the thumb touches at closure 0.77)
    closure: 0.75

# A perception (force, grasp status) changes the commands only this long after
# it arrived at the operator's side, s, 0..10. A human's simple reaction time.
reaction_time_s: 0.2

# What the operator feels: the sum of the normal forces of the contacts between
# this object and these links (ContactForces, as the glove's participant receives it).
perception:
  object: cylinder
  fingertip_links: [thumb_tip, index_tip, middle_tip, ring_tip, little_tip]

# Close at a constant rate (closure per s, > 0) until the perceived force
# reaches target_force_n (N, > 0); never beyond max_closure (above the reach's
# last closure, at most 2).
close:
  rate_per_s: 0.05
  target_force_n: 15.0
  max_closure: 1.2

# Hold the closure until the grasp is perceived as attached; without it for
# timeout_s (s, > 0) the operator gives up: opens (release.duration_s) and retreats.
hold:
  timeout_s: 15.0

# After the attach: wrist offsets in the world frame (m), each reached in
# duration_s (> 0); the orientation is kept.
lift:    {offset_m: [0.0, 0.0, 0.035], duration_s: 1.0}   # > 30 mm: the grasp service's "lifted"
carry:   {offset_m: [0.100, 0.0, 0.0], duration_s: 3.0}   # along the contact plane's normal
place:   {duration_s: 1.0}                                 # down by the lift's offset
release: {duration_s: 1.0}                                 # open to closure 0
retreat: {offset_m: [0.0, 0.0, 0.120], duration_s: 1.5}   # straight up, open

# Then hold still until feedback derived from the last command arrives (the
# remote side has executed everything), at most feedback_timeout_s (s, > 0).
finish:
  feedback_timeout_s: 20.0
