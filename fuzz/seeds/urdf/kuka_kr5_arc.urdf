<?xml version="1.0"?>
<!-- KUKA KR5 arc in the ROS-Industrial style: joint frames at the joints, KUKA's axis senses
     (A1 turns about -z, A4 and A6 about -x), zero pose with upper arm and forearm horizontal.
     Dimensions from the published DH table (assets/published-dh.json: Corke's KR5 after the
     ARTE toolbox): base height 0.4 m, A1-A2 offset 0.18 m, upper arm 0.6 m, A3-A4 offset
     0.12 m, forearm 0.62 m, flange 0.115 m. Limits from KUKA's data sheet. -->
<robot name="kuka_kr5_arc">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="tool0"/>
  <joint name="joint_a1" type="revolute">
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.70526" upper="2.70526" effort="0" velocity="2.7227"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.70526" upper="0.610865" effort="0" velocity="2.7227"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <origin xyz="0.6 0 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.22173" upper="2.75762" effort="0" velocity="2.7227"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <origin xyz="0.3 0 0.12" rpy="0 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.05433" upper="3.05433" effort="0" velocity="5.0615"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <origin xyz="0.32 0 0" rpy="0 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.26893" upper="2.26893" effort="0" velocity="5.0615"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.10865" upper="6.10865" effort="0" velocity="7.1558"/>
  </joint>
  <joint name="joint_a6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0.115 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
