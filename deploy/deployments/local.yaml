# Reference topology "local" of the space-link experiment (docs/experiments.md), the paper's idea:
# the whole virtual environment (glove, kinematics, collision, force, grasp) runs on the ground
# beside the operator, who grasps the virtual object with undelayed feedback; only the commands
# travel to the robot in space, which receives them a one-way delay later.
#
# The robot is `robot`, vdr-robot in the space segment (docs/robot.md): the same hand and scene in
# its own physics (MuJoCo), every command checked by its gate and acknowledged (CommandAck), its
# measurements on RobotState. Its topics are its own: the VE's services never read them
# (docs/topics.md, "Separate topics, not partitions"). It is not critical and not restarted: a
# restarted robot would begin with the object back at its start. Beside it `space-monitor`, a
# vdr-monitor in the space segment, measures what arrives there (space-monitor.json in the run
# directory: vdr-experiment's command latency in space).
#
# The glove is the closed-loop operator model (deploy/glove/operator_cylinder.yaml,
# docs/operator_model.md); it ends the deployment once it has perceived the feedback of its last
# command. Stream topics use the `stream` class. The link comes from VDR_LINK in the launcher's
# environment (docs/space_link.md):
#   VDR_LINK=custom:delay=0.5,jitter=0.02,loss=0.01 \
#     build/<dir>/bin/vdr-launch run deploy/deployments/local.yaml --domain 42 &
#   VDR_SEGMENT=ground VDR_LINK=custom:delay=0.5,jitter=0.02,loss=0.01 \
#     build/<dir>/bin/vdr-monitor --domain 42 --until-quiet 5
# The glove waits for four HandCommand readers: kinematics, the robot, the space monitor and one
# more (the monitor above, or the recorder of vdr-experiment, which runs this file for every delay).
# The stages come back from a crash or a kill (restart: on-failure), the grasp service from its
# checkpoint in the run directory (--state-file, docs/grasp.md): `vdr-experiment --chaos N` kills
# them at random during the carry (docs/experiments.md, "Chaos"). The glove does not restart:
# the closed-loop operator model cannot resume, and its exit ends the deployment.
name: local
domain: 0
services:
  - name: grasp
    program: vdr-grasp
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/grasp.yaml", "--qos", "stream",
           "--state-file", "${VDR_RUN_DIR}/grasp-state.json"]
    segment: ground
    restart: on-failure

  - name: force
    program: vdr-force
    args: ["--object", "${VDR_MODELS}/cylinder.urdf", "--config", "${VDR_DEPLOY}/config/force.yaml",
           "--qos", "stream"]
    segment: ground
    restart: on-failure

  - name: collision
    program: vdr-collision
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--qos", "stream"]
    segment: ground
    restart: on-failure

  - name: kinematics
    program: vdr-kinematics
    args: ["--model", "${VDR_MODELS}/vdr_hand.urdf", "--qos", "stream", "--report-period", "0"]
    segment: ground
    restart: on-failure

  - name: robot
    program: vdr-robot
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/robot.yaml", "--qos", "stream", "--report-period", "0"]
    segment: space
    critical: false

  - name: space-monitor
    program: vdr-monitor
    args: ["--source-id", "space-monitor", "--interval", "5", "--json",
           "${VDR_RUN_DIR}/space-monitor.json"]
    segment: space
    critical: false

  - name: glove
    program: vdr-glove
    args: ["--source", "operator", "--operator", "${VDR_DEPLOY}/glove/operator_cylinder.yaml",
           "--rate", "100", "--qos", "stream", "--wait-readers", "4", "--wait-timeout", "120",
           "--report-period", "0"]
    segment: ground
    exit_ends_deployment: true
