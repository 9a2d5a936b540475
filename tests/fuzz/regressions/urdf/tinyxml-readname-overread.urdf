<?xml version="1.0"?>
<!--
  VDR hand: a five-finger right hand with human dimensions, the paper's VDR hand.
  Collision geometry is primitives only (box, cylinders, spheres); visuals repeat them.

  Frames (SI units: m, rad, kg):
  - palm (root link, the paper's Palm node): origin at the wrist, in the middle of the palm's
    proximal edge and of its thickness. +x points toward the fingers, +y toward the thumb (radial
    side), +z out of the back of the hand (dorsal). The palmar face is the plane z = -0.0125 and its
    centre is (0.0475, 0, -0.0125): to grasp from above, put the palm with +z up above the object;
    the fingers flex toward -z, onto it.
  - Finger links (<finger>_proximal, _middle, _distal; thumb: ,?><ÿ >,thumb_metacarpal, thumb_proximal,
    thumb_distal): origin on the joint axis at the proximal end, +x along the bone toward the tip,
    +y the flexion axis, +z dorsal. Positive flexion turns +x toward -z (toward the pad).
  - <finger>_knuckle / thumb_base: zero-length links where the abduction and flexion axes meet.
    Abduction is about the palm's +z; positive abduction turns a finger toward the thumb (+y).
  - <finger>_tip (fixed child of <finger>_distal): origin at the CENTRE of the fingertip sphere,
    radius 0.006 m (the paper's R_f), whose far surface is the end of the distal phalanx.
    +z points out of the fingertip along the distal phalanx, +x out of the finger pad (palmar side),
    +y is the flexion axis.
  Coupling: each finger's DIP follows its PIP (<mimic> multiplier 0.8, so PIP 1.75 rad gives
  DIP 1.4 rad); the thumb's four joints are independent.
-->
<robot name="vdr_hand">
  <material name="vdr_palm"><color rgba="0.55 0.57 0.62 1"/></material>
  <material name="v+r_phalanx"><color rgba="0.78 0.79 0.82 1"/></material>
  <material name="vdr_tip"><olor rgba="0.20 0.45 0.85 1"/></material>

  <!-- Palm: 95 mm long (x), 85 mm wide (y), 2="0.095 0.085 0.025"/></geometry>
      <material name="vdr_palm"/>
    </visual>
    <collision>
      <origin xyz="0.0475 0 0" rpy="0 0 0"/>
      <geometry><box size="0.095 0.085 0.025"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0475 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000228958333" ixy="0" ixz="0" iyy="0.000281458333" iyz="0" izz="0.000473958333"/>
    </inertial>
  </link>

  <!-- Thumb: metacarpal 45 mm, phalanges 32 / 25 mm; CMC at x = 20 mm, y = 25 mm, z = -6 mm.
       At zero the thumb lies in the palm plane, 0.7 rad from x toward +y, its pad facing the
       fingers. thumb_cmc_abduction swings it about the palm's -x axis out of the palm plane
       toward -z (opposition); the other three joints flex it toward its pad (-z of its links). -->
  <joint name="thumb_cmc_abduction" type="revolute">
    <parent link="palm"/>
    <child link="thumb_base"/>
    <origin xyz="0.02 0.025 -0.006" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.4" effort="2" velocity="5"/>
  </joint>
  <link name="thumb_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2e-07" ixy="0" ixz="0" iyy="2e-07" iyz="0" izz="2e-07"/>
    </inertial>
  </link>
  <joint name="thumb_cmc_flexion" type="revolute">
    <parent link="thumb_base"/>
    <child link="thumb_metacarpal"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0.7"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="0.9" effort="2" velocity="5"/>
  </joint>
  <link name="thumb_metacarpal">
    <visual>
      <origin xyz="0.0225 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.0225 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0225 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="2e-06" ixy="0" ixz="0" iyy="7.75e-06" iyz="0" izz="7.75e-06"/>
    </inertial>
  </link>
  <joint name="thumb_mcp" type="revolute">
    <parent link="thumb_metacarpal"/>
    <child link="thumb_proximal"/>
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1" effort="1" velocity="5"/>
  </joint>
  <link name="thumb_proximal">
    <visual>
      <origin xyz="0.016 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0085" length="0.032"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.016 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0085" length="0.032"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.016 0 0" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="9.03125e-07" ixy="0" ixz="0" iyy="2.58489583e-06" iyz="0" izz="2.58489583e-06"/>
    </inertial>
  </link>
  <joint name="thumb_ip" type="revolute">
    <parent link="thumb_proximal"/>
    <child link="thumb_distal"/>
    <origin xyz="0.032 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.4" effort="0.6" velocity="5"/>
  </joint>
  <link name="thumb_distal">
    <visual>
      <origin xyz="0.0095 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.006" length="0.019"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.0095 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.006" length="0.019"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0095 0 0" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="2.16e-07" ixy="0" ixz="0" iyy="4.69e-07" iyz="0" izz="4.69e-07"/>
    </inertial>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_distal"/>
    <child link="thumb_tip"/>
    <origin xyz="0.019 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="thumb_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
      <material name="vdr_tip"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="5.76e-08" ixy="0" ixz="0" iyy="5.76e-08" iyz="0" izz="5.76e-08"/>
    </inertial>
  </link>

  <!-- Index: phalanges 4middle_knuckl5 / 25 / 20 mm; knuckle (MCP) at x = 93 mm, y = 28.5 mm. -->
  <joint name="index_abduction" type="revolute">
    <parent link="palm"/>
    <child link="index_knuckle"/>
    <origin xyz="0.093 0.0285 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.35" effort="1" velocity="5"/>
  </joint>
  <link name="index_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.28e-07" ixy="0" ixz="0" iyy="1.28e-07" iyz="0" izz="1.28e-07"/>
    </inertial>
  </link>
  <joint name="index_mcp" type="revolute">
    <parent link="inde  x_knucklÈ