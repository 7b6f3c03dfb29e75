<?xml version="1.0"?>
<!-- A LoCoBot-like navigation base, our own primitive-geometry model.
     Figures from the LoCoBot (Kobuki base) specs: base diameter 0.354 m, height about 0.1 m,
     camera on a pan/tilt head at about 0.6 m; tilt range used by RoboTHOR's LookUp/LookDown
     (+-30 deg steps) within -1.57 .. 1.57 rad. The base moves by teleport (navigation steps). -->
<robot name="locobot">
  <link name="base_link">
    <collision><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.177" length="0.1"/></geometry></collision>
  </link>
  <joint name="joint_plate" type="fixed">
    <parent link="base_link"/><child link="plate"/><origin xyz="0 0 0.12"/>
  </joint>
  <link name="plate">
    <collision><geometry><cylinder radius="0.15" length="0.01"/></geometry></collision>
  </link>
  <joint name="joint_mast" type="fixed">
    <parent link="plate"/><child link="mast"/><origin xyz="-0.03 0 0.22"/>
  </joint>
  <link name="mast">
    <collision><geometry><box size="0.03 0.03 0.44"/></geometry></collision>
  </link>
  <joint name="head_pan_joint" type="revolute">
    <parent link="mast"/><child link="head_pan"/><origin xyz="0.02 0 0.25"/>
    <axis xyz="0 0 1"/><limit lower="-2.7" upper="2.7" effort="5" velocity="1.0"/>
  </joint>
  <link name="head_pan">
    <collision><geometry><box size="0.04 0.06 0.03"/></geometry></collision>
  </link>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan"/><child link="head_tilt"/><origin xyz="0 0 0.03"/>
    <axis xyz="0 1 0"/><limit lower="-1.57" upper="1.57" effort="5" velocity="1.0"/>
  </joint>
  <link name="head_tilt">
    <collision><origin xyz="0.02 0 0"/><geometry><box size="0.03 0.09 0.025"/></geometry></collision>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="head_tilt"/><child link="camera"/><origin xyz="0.04 0 0"/>
  </joint>
  <link name="camera"/>
</robot>
