# The section 7.2 grasp (deploy/deployments/grasp.yaml) with the VDR four-finger hand: a
# ROS-style description package (deploy/models/vdr_four_finger_description: package:// mesh
# URIs, collision meshes with open edges, palm base_link, 16 actuated joints) and the scripted
# grasp of the cylinder found for it (deploy/glove/scenario_cylinder_four_finger.yaml). Every
# stage a process of its own, lockstep QoS, as grasp.yaml; docs/hand_model.md, "The four-finger
# hand".
#
# Run from the build tree:
#   build/<dir>/bin/vdr-launch run deploy/deployments/grasp-four-finger.yaml --domain 43 &
#   build/<dir>/bin/vdr-monitor --demo --domain 43 --until-quiet 2 \
#       --hand deploy/models/vdr_four_finger_description/urdf/vdr_four_finger.urdf
#
# The hand reaches every service: the scene's hand (vdr-collision, vdr-grasp), --model
# (vdr-kinematics), --hand (vdr-force, vdr-glove). Its description, urdf/vdr_four_finger.hand.yaml,
# gives vdr-grasp its palm (base_link), vdr-force its fingertips and their pushing axes,
# vdr-collision its contact links; vdr-glove checks every joint of the scenario against the hand.
name: grasp-four-finger
domain: 0
services:
  - name: grasp
    program: vdr-grasp
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table_four_finger.yaml",
           "--models-dir", "${VDR_MODELS}", "--config", "${VDR_DEPLOY}/config/grasp.yaml",
           "--qos", "lockstep", "--state-file", "${VDR_RUN_DIR}/grasp-state.json"]
    segment: space
    restart: on-failure

  - name: force
    program: vdr-force
    args: ["--object", "${VDR_MODELS}/cylinder.urdf", "--config", "${VDR_DEPLOY}/config/force.yaml",
           "--hand", "${VDR_MODELS}/vdr_four_finger_description/urdf/vdr_four_finger.urdf",
           "--qos", "lockstep"]
    segment: space
    restart: on-failure

  - name: collision
    program: vdr-collision
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table_four_finger.yaml",
           "--models-dir", "${VDR_MODELS}", "--qos", "lockstep"]
    segment: space
    restart: on-failure

  - name: kinematics
    program: vdr-kinematics
    args: ["--model", "${VDR_MODELS}/vdr_four_finger_description/urdf/vdr_four_finger.urdf",
           "--qos", "lockstep", "--report-period", "0"]
    segment: space
    restart: on-failure

  - name: glove
    program: vdr-glove
    args: ["--source", "scenario", "--scenario", "${VDR_DEPLOY}/glove/scenario_cylinder_four_finger.yaml",
           "--rate", "100", "--qos", "lockstep", "--wait-readers", "2", "--wait-timeout", "30",
           "--hand", "${VDR_MODELS}/vdr_four_finger_description/urdf/vdr_four_finger.urdf",
           "--report-period", "0", "--state-file", "${VDR_RUN_DIR}/glove-progress"]
    segment: ground
    exit_ends_deployment: true
    restart: on-failure
