# The section 7.2 experiment of grasp.yaml with the four stages composed into one process, as a
# ROS 2 component container hosts nodes: vdr-compose runs kinematics, collision, force and grasp,
# one thread and one DDS participant each, with exactly the arguments they have in grasp.yaml.
# Between them Fast DDS delivers intraprocess (no serialisation, no socket); tools outside see the
# same topics and endpoints as with separate processes (docs/performance.md, "Composition").
#
#   build/<dir>/bin/vdr-launch run deploy/deployments/grasp-composed.yaml --domain 42 &
#   build/<dir>/bin/vdr-monitor --demo --domain 42 --until-quiet 2
#
# pass_domain is off for the container: the launcher's --domain would reach its last stage only.
# Every stage takes the domain from $VDR_DOMAIN, which the launcher sets for each service.
name: grasp-composed
domain: 0
services:
  - name: stages
    program: vdr-compose
    args: ["grasp", "--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/grasp.yaml", "--qos", "lockstep",
           "+", "force", "--object", "${VDR_MODELS}/cylinder.urdf", "--config", "${VDR_DEPLOY}/config/force.yaml",
           "--qos", "lockstep",
           "+", "collision", "--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--qos", "lockstep",
           "+", "kinematics", "--model", "${VDR_MODELS}/vdr_hand.urdf", "--qos", "lockstep", "--report-period", "0"]
    segment: space
    pass_domain: false

  - name: glove
    program: vdr-glove
    args: ["--source", "scenario", "--scenario", "${VDR_DEPLOY}/glove/scenario_cylinder.yaml",
           "--rate", "100", "--qos", "lockstep", "--wait-readers", "2", "--wait-timeout", "30",
           "--report-period", "0"]
    segment: ground
    exit_ends_deployment: true
