<!-- Map server + simulated base (+ rviz). Usage:
       scripts/run roslaunch harmonic_nav sim.launch [map:=/path/map.yaml] [rviz:=false] [rviz_view:=map|follow]
         [x:=1.0 y:=0.7 yaw:=0.0] [drift:=true] [second_robot:=true] [obstacles:=3]
         [move_base:=true] [respawn_sim:=true] -->
<launch>
  <arg name="map" default="$(find harmonic_nav)/maps/lse_arena/lse_arena.yaml"/>
  <arg name="rviz" default="true"/>
  <!-- rviz's view: the whole map (map) or centred on the robot (follow). -->
  <arg name="rviz_view" default="map"/>
  <arg name="x" default="1.0"/>
  <arg name="y" default="0.7"/>
  <arg name="yaw" default="0.0"/>
  <!-- Odometry drift with a re-localisation every 5 s (launch/sim_drift.yaml). -->
  <arg name="drift" default="false"/>
  <!-- A second robot in namespace robot2 (frames robot2/odom, robot2/base_link). -->
  <arg name="second_robot" default="false"/>
  <!-- Seeded random moving obstacles (discs of 0.1 m at 0.15 m/s). -->
  <arg name="obstacles" default="0"/>
  <arg name="obstacle_seed" default="1"/>
  <!-- The move_base action server with the TRIVIAL straight-line follower (no obstacle
       avoidance; a stand-in until the potential-field planners are wired in). -->
  <arg name="move_base" default="false"/>
  <!-- Restart sim_base when it dies (the robot starts again at x, y, yaw). -->
  <arg name="respawn_sim" default="false"/>

  <node pkg="harmonic_nav" type="map_server" name="map_server" args="$(arg map)">
    <param name="frame_id" value="map"/>
  </node>

  <node pkg="harmonic_nav" type="sim_base" name="sim_base" output="screen" respawn="$(arg respawn_sim)">
    <rosparam file="$(find harmonic_nav)/launch/sim_base.yaml" command="load"/>
    <rosparam if="$(arg drift)" file="$(find harmonic_nav)/launch/sim_drift.yaml" command="load"/>
    <param name="initial_pose_x" value="$(arg x)"/>
    <param name="initial_pose_y" value="$(arg y)"/>
    <param name="initial_pose_a" value="$(arg yaw)"/>
    <param name="random_obstacles/count" value="$(arg obstacles)"/>
    <param name="random_obstacles/radius" value="0.1"/>
    <param name="random_obstacles/speed" value="0.15"/>
    <param name="random_obstacles/seed" value="$(arg obstacle_seed)"/>
    <!-- The robots see and collide with each other. -->
    <rosparam if="$(arg second_robot)" param="peers">[/robot2/sim_base]</rosparam>
  </node>

  <node if="$(arg move_base)" pkg="harmonic_nav" type="straight_line_move_base" name="move_base" output="screen">
    <rosparam file="$(find harmonic_nav)/launch/straight_line_move_base.yaml" command="load"/>
  </node>

  <group if="$(arg second_robot)" ns="robot2">
    <node pkg="harmonic_nav" type="sim_base" name="sim_base" output="screen">
      <rosparam file="$(find harmonic_nav)/launch/sim_base.yaml" command="load"/>
      <param name="tf_prefix" value="robot2"/>
      <param name="initial_pose_x" value="3.0"/>
      <param name="initial_pose_y" value="0.7"/>
      <param name="initial_pose_a" value="3.14159"/>
      <rosparam param="peers">[/sim_base]</rosparam>
      <remap from="map" to="/map"/>
    </node>
  </group>

  <!-- rviz/harmonic_nav.rviz, its view framed on the map (rviz_view:=map) or following the
       robot (rviz_view:=follow): scripts/ros/rviz_framed.py. -->
  <node if="$(arg rviz)" pkg="harmonic_nav" type="rviz_framed.py" name="rviz"
        args="--map $(arg map) --view $(arg rviz_view)"/>
</launch>
