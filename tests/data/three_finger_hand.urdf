<?xml version="1.0"?>
<!-- graspopt's test hand: three fingers of three revolute joints on a palm.
     Finger a lies in the plane z = 0.01 (axes z), so tests derive its
     kinematics and M_r by hand; its link a2 has an offset, rotated inertial
     frame. Finger b has a fixed joint in the middle (link b1_pad) and rotated
     joint frames; finger c has a continuous joint (c1). -->
<robot name="three_finger_hand">
  <link name="palm">
    <inertial><origin xyz="0 0 -0.01"/><mass value="0.3"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <collision><origin xyz="0 0 -0.01"/><geometry><box size="0.08 0.08 0.02"/></geometry></collision>
  </link>

  <!-- finger a: planar 3R, links 0.05, 0.04, tip 0.03 along x -->
  <joint name="a1" type="revolute">
    <parent link="palm"/><child link="a1_link"/>
    <origin xyz="0.02 0 0.01" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="1.2" effort="1.5" velocity="5"/>
  </joint>
  <link name="a1_link">
    <inertial><origin xyz="0.025 0 0"/><mass value="0.05"/>
      <inertia ixx="2e-6" ixy="0" ixz="0" iyy="1.2e-5" iyz="0" izz="1.1e-5"/></inertial>
    <collision><origin xyz="0.025 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.008" length="0.05"/></geometry></collision>
  </link>
  <joint name="a2" type="revolute">
    <parent link="a1_link"/><child link="a2_link"/>
    <origin xyz="0.05 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.6" effort="1.0" velocity="5"/>
  </joint>
  <link name="a2_link">
    <!-- offset and rotated: the frame of the principal axes -->
    <inertial><origin xyz="0.02 0.004 0.003" rpy="0.3 0.2 0.1"/><mass value="0.04"/>
      <inertia ixx="1.5e-6" ixy="0" ixz="0" iyy="6e-6" iyz="0" izz="5.5e-6"/></inertial>
    <collision><origin xyz="0.02 0 0"/><geometry><box size="0.04 0.014 0.014"/></geometry></collision>
  </link>
  <joint name="a3" type="revolute">
    <parent link="a2_link"/><child link="a3_link"/>
    <origin xyz="0.04 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5" effort="0.5" velocity="5"/>
  </joint>
  <link name="a3_link">
    <inertial><origin xyz="0.012 0 0"/><mass value="0.02"/>
      <inertia ixx="6e-7" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="2e-6"/></inertial>
    <collision><origin xyz="0.015 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="a_tip_joint" type="fixed">
    <parent link="a3_link"/><child link="a_tip"/>
    <origin xyz="0.03 0 0"/>
  </joint>
  <link name="a_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/>
      <inertia ixx="2e-7" ixy="0" ixz="0" iyy="2e-7" iyz="0" izz="2e-7"/></inertial>
    <collision><geometry><sphere radius="0.008"/></geometry></collision>
  </link>

  <!-- finger b: rotated joint frames, a fixed pad between b1 and b2 -->
  <joint name="b1" type="revolute">
    <parent link="palm"/><child link="b1_link"/>
    <origin xyz="-0.01 0.03 0.012" rpy="0 0 1.9"/><axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="2.0" velocity="5"/>
  </joint>
  <link name="b1_link">
    <inertial><origin xyz="0.01 0 0.005"/><mass value="0.03"/>
      <inertia ixx="3e-6" ixy="1e-7" ixz="0" iyy="4e-6" iyz="0" izz="4e-6"/></inertial>
    <collision><geometry><cylinder radius="0.009" length="0.02"/></geometry></collision>
  </link>
  <joint name="b1_pad_joint" type="fixed">
    <parent link="b1_link"/><child link="b1_pad"/>
    <origin xyz="0.02 0 0.004" rpy="0.2 -0.1 0.05"/>
  </joint>
  <link name="b1_pad">
    <inertial><origin xyz="0.005 0.001 0" rpy="0 0.4 0"/><mass value="0.015"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="1.5e-6"/></inertial>
  </link>
  <joint name="b2" type="revolute">
    <parent link="b1_pad"/><child link="b2_link"/>
    <origin xyz="0.012 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-0.2" upper="1.7" effort="1.2" velocity="5"/>
  </joint>
  <link name="b2_link">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.035"/>
      <inertia ixx="2e-6" ixy="0" ixz="0" iyy="7e-6" iyz="0" izz="7e-6"/></inertial>
    <collision><origin xyz="0.02 0 0"/><geometry><box size="0.04 0.015 0.015"/></geometry></collision>
  </link>
  <joint name="b3" type="revolute">
    <parent link="b2_link"/><child link="b3_link"/>
    <origin xyz="0.045 0 0" rpy="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.4" effort="0.8" velocity="5"/>
  </joint>
  <link name="b3_link">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.02"/>
      <inertia ixx="8e-7" ixy="0" ixz="0" iyy="2.5e-6" iyz="0" izz="2.5e-6"/></inertial>
    <collision><origin xyz="0.015 0 0"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>

  <!-- finger c: a continuous first joint -->
  <joint name="c1" type="continuous">
    <parent link="palm"/><child link="c1_link"/>
    <origin xyz="-0.01 -0.03 0.012" rpy="0 -1.2 -1.9"/><axis xyz="1 0 0"/>
    <limit effort="2.5" velocity="5"/>
  </joint>
  <link name="c1_link">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.03"/>
      <inertia ixx="3e-6" ixy="0" ixz="0" iyy="3e-6" iyz="0" izz="2e-6"/></inertial>
    <collision><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.009" length="0.02"/></geometry></collision>
  </link>
  <joint name="c2" type="revolute">
    <parent link="c1_link"/><child link="c2_link"/>
    <origin xyz="0 0 0.02"/><axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.6" effort="1.2" velocity="5"/>
  </joint>
  <link name="c2_link">
    <inertial><origin xyz="0 0 0.022"/><mass value="0.035"/>
      <inertia ixx="7e-6" ixy="0" ixz="0" iyy="7e-6" iyz="0" izz="2e-6"/></inertial>
    <collision><origin xyz="0 0 0.022"/><geometry><cylinder radius="0.008" length="0.044"/></geometry></collision>
  </link>
  <joint name="c3" type="revolute">
    <parent link="c2_link"/><child link="c3_link"/>
    <origin xyz="0 0 0.044"/><axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.6" effort="0.8" velocity="5"/>
  </joint>
  <link name="c3_link">
    <inertial><origin xyz="0 0 0.014"/><mass value="0.02"/>
      <inertia ixx="2.5e-6" ixy="0" ixz="0" iyy="2.5e-6" iyz="0" izz="8e-7"/></inertial>
    <collision><origin xyz="0 0 0.014"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
</robot>
