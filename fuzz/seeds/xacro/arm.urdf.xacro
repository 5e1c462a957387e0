<?xml version="1.0"?>
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="side" default="right"/>
  <xacro:property name="l" value="0.4"/>
  <xacro:property name="axes" value="${['0 0 1', '0 1 0', '0 1 0']}"/>
  <xacro:macro name="seg" params="i parent *origin axis:=^|'0 0 1'">
    <link name="${side}_l${i}"/>
    <joint name="$(arg side)_j${i}" type="revolute">
      <parent link="${parent}"/>
      <child link="${side}_l${i}"/>
      <xacro:insert_block name="origin"/>
      <axis xyz="${axis}"/>
      <limit lower="${-pi}" upper="${pi}" effort="1" velocity="1"/>
    </joint>
  </xacro:macro>
  <xacro:macro name="chain" params="n">
    <xacro:if value="${n > 0}">
      <xacro:chain n="${n - 1}"/>
      <xacro:seg i="${n}" parent="${'base' if n == 1 else side + '_l' + str(n - 1)}" axis="${axes[n - 1]}">
        <origin xyz="0 0 ${l * (n > 1)}" rpy="0 ${radians(90) if n == 2 else 0} 0"/>
      </xacro:seg>
    </xacro:if>
  </xacro:macro>
  <xacro:property name="side" value="$(arg side)"/>
  <link name="base"/>
  <xacro:chain n="3"/>
</robot>
