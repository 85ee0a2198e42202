<?xml version="1.0"?>
<robot name="twoarms" xmlns:rodchain="https://rodchain.dev/urdf/1">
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
