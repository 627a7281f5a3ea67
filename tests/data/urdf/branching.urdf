<?xml version="1.0"?>
<!-- A chassis with two arms: the EE of one is not reachable through the chain of the other. -->
<robot name="branching">
  <link name="base_link"/>
  <link name="left_base"/><link name="left_tip"/>
  <link name="right_base"/><link name="right_tip"/>
  <joint name="lm" type="fixed"><parent link="base_link"/><child link="left_base"/><origin xyz="0 0.3 0.4"/></joint>
  <joint name="rm" type="fixed"><parent link="base_link"/><child link="right_base"/><origin xyz="0 -0.3 0.4"/></joint>
  <joint name="l1" type="revolute"><parent link="left_base"/><child link="left_tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="r1" type="revolute"><parent link="right_base"/><child link="right_tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>
