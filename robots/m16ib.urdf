<?xml version="1.0"?>
<!-- The Fanuc M16iB of robots/m16ib.json written as a URDF, for the test that both give the
     same controller. Link link_i turns with joint_i; frame_i (a fixed child of link_i) is DH
     frame i, where the capsules of robots/m16ib_capsules.json live. Joint i+1 sits at
     Tz(d_i) Tx(a_i) Rx(alpha_i) on link_i, as in the DH convention. -->
<robot name="m16ib_urdf">
  <link name="base"/>
  <joint name="joint_1" type="revolute">
    <parent link="base"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="1.0" effort="100"/>
  </joint>
  <link name="link_1"/>
  <joint name="frame_1_joint" type="fixed">
    <parent link="link_1"/>
    <child link="frame_1"/>
    <origin xyz="0.15 0 0.65" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="frame_1"/>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.15 0 0.65" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="3.141592653589793" velocity="1.0" effort="100"/>
  </joint>
  <link name="link_2"/>
  <joint name="frame_2_joint" type="fixed">
    <parent link="link_2"/>
    <child link="frame_2"/>
    <origin xyz="0.77 0 0.0" rpy="0.0 0 0"/>
  </joint>
  <link name="frame_2"/>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.77 0 0.0" rpy="0.0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="1.0" effort="100"/>
  </joint>
  <link name="link_3"/>
  <joint name="frame_3_joint" type="fixed">
    <parent link="link_3"/>
    <child link="frame_3"/>
    <origin xyz="0.1 0 0.0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="frame_3"/>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.1 0 0.0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="1.0" effort="100"/>
  </joint>
  <link name="link_4"/>
  <joint name="frame_4_joint" type="fixed">
    <parent link="link_4"/>
    <child link="frame_4"/>
    <origin xyz="0.0 0 0.74" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="frame_4"/>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.0 0 0.74" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" velocity="0.5" effort="100"/>
  </joint>
  <link name="link_5"/>
  <joint name="frame_5_joint" type="fixed">
    <parent link="link_5"/>
    <child link="frame_5"/>
    <origin xyz="0.0 0 0.0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="frame_5"/>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.0 0 0.0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="0.5" effort="100"/>
  </joint>
  <link name="link_6"/>
  <joint name="frame_6_joint" type="fixed">
    <parent link="link_6"/>
    <child link="frame_6"/>
    <origin xyz="0.0 0 0.1" rpy="0.0 0 0"/>
  </joint>
  <link name="frame_6"/>
</robot>
