<?xml version="1.0"?>
<!-- Stretch RE1 (Hello Robot), our own primitive-geometry model.
     Figures from the Stretch RE1 hardware guide / data sheet: base footprint 34 cm x 33 cm,
     lift travel 1.1 m on a 1.1 m mast, telescoping arm extension 0.52 m perpendicular to the
     driving direction, wrist yaw range about 300 deg (-1.75 .. 4.0 rad), gripper about 0.1 m.
     The fingers are modelled closed (PickUp is a magic grasp), so no object
     can be wedged between them.
     The body never rotates in SPP, so the base is one prismatic joint along x from `world`. -->
<robot name="stretch_re1">
  <link name="world"/>
  <joint name="joint_base_x" type="prismatic">
    <parent link="world"/><child link="base_link"/>
    <axis xyz="1 0 0"/><limit lower="-3.0" upper="3.0" effort="100" velocity="0.3"/>
  </joint>
  <link name="base_link">
    <collision><origin xyz="0 0 0.09"/><geometry><box size="0.34 0.33 0.18"/></geometry></collision>
  </link>
  <joint name="joint_mast" type="fixed">
    <parent link="base_link"/><child link="mast"/><origin xyz="-0.07 0.12 0.18"/>
  </joint>
  <link name="mast">
    <collision><origin xyz="0 0 0.55"/><geometry><box size="0.07 0.07 1.1"/></geometry></collision>
  </link>
  <joint name="joint_lift" type="prismatic">
    <parent link="mast"/><child link="lift"/><origin xyz="0.06 0 0.05"/>
    <axis xyz="0 0 1"/><limit lower="0.0" upper="1.1" effort="100" velocity="0.2"/>
  </joint>
  <link name="lift">
    <collision><origin xyz="0 0 0"/><geometry><box size="0.06 0.12 0.08"/></geometry></collision>
  </link>
  <joint name="joint_arm" type="prismatic">
    <parent link="lift"/><child link="arm"/><origin xyz="0.02 -0.06 0"/>
    <axis xyz="0 -1 0"/><limit lower="0.0" upper="0.52" effort="100" velocity="0.2"/>
  </joint>
  <link name="arm">
    <collision><origin xyz="0 0.13 0"/><geometry><box size="0.05 0.26 0.04"/></geometry></collision>
  </link>
  <joint name="joint_wrist_yaw" type="revolute">
    <parent link="arm"/><child link="wrist"/><origin xyz="0 -0.02 -0.02"/>
    <axis xyz="0 0 1"/><limit lower="-1.75" upper="4.0" effort="10" velocity="1.0"/>
  </joint>
  <link name="wrist">
    <collision><origin xyz="0 0 -0.03"/><geometry><cylinder radius="0.025" length="0.06"/></geometry></collision>
  </link>
  <joint name="joint_gripper" type="fixed">
    <parent link="wrist"/><child link="gripper"/><origin xyz="0 -0.05 -0.07"/>
  </joint>
  <link name="gripper">
    <collision><origin xyz="0 0.03 0"/><geometry><box size="0.08 0.06 0.04"/></geometry></collision>
  </link>
  <joint name="joint_finger_left" type="fixed">
    <parent link="gripper"/><child link="finger_left"/><origin xyz="0.014 -0.04 0"/>
  </joint>
  <link name="finger_left">
    <collision><geometry><box size="0.028 0.08 0.02"/></geometry></collision>
  </link>
  <joint name="joint_finger_right" type="fixed">
    <parent link="gripper"/><child link="finger_right"/><origin xyz="-0.014 -0.04 0"/>
  </joint>
  <link name="finger_right">
    <collision><geometry><box size="0.028 0.08 0.02"/></geometry></collision>
  </link>
  <joint name="joint_grasp_center" type="fixed">
    <parent link="gripper"/><child link="grasp_center"/><origin xyz="0 -0.07 0"/>
  </joint>
  <link name="grasp_center"/>
  <!-- Wrist camera above the fingers looking along them (its +x), tilted down about 50 deg. -->
  <joint name="joint_wrist_camera" type="fixed">
    <parent link="gripper"/><child link="wrist_camera"/>
    <origin xyz="0 -0.02 0.1" rpy="0 0.9 -1.5708"/>
  </joint>
  <link name="wrist_camera"/>
</robot>
