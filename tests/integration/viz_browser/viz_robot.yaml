# The predictive display (docs/viz.md, "Predictive display"): the paper's section 7.2 grasp in the
# virtual environment (VE: glove, kinematics, collision, force, grasp) on the ground beside the
# operator, with vdr-viz; vdr-robot in the space segment follows the commands a one-way delay later,
# and its telemetry comes back another one-way delay later: the viewer draws the VE's hand and
# cylinder solid and the robot's as a translucent ghost, a round trip behind. The link comes from
# `--link` (or VDR_LINK), e.g. 0.5 s each way:
#   build/<dir>/bin/vdr-launch run tests/integration/viz_browser/viz_robot.yaml --domain 42 \
#     --link custom:delay=0.5
# then open http://127.0.0.1:8080/ (VDR_VIZ_PORT, VDR_VIZ_BIND and VDR_VIZ_TOKEN as in
# deploy/deployments/viz.yaml). viz_ghost_test.mjs runs it on a domain and a port of its own.
#
# The glove waits for four HandCommand readers: kinematics, vdr-viz, vdr-robot (across the link)
# and one more, started once you watch: the test's vdr-monitor, or by hand
#   build/<dir>/bin/vdr-monitor --domain 42 --until-quiet 2
# Its exit ends nothing: the robot holds its last pose, the viewer stays up with the ghost where
# the robot stopped, until the deployment is stopped (Ctrl-C, SIGTERM). Stream topics use the
# `stream` class, as across a real link (docs/qos.md).
name: viz-robot
domain: 0
services:
  - name: viz
    program: vdr-viz
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--model", "${VDR_MODELS}/vdr_hand.urdf",
           "--port", "${VDR_VIZ_PORT:-8080}", "--bind", "${VDR_VIZ_BIND:-127.0.0.1}"]
    segment: ground

  - name: robot
    program: vdr-robot
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/robot.yaml", "--qos", "stream", "--report-period", "0"]
    segment: space

  - name: grasp
    program: vdr-grasp
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/grasp.yaml", "--qos", "stream"]
    segment: ground

  - name: force
    program: vdr-force
    args: ["--object", "${VDR_MODELS}/cylinder.urdf", "--config", "${VDR_DEPLOY}/config/force.yaml",
           "--qos", "stream"]
    segment: ground

  - name: collision
    program: vdr-collision
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--qos", "stream"]
    segment: ground

  - name: kinematics
    program: vdr-kinematics
    args: ["--model", "${VDR_MODELS}/vdr_hand.urdf", "--qos", "stream", "--report-period", "0"]
    segment: ground

  - name: glove
    program: vdr-glove
    args: ["--source", "scenario", "--scenario", "${VDR_DEPLOY}/glove/scenario_cylinder.yaml",
           "--rate", "100", "--qos", "stream", "--wait-readers", "4", "--wait-timeout", "60",
           "--report-period", "0"]
    segment: ground
    critical: false
