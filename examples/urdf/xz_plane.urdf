<?xml version="1.0"?>
<!-- A 4R arm whose axes are along y: it moves in the base's x-z plane (a vertical arm,
     the usual way a planar arm is written for Gazebo). -->
<robot name="XzPlane">
  <link name="base_link"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="ee"/>
  <joint name="q1" type="revolute">
    <parent link="base_link"/><child link="a"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="q2" type="revolute">
    <parent link="a"/><child link="b"/><origin xyz="0 0 0.9"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="q3" type="revolute">
    <parent link="b"/><child link="c"/><origin xyz="0.1 0 0.7"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="q4" type="continuous">
    <parent link="c"/><child link="d"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="ee_fix" type="fixed">
    <parent link="d"/><child link="ee"/><origin xyz="0 0 0.3"/>
  </joint>
</robot>
