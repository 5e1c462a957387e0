<?xml version="1.0"?>
<!-- The UR5 as macros: a joint macro with a block parameter, defaults and a forwarded
     parameter, a recursive macro for the links, kinematics and limits from YAML. -->
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:include filename="common.xacro" ns="common"/>

  <!-- `prefix` is the calling macro's: xacro scopes dynamically -->
  <xacro:macro name="ur_joint" params="name parent child *origin axis:=${common.axis_y} limits effort:=^|1.0">
    <joint name="${prefix}${name}_joint" type="revolute">
      <parent link="${prefix}${parent}"/>
      <child link="${prefix}${child}"/>
      <xacro:insert_block name="origin"/>
      <axis xyz="${axis}"/>
      <limit lower="${-limits.max_position}" upper="${limits.max_position}" effort="${limits.max_effort}" velocity="${limits.max_velocity}"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="ur_links" params="names">
    <xacro:if value="${len(names) > 0}">
      <link name="${prefix}${names[0]}"/>
      <xacro:ur_links names="${names[1:]}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="origin_of" params="k">
    <origin xyz="${k.x} ${k.y} ${k.z}" rpy="${k.roll} ${k.pitch} ${k.yaw}"/>
  </xacro:macro>

  <xacro:macro name="ur_robot" params="prefix kinematics_file limits_file">
    <xacro:property name="config" value="${xacro.load_yaml(kinematics_file)}" lazy_eval="false"/>
    <xacro:property name="kin" value="${config['kinematics']}"/>
    <xacro:property name="lim" value="${xacro.load_yaml(limits_file).joint_limits}"/>
    <xacro:property name="effort" value="0.0"/>
    <xacro:ur_links names="${['base_link', 'shoulder_link', 'upper_arm_link', 'forearm_link', 'wrist_1_link', 'wrist_2_link', 'wrist_3_link', 'ee_link']}"/>

    <xacro:ur_joint name="shoulder_pan" parent="base_link" child="shoulder_link" axis="${common.axis_z}" limits="${lim.shoulder_pan}">
      <xacro:origin_of k="${kin.shoulder_pan}"/>
    </xacro:ur_joint>
    <xacro:ur_joint name="shoulder_lift" parent="shoulder_link" child="upper_arm_link" limits="${lim.shoulder_lift}">
      <xacro:origin_of k="${kin.shoulder_lift}"/>
    </xacro:ur_joint>
    <xacro:ur_joint name="elbow" parent="upper_arm_link" child="forearm_link" limits="${lim['elbow']}">
      <xacro:origin_of k="${kin.elbow}"/>
    </xacro:ur_joint>
    <xacro:ur_joint name="wrist_1" parent="forearm_link" child="wrist_1_link" limits="${lim.wrist_1}">
      <xacro:origin_of k="${kin.wrist_1}"/>
    </xacro:ur_joint>
    <xacro:ur_joint name="wrist_2" parent="wrist_1_link" child="wrist_2_link" axis="0 0 1" limits="${lim.wrist_2}">
      <xacro:origin_of k="${kin.wrist_2}"/>
    </xacro:ur_joint>
    <xacro:ur_joint name="wrist_3" parent="wrist_2_link" child="wrist_3_link" limits="${lim.wrist_3}">
      <xacro:origin_of k="${kin.wrist_3}"/>
    </xacro:ur_joint>

    <joint name="${prefix}ee_fixed_joint" type="fixed">
      <parent link="${prefix}wrist_3_link"/>
      <child link="${prefix}ee_link"/>
      <origin xyz="${config.flange.x} ${config.flange.y} ${config.flange.z}" rpy="0.0 0.0 ${config.flange.yaw}"/>
    </joint>
  </xacro:macro>
</robot>
