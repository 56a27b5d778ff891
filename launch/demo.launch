<!-- The navigation demo: map_server + sim_base (launch/sim.launch) + global_planner +
     local_planner (the move_base action server with the harmonic local window), and rviz
     unless rviz:=false. Usage:
       scripts/run roslaunch harmonic_nav demo.launch [map:=/path/map.yaml] [rviz:=false] [rviz_view:=map|follow]
         [x:=0.5 y:=0.5 yaw:=0.0] [obstacles:=0] [obstacle_seed:=1] [respawn_sim:=false] -->
<launch>
  <arg name="map" default="$(find harmonic_nav)/maps/lse_arena/lse_arena.yaml"/>
  <arg name="rviz" default="true"/>
  <arg name="rviz_view" default="map"/>
  <arg name="x" default="0.5"/>
  <arg name="y" default="0.5"/>
  <arg name="yaw" default="0.0"/>
  <arg name="obstacles" default="0"/>
  <arg name="obstacle_seed" default="1"/>
  <arg name="respawn_sim" default="false"/>

  <include file="$(find harmonic_nav)/launch/sim.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="rviz_view" value="$(arg rviz_view)"/>
    <arg name="x" value="$(arg x)"/>
    <arg name="y" value="$(arg y)"/>
    <arg name="yaw" value="$(arg yaw)"/>
    <arg name="obstacles" value="$(arg obstacles)"/>
    <arg name="obstacle_seed" value="$(arg obstacle_seed)"/>
    <arg name="move_base" value="false"/>
    <arg name="respawn_sim" value="$(arg respawn_sim)"/>
  </include>

  <node pkg="harmonic_nav" type="global_planner" name="global_planner" output="screen">
    <rosparam file="$(find harmonic_nav)/launch/global_planner.yaml" command="load"/>
  </node>

  <node pkg="harmonic_nav" type="local_planner" name="move_base" output="screen">
    <rosparam file="$(find harmonic_nav)/launch/local_planner.yaml" command="load"/>
  </node>
</launch>
