# The answer of an external guidance node to a GuidanceQuery.
# Published on <ns>/<vehicle>/guidance/command with the sequence number of the query it answers.

# Values of attitude_mode.
# Hold the previous attitude command (attitude and body_rates_rad_s are ignored).
uint8 ATTITUDE_NONE=0
# Command the attitude quaternion in attitude.
uint8 ATTITUDE_QUATERNION=1
# Command the body angular rates in body_rates_rad_s.
uint8 ATTITUDE_BODY_RATES=2

# Values of phase_request.
# No phase change requested.
uint8 PHASE_REQUEST_NONE=0
# End the active phase now; the sequence continues with its next phase.
uint8 PHASE_REQUEST_END_PHASE=1
# End the active phase now and continue with phase jump_to_phase.
uint8 PHASE_REQUEST_JUMP=2

# stamp: simulation time of the query being answered, since the mission's T = 0. frame_id: the
# mission's integration frame name.
std_msgs/Header header

# Sequence number of the query this answers (no unit).
uint64 sequence

# How to read the attitude fields: one of the ATTITUDE_* constants (no unit).
uint8 attitude_mode

# Commanded attitude: rotation from the body frame to the integration frame, unit quaternion
# (no unit); used when attitude_mode is ATTITUDE_QUATERNION.
geometry_msgs/Quaternion attitude

# Commanded angular velocity of the body relative to the integration frame, rad/s, body frame
# components; used when attitude_mode is ATTITUDE_BODY_RATES.
float64[3] body_rates_rad_s

# Throttle setting per engine, fraction 0..1 of rated thrust, in the vehicle's engine order;
# empty leaves every throttle unchanged.
float64[] throttle

# Engine on/off per engine (no unit), in the vehicle's engine order; empty leaves all unchanged.
bool[] engine_on

# Phase change requested: one of the PHASE_REQUEST_* constants (no unit).
uint8 phase_request

# Target phase number for PHASE_REQUEST_JUMP (no unit); ignored otherwise.
uint32 jump_to_phase
