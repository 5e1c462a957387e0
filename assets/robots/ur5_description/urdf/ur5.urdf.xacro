<?xml version="1.0"?>
<!-- dhx's xacro fixture: `dhx extract assets/robots/ur5_description/urdf/ur5.urdf.xacro`
     gives the table of ../../ur5.urdf; the xacro argument prefix:=left_ prefixes every name. -->
<robot name="ur5" xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:arg name="prefix" default=""/>
  <xacro:arg name="kinematics" default="$(find dhx_ur5_description)/config/ur5/kinematics.yaml"/>
  <xacro:arg name="limits" default="$(find dhx_ur5_description)/config/ur5/joint_limits.yaml"/>
  <xacro:include filename="$(find dhx_ur5_description)/urdf/ur_macro.xacro"/>
  <xacro:ur_robot prefix="$(arg prefix)" kinematics_file="$(arg kinematics)" limits_file="$(arg limits)"/>
</robot>
