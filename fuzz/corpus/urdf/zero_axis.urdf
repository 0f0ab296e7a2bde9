<robot name="zero_axis">
  <link name="base"/>
  <link name="fork"/>
  <link name="wheel"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <joint name="steer" type="continuous"><parent link="base"/><child link="fork"/><axis xyz="0 0 0"/></joint>
  <joint name="spin" type="continuous">
    <origin xyz="0.05 0 -0.1"/><parent link="fork"/><child link="wheel"/><axis xyz="0 1 0"/>
  </joint>
</robot>
