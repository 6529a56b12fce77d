<?xml version="1.0"?>
<!-- The 7-DoF arm of arm7.skeleton.json as a URDF, for the peer tools that read URDF (ikpy,
     Pinocchio): the same joints, offsets, axes and limits. -->
<robot name="arm7">
  <link name="base"/>
  <link name="shoulder_yaw"/>
  <link name="shoulder_pitch"/>
  <link name="upperarm_roll"/>
  <link name="elbow"/>
  <link name="forearm_roll"/>
  <link name="wrist_pitch"/>
  <link name="wrist_roll"/>
  <link name="tool"/>
  <joint name="shoulder_yaw" type="revolute">
    <parent link="base"/><child link="shoulder_yaw"/>
    <origin xyz="0 0 0.34" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="1" velocity="1"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder_yaw"/><child link="shoulder_pitch"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.09" upper="2.09" effort="1" velocity="1"/>
  </joint>
  <joint name="upperarm_roll" type="revolute">
    <parent link="shoulder_pitch"/><child link="upperarm_roll"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upperarm_roll"/><child link="elbow"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.09" upper="2.09" effort="1" velocity="1"/>
  </joint>
  <joint name="forearm_roll" type="revolute">
    <parent link="elbow"/><child link="forearm_roll"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="1" velocity="1"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm_roll"/><child link="wrist_pitch"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.09" upper="2.09" effort="1" velocity="1"/>
  </joint>
  <joint name="wrist_roll" type="revolute">
    <parent link="wrist_pitch"/><child link="wrist_roll"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="1" velocity="1"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="wrist_roll"/><child link="tool"/>
    <origin xyz="0 0 0.126" rpy="0 0 0"/>
  </joint>
</robot>
