# A convex obstacle found by a team robot (core/team/kbase.hpp ObstacleInfo): its superscribed
# circle, by the world's id.
int32 id
float64 x
float64 y
float64 radius
