//! The list of variables: name, unit, one-line meaning, and how each is evaluated.

use super::Derived;

macro_rules! symbol_table {
    ($( $variant:ident => $name:literal, $unit:literal, $doc:literal, |$d:ident| $eval:expr; )*) => {
        /// A computed variable of the symbol table (see `mats vars`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[non_exhaustive]
        pub enum Var { $( #[doc = $doc] $variant, )* }

        impl Var {
            /// Every variable, in listing order.
            pub const ALL: &'static [Var] = &[$(Var::$variant),*];

            /// The name used in decks, outputs and criteria.
            pub fn name(self) -> &'static str { match self { $(Var::$variant => $name,)* } }

            /// The unit of the value (SI unless the name says otherwise); "1" if dimensionless.
            pub fn unit(self) -> &'static str { match self { $(Var::$variant => $unit,)* } }

            /// One-line meaning, including the frame where it matters.
            pub fn doc(self) -> &'static str { match self { $(Var::$variant => $doc,)* } }

            /// The value of this variable at the sampled instant.
            pub fn eval(self, d: &Derived) -> f64 {
                match self { $(Var::$variant => { let $d = d; $eval },)* }
            }
        }
    };
}

symbol_table! {
    TimeS => "t_s", "s", "time since the mission epoch (T = 0)", |d| d.s.t_s;
    TimeMin => "t_min", "min", "time since the mission epoch in minutes", |d| d.s.t_s / 60.0;
    PhaseTimeS => "t_phase_s", "s", "time since the start of the current phase", |d| d.s.t_s - d.s.t_phase_start_s;
    X => "x_m", "m", "inertial position x, integration frame", |d| d.s.r_m.x;
    Y => "y_m", "m", "inertial position y, integration frame", |d| d.s.r_m.y;
    Z => "z_m", "m", "inertial position z, integration frame", |d| d.s.r_m.z;
    Vx => "vx_m_s", "m/s", "inertial velocity x, integration frame", |d| d.s.v_m_s.x;
    Vy => "vy_m_s", "m/s", "inertial velocity y, integration frame", |d| d.s.v_m_s.y;
    Vz => "vz_m_s", "m/s", "inertial velocity z, integration frame", |d| d.s.v_m_s.z;
    Radius => "r_m", "m", "distance from the central body's centre", |d| d.r_m;
    RadiusKm => "r_km", "km", "distance from the central body's centre in km", |d| d.r_m / 1e3;
    Speed => "v_m_s", "m/s", "inertial speed", |d| d.v_m_s;
    SpeedRel => "v_rel_m_s", "m/s", "speed relative to the rotating central body", |d| d.v_rel_m_s;
    Fpa => "fpa_deg", "deg", "inertial flight-path angle above the local horizontal (geocentric)", |d| d.fpa_rad.to_degrees();
    FpaRel => "fpa_rel_deg", "deg", "Earth-relative flight-path angle above the local geodetic horizontal", |d| d.fpa_rel_rad.to_degrees();
    Azimuth => "az_deg", "deg", "inertial velocity azimuth, clockwise from north, in [0, 360)", |d| d.az_rad.to_degrees();
    AzimuthRel => "az_rel_deg", "deg", "Earth-relative velocity azimuth, clockwise from north, in [0, 360)", |d| d.az_rel_rad.to_degrees();
    RadialVelocity => "rdot_m_s", "m/s", "rate of change of the radius (inertial radial velocity)", |d| d.rdot_m_s;
    VerticalVelocity => "hdot_m_s", "m/s", "Earth-relative vertical velocity, positive up (−v_down)", |d| -d.v_ned_m_s.z;
    VNorth => "v_north_m_s", "m/s", "Earth-relative velocity, north component (geodetic NED)", |d| d.v_ned_m_s.x;
    VEast => "v_east_m_s", "m/s", "Earth-relative velocity, east component (geodetic NED)", |d| d.v_ned_m_s.y;
    VDown => "v_down_m_s", "m/s", "Earth-relative velocity, down component (geodetic NED)", |d| d.v_ned_m_s.z;
    Lat => "lat_deg", "deg", "geodetic latitude on the central body's ellipsoid", |d| d.geo.lat_rad.to_degrees();
    LatGc => "lat_gc_deg", "deg", "geocentric latitude", |d| d.lat_gc_rad.to_degrees();
    Lon => "lon_deg", "deg", "longitude east of the prime meridian, in (−180, 180]", |d| d.geo.lon_rad.to_degrees();
    Alt => "alt_m", "m", "geodetic altitude above the ellipsoid", |d| d.geo.alt_m;
    AltKm => "alt_km", "km", "geodetic altitude above the ellipsoid in km", |d| d.geo.alt_m / 1e3;
    Sma => "sma_m", "m", "osculating semi-major axis (negative if hyperbolic)", |d| d.el.sma_m;
    SmaKm => "sma_km", "km", "osculating semi-major axis in km", |d| d.el.sma_m / 1e3;
    Ecc => "ecc", "1", "osculating eccentricity", |d| d.el.ecc;
    Inc => "inc_deg", "deg", "osculating inclination to the integration frame's equator", |d| d.el.inc_rad.to_degrees();
    Raan => "raan_deg", "deg", "osculating right ascension of the ascending node", |d| d.el.raan_rad.to_degrees();
    IncEq => "inc_eq_deg", "deg", "osculating inclination to the central body's own equator at the instant (= inc_deg for the Earth)", |d| d.equatorial_inc_raan().0.to_degrees();
    RaanEq => "raan_eq_deg", "deg", "ascending node on the central body's equator, from that equator's node on the frame equator (IAU)", |d| d.equatorial_inc_raan().1.to_degrees();
    Argp => "argp_deg", "deg", "osculating argument of periapsis", |d| d.el.argp_rad.to_degrees();
    TrueAnomaly => "ta_deg", "deg", "osculating true anomaly", |d| d.el.ta_rad.to_degrees();
    ArgLat => "arglat_deg", "deg", "argument of latitude ω + ν in [0, 360)", |d| (d.el.argp_rad + d.el.ta_rad).to_degrees().rem_euclid(360.0);
    ApoAlt => "apo_alt_km", "km", "osculating apoapsis radius minus the equatorial radius (inf if unbound)", |d| d.apo_alt_m / 1e3;
    PeriAlt => "peri_alt_km", "km", "osculating periapsis radius minus the equatorial radius", |d| d.peri_alt_m / 1e3;
    Period => "period_s", "s", "osculating Keplerian period (inf if unbound)", |d| d.period_s;
    Energy => "energy_j_kg", "J/kg", "specific orbital energy v²/2 − μ/r", |d| d.energy_j_kg;
    AngMom => "h_m2_s", "m²/s", "specific angular momentum magnitude", |d| d.h_m2_s;
    Mass => "mass_kg", "kg", "vehicle mass", |d| d.s.mass_kg;
    Density => "rho_kg_m3", "kg/m³", "ambient air density (0 outside the atmosphere model or with no atmosphere)", |d| d.s.air.density_kg_m3;
    Pressure => "p_pa", "Pa", "ambient static pressure", |d| d.s.air.pressure_pa;
    Temperature => "temp_k", "K", "ambient temperature", |d| d.s.air.temperature_k;
    SoundSpeed => "sound_m_s", "m/s", "ambient speed of sound", |d| d.s.air.speed_of_sound_m_s;
    Airspeed => "tas_m_s", "m/s", "true airspeed (velocity relative to the co-rotating air plus wind)", |d| d.s.airspeed_m_s;
    Mach => "mach", "1", "Mach number, airspeed over the ambient speed of sound (0 without air)", |d| d.s.mach();
    DynPressure => "q_pa", "Pa", "dynamic pressure ½ρV²", |d| 0.5 * d.s.air.density_kg_m3 * d.s.airspeed_m_s * d.s.airspeed_m_s;
    DragAccel => "drag_accel_m_s2", "m/s²", "magnitude of the aerodynamic drag acceleration", |d| d.s.drag_accel_m_s2;
    GravAccel => "grav_accel_m_s2", "m/s²", "magnitude of the gravitational acceleration", |d| d.s.grav_accel_m_s2;
    Thrust => "thrust_n", "N", "total delivered thrust of the burning engines", |d| d.s.thrust_n;
    MassFlow => "mass_flow_kg_s", "kg/s", "total propellant mass flow", |d| d.s.mass_flow_kg_s;
    Propellant => "propellant_kg", "kg", "propellant remaining on board (burn-out at 0)", |d| d.s.propellant_kg;
    Alpha => "alpha_deg", "deg", "total angle of attack: body x axis to the air-relative velocity", |d| d.s.alpha_rad.to_degrees();
    SensedAccel => "sensed_accel_m_s2", "m/s²", "magnitude of the sensed (non-gravitational) acceleration", |d| d.s.sensed_accel_body_m_s2.norm();
    AxialAccelG => "axial_accel_g", "g0", "sensed acceleration along body x in standard gravities", |d| d.s.sensed_accel_body_m_s2.x / crate::constants::G0_M_S2;
    AlphaPitch => "alpha_pitch_deg", "deg", "pitch angle of attack atan2(w, u), air-relative velocity (u, v, w) in body axes", |d| d.s.alpha_pitch_rad.to_degrees();
    AlphaYaw => "alpha_yaw_deg", "deg", "yaw angle of attack atan2(v, u), air-relative velocity in body axes", |d| d.s.alpha_yaw_rad.to_degrees();
    RefArea => "ref_area_m2", "m²", "aerodynamic reference area after ablation losses", |d| d.s.ref_area_m2;
    LiftAccel => "lift_accel_m_s2", "m/s²", "magnitude of the normal- plus side-force acceleration (CN, CY tables)", |d| d.s.lift_accel_m_s2;
    Yaw => "yaw_deg", "deg", "3-2-1 yaw (heading) of the body relative to local geodetic NED, (−180, 180]", |d| d.euler_ned.yaw_rad.to_degrees();
    Pitch => "pitch_deg", "deg", "3-2-1 pitch of the body relative to local geodetic NED, [−90, 90]", |d| d.euler_ned.pitch_rad.to_degrees();
    Roll => "roll_deg", "deg", "3-2-1 roll (bank) of the body relative to local geodetic NED, (−180, 180]", |d| d.euler_ned.roll_rad.to_degrees();
    RollRate => "p_deg_s", "deg/s", "body roll rate p relative to inertial space (6DOF; 0 in 3DOF)", |d| d.s.omega_body_rad_s.x.to_degrees();
    PitchRate => "q_deg_s", "deg/s", "body pitch rate q relative to inertial space (6DOF; 0 in 3DOF)", |d| d.s.omega_body_rad_s.y.to_degrees();
    YawRate => "r_deg_s", "deg/s", "body yaw rate r relative to inertial space (6DOF; 0 in 3DOF)", |d| d.s.omega_body_rad_s.z.to_degrees();
    RollRateRel => "p_rel_deg_s", "deg/s", "body roll rate relative to the rotating central body", |d| d.omega_body_wrt_body_rad_s.x.to_degrees();
    PitchRateRel => "q_rel_deg_s", "deg/s", "body pitch rate relative to the rotating central body", |d| d.omega_body_wrt_body_rad_s.y.to_degrees();
    YawRateRel => "r_rel_deg_s", "deg/s", "body yaw rate relative to the rotating central body", |d| d.omega_body_wrt_body_rad_s.z.to_degrees();
    Beta => "beta_deg", "deg", "sideslip asin(v / V) of the air-relative velocity in body axes (0 without airspeed)", |d| { let v = d.s.v_air_body_m_s; if d.s.airspeed_m_s > 0.0 { (v.y / d.s.airspeed_m_s).clamp(-1.0, 1.0).asin().to_degrees() } else { 0.0 } };
    AeroFx => "fx_aero_n", "N", "aerodynamic force along body x", |d| d.s.aero_force_body_n.x;
    AeroFy => "fy_aero_n", "N", "aerodynamic force along body y", |d| d.s.aero_force_body_n.y;
    AeroFz => "fz_aero_n", "N", "aerodynamic force along body z", |d| d.s.aero_force_body_n.z;
    AeroL => "l_aero_nm", "N·m", "aerodynamic rolling moment about the c.g., body x (6DOF)", |d| d.s.aero_moment_body_nm.x;
    AeroM => "m_aero_nm", "N·m", "aerodynamic pitching moment about the c.g., body y (6DOF)", |d| d.s.aero_moment_body_nm.y;
    AeroN => "n_aero_nm", "N·m", "aerodynamic yawing moment about the c.g., body z (6DOF)", |d| d.s.aero_moment_body_nm.z;
    ControlL => "l_ctl_nm", "N·m", "autopilot control moment about the c.g., body x (6DOF under an attitude command)", |d| d.s.control_moment_body_nm.x;
    ControlM => "m_ctl_nm", "N·m", "autopilot control moment about the c.g., body y (6DOF under an attitude command)", |d| d.s.control_moment_body_nm.y;
    ControlN => "n_ctl_nm", "N·m", "autopilot control moment about the c.g., body z (6DOF under an attitude command)", |d| d.s.control_moment_body_nm.z;
    GravityL => "l_gg_nm", "N·m", "gravity-gradient moment about the c.g., body x (6DOF with gravity_gradient_torque)", |d| d.s.gravity_gradient_moment_body_nm.x;
    GravityM => "m_gg_nm", "N·m", "gravity-gradient moment about the c.g., body y (6DOF with gravity_gradient_torque)", |d| d.s.gravity_gradient_moment_body_nm.y;
    GravityN => "n_gg_nm", "N·m", "gravity-gradient moment about the c.g., body z (6DOF with gravity_gradient_torque)", |d| d.s.gravity_gradient_moment_body_nm.z;
    ImpactLat => "iip_lat_deg", "deg", "geodetic latitude of the vacuum impact point (point-mass conic to the ellipsoid; NaN if none)", |d| d.impact().map_or(f64::NAN, |p| p.lat_rad.to_degrees());
    ImpactLon => "iip_lon_deg", "deg", "longitude of the vacuum impact point, with the body's rotation during the fall (NaN if none)", |d| d.impact().map_or(f64::NAN, |p| p.lon_rad.to_degrees());
    ImpactTime => "iip_time_s", "s", "time from now to the vacuum impact (NaN if the conic does not reach the surface)", |d| d.impact().map_or(f64::NAN, |p| p.time_to_impact_s);
    AttitudeError => "att_err_deg", "deg", "angle from the body axes to the autopilot's reference attitude (6DOF; 0 without a command)", |d| d.s.attitude_error_rad.to_degrees();
}
