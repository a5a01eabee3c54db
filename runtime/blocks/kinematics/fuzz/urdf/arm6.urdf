<?xml version="1.0"?>
<!-- A 6-DOF arm: shoulder yaw (z) and pitch (y) 0.3 m above the base,
     upper arm 0.4 m and forearm 0.35 m (elbow pitch about y), a spherical
     wrist (z, y, z) and a tool flange 0.1 m beyond it, turned 90 degrees
     about its z. robot_cart.usc mounts robot_basic.usc with this model. -->
<robot name="arm6">
  <link name="base_link">
    <visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.08" length="0.3"/></geometry></visual>
  </link>
  <link name="shoulder"/>
  <link name="upper_arm">
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></visual>
  </link>
  <link name="forearm">
    <visual><origin xyz="0 0 0.175"/><geometry><cylinder radius="0.04" length="0.35"/></geometry></visual>
  </link>
  <link name="wrist1"/>
  <link name="wrist2"/>
  <link name="wrist3"/>
  <link name="tool"/>

  <joint name="shoulder_yaw" type="revolute">
    <parent link="base_link"/><child link="shoulder"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="100" velocity="1.5"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder"/><child link="upper_arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="1.5"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="60" velocity="1.5"/>
  </joint>
  <joint name="wrist_roll1" type="revolute">
    <parent link="forearm"/><child link="wrist1"/>
    <origin xyz="0 0 0.35"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="20" velocity="2"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist1"/><child link="wrist2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="20" velocity="2"/>
  </joint>
  <joint name="wrist_roll2" type="revolute">
    <parent link="wrist2"/><child link="wrist3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="10" velocity="2"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="wrist3"/><child link="tool"/>
    <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/>
  </joint>
</robot>
