<robot>
<link name="a"/><link name="a"/></robot>