# Virtual contact force (paper, section 4) and friction cone (section 5).
# Values of the paper's section 7.1 unless stated; docs/force.md explains each.
# Every key is optional (absent keys keep these defaults); unknown keys are refused.

nominal_step_s: 0.01           # t of eq. (5)-(6), s: the collision stage's sampling period
mass_kg: 0.1                   # m of eq. (1)
damping_n_s_per_m: 1000.0      # b of eq. (1)
stiffness_n_per_m: 10000.0     # k of eq. (1)
fingertip_radius_m: 0.006      # R_f of eq. (2)
max_deformation_m: 0.1         # a deeper deformation is rejected, not turned into a force

# Deformation x: paper (eq. 2 as printed, x = R_f + D_o - T_x), paper_radial
# (x = R_f + D_o - |T_p|, exact for a sphere), exact (overlap from the collision stage).
mode: exact
paper_axis: +x                 # object axis that points to the fingertip (mode paper only)

max_step_s: 0.05               # a longer step between two samples of a contact restarts its history
max_friction_angle_deg: 85.0   # theta is capped here so that F = f / cos(theta) stays finite

friction:
  mu: 0.55                     # mu_j of eq. (7)-(8) for every contact without an override
  links: {}                    # per hand link, e.g. {thumb_tip: 0.6}
  objects: {}                  # per object, e.g. {cylinder: 0.4}
  pairs: []                    # per link/object pair, e.g. [{link: thumb_tip, object: cylinder, mu: 0.5}]
