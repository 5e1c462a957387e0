<?xml version="1.0"?>
<!-- Joint axes along no coordinate direction (and not of unit length, as URDF allows),
     frames with general rpy, and a continuous joint. -->
<robot name="tilted">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="d"/>
  <link name="tip"/>
  <joint name="t1" type="continuous">
    <parent link="base"/>
    <child link="a"/>
    <origin xyz="0.05 -0.02 0.3" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0 0.6 0.8"/>
  </joint>
  <joint name="t2" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0.2 0.1 0.15" rpy="0.7 0.0 -1.1"/>
    <axis xyz="1 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="t3" type="prismatic">
    <parent link="b"/>
    <child link="c"/>
    <origin xyz="0.0 0.3 0.05" rpy="0 0.4 0"/>
    <axis xyz="0.3 -0.2 0.9"/>
    <limit lower="-0.1" upper="0.25" effort="1" velocity="1"/>
  </joint>
  <joint name="t4" type="revolute">
    <parent link="c"/>
    <child link="d"/>
    <origin xyz="0.1 0 0.2" rpy="-0.3 0.2 2.0"/>
    <axis xyz="-0.5 0 -2"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="tip_fixed" type="fixed">
    <parent link="d"/>
    <child link="tip"/>
    <origin xyz="0.04 0.05 0.06" rpy="0.5 0.5 0.5"/>
  </joint>
</robot>
