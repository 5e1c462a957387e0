<?xml version="1.0"?>
<!-- PUMA 560 in the style of real URDFs: each joint frame at its joint, with its own rpy;
     link frames are not DH frames. Dimensions from the published DH table
     (assets/published-dh.json: Corke, after Armstrong, Khatib and Burdick 1986): shoulder
     height 0.67183 m above the floor, upper arm 0.4318 m, shoulder offset 0.15005 m, elbow
     offset 0.0203 m, forearm 0.4318 m; flange 0.05625 m beyond the wrist centre.
     Zero pose: upper arm horizontal along +x, forearm vertical. Limits after Corke. -->
<robot name="puma560">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="link5"/>
  <link name="link6"/>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.67183" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792527" upper="2.792527" effort="97.6" velocity="1.0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.926991" upper="0.785398" effort="186.4" velocity="1.0"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0.15005" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="3.926991" effort="89.4" velocity="1.0"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.919862" upper="2.967060" effort="24.2" velocity="1.0"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.745329" upper="1.745329" effort="20.1" velocity="1.0"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642576" upper="4.642576" effort="21.3" velocity="1.0"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="link6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.05625" rpy="0 0 0"/>
  </joint>
</robot>
