<?xml version="1.0"?>
<!--
  VDR four-finger hand: a right hand in the style of commercial four-finger research hands
  (thumb, index, middle, ring), written as a vendor publishes one for ROS: meshes by package://
  URI in <visual> and <collision>, collision meshes with open edges (a palm shell without its
  back face, phalanges as tubes without end caps), a palm link called base_link, and every one
  of its 16 joints actuated: the distal joints have no <mimic> (a glove drives them from its
  PIP channels, config/vdr_four_finger_mapping.yaml). Meshes: scripts/make_meshes.py.
  Hand description (palm, fingertips, pushing axes, contact links, glove mapping):
  vdr_four_finger.hand.yaml beside this file.

  Frames (SI units: m, rad, kg):
  - base_link (root): origin at the wrist, in the middle of the palm's proximal edge and of its
    thickness. +x toward the fingers, +y toward the thumb, +z out of the back of the hand. The
    palm is 95 mm long (x), 80 mm wide (y), 25 mm thick (z); its palmar face is z = -0.0125.
  - <finger>_base_link: zero-length links where the abduction (about +z of base_link; positive
    toward the thumb) and MCP flexion axes meet, at x = 95 mm, y = +26 (index), 0 (middle),
    -26 mm (ring).
  - Phalanx links (<finger>_proximal_link, _middle_link, _distal_link; thumb_metacarpal_link,
    thumb_proximal_link, thumb_distal_link): origin on the joint axis at the proximal end, +x
    along the bone, +y the flexion axis; positive flexion turns +x toward -z (the palmar side).
  - Fingertips: a sphere of radius 6 mm whose centre is the tip link's origin, at the distal end
    of the distal tube. index_tip_link, middle_tip_link, ring_tip_link keep the distal link's
    axes: they push along +x. thumb_tip_link is turned so that its +z runs along the thumb's
    distal phalanx: it pushes along +z. (Two conventions in one hand, as vendors mix them; the
    hand description gives each tip's pushing axis.)
  - The thumb, as in deploy/models/vdr_hand.urdf: its CMC at (20, 25, -6) mm; at zero it lies
    in the palm plane, 0.7 rad from +x toward +y, its pad facing the fingers;
    thumb_rotation_joint (axis -x) swings it toward -z into opposition.
-->
<robot name="vdr_four_finger">
  <material name="vdr_palm"><color rgba="0.55 0.57 0.62 1"/></material>
  <material name="vdr_phalanx"><color rgba="0.78 0.79 0.82 1"/></material>
  <material name="vdr_tip"><color rgba="0.20 0.45 0.85 1"/></material>

  <!-- Palm shell: binary STL, open at the back (z = +12.5 mm). -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/base_link.stl"/></geometry>
      <material name="vdr_palm"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/base_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0475 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000204895833" ixy="0" ixz="0" iyy="0.000281458333" iyz="0" izz="0.000449895833"/>
    </inertial>
  </link>

  <!-- Thumb: metacarpal 45 mm (r 10 mm), proximal 32 mm (r 8.5 mm), distal 19 mm to the tip
       centre (r 6 mm). -->
  <joint name="thumb_rotation_joint" type="revolute">
    <parent link="base_link"/>
    <child link="thumb_base_link"/>
    <origin xyz="0.02 0.025 -0.006" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.6" effort="2" velocity="5"/>
  </joint>
  <link name="thumb_base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.28e-07" ixy="0" ixz="0" iyy="1.28e-07" iyz="0" izz="1.28e-07"/>
    </inertial>
  </link>
  <joint name="thumb_cmc_joint" type="revolute">
    <parent link="thumb_base_link"/>
    <child link="thumb_metacarpal_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0.7"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="0.9" effort="2" velocity="5"/>
  </joint>
  <link name="thumb_metacarpal_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/thumb_metacarpal.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/thumb_metacarpal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0225 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="2e-06" ixy="0" ixz="0" iyy="7.75e-06" iyz="0" izz="7.75e-06"/>
    </inertial>
  </link>
  <joint name="thumb_mcp_joint" type="revolute">
    <parent link="thumb_metacarpal_link"/>
    <child link="thumb_proximal_link"/>
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.2" effort="1" velocity="5"/>
  </joint>
  <link name="thumb_proximal_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/thumb_proximal.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/thumb_proximal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.016 0 0" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="9.03125e-07" ixy="0" ixz="0" iyy="2.58489583e-06" iyz="0" izz="2.58489583e-06"/>
    </inertial>
  </link>
  <joint name="thumb_ip_joint" type="revolute">
    <parent link="thumb_proximal_link"/>
    <child link="thumb_distal_link"/>
    <origin xyz="0.032 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5" effort="0.6" velocity="5"/>
  </joint>
  <link name="thumb_distal_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/thumb_distal.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/thumb_distal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0095 0 0" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="2.16e-07" ixy="0" ixz="0" iyy="4.69e-07" iyz="0" izz="4.69e-07"/>
    </inertial>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_distal_link"/>
    <child link="thumb_tip_link"/>
    <origin xyz="0.019 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="thumb_tip_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/fingertip.stl"/></geometry>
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

  <!-- Index: proximal 45 mm (r 8 mm), middle 28 mm (r 7 mm), distal 16 mm to the tip centre
       (r 6 mm); knuckle at x = 95 mm, y = 26 mm. The DIP joint is actuated. -->
  <joint name="index_abduction_joint" type="revolute">
    <parent link="base_link"/>
    <child link="index_base_link"/>
    <origin xyz="0.095 0.026 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" effort="1" velocity="5"/>
  </joint>
  <link name="index_base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.28e-07" ixy="0" ixz="0" iyy="1.28e-07" iyz="0" izz="1.28e-07"/>
    </inertial>
  </link>
  <joint name="index_mcp_joint" type="revolute">
    <parent link="index_base_link"/>
    <child link="index_proximal_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1" velocity="5"/>
  </joint>
  <link name="index_proximal_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_proximal.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_proximal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0225 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="9.6e-07" ixy="0" ixz="0" iyy="5.5425e-06" iyz="0" izz="5.5425e-06"/>
    </inertial>
  </link>
  <joint name="index_pip_joint" type="revolute">
    <parent link="index_proximal_link"/>
    <child link="index_middle_link"/>
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.75" effort="0.6" velocity="5"/>
  </joint>
  <link name="index_middle_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_middle.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_middle.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.014 0 0" rpy="0 0 0"/>
      <mass value="0.018"/>
      <inertia ixx="4.41e-07" ixy="0" ixz="0" iyy="1.3965e-06" iyz="0" izz="1.3965e-06"/>
    </inertial>
  </link>
  <joint name="index_dip_joint" type="revolute">
    <parent link="index_middle_link"/>
    <child link="index_distal_link"/>
    <origin xyz="0.028 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.6" effort="0.4" velocity="5"/>
  </joint>
  <link name="index_distal_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_distal.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_distal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.8e-07" ixy="0" ixz="0" iyy="3.03333333e-07" iyz="0" izz="3.03333333e-07"/>
    </inertial>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_distal_link"/>
    <child link="index_tip_link"/>
    <origin xyz="0.016 0 0" rpy="0 0 0"/>
  </joint>
  <link name="index_tip_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/fingertip.stl"/></geometry>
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

  <!-- Middle: proximal 45 mm (r 8 mm), middle 28 mm (r 7 mm), distal 16 mm to the tip centre
       (r 6 mm); knuckle at x = 95 mm, y = 0 mm. The DIP joint is actuated. -->
  <joint name="middle_abduction_joint" type="revolute">
    <parent link="base_link"/>
    <child link="middle_base_link"/>
    <origin xyz="0.095 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" effort="1" velocity="5"/>
  </joint>
  <link name="middle_base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.28e-07" ixy="0" ixz="0" iyy="1.28e-07" iyz="0" izz="1.28e-07"/>
    </inertial>
  </link>
  <joint name="middle_mcp_joint" type="revolute">
    <parent link="middle_base_link"/>
    <child link="middle_proximal_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1" velocity="5"/>
  </joint>
  <link name="middle_proximal_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_proximal.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_proximal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0225 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="9.6e-07" ixy="0" ixz="0" iyy="5.5425e-06" iyz="0" izz="5.5425e-06"/>
    </inertial>
  </link>
  <joint name="middle_pip_joint" type="revolute">
    <parent link="middle_proximal_link"/>
    <child link="middle_middle_link"/>
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.75" effort="0.6" velocity="5"/>
  </joint>
  <link name="middle_middle_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_middle.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_middle.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.014 0 0" rpy="0 0 0"/>
      <mass value="0.018"/>
      <inertia ixx="4.41e-07" ixy="0" ixz="0" iyy="1.3965e-06" iyz="0" izz="1.3965e-06"/>
    </inertial>
  </link>
  <joint name="middle_dip_joint" type="revolute">
    <parent link="middle_middle_link"/>
    <child link="middle_distal_link"/>
    <origin xyz="0.028 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.6" effort="0.4" velocity="5"/>
  </joint>
  <link name="middle_distal_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_distal.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_distal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.8e-07" ixy="0" ixz="0" iyy="3.03333333e-07" iyz="0" izz="3.03333333e-07"/>
    </inertial>
  </link>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_distal_link"/>
    <child link="middle_tip_link"/>
    <origin xyz="0.016 0 0" rpy="0 0 0"/>
  </joint>
  <link name="middle_tip_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/fingertip.stl"/></geometry>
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

  <!-- Ring: proximal 45 mm (r 8 mm), middle 28 mm (r 7 mm), distal 16 mm to the tip centre
       (r 6 mm); knuckle at x = 95 mm, y = -26 mm. The DIP joint is actuated. -->
  <joint name="ring_abduction_joint" type="revolute">
    <parent link="base_link"/>
    <child link="ring_base_link"/>
    <origin xyz="0.095 -0.026 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" effort="1" velocity="5"/>
  </joint>
  <link name="ring_base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.28e-07" ixy="0" ixz="0" iyy="1.28e-07" iyz="0" izz="1.28e-07"/>
    </inertial>
  </link>
  <joint name="ring_mcp_joint" type="revolute">
    <parent link="ring_base_link"/>
    <child link="ring_proximal_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1" velocity="5"/>
  </joint>
  <link name="ring_proximal_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_proximal.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_proximal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0225 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="9.6e-07" ixy="0" ixz="0" iyy="5.5425e-06" iyz="0" izz="5.5425e-06"/>
    </inertial>
  </link>
  <joint name="ring_pip_joint" type="revolute">
    <parent link="ring_proximal_link"/>
    <child link="ring_middle_link"/>
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.75" effort="0.6" velocity="5"/>
  </joint>
  <link name="ring_middle_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_middle.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_middle.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.014 0 0" rpy="0 0 0"/>
      <mass value="0.018"/>
      <inertia ixx="4.41e-07" ixy="0" ixz="0" iyy="1.3965e-06" iyz="0" izz="1.3965e-06"/>
    </inertial>
  </link>
  <joint name="ring_dip_joint" type="revolute">
    <parent link="ring_middle_link"/>
    <child link="ring_distal_link"/>
    <origin xyz="0.028 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.6" effort="0.4" velocity="5"/>
  </joint>
  <link name="ring_distal_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_distal.stl"/></geometry>
      <material name="vdr_phalanx"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/finger_distal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.8e-07" ixy="0" ixz="0" iyy="3.03333333e-07" iyz="0" izz="3.03333333e-07"/>
    </inertial>
  </link>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_distal_link"/>
    <child link="ring_tip_link"/>
    <origin xyz="0.016 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ring_tip_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://vdr_four_finger_description/meshes/fingertip.stl"/></geometry>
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
