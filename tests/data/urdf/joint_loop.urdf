<?xml version="1.0"?>
<!-- A one-joint arm plus a link that is its own parent (joint spin): urdfdom would leak such a model. -->
<robot name="joint_loop">
  <link name="base_link"/><link name="arm_base_link"/><link name="tool0"/><link name="spare"/>
  <joint name="mount" type="fixed"><parent link="base_link"/><child link="arm_base_link"/><origin xyz="0 0 0.4"/></joint>
  <joint name="elbow" type="revolute"><parent link="arm_base_link"/><child link="tool0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" velocity="1" effort="1"/></joint>
  <joint name="spin" type="fixed"><parent link="spare"/><child link="spare"/></joint>
</robot>
