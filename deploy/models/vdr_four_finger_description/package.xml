<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format2.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- A robot description package as ROS knows one: the URDF refers to its meshes as
     package://vdr_four_finger_description/meshes/..., which VDR Grasp resolves through this
     file (docs/hand_model.md, "Package URIs"). Nothing here needs ROS. -->
<package format="2">
  <name>vdr_four_finger_description</name>
  <version>0.1.0</version>
  <description>
    URDF, meshes, hand description and glove mapping of the VDR four-finger hand: thumb, index,
    middle and ring finger, 16 actuated revolute joints, collision meshes with open edges.
  </description>
  <maintainer email="vdr-grasp@example.org">VDR Grasp</maintainer>
  <!-- The repository states no licence of its own; this package follows it. -->
  <license>same as the VDR Grasp repository</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>urdf</exec_depend>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
