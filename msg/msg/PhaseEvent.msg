# A change in a vehicle's phase sequence, or another event of a mats run.
# Published on <ns>/events when it happens.

# Values of kind.
# A phase began: phase is the phase that started.
uint8 PHASE_START=0
# A phase ended: phase is the phase that ended, next_phase the one that follows.
uint8 PHASE_END=1
# A phase-end criterion was met: criterion holds its text.
uint8 CRITERION=2
# A stage or mass item was jettisoned: detail names it.
uint8 JETTISON=3
# An interrupt fired (output, auxiliary or guidance): detail says which.
uint8 INTERRUPT=4
# A guidance answer did not arrive in time and the phase's timeout policy applied: detail says which.
uint8 TIMEOUT=5
# A guidance command was refused: detail says why.
uint8 COMMAND_REJECTED=6
# The sequence jumped to a phase other than the next one: next_phase is the target.
uint8 JUMP=7
# The run ended normally.
uint8 RUN_END=8
# The run stopped on an error: detail holds the error message.
uint8 ERROR=9
# The run started (sent once per vehicle before its first phase).
uint8 RUN_START=10

# stamp: simulation time of the event since the mission's T = 0. frame_id: the mission's
# integration frame name.
std_msgs/Header header

# Vehicle name as given in the deck (identifier, no unit); empty for run-wide events.
string vehicle

# Phase number the event belongs to (no unit).
uint32 phase

# Phase number that follows, for PHASE_END, CRITERION and JUMP; otherwise equal to phase (no unit).
uint32 next_phase

# What happened: one of the constants above (no unit).
uint8 kind

# Text of the criterion that fired, as written in the deck, e.g. "alt_m >= 100000"; empty otherwise.
string criterion

# Free-text detail for a person reading the log (no unit); may be empty.
string detail
