<?xml version="1.0"?>
<!-- Constants, included with a namespace: ${common.axis_y} -->
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:property name="axis_y" value="0 1 0"/>
  <xacro:property name="axis_z" value="0 0 1"/>
</robot>
