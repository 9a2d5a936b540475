# The section 7.2 grasp (grasp.yaml) on two machines: the operator's ground station runs the glove
# and a monitor, the robot's computer in space runs kinematics, collision, force and grasp. No
# multicast crosses between them: each host runs a Fast DDS discovery server, and every participant
# is a client of both (redundant servers; docs/deployment.md walks through it).
#
# On the ground station (192.168.10.1) and on the robot's computer (192.168.10.2), from the
# repository root, one command each (either may start first):
#   build/<dir>/bin/vdr-launch run deploy/deployments/grasp-two-hosts.yaml --host ground
#   build/<dir>/bin/vdr-launch run deploy/deployments/grasp-two-hosts.yaml --host space
# Change the addresses to the machines' own. With the space link: add --link moon on both.
name: grasp-two-hosts
domain: 42
discovery: server
hosts:
  - name: ground
    address: 192.168.10.1
    segment: ground
    discovery_server: {port: 11811}
  - name: space
    address: 192.168.10.2
    segment: space
    discovery_server: {port: 11811}
services:
  - name: grasp
    host: space
    program: vdr-grasp
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--config", "${VDR_DEPLOY}/config/grasp.yaml", "--qos", "lockstep",
           "--state-file", "${VDR_RUN_DIR}/grasp-state.json"]
    restart: on-failure

  - name: force
    host: space
    program: vdr-force
    args: ["--object", "${VDR_MODELS}/cylinder.urdf", "--config", "${VDR_DEPLOY}/config/force.yaml",
           "--qos", "lockstep"]
    restart: on-failure

  - name: collision
    host: space
    program: vdr-collision
    args: ["--scene", "${VDR_DEPLOY}/scenes/cylinder_on_table.yaml", "--models-dir", "${VDR_MODELS}",
           "--qos", "lockstep"]
    restart: on-failure

  - name: kinematics
    host: space
    program: vdr-kinematics
    args: ["--model", "${VDR_MODELS}/vdr_hand.urdf", "--qos", "lockstep", "--report-period", "0"]
    restart: on-failure

  # The second HandCommand reader the glove waits for, and the operator's view of the run.
  - name: monitor
    host: ground
    program: vdr-monitor
    args: ["--demo"]
    critical: false

  - name: glove
    host: ground
    program: vdr-glove
    args: ["--source", "scenario", "--scenario", "${VDR_DEPLOY}/glove/scenario_cylinder.yaml",
           "--rate", "100", "--qos", "lockstep", "--wait-readers", "2", "--wait-timeout", "60",
           "--report-period", "0", "--state-file", "${VDR_RUN_DIR}/glove-progress"]
    start_after_s: 1
    exit_ends_deployment: true
    restart: on-failure
