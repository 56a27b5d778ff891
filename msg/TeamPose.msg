# A teammate's pose register (core/team/kbase.hpp PoseEntry), ordered by (stamp, content).
int32 robot
int64 stamp     # its control step
float64 x
float64 y
uint8 mode      # its generic mode (core/team/modes.hpp: 0 Search ... 4 TransportBObject)
