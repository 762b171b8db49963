# A request from mats to an external guidance node at a guidance interrupt.
# Published on <ns>/<vehicle>/guidance/query; mats then blocks until the GuidanceCommand with
# the same sequence number arrives on <ns>/<vehicle>/guidance/command, or until the phase's
# timeout policy applies.

# Values of interrupt.
# Handshake before the run: resent until answered; the answer's commands are ignored.
uint8 HANDSHAKE=0
# Periodic guidance interrupt of the active phase.
uint8 PERIODIC=1
# A phase has just started.
uint8 PHASE_START=2
# A phase is about to end.
uint8 PHASE_END=3
# A phase criterion was crossed.
uint8 CRITERION=4

# stamp: simulation time of the query since the mission's T = 0. frame_id: the mission's
# integration frame name.
std_msgs/Header header

# Query number, per vehicle: 0 for the handshake, then strictly increasing (no unit). The answer
# must carry the same number; answers with another number are discarded as stale.
uint64 sequence

# Why the query was sent: one of the constants above (no unit).
uint8 interrupt

# Number of engines on the vehicle's active configuration (no unit): the throttle and engine_on
# arrays of the answer must be empty (leave unchanged) or have exactly this length.
uint32 engine_count

# How long mats waits for the answer before the timeout policy applies, s of wall-clock time;
# 0 means it waits without limit.
float64 timeout_s

# Vehicle state at the interrupt.
VehicleState state
