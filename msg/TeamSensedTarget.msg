# A target as a robot senses it (core/team/agent.hpp SensedTarget).
int32 id
float64 found_x     # where it was first put
float64 found_y
float64 x           # where it is now
float64 y
bool big
int32 carrier       # -1: none
int32 holder
int32 helper
bool returned
