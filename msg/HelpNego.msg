# HelpNego (seed 002; core/team/helpnego.hpp NegoMessage): the negotiation that recruits one
# helper for a big target. Topic: /team/help_nego (every robot hears every message and keeps
# those with to = -1 or to = itself).
uint8 INITIATE=0
uint8 REPLY=1
uint8 AWARD=2
uint8 ACCEPT=3
uint8 DECLINE=4
uint8 RELEASE=5
uint8 kind
int32 from
int32 to            # -1: everyone (INITIATE); else the one it is for
int32 target        # the big target
int32 initiator     # the robot that holds it
int64 priority      # INITIATE / AWARD: the session's priority (smaller first)
float64 cost        # REPLY: the helper's distance to the target [m]
float64 x           # where the target is [m]
float64 y
