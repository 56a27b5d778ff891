# A target found by a team robot (core/team/kbase.hpp TargetInfo): where it was found, its size.
int32 id
float64 x
float64 y
bool big
