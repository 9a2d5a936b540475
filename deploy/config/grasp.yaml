# Stable grasping conditions (paper, section 5) and the grasp cycle (section 6).
# docs/grasp.md explains each key. Every key is optional (absent keys keep these
# defaults); unknown keys are refused.

# palm_link: the link the object is attached to while grasped. Absent here: it is the hand
# description's palm (docs/hand_model.md); set it only to override that.
min_contact_force_n: 0.01    # a contact counts only with f_cj above this, N
min_contacts: 2              # condition (a) needs at least this many contacts (>= 2)
default_mu: 0.55             # mu_j of a contact that carries none (paper, section 7.1)

plane:                       # condition (a): contacts in a plane containing the central axis
  tolerance_m: 0.008         # largest distance of a contact from the best such plane, m
  min_spread_deg: 150        # smallest angular spread of the contacts about the axis, deg

balance:                     # condition (b): the contact forces balance F_0
  gate: capacity             # which form gates the grasp: capacity | literal (both are reported)
  external_force_n: null     # F_0 [x, y, z], world, N; null: the object's weight m g, downward
  literal_tolerance_n: 0.5   # | sum F_cj - |F_0| | allowed by the literal form, N
  capacity_safety_factor: 1.0  # the capacity must reach this multiple of |F_0|

wrench:                      # beyond the paper: force closure and epsilon quality
  cone_edges: 8              # edges of each linearised friction cone
  torque_length_m: 0.0       # torque scale, m; 0: the object's largest radius from its centre
  gate_force_closure: false  # also require force closure and epsilon >= min_epsilon
  min_epsilon: 0.0           # dimensionless
  reuse_hull: true           # report the last hull while the wrenches provably keep its verdict
  epsilon_tolerance: 0.001   # ... and are within this of its wrenches (bounds the epsilon's error); 0: identical only

hysteresis:                  # stable when every margin >= +h, unstable once one is < -h
  plane_m: 0.001             # condition (a), plane distance, m
  spread_deg: 5              # condition (a), angular spread, deg
  balance_n: 0.05            # condition (b), N
  friction: 0.01             # condition (c), mu - tan(theta)
  epsilon: 0.002             # force closure epsilon (when gated)

timing:                      # s
  hold_s: 0.1                # stable this long in segment grasp -> attach (translate)
  release_s: 0.1             # not stable this long while attached -> detach (release)
  contact_loss_s: 0.05       # no contact this long -> grasp back to approach, release to move

segments:                    # m
  approach_distance_m: 0.10  # palm origin within this of the object's surface -> approach
  approach_exit_margin_m: 0.02  # back to move beyond approach_distance_m + this
  place_distance_m: 0.02     # after a lift, the object's bottom within this of the support -> place
  place_exit_margin_m: 0.01  # lifted clear: bottom beyond place_distance_m + this

fall:                        # the object once released
  gravity_mps2: 9.81         # g, along world -z
  inherit_release_velocity: false  # keep the palm-driven velocity at release (else fall from rest)
