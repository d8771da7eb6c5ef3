<?xml version="1.0"?>
<!-- R-P-R-R: a telescoping second link (prismatic along it, 0.2 to 0.9 m). -->
<robot name="Rprr">
  <link name="base"/><link name="l1"/><link name="slide"/><link name="l3"/><link name="l4"/><link name="tip"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="extend" type="prismatic">
    <parent link="l1"/><child link="slide"/>
    <origin xyz="0.9 0 0" rpy="0 0 0.4"/><axis xyz="1 0 0"/>
    <limit lower="0.2" upper="0.9" effort="1" velocity="1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="slide"/><child link="l3"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/>
  </joint>
  <joint name="j4" type="continuous">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.7 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="tip_fix" type="fixed">
    <parent link="l4"/><child link="tip"/><origin xyz="0.4 0 0"/>
  </joint>
</robot>
