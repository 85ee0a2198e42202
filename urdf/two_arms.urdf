<?xml version="1.0"?>
<!--
  A stiff rod in high tension between two light motor-driven bodies, with the rodchain URDF
  extension (docs/urdf-extension.md). SI units; world z up; gravity -z.

  base (fixed) - `q1` (revolute about y, at the origin) - arm1 (0.3 kg, centre of mass 0.05 m
  up); base - `q2` (revolute about y, 0.3 m along +x) - arm2, the same. Both motors are
  position motors (k = 50 N·m/rad, damping 2). A 0.3 m glass-fibre rod (r = 1 mm,
  EA/L = 586 kN/m) is clamped to both arm tips, 0.1 m above the joints. Targets q1 = -0.6,
  q2 = 0.6 turn the arms apart; the rod barely lets them move (2.5 mrad) and carries
  298.6 N, the motors' 29.87 N·m over the 0.1 m arms. Neither end moves freely, so the rod's
  springs sit at its elastic centre and rapier's joints need more sweeps to carry the load
  (docs/coupling.md, "Rods between jointed bodies").
-->
<robot name="two_arms" xmlns:rodchain="https://rodchain.dev/urdf/1">
  <link name="base">
    <inertial><mass value="5"/><inertia ixx="1e-2" ixy="0" ixz="0" iyy="1e-2" iyz="0" izz="1e-2"/></inertial>
  </link>
  <link name="arm1">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.3"/><inertia ixx="3e-4" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
  <joint name="q1" type="revolute">
    <parent link="base"/><child link="arm1"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="5"/>
  </joint>
  <link name="arm2">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.3"/><inertia ixx="3e-4" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
  <joint name="q2" type="revolute">
    <parent link="base"/><child link="arm2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="5"/>
  </joint>
  <link name="rod">
    <visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.001" length="0.3"/></geometry></visual>
  </link>
  <joint name="rodclamp" type="fixed">
    <parent link="arm1"/><child link="rod"/>
    <origin xyz="0 0 0.1" rpy="0 1.5707963267948966 0"/>
  </joint>
  <rodchain:motor joint="q1" type="position" stiffness="50" damping="2" target="0"/>
  <rodchain:motor joint="q2" type="position" stiffness="50" damping="2" target="0"/>
  <rodchain:flexible link="rod" youngs_modulus="56e9" shear_modulus="21.5e9" density="1900" segments="50">
    <rodchain:tip type="clamp" link="arm2" xyz="0 0 0.1" rpy="0 1.5707963267948966 0"/>
  </rodchain:flexible>
</robot>
