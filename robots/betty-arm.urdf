<?xml version="1.0"?>
<!--
  betty-arm: a small six-joint arm for betty's table scenarios (problems/betty: a table whose top
  is at z = 0.105 m, x from 0.12 to 0.6 m, y within 0.2 m of the middle). Written for betty; its
  sizes are assumed, not those of any product.

  Mount its base link at the near edge of the table at the height of the top, e.g. at
  (0, 0, 0.105) in the world, facing +x: the pedestal stays clear of the table (radius 6 cm) and
  the grasp point reaches the whole top from 0.2 to 0.6 m away, from above (tests/arm_test.cc).

  Zero pose: the arm stands straight up along the base's z. Joints (rad):
    shoulder_pan   about z   [-2.9, 2.9]   on the pedestal, 0.12 m up
    shoulder_lift  about y   [-2.0, 2.0]   0.10 m above the pan joint (positive tips the arm to +x)
    elbow          about y   [-2.7, 2.7]   0.35 m up the upper arm
    forearm_roll   about z   [-2.9, 2.9]   halfway (0.15 m) along the 0.30 m forearm
    wrist_pitch    about y   [-2.0, 2.0]   at the end of the forearm
    wrist_roll     about z   continuous    0.06 m beyond the wrist pitch, the flange
  The gripper (a palm and two fixed fingers) sits on a 2 cm flange; its grasp point, the leaf
  link grasp_point, lies 8 cm beyond the flange between the fingers (which end 3 mm beyond it,
  so that it can take a stick lying on the table by its axis), its z axis the approach
  axis. Collision shapes are cylinders (along their link's z, URDF's convention) and boxes.
-->
<robot name="betty-arm">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.06"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.12"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="2"/>
  </joint>
  <link name="shoulder_link">
    <collision>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="40" velocity="2"/>
  </joint>
  <link name="upper_arm_link">
    <collision>
      <origin xyz="0 0 0.175"/>
      <geometry><cylinder radius="0.035" length="0.35"/></geometry>
    </collision>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 0 0.35"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.7" upper="2.7" effort="20" velocity="2"/>
  </joint>
  <link name="forearm_link">
    <collision>
      <origin xyz="0 0 0.075"/>
      <geometry><cylinder radius="0.03" length="0.15"/></geometry>
    </collision>
  </link>

  <joint name="forearm_roll" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_link"/>
    <origin xyz="0 0 0.15"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="10" velocity="3"/>
  </joint>
  <link name="wrist_link">
    <collision>
      <origin xyz="0 0 0.075"/>
      <geometry><cylinder radius="0.03" length="0.15"/></geometry>
    </collision>
  </link>

  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_link"/>
    <child link="hand_link"/>
    <origin xyz="0 0 0.15"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="10" velocity="3"/>
  </joint>
  <link name="hand_link">
    <collision>
      <origin xyz="0 0 0.03"/>
      <geometry><cylinder radius="0.028" length="0.06"/></geometry>
    </collision>
  </link>

  <joint name="wrist_roll" type="continuous">
    <parent link="hand_link"/>
    <child link="flange_link"/>
    <origin xyz="0 0 0.06"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="flange_link">
    <collision>
      <origin xyz="0 0 0.01"/>
      <geometry><cylinder radius="0.03" length="0.02"/></geometry>
    </collision>
  </link>

  <joint name="gripper_mount" type="fixed">
    <parent link="flange_link"/>
    <child link="gripper_link"/>
    <origin xyz="0 0 0.02"/>
  </joint>
  <link name="gripper_link">
    <collision name="palm">
      <origin xyz="0 0 0.01"/>
      <geometry><box size="0.04 0.09 0.02"/></geometry>
    </collision>
    <collision name="left_finger">
      <origin xyz="0 0.035 0.0515"/>
      <geometry><box size="0.02 0.01 0.063"/></geometry>
    </collision>
    <collision name="right_finger">
      <origin xyz="0 -0.035 0.0515"/>
      <geometry><box size="0.02 0.01 0.063"/></geometry>
    </collision>
  </link>

  <joint name="grasp_point_joint" type="fixed">
    <parent link="gripper_link"/>
    <child link="grasp_point"/>
    <origin xyz="0 0 0.08"/>
  </joint>
  <link name="grasp_point"/>
</robot>
