<mujoco model="arm"><compiler angle="degree" eulerseq="XYZ"/>
<default><joint axis="0 1 0" range="-90 90"/><default class="w"><joint axis="1 0 0"/></default></default>
<worldbody><body name="l1" pos="0 0 0.3"><joint name="j1" axis="0 0 1" ref="10"/><geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.05"/>
<frame pos="0.5 0 0" euler="90 0 0"><body name="l2" quat="1 0 0 0" childclass="w"><joint name="j2" pos="0 0 0.1"/><joint name="j3" type="slide"/>
<body name="tip" pos="0.4 0 0" xyaxes="0 1 0 -1 0 0"><geom type="box" size="0.1 0.1 0.1"/></body></body></frame></body></worldbody></mujoco>
