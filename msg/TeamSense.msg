# What team_world tells one robot each control step (core/team/agent.hpp Perception): its own
# pose and velocity, what lies within its sensing radius, and the world's events. Topic:
# robot_i/team_sense; header.stamp is the step's simulated time.
Header header
int64 step
bool alive
float64 x
float64 y
float64 vx
float64 vy
TeamObstacle[] obstacles
TeamSensedTarget[] targets
TeamSensedRobot[] robots
int32 bonded_target     # event: a helper bonded to the big target this robot holds (-1: none)
int32 bonded_helper
bool delivered          # event: the pair this robot helped delivered its target
bool bond_broken        # event: the bond broke (partner failed, or the world refused it)
