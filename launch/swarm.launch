<!-- The swarm of seed 003 (docs/swarm.md): swarm_sim moves the robots of a scenario and gives each
     only what it senses; one swarm_robot node per robot (robot_0 ... robot_15: robots <= 16)
     runs the controller. Lockstep: the simulator waits for every robot's twist each period.
       roslaunch harmonic_nav swarm.launch robots:=8 scenario:=fig11 [seed:=1] [rviz:=false]
     /swarm_sim/status (JSON, latched) says how many reached, collisions, and done. -->
<launch>
  <arg name="robots" default="8"/>
  <arg name="scenario" default="fig11"/>
  <arg name="seed" default="1"/>
  <arg name="spacing" default="1.0"/>
  <arg name="partition" default="true"/>
  <arg name="escape" default="true"/>
  <arg name="unification" default="true"/>
  <arg name="time_limit" default="300"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="rviz" default="true"/>

  <node pkg="harmonic_nav" type="swarm_sim" name="swarm_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="robots" value="$(arg robots)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="spacing" value="$(arg spacing)"/>
    <param name="partition" value="$(arg partition)"/>
    <param name="escape" value="$(arg escape)"/>
    <param name="unification" value="$(arg unification)"/>
    <param name="time_limit" value="$(arg time_limit)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
  </node>
  <group ns="robot_0" if="$(eval arg('robots') > 0)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_1" if="$(eval arg('robots') > 1)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_2" if="$(eval arg('robots') > 2)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_3" if="$(eval arg('robots') > 3)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_4" if="$(eval arg('robots') > 4)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_5" if="$(eval arg('robots') > 5)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_6" if="$(eval arg('robots') > 6)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_7" if="$(eval arg('robots') > 7)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_8" if="$(eval arg('robots') > 8)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_9" if="$(eval arg('robots') > 9)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_10" if="$(eval arg('robots') > 10)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_11" if="$(eval arg('robots') > 11)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_12" if="$(eval arg('robots') > 12)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_13" if="$(eval arg('robots') > 13)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_14" if="$(eval arg('robots') > 14)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <group ns="robot_15" if="$(eval arg('robots') > 15)">
    <node pkg="harmonic_nav" type="swarm_robot" name="swarm_robot">
      <param name="spacing" value="$(arg spacing)"/>
      <param name="partition" value="$(arg partition)"/>
      <param name="escape" value="$(arg escape)"/>
      <param name="unification" value="$(arg unification)"/>
    </node>
  </group>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-f map"/>
</launch>
