<?xml version="1.0"?>
<!-- Rounding as real URDFs carry it: joint_2 is turned by rpy 1.5708 (not pi/2), joint_3's
     frame turns back by -1.5708 and gives its axis in base terms, so axes 2 and 3, parallel
     by design, are 3.7e-6 rad apart (their common normal is about 100 km away). By default dhx
     takes them as parallel to the file's precision and says so; with an angular tolerance given
     it takes the file as written and warns; with the snap option the angles are made exact and
     the rounding's effect is reported. -->
<robot name="rounded">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4 0 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="link3"/>
    <child link="tool0"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
</robot>
