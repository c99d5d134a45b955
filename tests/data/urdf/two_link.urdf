<?xml version="1.0"?>
<!-- A planar 2-link arm (MIT OR Apache-2.0, part of rmc) with exactly known parameters, moving in the
     vertical x-z plane (both axes +y, gravity -z). tests/python/fmu_support/two_link.py writes its
     dynamics in closed form from these numbers: link i of length l_i, mass m_i, centre of mass at c_i on
     the link's x axis, inertia I_i about the y axis through the centre of mass.
       l1 = 0.5 m, m1 = 2.0 kg, c1 = 0.25 m, I1 = 0.04 kg·m²
       l2 = 0.4 m, m2 = 1.0 kg, c2 = 0.20 m, I2 = 0.01 kg·m²
     No friction, damping or armature; the tool frame is at the end of link 2 (load it with the tool as the
     tip, the CLI's tip option: the default tip is link2, whose origin is the elbow). -->
<robot name="two_link">
  <link name="base"/>
  <link name="link1">
    <inertial><origin xyz="0.25 0 0"/><mass value="2.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.2 0 0"/><mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="link1"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="60" velocity="4"/></joint>
  <joint name="elbow" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="60" velocity="4"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="link2"/><child link="tool"/><origin xyz="0.4 0 0"/></joint>
</robot>
