# Reference topology "direct": classic direct teleoperation, no virtual environment. The
# operator's glove on the ground, the robot (vdr-robot) in space; every command crosses the link up,
# and what the operator perceives crosses it down: the robot's own measured contact forces and grasp
# status (vdr-robot --operator-feedback publishes ContactForces and GraspStatus derived from its
# contacts, docs/robot.md), so the glove's closed-loop operator model runs unchanged and acts on what
# the robot did a round trip ago. No VE service may run beside it: they would take the robot's
# ContactForces as their own.
#
# The glove is the closed-loop operator model (deploy/glove/operator_cylinder.yaml,
# docs/operator_model.md); it ends the deployment once it has perceived the feedback of its last
# command. Stream topics use the `stream` class. The link comes from VDR_LINK in the launcher's
# environment (docs/space_link.md):
#   VDR_LINK=moon build/<dir>/bin/vdr-launch run deploy/deployments/direct.yaml --domain 42 &
#   VDR_SEGMENT=ground VDR_LINK=moon build/<dir>/bin/vdr-monitor --domain 42 --until-quiet 5
# The glove waits for two HandCommand readers: the robot and one more (the monitor above, or a
# test's reader), then for the robot's feedback writers.
name: direct
domain: 0
services:
  - name: robot
    program: vdr-robot
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/robot.yaml", "--qos", "stream", "--report-period", "0",
           "--operator-feedback"]
    segment: space

  # Discovery crosses the link too (several round trips at 3.5 s one way): a generous wait.
  - name: glove
    program: vdr-glove
    args: ["--source", "operator", "--operator", "${VDR_DEPLOY}/glove/operator_cylinder.yaml",
           "--rate", "100", "--qos", "stream", "--wait-readers", "2", "--wait-timeout", "120",
           "--report-period", "0"]
    segment: ground
    exit_ends_deployment: true
