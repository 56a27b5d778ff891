<!-- The robot team of seed 002 (docs/team.md): team_world owns the targets, hidden obstacles and
     the robots' kinematics and tells each robot what it senses; one team_robot node per robot
     (robot_0 ... robot_15: robots <= 16) runs its layers and talks to its teammates only over
     /team/share_info and /team/help_nego. Lockstep: the world waits for every robot alive.
       roslaunch harmonic_nav team.launch robots:=3 map:=$(rospack find harmonic_nav)/maps/...yaml
         [small:=2] [big:=1] [obstacles:=2] [seed:=1] [rviz:=false] [drop_share:=0.2]
     /team_world/status (JSON, latched) says targets returned, collisions, and done.
     first_robot:=K last_robot:=L start robots K..L only (the others elsewhere).
     robot_machine:=NAME runs every team_robot on the launch <machine> NAME (declare it in a
     launch file of your own that includes this one; see docs/team.md). -->
<launch>
  <arg name="robots" default="3"/>
  <arg name="map" default="$(find harmonic_nav)/maps/turtlebot3_world/map.yaml"/>
  <arg name="small" default="2"/>
  <arg name="big" default="1"/>
  <arg name="obstacles" default="2"/>
  <arg name="seed" default="1"/>
  <arg name="sector" default="1.0"/>
  <arg name="law" default="newton"/>
  <arg name="field_model" default="gaussian"/>
  <arg name="time_limit" default="600"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="fail_timeout" default="3.0"/>
  <arg name="drop_share" default="0.0"/>
  <arg name="robot_machine" default=""/>
  <arg name="first_robot" default="0"/>
  <arg name="last_robot" default="$(eval arg('robots') - 1)"/>
  <arg name="rviz" default="true"/>
  <arg name="world" default="true"/>

  <node if="$(arg world)" pkg="harmonic_nav" type="team_world" name="team_world" output="screen"
        required="true">
    <param name="map" value="$(arg map)"/>
    <param name="robots" value="$(arg robots)"/>
    <param name="small" value="$(arg small)"/>
    <param name="big" value="$(arg big)"/>
    <param name="obstacles" value="$(arg obstacles)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="sector" value="$(arg sector)"/>
    <param name="law" value="$(arg law)"/>
    <param name="field_model" value="$(arg field_model)"/>
    <param name="time_limit" value="$(arg time_limit)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="fail_timeout" value="$(arg fail_timeout)"/>
  </node>
  <include file="$(find harmonic_nav)/launch/team_robots.launch"
           if="$(eval arg('first_robot') &lt;= arg('last_robot'))">
    <arg name="index" value="$(arg first_robot)"/>
    <arg name="last" value="$(arg last_robot)"/>
    <arg name="robots" value="$(arg robots)"/>
    <arg name="map" value="$(arg map)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="sector" value="$(arg sector)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="field_model" value="$(arg field_model)"/>
    <arg name="drop_share" value="$(arg drop_share)"/>
    <arg name="machine" value="$(arg robot_machine)"/>
  </include>
  <group if="$(arg rviz)">
    <node pkg="harmonic_nav" type="map_server" name="map_server" args="$(arg map)"/>
    <node pkg="rviz" type="rviz" name="rviz" args="-d $(find harmonic_nav)/rviz/team.rviz"/>
  </group>
</launch>
