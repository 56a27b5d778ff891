# A physical action a robot asks team_world for (core/team/agent.hpp TeamAction).
uint8 PICK=0
uint8 HOLD=1
uint8 UNHOLD=2
uint8 BOND=3
uint8 DELIVER=4
uint8 kind
int32 target
int32 partner       # BOND: the initiator holding the target
