# The grasp deployment (deploy/deployments/grasp.yaml: the paper's section 7.2 side grasp of the
# cylinder through glove, kinematics, collision, force and grasp) with the viewer: vdr-viz on the
# ground segment, next to the operator, serving the web page and the Foxglove WebSocket protocol
# on http://127.0.0.1:8080/ (docs/viz.md).
#
# Run from the build tree, then open http://127.0.0.1:8080/ in a browser, or connect Foxglove
# Studio to ws://127.0.0.1:8080:
#   build/<dir>/bin/vdr-launch run deploy/deployments/viz.yaml --domain 42
# The viewer's port and address are the variables VDR_VIZ_PORT (default 8080; 0: any free one,
# printed in viz.log) and VDR_VIZ_BIND (default 127.0.0.1; 0.0.0.0 for every interface), from
# `--set` or the environment:
#   build/<dir>/bin/vdr-launch run deploy/deployments/viz.yaml --domain 42 --set VDR_VIZ_PORT=8090
# On any other address than 127.0.0.1, give the viewer a token: vdr-viz reads VDR_VIZ_TOKEN from
# the environment the launcher passes on (not an argument: arguments show in `ps`), then open
# http://<host>:8080/?token=<token> (docs/viz.md, "Security"):
#   VDR_VIZ_TOKEN=$(openssl rand -hex 16) VDR_VIZ_BIND=0.0.0.0 build/<dir>/bin/vdr-launch run ...
#
# vdr-viz's HandCommand reader is the second reader the glove waits for (--wait-readers 2), so the
# scenario starts as soon as the viewer is up; like in grasp.yaml, the glove's exit ends the
# deployment. vdr-viz starts first: a page opened early sees the whole grasp.
name: viz
domain: 0
services:
  - name: viz
    program: vdr-viz
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--model", "${VDR_MODELS}/vdr_hand.urdf",
           "--port", "${VDR_VIZ_PORT:-8080}", "--bind", "${VDR_VIZ_BIND:-127.0.0.1}"]
    segment: ground

  - name: grasp
    program: vdr-grasp
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/grasp.yaml", "--qos", "lockstep"]
    segment: space

  - name: force
    program: vdr-force
    args: ["--object", "${VDR_MODELS}/cylinder.urdf", "--config", "${VDR_DEPLOY}/config/force.yaml",
           "--qos", "lockstep"]
    segment: space

  - name: collision
    program: vdr-collision
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--qos", "lockstep"]
    segment: space

  - name: kinematics
    program: vdr-kinematics
    args: ["--model", "${VDR_MODELS}/vdr_hand.urdf", "--qos", "lockstep", "--report-period", "0"]
    segment: space

  - name: glove
    program: vdr-glove
    args: ["--source", "scenario", "--scenario", "${VDR_DEPLOY}/glove/scenario_cylinder.yaml",
           "--rate", "100", "--qos", "lockstep", "--wait-readers", "2", "--wait-timeout", "30",
           "--report-period", "0"]
    segment: ground
    exit_ends_deployment: true
