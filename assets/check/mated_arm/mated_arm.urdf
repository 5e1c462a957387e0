<robot name="mated_arm">
  <link name="body0"><visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/body0.stl"/></geometry></visual></link>
  <link name="body1"><visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/body1.stl"/></geometry></visual></link>
  <link name="body2"><visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/body2.stl"/></geometry></visual></link>
  <link name="body3"><visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/body3.stl"/></geometry></visual></link>
  <link name="body4"><visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/body4.stl"/></geometry></visual></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="body0"/><child link="body1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="body1"/><child link="body2"/><origin xyz="0 0 0.67183" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="body2"/><child link="body3"/><origin xyz="0.4318 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="body3"/><child link="body4"/><origin xyz="0.020299999999999985 0 0.15005" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="body4"/><child link="tool"/><origin xyz="0 0 0.5318000000000002" rpy="0 0 0"/></joint>
</robot>
