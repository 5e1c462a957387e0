<robot name="tilted_masses">
  <!-- A test robot for the dynamics outputs: a base turned against the root (gravity is
       not its -Z), masses on fixed children, rotated inertials, a prismatic and a
       continuous joint with speed and effort limits, damping and Coulomb friction, and a finger outside the chain. -->
  <link name="world"/>
  <link name="base"><inertial><origin xyz="0 0 0.05"/><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="l1"><inertial><origin xyz="0.02 0.01 0.1" rpy="0.3 -0.4 0.7"/><mass value="2"/><inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.03" iyz="0.0005" izz="0.025"/></inertial>
    <visual><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><geometry><box size="0.1 0.1 0.2"/></geometry><material name="red"><color rgba="1 0 0 1"/></material></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision></link>
  <link name="l1_cover"><inertial><origin xyz="0.05 0 0" rpy="1 0 0"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
  <link name="l2"/>
  <link name="l2_body"><inertial><origin xyz="0.15 0 0" rpy="0 1.2 0"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
     <visual><origin xyz="0.15 0 0"/><geometry><sphere radius="0.04"/></geometry></visual></link>
  <link name="l3"><inertial><origin xyz="0 0 0.05"/><mass value="0.8"/><inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.001"/></inertial>
     <visual><geometry><cylinder radius="0.02" length="0.1"/></geometry></visual></link>
  <link name="l4"><inertial><origin xyz="0 0.03 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="tool"/>
  <link name="finger"><inertial><origin xyz="0 0 0.02"/><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
     <visual><origin xyz="0 0 0.02"/><geometry><box size="0.01 0.01 0.04"/></geometry></visual></link>
  <joint name="wj" type="fixed"><parent link="world"/><child link="base"/><origin xyz="0.1 0.2 0.3" rpy="0.4 0.2 0.5"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.2" rpy="0.05 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="2"/><dynamics damping="0.5" friction="1.2"/></joint>
  <joint name="c1" type="fixed"><parent link="l1"/><child link="l1_cover"/><origin xyz="0 0.05 0.1" rpy="0 0 1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0.1 0.2" rpy="-1.5707963 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="80" velocity="1.5"/></joint>
  <joint name="b2" type="fixed"><parent link="l2"/><child link="l2_body"/><origin xyz="0 0 0" rpy="0 0 0.2"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2_body"/><child link="l3"/><origin xyz="0.3 0 0" rpy="0 1.5707963 0"/><axis xyz="0 0 1"/><limit lower="0" upper="0.3" effort="200" velocity="0.5"/><dynamics damping="3" friction="0.7"/></joint>
  <joint name="j4" type="continuous"><parent link="l3"/><child link="l4"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 1 0"/><limit effort="10" velocity="3"/></joint>
  <joint name="t" type="fixed"><parent link="l4"/><child link="tool"/><origin xyz="0 0.05 0"/></joint>
  <joint name="g" type="prismatic"><parent link="tool"/><child link="finger"/><origin xyz="0.01 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/></joint>
</robot>
