# A teammate as a robot senses it (core/team/agent.hpp SensedRobot).
int32 id
float64 x
float64 y
bool alive
uint8 mode
