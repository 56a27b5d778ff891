# ShareInfo (seed 002): one robot's periodic broadcast of its pose and its KBase's new entries
# (every full_every-th broadcast: the whole KBase), merged by every receiver (KBase::merge, a
# join: idempotent, commutative, associative). Topic: /team/share_info.
int32 from
int32[] searched            # sector ids
TeamObstacle[] obstacles
TeamTarget[] targets
TeamTargetState[] states
TeamPose[] teammates        # the sender's own pose is one of them
