<robot name="missing_name">
  <link name="base"/>
  <link>
    <collision><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision>
  </link>
</robot>
