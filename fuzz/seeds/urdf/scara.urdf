<?xml version="1.0"?>
<!-- A SCARA (RRPR) with fixed joints in the middle of the chain (a pedestal, an arm cover,
     a quill adapter): the prismatic quill moves down (axis 0 0 -1), the last joint turns
     about -z. Dimensions of a 600 mm class SCARA. -->
<robot name="scara">
  <link name="world_mount"/>
  <link name="pedestal"/>
  <link name="arm1"/>
  <link name="arm1_end"/>
  <link name="arm2"/>
  <link name="quill_adapter"/>
  <link name="quill"/>
  <link name="flange"/>
  <link name="tool0"/>
  <joint name="pedestal_fixed" type="fixed">
    <parent link="world_mount"/>
    <child link="pedestal"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.5"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="pedestal"/>
    <child link="arm1"/>
    <origin xyz="0 0 0.187" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.53" upper="2.53" effort="100" velocity="5"/>
  </joint>
  <joint name="arm1_cover" type="fixed">
    <parent link="arm1"/>
    <child link="arm1_end"/>
    <origin xyz="0.325 0 0.02" rpy="0 0 -0.5"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="arm1_end"/>
    <child link="arm2"/>
    <origin xyz="0 0 0" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="100" velocity="5"/>
  </joint>
  <joint name="quill_mount" type="fixed">
    <parent link="arm2"/>
    <child link="quill_adapter"/>
    <origin xyz="0.275 0 -0.01" rpy="3.141592653589793 0 0"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="quill_adapter"/>
    <child link="quill"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.2" effort="200" velocity="1"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="quill"/>
    <child link="flange"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-6.28" upper="6.28" effort="20" velocity="10"/>
  </joint>
  <joint name="tool_offset" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0.03 0 0.05" rpy="0 0 0"/>
  </joint>
</robot>
