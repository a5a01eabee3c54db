<robot name="x">
 <link name="a"/><link name="b"/>
 <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1 0 0" rpy="0 0 1.5"/><axis xyz="0 0 1"/></joint>
</robot>
