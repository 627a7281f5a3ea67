<?xml version="1.0"?>
<robot name="broken">
  <link name="base_link"/>
  <joint name="j" type="revolute">
    <parent link="base_link"/>
    <child link="missing_child"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>
