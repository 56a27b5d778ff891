# A team robot's answer to one TeamSense (the same step): its holonomic velocity (also on
# cmd_vel), its generic mode (what its lights show), the actions it asks for. Topic:
# robot_i/team_command.
Header header
int32 robot
int64 step
float64 vx
float64 vy
bool moves
uint8 mode
TeamAction[] actions
int32 shares_dropped    # ShareInfo messages this robot's receiving side dropped so far (~drop)
