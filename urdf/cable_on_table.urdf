<?xml version="1.0"?>
<!--
  A cable lying on a table, dragged and lifted by a gripper (docs/contact.md; `cargo run
  (release) example cable_on_table`). SI units; world z up, gravity -z.

  The base carries the table: a box whose top is the plane z = 0 from x = -0.3 to 1.7 m
  (its <collision> becomes a fixed collider). A carriage on a prismatic joint along x
  (`drag`) carries a gripper on a prismatic joint along z (`lift`), both on stiff position
  motors; the gripper holds the cable's end clamped along +x, 5 mm above the table.
  The cable: 1 m, r = 4 mm, E = 100 MPa (a soft jacketed cable, EI = 0.020 N·m²), 2000 kg/m³
  (0.99 N/m of weight, wL³/EI = 49), 100 elements, carrying its weight, its end free; it
  settles onto the table from its straight start 1 mm above it (r = 4 mm, table at 0).
  Lifted by 0.2 m it hangs in a heavy elastica down to a touch-down point and lies flat beyond.
-->
<robot name="cable_on_table" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <link name="base">
    <inertial><mass value="50"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><origin xyz="0.7 0 -0.02"/><geometry><box size="2.0 0.4 0.04"/></geometry></collision>
  </link>

  <link name="carriage">
    <inertial><mass value="1.0"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <joint name="drag" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0 0 0.005"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="1.0" effort="500" velocity="2"/>
  </joint>

  <link name="gripper">
    <inertial><mass value="0.5"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <visual><geometry><box size="0.03 0.03 0.03"/></geometry></visual>
  </link>
  <joint name="lift" type="prismatic">
    <parent link="carriage"/><child link="gripper"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.5" effort="500" velocity="2"/>
  </joint>

  <!-- the cable: its frame is the rod's base frame, +z along the world's +x -->
  <link name="cable">
    <visual><origin xyz="0 0 0.5"/><geometry><cylinder radius="0.004" length="1.0"/></geometry></visual>
    <collision><origin xyz="0 0 0.5"/><geometry><cylinder radius="0.004" length="1.0"/></geometry></collision>
  </link>
  <joint name="cable_clamp" type="fixed">
    <parent link="gripper"/><child link="cable"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <rodchain:motor joint="drag" type="position" stiffness="5000" damping="200" target="0"/>
  <rodchain:motor joint="lift" type="position" stiffness="5000" damping="200" target="0"/>

  <rodchain:flexible link="cable" youngs_modulus="100e6" shear_modulus="35e6" density="2000"
      model="auto" segments="100">
    <rodchain:tip type="free"/>
  </rodchain:flexible>
</robot>
