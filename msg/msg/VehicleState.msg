# State of one vehicle at one instant of a mats run.
# Published on <ns>/<vehicle>/state at print points and guidance interrupts, and carried
# inside GuidanceQuery. SI units; the unit and frame of every field are in its name and comment.

# stamp: simulation time since the mission's T = 0 (not wall-clock, not Unix time); the sim
# clock on /clock runs on the same base. frame_id: name of the mission's integration frame
# (an inertial frame centred on the central body, e.g. "j2000" or "mean_of_1950").
std_msgs/Header header

# Vehicle name as given in the deck (identifier, no unit).
string vehicle

# Active phase number as numbered in the deck (no unit).
uint32 phase

# Time elapsed since the active phase started, s.
float64 time_since_phase_start_s

# Absolute epoch of header.stamp (mission epoch + stamp) in the mission's time scale, ISO 8601
# followed by the scale, e.g. "1965-03-23T14:24:00.000000000 UTC".
string epoch

# Position of the vehicle's reference point, m, integration frame (header.frame_id),
# origin at the central body's centre of mass.
float64[3] position_m

# Inertial velocity of the reference point, m/s, integration frame.
float64[3] velocity_m_s

# Attitude: rotation from the body frame to the integration frame, unit quaternion (no unit).
# Body frame: x along the vehicle's longitudinal axis towards the nose, right-handed.
geometry_msgs/Quaternion attitude

# Angular velocity of the body frame relative to the integration frame, rad/s, body frame
# components (roll, pitch, yaw rates).
float64[3] body_rates_rad_s

# Total vehicle mass, kg.
float64 mass_kg

# Geodetic latitude, deg, on the central body's reference ellipsoid (WGS-84 for Earth).
float64 latitude_deg

# Longitude, deg, east positive, in (-180, 180], body-fixed frame of the central body.
float64 longitude_deg

# Height above the reference ellipsoid along its normal, m.
float64 altitude_m

# Velocity relative to the rotating central body (Earth-relative), m/s, local north-east-down
# frame at the vehicle's geodetic position.
float64[3] velocity_ned_m_s

# Mach number of the air-relative velocity (winds included), no unit; 0 outside the atmosphere.
float64 mach

# Dynamic pressure 0.5 * density * airspeed^2, Pa; 0 outside the atmosphere.
float64 dynamic_pressure_pa

# Sensed (non-gravitational) specific force at the reference point, m/s^2, body frame:
# thrust plus aerodynamic plus other contact forces over mass, what an ideal accelerometer reads.
float64[3] sensed_acceleration_body_m_s2
