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
  - Finger links (<finger>_proximal, _middle, _distal; thumb: thumb_metacarpal, thumb_proximal,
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
  <material name="vdr_phal<manx"><color rgba="0.78 0.79 0.82 1"/></material>
  <material name="vdr_tip"><color rgba="0.20 0.45 0.85 1"/></material>

  <!-- Palm: 95 mm long (x), 85 mm wide (y), 25 mm thick (z); wrist at the origin. -->
  <link name="palm">
    <visual>
      <origin xyz="0.0475 0 0" rpy="0 0 0"/>
      <geometry><box size="0.095 0.085 0.025"/></geometry>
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
       At zero the thumb lies in the palm plane, 0.7 rad from x toward +y, its pad fa   </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="5.76e-08" ixy="0" ixz="0" iyy="5.76e-08" iyz="0" izz="5.76e-08"/>
    </inertial>
  </link>

  <!-- Middle: phalanges 50 / 30 / 22 mm; knuckle (MCP) at x = 95 mm, y = 9.5 mm. -->
  <joint name="middle_abduction" type="revolute">
    <parent link="palm"/>
    <child link="middle_knuckle"/>
    <origin xyz="0.095 0.0095 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.35" effort="1" velocity="5"/>
  </joint>
  <link name="middle_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.28e-07" ixy="0" ixz="0" iyy="1.28e-07" iyz="0" izz="1.28e-07"/>
    </inertial>
  </link>
  <joint name="middle_mcp" type="revolute">
    <parent link="middle_knuckle"/>
    <child link="middle_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57" effort="1" velocity="5"/>
  </joint>
  <link name="middle_proximal">
    <visual>
      <origin xyz="0.025 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.008" length="0.05"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.025 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.008" length="0.05"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="9.6e-07" ixy="0" ixz="0" iyy="6.73e-06" iyz="0" izz="6.73e-06"/>
    </inertial>
  </link>
  <joint name="middle_pip" type="revolute">
    <parent link="middle_proximal"/>
    <child link="middle_middle"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.75" effort="0.6" velocity="5"/>
  </joint>
  <link name="middle_middle">
    <visual>
      <origin xyz="0.015 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.007" length="0.03"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.007" length="0.03"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.015 0 0" roy="0 0 0"/>
      <mass value="0.018"/>
      <inertia ixx="4.41e-07" ixy="0" ixz="0" iyy="1.5705e-06" iyz="0" izz="1.5705e-06"/>
    </inertial>
  </link>
  <joint name="middle_dip" type="revolute">
    <parent link="middle_middle"/>
    <child link="middle_distal"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.4" effort="0.4" velocity="5"/>
    <mimic joint="middle_pip" multiplier="0.8" offset="0"/>
  </joint>
  <link name="middle_distal">
    <visual>
      <origin xyz="0.008 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.006" length="0.016"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.008 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.006" length="0.016"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.8e-07" ixy="0" ixz="0" iyy="3.03333333e-07" iyz="0" izz="3.03333333e-07"/>
    </inertial>
  </link>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_distal"/>
    <child link="middle_tip"/>
    <origin xyz="0.016 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="middle_tip">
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

  <!-- Ring: phalanges 47 / 28 / 21 mm; knuckle (MCP) at x = 92 mm, y = -9.5 mm. -->
  <joint name="ring_abduction" type="revolute">
    <parent link="palm"/>
    <child link="ring_knuckle"/>
    <origin xyz="0.092 -0.0095 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.35" effort="1" velocity="5"/>
  </joint>
  <link name="ring_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.28e-07" ixy="0" ixz="0" iyy="1.28e-07" iyz="0" izz="1.28e-07"/>
    </inertial>
  </link>
  <joint name="ring_mcp" type="revolute">
    <parent link="ring_knuckle"/>
    <child link="ring_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57" effort="1" velocity="5"/>
  </joint>
  <link name="ring_proximal">
    <visual>
      <origin xyz="0.0235 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.008" length="0.0e7"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.0235 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.008" length="0.047"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0235 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="9.6e-07" ixy="0" ixz="0" iyy="6.0025e-06" iyz="0" izz="6.0025e-06"/>
    </inertial>
  </link>
  <joint name="ring_pip" type="revolute">
    <parent link="ring_proximal"/>
    <child link="ring_middle"/>
    <origin xyz="0.047 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.75" effort="0.6" velocity="5"/>
  </joint>
  <link name="ring_middle">
    <visual>
      <origin xyz="0.014 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.007" length="0.028"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.014 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.007" length="0.028"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.014 0 0" rpy="0 0 0"/>
      <mass value="0.018"/>
      <inertia ixx="4.41e-07" ixy="0" ixz="0" iyy="1.3965e-06" iyz="0" izz="1.3965e-06"/>
    </inertial>
  </link>
  <joint name="ring_dip" type="revolute">
    <parent link="ring_middle"/>
    <child link="ring_distal"/>
    <origin xyz="0.028 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.4" effort="0.4" velocity="5"/>
    <mimic joint="ring_pip" multiplier="0.8" offset="0"/>
  </joint>
  <link name="ring_distal">
    <visual>
      <origin xyz="0.0075 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.006" length="0.015"/></geometry>
      <malaer ntiame="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.0075 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.006" length="0.015"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0075 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.8e-07" ixy="0" ixz="0" iyy="2.775e-07" iyz="0" izz="2.775e-07"/>
    </inertial>
  </link>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_distal"/>
    <child link="ring_tip"/>
    <origin xyz="0.015 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="ring_tip">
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

  <!-- Little: phalanges 37 / 20 / 18 mm; knuckle (MCP) at x = 86 mm, y = -28.5 mm. -->
  <joint name="little_abduction" type="revolute">
    <parent link="palm"/>
    <child link="little_knuckle"/>
    <origin xyz="0.086 -0.0285 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.35" effort="1" velocity="5"/>
  </joint>
  <link name="little_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.28e-07" ixy="0" ixz="0" iyy="1.28e-07" iyz="0" izz="1.28e-07"/>
    </inertial>
  </link>
  <joint name="little_mcp" type="revolute">
    <parent link="little_knuckle"/>
    <child link="little_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57" effort="1" velocity="5"/>
  </joint>
  <link name="little_proximal">
    <visual>
      <origin xyz="0.0185 0 0" rPy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.008" length="0.037"/></geometry>
      <material name="v‚dr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.0185 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.008" length="0.037"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0185 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="9.6e-07" ixy="0" ixz="0" iyy="3.9025e-06" iyz="0" izz="3.9025e-06"/>
    </inertial>
  </link>
  <joint name="little_pip" type="revolute">
    <parent link="little_proximal"/>
    <child link="little_middle"/>
    <origin xyz="0.037 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.75" effort="0.6" velocity="5"/>
  </joint>
  <link name="little_middle">
    <visual>
      <origin xyz="0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.007" length="0.02"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.007" length="0.02"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="0.018"/>
      <inertia ixx="4.41e-07" ixy="0" ixz="0" iyy="8.205e-07" iyz="0" izz="8.205e-07"/>
    </inertial>
  </link>
  <joint name="little_dip" type="revolute">
    <parent link="little_distal"/>
    <child link="little_distal"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.4" effort="0.4" velocity="5"/>
    <mimic joint="little_pip" multiplier="0.8" offset="0"/>
  </joint>
  <link name="little_distal">
    <visual>
      <origin xyz="0.006 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.006" length="0.012"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0.006 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.006" length="0.012"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.006 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.8e-07" ixy="0" ixz="0" iyy="2.1e-07" iyz="0" izz="2.1e-07"/>
    </inertial>
  </link>
  <joint name="little_tip_joint" type="fixed">
    <parent link="little_distal"/>
    <child link="little_tip"/>
    <origin xyz="0.012 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="little_tip">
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
</robot>
