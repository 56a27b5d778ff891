<!-- team.launch's robots: team_robot in namespace robot_<index>, then this file again for
     index + 1 while index + 1 < robots. machine: the launch <machine> to run them on ("": this
     one). Include it directly to start only some robots: index:=K last:=K runs robot_K alone; the
     defaults (robots 0..2 of 3 on the package's turtlebot3_world) are team.launch's. -->
<launch>
  <arg name="index" default="0"/>
  <arg name="robots" default="3"/>
  <arg name="last" default="$(eval arg('robots') - 1)"/>
  <arg name="map" default="$(find harmonic_nav)/maps/turtlebot3_world/map.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="sector" default="1.0"/>
  <arg name="law" default="newton"/>
  <arg name="field_model" default="gaussian"/>
  <arg name="drop_share" default="0.0"/>
  <arg name="machine" default=""/>

  <group ns="robot_$(arg index)">
    <node pkg="harmonic_nav" type="team_robot" name="team_robot" machine="$(arg machine)">
      <param name="robot" value="$(arg index)"/>
      <param name="robots" value="$(arg robots)"/>
      <param name="map" value="$(arg map)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="sector" value="$(arg sector)"/>
      <param name="law" value="$(arg law)"/>
      <param name="field_model" value="$(arg field_model)"/>
      <param name="drop_share" value="$(arg drop_share)"/>
    </node>
  </group>
  <include file="$(find harmonic_nav)/launch/team_robots.launch"
           if="$(eval arg('index') + 1 &lt;= arg('last'))">
    <arg name="index" value="$(eval arg('index') + 1)"/>
    <arg name="robots" value="$(arg robots)"/>
    <arg name="last" value="$(arg last)"/>
    <arg name="map" value="$(arg map)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="sector" value="$(arg sector)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="field_model" value="$(arg field_model)"/>
    <arg name="drop_share" value="$(arg drop_share)"/>
    <arg name="machine" value="$(arg machine)"/>
  </include>
</launch>
