<?xml version="1.0"?>
<!--
  A spatial parallel continuum manipulator with the rodchain URDF extension
  (docs/urdf-extension.md): three glass-fibre rods, each clamped on a carriage that a
  prismatic joint lifts along a vertical rail, hold a platform between them; nothing else
  holds it. SI units; world z up; gravity -z.

  Rails at radius R_b = 0.15 m, at φ = 0°, 120°, 240° about z; each carriage (`lift1` to
  `lift3`, position motors) starts 0.1 m up. The rods: r = 1 mm, L = 0.4 m, E = 56 GPa,
  G = 21.5 GPa, ρ = 1900 kg/m³ (the paper's glass fibre), with their weight; EI = 0.04398 N·m²,
  EA/L = 4.398e5 N/m. Each leans inwards by β = asin((R_b − R_p)/L) = asin(0.225) =
  0.226943 rad (13.0°) towards a platform circle of R_p = 0.06 m: rod i's base frame on its
  carriage has rpy = (0, −β, φ_i), so its +z is (−sin β cos φ, −sin β sin φ, cos β) and its
  straight tip lies at radius R_b − L sin β = R_p, L cos β = 0.389744 m above the carriage.

  The platform (0.2 kg, an aluminium triangle plate; its frame at the centre of the rods'
  tip circle, world-aligned at load, 0.489744 m up; its centre of mass 4 mm above) is the
  child of `rod1` (URDF is a tree), placed at that rod's straight end: in rod1's frame at
  (−R_p cos β, 0, L + R_p sin β) = (−0.058462, 0, 0.4135), rpy (0, β, 0). Rod 1's tip is
  clamped there by default; rods 2 and 3 name their clamps on the platform, at
  (R_p cos φ, R_p sin φ, 0) with the rods' own rpy (0, −β, φ). So all three are straight and
  unstressed at load; the platform's weight (1.96 N) then loads each by ~0.67 N, 6 % of a
  clamped rod's buckling load 4π²EI/L² = 10.85 N.

  Lifting the carriages unequally tilts and shifts the platform: the rods are nearly
  inextensible, so their tips follow the carriages, and they bend (and twist) to the
  platform's pose, which their elastic equilibrium with its weight decides. model="auto"
  gives thin-extensible (clamps; the mechanism is spatial).

  Carriages: 0.3 kg; their rotational inertia is 1e-3 kg·m², not a 5 cm block's 1.25e-4, for
  rapier's Gauss-Seidel (docs/urdf-extension.md); statics do not depend on it. Motors: 2e4 N/m,
  damping 155 N·s/m (critical for 0.3 kg), at most 20 N (a small linear actuator): the
  carriages sit 0.18 mm below their targets under their weight and the rods' (read their
  positions, not the targets). Without the force limit a 3 cm step target moves a carriage
  2 cm within one 1/60 s step, and the rods' next solves fail in one substep before they
  recover (the README's envelope has that variant).
-->
<robot name="tripod" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <link name="frame">
    <inertial><mass value="20"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.2" length="0.02"/></geometry></visual>
    <visual><origin xyz="0.165 0 0.15"/><geometry><box size="0.02 0.03 0.3"/></geometry></visual>
    <visual><origin xyz="-0.0825 0.142894 0.15"/><geometry><box size="0.02 0.03 0.3"/></geometry></visual>
    <visual><origin xyz="-0.0825 -0.142894 0.15"/><geometry><box size="0.02 0.03 0.3"/></geometry></visual>
  </link>

  <link name="carriage1">
    <inertial><mass value="0.3"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><geometry><box size="0.04 0.05 0.03"/></geometry></visual>
  </link>
  <joint name="lift1" type="prismatic">
    <parent link="frame"/><child link="carriage1"/>
    <origin xyz="0.15 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-0.09" upper="0.15" effort="200" velocity="1"/>
  </joint>

  <link name="carriage2">
    <inertial><mass value="0.3"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><geometry><box size="0.04 0.05 0.03"/></geometry></visual>
  </link>
  <joint name="lift2" type="prismatic">
    <parent link="frame"/><child link="carriage2"/>
    <origin xyz="-0.075 0.129903811 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-0.09" upper="0.15" effort="200" velocity="1"/>
  </joint>

  <link name="carriage3">
    <inertial><mass value="0.3"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><geometry><box size="0.04 0.05 0.03"/></geometry></visual>
  </link>
  <joint name="lift3" type="prismatic">
    <parent link="frame"/><child link="carriage3"/>
    <origin xyz="-0.075 -0.129903811 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-0.09" upper="0.15" effort="200" velocity="1"/>
  </joint>

  <link name="rod1">
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.001" length="0.4"/></geometry></visual>
  </link>
  <joint name="rod1_clamp" type="fixed">
    <parent link="carriage1"/><child link="rod1"/>
    <origin rpy="0 -0.22694303617851994 0"/>
  </joint>

  <link name="rod2">
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.001" length="0.4"/></geometry></visual>
  </link>
  <joint name="rod2_clamp" type="fixed">
    <parent link="carriage2"/><child link="rod2"/>
    <origin rpy="0 -0.22694303617851994 2.0943951023931953"/>
  </joint>

  <link name="rod3">
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.001" length="0.4"/></geometry></visual>
  </link>
  <joint name="rod3_clamp" type="fixed">
    <parent link="carriage3"/><child link="rod3"/>
    <origin rpy="0 -0.22694303617851994 4.1887902047863905"/>
  </joint>

  <!-- a 0.2 kg triangle plate of 0.08 m radius: I ≈ m r²/4 = 3.2e-4, 6.4e-4 about z -->
  <link name="platform">
    <inertial><origin xyz="0 0 0.004"/><mass value="0.2"/>
      <inertia ixx="3.2e-4" ixy="0" ixz="0" iyy="3.2e-4" iyz="0" izz="6.4e-4"/></inertial>
    <visual><origin xyz="0 0 0.004"/><geometry><cylinder radius="0.075" length="0.008"/></geometry></visual>
  </link>
  <joint name="platform_mount" type="fixed">
    <parent link="rod1"/><child link="platform"/>
    <origin xyz="-0.058461525809715226 0 0.4135" rpy="0 0.22694303617851994 0"/>
  </joint>

  <rodchain:motor joint="lift1" type="position" stiffness="2e4" damping="155" target="0" max_force="20"/>
  <rodchain:motor joint="lift2" type="position" stiffness="2e4" damping="155" target="0" max_force="20"/>
  <rodchain:motor joint="lift3" type="position" stiffness="2e4" damping="155" target="0" max_force="20"/>

  <rodchain:flexible link="rod1" youngs_modulus="56e9" shear_modulus="21.5e9" density="1900"
      model="auto" segments="50"/>
  <rodchain:flexible link="rod2" youngs_modulus="56e9" shear_modulus="21.5e9" density="1900"
      model="auto" segments="50">
    <rodchain:tip type="clamp" link="platform" xyz="-0.03 0.051961524 0"
        rpy="0 -0.22694303617851994 2.0943951023931953"/>
  </rodchain:flexible>
  <rodchain:flexible link="rod3" youngs_modulus="56e9" shear_modulus="21.5e9" density="1900"
      model="auto" segments="50">
    <rodchain:tip type="clamp" link="platform" xyz="-0.03 -0.051961524 0"
        rpy="0 -0.22694303617851994 4.1887902047863905"/>
  </rodchain:flexible>
</robot>
