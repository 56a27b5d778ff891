# A target's state register (core/team/kbase.hpp TargetState): ordered by (returned, stamp,
# writer, content); a returned target stays returned.
uint8 FOUND=0
uint8 CLAIMED=1
uint8 CARRIED=2
uint8 RETURNED=3
int32 id
uint8 phase
int32 robot     # claimer / carrier, -1: none
int32 helper    # the second carrier of a big target, -1: none
float64 x       # last known position [m]
float64 y
int64 stamp     # the writer's control step
int32 writer
