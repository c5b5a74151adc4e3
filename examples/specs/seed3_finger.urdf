<?xml version="1.0"?>
<!-- The seed's 3-DOF finger (§5) as a URDF chain: t1 about the vertical, t2 tilts the first
     link (length 1.2) from the vertical, t3 bends the second (length 1.2) back; the fingertip
     is the end of the second link. planner/tests/robot.rs gives it to the egg this way:
     [[kinematics]] name = "seed3", urdf = { file = "seed3_finger.urdf", base = "base", tip = "tip" } -->
<robot name="seed3">
  <link name="base"/>
  <link name="yaw"/>
  <link name="proximal"/>
  <link name="distal"/>
  <link name="tip"/>
  <joint name="t1" type="revolute">
    <parent link="base"/>
    <child link="yaw"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="1" velocity="1"/>
  </joint>
  <joint name="t2" type="revolute">
    <parent link="yaw"/>
    <child link="proximal"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="3.0" effort="1" velocity="1"/>
  </joint>
  <joint name="t3" type="revolute">
    <parent link="proximal"/>
    <child link="distal"/>
    <origin xyz="0 0 1.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.0" upper="3.0" effort="1" velocity="1"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="distal"/>
    <child link="tip"/>
    <origin xyz="0 0 1.2"/>
  </joint>
</robot>
