<mujoco><worldbody><body name="t"><body name="a" axisangle="0 0 1 45"><joint name="ja"/><body name="ta" zaxis="0 1 0" pos="1 0 0"/></body>
<body name="b" pos="0 1 0"><joint name="jb" type="ball"/><freejoint/></body></body></worldbody></mujoco>
