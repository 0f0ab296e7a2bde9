<?xml version="1.0"?>
<robot name="xacro_macros" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="wheel_radius" value="0.1"/>
  <xacro:macro name="wheel" params="side y">
    <link name="${side}_wheel">
      <collision><geometry><cylinder radius="${wheel_radius}" length="0.02"/></geometry></collision>
    </link>
    <joint name="${side}_joint" type="continuous">
      <origin xyz="0 ${y} 0.1" rpy="${pi/2} 0 0"/><parent link="base"/><child link="${side}_wheel"/>
    </joint>
  </xacro:macro>
  <link name="base"/>
  <xacro:wheel side="left" y="0.2"/>
  <xacro:wheel side="right" y="-0.2"/>
</robot>
