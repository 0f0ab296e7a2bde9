<robot name="vector_count">
  <link name="base"/>
  <link name="wheel"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <joint name="spin" type="continuous">
    <origin xyz="0 0.1"/><parent link="base"/><child link="wheel"/><axis xyz="0 one 0"/>
  </joint>
</robot>
