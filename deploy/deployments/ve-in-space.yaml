# Reference topology "ve-in-space" of the space-link experiment (docs/experiments.md): the
# operator's glove on the ground, the virtual environment (kinematics, collision, force, grasp) in
# space, beside the robot. (Until the robot existed this was "direct"; direct.yaml is now the
# classic direct teleoperation of the real robot, with no VE: docs/robot.md.) Every command
# crosses the link up and every piece of feedback the operator perceives (ContactForces,
# GraspStatus) crosses it down: the operator acts on what happened a round trip ago.
#
# The glove is the closed-loop operator model (deploy/glove/operator_cylinder.yaml,
# docs/operator_model.md); it ends the deployment once it has perceived the feedback of its last
# command. The stream topics use the `stream` class (best effort, newest sample only): under a
# delay, lockstep's reliable keep-all delivery would measure repairs and queues, not the control
# loop. The link comes from VDR_LINK in the launcher's environment, which every service inherits
# (docs/space_link.md):
#   VDR_LINK=custom:delay=0.5,jitter=0.02,loss=0.01 \
#     build/<dir>/bin/vdr-launch run deploy/deployments/ve-in-space.yaml --domain 42 &
#   VDR_SEGMENT=space VDR_LINK=custom:delay=0.5,jitter=0.02,loss=0.01 \
#     build/<dir>/bin/vdr-monitor --domain 42 --until-quiet 5
# The glove waits for two HandCommand readers: kinematics and one more (the monitor above, or the
# recorder of vdr-experiment, which runs this file for every delay).
# The stages come back from a crash or a kill (restart: on-failure), the grasp service from its
# checkpoint in the run directory (--state-file, docs/grasp.md): `vdr-experiment --chaos N` kills
# them at random during the carry (docs/experiments.md, "Chaos"). The glove does not restart:
# the closed-loop operator model cannot resume, and its exit ends the deployment.
name: ve-in-space
domain: 0
services:
  - name: grasp
    program: vdr-grasp
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/grasp.yaml", "--qos", "stream",
           "--state-file", "${VDR_RUN_DIR}/grasp-state.json"]
    segment: space
    restart: on-failure

  - name: force
    program: vdr-force
    args: ["--object", "${VDR_MODELS}/cylinder.urdf", "--config", "${VDR_DEPLOY}/config/force.yaml",
           "--qos", "stream"]
    segment: space
    restart: on-failure

  - name: collision
    program: vdr-collision
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--qos", "stream"]
    segment: space
    restart: on-failure

  - name: kinematics
    program: vdr-kinematics
    args: ["--model", "${VDR_MODELS}/vdr_hand.urdf", "--qos", "stream", "--report-period", "0"]
    segment: space
    restart: on-failure

  # Discovery crosses the link too (several round trips at 3.5 s one way): a generous wait.
  - name: glove
    program: vdr-glove
    args: ["--source", "operator", "--operator", "${VDR_DEPLOY}/glove/operator_cylinder.yaml",
           "--rate", "100", "--qos", "stream", "--wait-readers", "2", "--wait-timeout", "120",
           "--report-period", "0"]
    segment: ground
    exit_ends_deployment: true
