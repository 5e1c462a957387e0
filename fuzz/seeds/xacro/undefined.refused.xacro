<robot name="r" xmlns:xacro="x"><link name="${nope}"/></robot>
