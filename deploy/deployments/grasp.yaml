# The paper's section 7.2 experiment: the scripted side grasp of the cylinder on the table
# (deploy/glove/scenario_cylinder.yaml) through every stage of the pipeline as a separate
# process: glove -> kinematics -> collision -> force -> grasp, with the grasp service's
# ObjectState fed back to collision (docs/experiments_grasp.md).
#
# Run from the build tree (the demo, `deploy/vdr demo`, adds vdr-monitor, which is the second
# HandCommand reader the glove waits for):
#   build/<dir>/bin/vdr-launch run deploy/deployments/grasp.yaml --domain 42 &
#   build/<dir>/bin/vdr-monitor --demo --domain 42 --until-quiet 2
#
# Every stream topic is lockstep (reliable, keep all, transient local): each stage processes
# every glove sample in order, so a run gives the same grasp events and object poses every time,
# and a stage that matches late still gets every sample. Consumers start first; the glove starts
# publishing only once kinematics and one more reader (the monitor, or the integration test's
# reader, which waits until every stage's writer is up) have matched HandCommand.
#
# A stage that dies is started again within a second (restart: on-failure); the glove resumes the
# scenario on its timeline with the sample numbers going on (--state-file), the grasp service
# resumes the object's parent frame, pose, segment and event count from its checkpoint in
# the run directory (docs/grasp.md, "Surviving a restart"; docs/reliability.md).
name: grasp
domain: 0
services:
  - name: grasp
    program: vdr-grasp
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/grasp.yaml", "--qos", "lockstep",
           "--state-file", "${VDR_RUN_DIR}/grasp-state.json"]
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
           "--report-period", "0", "--state-file", "${VDR_RUN_DIR}/glove-progress"]
    segment: ground
    exit_ends_deployment: true
    restart: on-failure
