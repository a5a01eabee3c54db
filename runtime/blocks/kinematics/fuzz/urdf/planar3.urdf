<?xml version="1.0"?>
<!-- A planar arm of three revolute joints about z (links 0.5, 0.4, 0.2 m)
     and a fixed tool frame at the end: the robot of robot_basic.usc. -->
<robot name="planar3">
  <link name="base_link"/>
  <link name="link1">
    <visual><origin xyz="0.25 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.03" length="0.5"/></geometry></visual>
  </link>
  <link name="link2">
    <visual><origin xyz="0.2 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.025" length="0.4"/></geometry></visual>
  </link>
  <link name="link3">
    <visual><origin xyz="0.1 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></visual>
  </link>
  <link name="tool"/>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="50" velocity="1.5"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="30" velocity="1.5"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="10" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/><child link="tool"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>
</robot>
