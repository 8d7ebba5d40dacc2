<?xml version="1.0"?>
<!-- graspopt's planar test hand: two 2R fingers in the plane z = 0 (axes z),
     mounted at x = -0.03 ("left") and x = +0.03 ("right") on a palm whose box
     lies below the plane. Every collision shape is a sphere at a link's middle
     or a box, so tests derive distances by hand. Links 0.04 and 0.03 long;
     the tip links sit at the fingertips (fixed joints). -->
<robot name="planar_two_finger_hand">
  <link name="palm">
    <inertial><mass value="0.2"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <collision><origin xyz="0 0 -0.015"/><geometry><box size="0.1 0.04 0.01"/></geometry></collision>
  </link>

  <joint name="l1" type="revolute">
    <parent link="palm"/><child link="l1_link"/>
    <origin xyz="-0.03 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="1.0" velocity="5"/>
  </joint>
  <link name="l1_link">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.02"/>
      <inertia ixx="1e-7" ixy="0" ixz="0" iyy="2.7e-6" iyz="0" izz="2.7e-6"/></inertial>
    <collision><origin xyz="0.02 0 0"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <joint name="l2" type="revolute">
    <parent link="l1_link"/><child link="l2_link"/>
    <origin xyz="0.04 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="0.5" velocity="5"/>
  </joint>
  <link name="l2_link">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.015"/>
      <inertia ixx="1e-7" ixy="0" ixz="0" iyy="1.1e-6" iyz="0" izz="1.1e-6"/></inertial>
    <collision><origin xyz="0.015 0 0"/><geometry><sphere radius="0.006"/></geometry></collision>
  </link>
  <joint name="l_tip_joint" type="fixed">
    <parent link="l2_link"/><child link="l_tip"/><origin xyz="0.03 0 0"/>
  </joint>
  <link name="l_tip"/>

  <joint name="r1" type="revolute">
    <parent link="palm"/><child link="r1_link"/>
    <origin xyz="0.03 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="6.3" effort="1.0" velocity="5"/>
  </joint>
  <link name="r1_link">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.02"/>
      <inertia ixx="1e-7" ixy="0" ixz="0" iyy="2.7e-6" iyz="0" izz="2.7e-6"/></inertial>
    <collision><origin xyz="0.02 0 0"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <joint name="r2" type="revolute">
    <parent link="r1_link"/><child link="r2_link"/>
    <origin xyz="0.04 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="0.5" velocity="5"/>
  </joint>
  <link name="r2_link">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.015"/>
      <inertia ixx="1e-7" ixy="0" ixz="0" iyy="1.1e-6" iyz="0" izz="1.1e-6"/></inertial>
    <collision><origin xyz="0.015 0 0"/><geometry><sphere radius="0.006"/></geometry></collision>
  </link>
  <joint name="r_tip_joint" type="fixed">
    <parent link="r2_link"/><child link="r_tip"/><origin xyz="0.03 0 0"/>
  </joint>
  <link name="r_tip"/>
</robot>
