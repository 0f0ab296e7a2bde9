<robot name="fixed_drive_wheel">
  <link name="base"/>
  <link name="left_wheel"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <link name="caster_wheel"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.02"/></geometry></collision></link>
  <joint name="left_wheel_joint" type="fixed">
    <origin xyz="0 0.2 0.1"/><parent link="base"/><child link="left_wheel"/>
  </joint>
  <joint name="caster_joint" type="continuous">
    <origin xyz="-0.2 0 0.04"/><parent link="base"/><child link="caster_wheel"/><axis xyz="0 1 0"/>
  </joint>
</robot>
