<?xml version="1.0"?>
<!-- Sawyer (Rethink Robotics), our own primitive-geometry model of the 7-DoF arm.
     Figures from the Sawyer data sheet and its published URDF: reach 1.26 m, shoulder height
     0.317 m, four 0.26 m segments from shoulder to wrist (so that, gripper pointing down, the
     tool centre reaches the far edge of Meta-World's hand box, 1.1 m in front), wrist to
     flange 0.12 m; joint limits
     j0 +-3.0503, j1 -3.8095..2.2736, j2 +-3.0426, j3 +-3.0439, j4 +-2.9761, j5 +-2.9761,
     j6 +-4.7124 rad. At zero the arm points forward along +y (the Meta-World layout). -->
<robot name="sawyer">
  <link name="base">
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.11" length="0.2"/></geometry></collision>
  </link>
  <joint name="right_j0" type="revolute">
    <parent link="base"/><child link="right_l0"/><origin xyz="0 0 0.237"/>
    <axis xyz="0 0 1"/><limit lower="-3.0503" upper="3.0503" effort="80" velocity="1.74"/>
  </joint>
  <link name="right_l0">
    <collision><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.08" length="0.16"/></geometry></collision>
  </link>
  <joint name="right_j1" type="revolute">
    <parent link="right_l0"/><child link="right_l1"/><origin xyz="0 0.081 0.08"/>
    <axis xyz="1 0 0"/><limit lower="-3.8095" upper="2.2736" effort="80" velocity="1.33"/>
  </joint>
  <link name="right_l1">
    <collision><origin xyz="0 0.13 0" rpy="1.5708 0 0"/><geometry><capsule radius="0.065" length="0.2"/></geometry></collision>
  </link>
  <joint name="right_j2" type="revolute">
    <parent link="right_l1"/><child link="right_l2"/><origin xyz="0 0.26 0"/>
    <axis xyz="0 1 0"/><limit lower="-3.0426" upper="3.0426" effort="40" velocity="1.95"/>
  </joint>
  <link name="right_l2">
    <collision><origin xyz="0 0.13 0" rpy="1.5708 0 0"/><geometry><capsule radius="0.055" length="0.2"/></geometry></collision>
  </link>
  <joint name="right_j3" type="revolute">
    <parent link="right_l2"/><child link="right_l3"/><origin xyz="0 0.26 0"/>
    <axis xyz="1 0 0"/><limit lower="-3.0439" upper="3.0439" effort="40" velocity="1.95"/>
  </joint>
  <link name="right_l3">
    <collision><origin xyz="0 0.13 0" rpy="1.5708 0 0"/><geometry><capsule radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="right_j4" type="revolute">
    <parent link="right_l3"/><child link="right_l4"/><origin xyz="0 0.26 0"/>
    <axis xyz="0 1 0"/><limit lower="-2.9761" upper="2.9761" effort="9" velocity="3.48"/>
  </joint>
  <link name="right_l4">
    <collision><origin xyz="0 0.13 0" rpy="1.5708 0 0"/><geometry><capsule radius="0.045" length="0.2"/></geometry></collision>
  </link>
  <joint name="right_j5" type="revolute">
    <parent link="right_l4"/><child link="right_l5"/><origin xyz="0 0.26 0"/>
    <axis xyz="1 0 0"/><limit lower="-2.9761" upper="2.9761" effort="9" velocity="3.48"/>
  </joint>
  <link name="right_l5">
    <collision><origin xyz="0 0.06 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.1"/></geometry></collision>
  </link>
  <joint name="right_j6" type="revolute">
    <parent link="right_l5"/><child link="right_hand"/><origin xyz="0 0.12 0"/>
    <axis xyz="0 1 0"/><limit lower="-4.7124" upper="4.7124" effort="9" velocity="4.63"/>
  </joint>
  <link name="right_hand">
    <collision><origin xyz="0 0.02 0"/><geometry><box size="0.08 0.04 0.06"/></geometry></collision>
  </link>
  <joint name="right_gripper_l_finger_joint" type="prismatic">
    <parent link="right_hand"/><child link="right_l_finger"/><origin xyz="0.01 0.07 0"/>
    <axis xyz="1 0 0"/><limit lower="0.0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="right_l_finger">
    <collision><geometry><box size="0.01 0.06 0.02"/></geometry></collision>
  </link>
  <joint name="right_gripper_r_finger_joint" type="prismatic">
    <parent link="right_hand"/><child link="right_r_finger"/><origin xyz="-0.01 0.07 0"/>
    <axis xyz="-1 0 0"/><limit lower="0.0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="right_r_finger">
    <collision><geometry><box size="0.01 0.06 0.02"/></geometry></collision>
  </link>
  <joint name="right_tcp_joint" type="fixed">
    <parent link="right_hand"/><child link="right_tcp"/><origin xyz="0 0.1 0"/>
  </joint>
  <link name="right_tcp"/>
  <!-- Wrist camera beside the palm, looking along the fingers (+y of the hand), tilted 0.5 rad
       toward them so both fingertips and what lies between them are in view. -->
  <joint name="right_hand_camera_joint" type="fixed">
    <parent link="right_hand"/><child link="right_hand_camera"/>
    <origin xyz="0 0.045 0.055" rpy="0 0.5 1.5708"/>
  </joint>
  <link name="right_hand_camera"/>
</robot>
