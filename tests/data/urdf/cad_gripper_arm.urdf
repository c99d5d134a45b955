<?xml version="1.0"?>
<!-- A handmade 2-DOF arm (MIT OR Apache-2.0, part of rmc) whose last link carries the inertial of
     TALOS' gripper_left_motor_single_link as its CAD export gives it (example-robot-data
     talos_reduced.urdf): principal moments 7.86e-5, 1.47e-4, 2.32e-4 kg·m², 2.5 % off the triangle
     inequality. Used for the load warning and the strict-inertia option. -->
<robot name="cad_gripper">
  <link name="base"/>
  <link name="upper">
    <inertial><origin xyz="0 0 0.15"/><mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.002"/></inertial>
  </link>
  <link name="gripper_left_motor_single_link">
    <inertial><origin xyz="0.02589 -0.01284 -0.00640"/><mass value="0.14765"/>
      <inertia ixx="0.00011500000" ixy="0.00005200000" ixz="0.00002500000" iyy="0.00015300000" iyz="0.00003400000" izz="0.00019000000"/></inertial>
  </link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="20" velocity="2"/></joint>
  <joint name="wrist" type="revolute"><parent link="upper"/><child link="gripper_left_motor_single_link"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="5" velocity="2"/></joint>
</robot>
