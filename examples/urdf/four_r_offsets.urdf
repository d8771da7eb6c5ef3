<?xml version="1.0"?>
<!-- A planar 4R arm with what URDFs from CAD have: the base frame rotated and lifted
     before the first joint, fixed joints between moving ones with in-plane offsets and
     turns, one link frame flipped about x (its joint axis written as -z), a link 3 cm
     to the side (along the axes), and a side
     branch (a camera on a pan joint) off the chain. -->
<robot name="FourROffsets">
  <link name="world"/>
  <link name="pedestal"/>
  <link name="l1"/>
  <link name="l1_end"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l3_bracket"/>
  <link name="l4"/>
  <link name="flange"/>
  <link name="camera_mount"/>
  <link name="camera"/>
  <joint name="to_pedestal" type="fixed">
    <parent link="world"/><child link="pedestal"/>
    <origin xyz="0.2 -0.1 0.35" rpy="0 0 0.3"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="pedestal"/><child link="l1"/>
    <origin xyz="0.05 0.02 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="1" velocity="1"/>
  </joint>
  <joint name="l1_tube" type="fixed">
    <parent link="l1"/><child link="l1_end"/>
    <origin xyz="0.7 0.1 0" rpy="0 0 0.25"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1_end"/><child link="l2"/>
    <origin xyz="0.3 0 0" rpy="3.141592653589793 0 0"/><axis xyz="0 0 -1"/>
    <limit lower="-2.0" upper="2.0" effort="1" velocity="1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.8 -0.05 0.03"/><axis xyz="0 0 -1"/>
    <limit lower="-2.0" upper="2.0" effort="1" velocity="1"/>
  </joint>
  <joint name="bracket" type="fixed">
    <parent link="l3"/><child link="l3_bracket"/>
    <origin xyz="0.4 0 0" rpy="-3.141592653589793 0 -0.4"/>
  </joint>
  <joint name="j4" type="continuous">
    <parent link="l3_bracket"/><child link="l4"/>
    <origin xyz="0.2 0.1 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="to_flange" type="fixed">
    <parent link="l4"/><child link="flange"/>
    <origin xyz="0.45 0 0" rpy="0 0 0.5"/>
  </joint>
  <joint name="camera_fix" type="fixed">
    <parent link="l2"/><child link="camera_mount"/>
    <origin xyz="0.3 0 0.1" rpy="0 1.2 0"/>
  </joint>
  <joint name="camera_pan" type="revolute">
    <parent link="camera_mount"/><child link="camera"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
