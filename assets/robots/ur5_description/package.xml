<?xml version="1.0"?>
<!-- dhx's xacro fixture: the UR5 of ../ur5.urdf, written the way ROS description packages
     write their robots (a macro file, kinematics and limits in YAML, $(find) of its own
     package), so that its expansion can be checked against the plain URDF. -->
<package format="3">
  <name>dhx_ur5_description</name>
  <version>0.1.0</version>
  <description>The UR5 of dhx's assets as a xacro description package</description>
  <maintainer email="dhx@example.invalid">dhx</maintainer>
  <license>MIT</license>
</package>
