<?xml version="1.0"?>
<robot name="carriages" xmlns:rodchain="https://rodchain.dev/urdf/1">
  <link name="base">
    <inertial><mass value="5"/><inertia ixx="1e-2" ixy="0" ixz="0" iyy="1e-2" iyz="0" izz="1e-2"/></inertial>
  </link>
  <link name="A">
    <inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <joint name="ja" type="prismatic">
    <parent link="base"/><child link="A"/>
    <origin xyz="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="B">
    <inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <joint name="jb" type="prismatic">
    <parent link="base"/><child link="B"/>
    <origin xyz="0 0 0.3"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="rod">
    <visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.001" length="0.3"/></geometry></visual>
  </link>
  <joint name="rodclamp" type="fixed">
    <parent link="A"/><child link="rod"/>
    <origin xyz="0 0 0"/>
  </joint>
  <rodchain:motor joint="ja" type="position" stiffness="2000" damping="100" target="0"/>
  <rodchain:motor joint="jb" type="position" stiffness="2000" damping="100" target="0"/>
  <rodchain:flexible link="rod" youngs_modulus="56e9" shear_modulus="21.5e9" density="1900" segments="50">
    <rodchain:tip type="clamp" link="B" xyz="0 0 0"/>
  </rodchain:flexible>
</robot>
