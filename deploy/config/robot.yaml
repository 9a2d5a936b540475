# The robot across the link (vdr-robot, docs/robot.md): its physics, its safety gate, its
# rates. Every key is optional (absent keys keep these defaults); unknown keys are refused.

physics:                        # the MuJoCo world (common/robot, RobotSim)
  timestep_s: 0.001             # physics step, s: 1 kHz; finer is allowed (down to 1e-5)
  gravity_m_s2: 9.81
  friction: 0.55                # sliding friction of every contact: the force stage's mu
  joint_kp: 100.0               # position actuators, N m/rad
  joint_kv: 1.0                 # damping of the actuated joints, N m s/rad
  joint_armature: 0.001         # rotor inertia of every joint, kg m^2
  default_link_mass_kg: 0.01    # a hand link without a URDF mass
  wrist_time_constant_s: 0.01   # the weld of the hand's base to the commanded wrist pose, s

safety:                         # the command gate (common/robot, CommandGate)
  max_joint_speed_rad_s: 3.0    # each joint target moves at most this fast
  max_wrist_speed_m_s: 0.5      # the wrist target's translation
  max_wrist_turn_rad_s: 3.0     # the wrist target's rotation
  lifespan_s: 2.0               # a command older than this on arrival is refused (Moon: 1.28 s)
  deadline_s: 0.1               # no accepted command for this long: hold the last targets
  # A joint target at most this far beyond a limit is clamped onto it, further out refused, rad.
  # The operator model closes up to closure 1.2 (deploy/glove/operator_cylinder.yaml), which asks
  # the thumb IP 0.196 rad beyond its 1.4 rad limit; the VE's kinematics clamps it there.
  joint_limit_margin_rad: 0.25
  # Each command is played out at its source stamp plus the smallest delay seen plus this much,
  # the motion interpolated between commands: the link's jitter (Moon: +-20 ms, docs/space_link.md)
  # does not reach the hand. Executed on arrival, the Moon link's jittered commands shook the
  # cylinder in the grasp: put down 5.6 mm from the VE's, 3.8 mm without jitter. Below deadline_s.
  playout_delay_s: 0.05

home:                           # where the hand waits for the first command, joints at zero
  wrist_position_m: [0.0, 0.0, 0.5]   # the palm in the world, m: clear of the scene
  wrist_rpy_rad: [0.0, 0.0, 0.0]      # URDF roll, pitch, yaw, rad

telemetry:
  rate_hz: 100.0                # RobotState samples per second

feedback:                       # --operator-feedback only (the direct topology)
  attach_min_links: 2           # attached once this many hand links push the object ...
  attach_force_n: 0.5           # ... each with at least this normal force, N
  release_force_n: 0.1          # released once fewer push it with this much, N
