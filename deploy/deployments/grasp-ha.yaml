# The section 7.2 grasp (deployments/grasp.yaml) with a hot standby of the grasp service: a second
# vdr-grasp beside the primary computes the same state from the same inputs, writes ObjectState with
# a lower ownership strength and holds its GraspEvents and GraspStatus back. When the primary dies,
# its writers' liveliness (MANUAL_BY_TOPIC, 250 ms lease) runs out: every ObjectState reader takes
# the standby's samples, and the standby publishes the events the primary never did and carries on
# as the primary (docs/grasp.md, "Hot standby"). The cylinder stays on the palm through it.
#
#   build/<dir>/bin/vdr-launch run deploy/deployments/grasp-ha.yaml --domain 42 &
#   build/<dir>/bin/vdr-monitor --demo --domain 42 --until-quiet 2
#   kill -9 <pid of grasp from `vdr-launch status`>      # mid-carry: grasp-standby takes over
#
# The primary is not critical and is not restarted: a primary started again next to a standby that
# took over would publish the same events a second time. Start a new standby instead.
name: grasp-ha
domain: 0
services:
  - name: grasp
    program: vdr-grasp
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/grasp.yaml", "--qos", "lockstep",
           "--state-file", "${VDR_RUN_DIR}/grasp-state.json"]
    segment: space
    critical: false

  - name: grasp-standby
    program: vdr-grasp
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/grasp.yaml", "--qos", "lockstep", "--standby",
           "--state-file", "${VDR_RUN_DIR}/grasp-standby-state.json"]
    segment: space
    restart: on-failure

  - name: force
    program: vdr-force
    args: ["--object", "${VDR_MODELS}/cylinder.urdf", "--config", "${VDR_DEPLOY}/config/force.yaml",
           "--qos", "lockstep"]
    segment: space
    restart: on-failure

  - name: collision
    program: vdr-collision
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--qos", "lockstep"]
    segment: space
    restart: on-failure

  - name: kinematics
    program: vdr-kinematics
    args: ["--model", "${VDR_MODELS}/vdr_hand.urdf", "--qos", "lockstep", "--report-period", "0"]
    segment: space
    restart: on-failure

  - name: glove
    program: vdr-glove
    args: ["--source", "scenario", "--scenario", "${VDR_DEPLOY}/glove/scenario_cylinder.yaml",
           "--rate", "100", "--qos", "lockstep", "--wait-readers", "2", "--wait-timeout", "30",
           "--report-period", "0"]
    segment: ground
    exit_ends_deployment: true
