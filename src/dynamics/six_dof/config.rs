//! The validated rigid-body description of a vehicle: mass properties (constant or tables),
//! aerodynamic moment coefficients and the initial attitude and body rates.

use super::autopilot::AutopilotConfig;
use crate::dynamics::rigid_body::{inertia_tensor, InertiaError, MassProperties};
use crate::vars::Var;
use crate::vehicle::Quantity;
use nalgebra::{Matrix3, Vector3};

/// Variables an inertia table may depend on: their rates are known inside the right-hand
/// side (1 for the clocks, −ṁ for the masses), so İ follows by the chain rule.
pub const INERTIA_TABLE_ARGS: [Var; 4] = [Var::TimeS, Var::PhaseTimeS, Var::Mass, Var::Propellant];

/// Moments and products of inertia about the c.g. in body axes, kg·m², each a constant or a
/// table of [`INERTIA_TABLE_ARGS`]. The tensor is `[[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], …]`.
#[derive(Debug, Clone)]
pub struct InertiaModel {
    /// Ixx, Iyy, Izz, Ixy, Ixz, Iyz (products with the positive-integral sign convention).
    pub components: [Quantity; 6],
}

impl InertiaModel {
    /// Constant mass properties with the given principal moments and products, kg·m².
    pub fn constant(ixx: f64, iyy: f64, izz: f64, ixy: f64, ixz: f64, iyz: f64) -> Self {
        InertiaModel { components: [ixx, iyy, izz, ixy, ixz, iyz].map(Quantity::Constant) }
    }

    /// Whether every component is a constant (then İ = 0 and the tensor is computed once).
    pub fn is_constant(&self) -> bool {
        self.components.iter().all(|q| matches!(q, Quantity::Constant(_)))
    }

    /// The tensor, kg·m², for the given variable lookup.
    #[inline]
    pub fn tensor(&self, lookup: &mut impl FnMut(Var) -> f64) -> Matrix3<f64> {
        let [ixx, iyy, izz, ixy, ixz, iyz] = [0, 1, 2, 3, 4, 5].map(|i| self.components[i].value(lookup));
        inertia_tensor(ixx, iyy, izz, ixy, ixz, iyz)
    }
}

/// Aerodynamic moment coefficients about the moment reference point, body axes: static
/// coefficients (constants or tables of any variable, e.g. `aoa_deg`, `beta_deg`, `mach`) and
/// rate damping derivatives, `L = q̄ S b (Cl + Clp p b/2V + Clr r b/2V)`,
/// `M = q̄ S c̄ (Cm + Cmq q c̄/2V + Cmα̇ α̇ c̄/2V)`, `N = q̄ S b (Cn + Cnp p b/2V + Cnr r b/2V)`
/// with p, q, r the body rates relative to inertial space, α̇ the rate of the pitch angle of
/// attack and V the true airspeed.
#[derive(Debug, Clone)]
pub struct AeroMoments {
    /// Reference span b (rolling and yawing moments), m.
    pub span_m: f64,
    /// Reference chord c̄ (pitching moment), m.
    pub chord_m: f64,
    /// Static rolling-moment coefficient Cl.
    pub cl: Quantity,
    /// Static pitching-moment coefficient Cm.
    pub cm: Quantity,
    /// Static yawing-moment coefficient Cn.
    pub cn: Quantity,
    /// Roll damping Clp, per rad.
    pub clp_per_rad: f64,
    /// Roll due to yaw rate Clr, per rad.
    pub clr_per_rad: f64,
    /// Pitch damping Cmq, per rad.
    pub cmq_per_rad: f64,
    /// Pitch moment due to the rate of the angle of attack Cmα̇, per rad.
    pub cm_alpha_dot_per_rad: f64,
    /// Yaw due to roll rate Cnp, per rad.
    pub cnp_per_rad: f64,
    /// Yaw damping Cnr, per rad.
    pub cnr_per_rad: f64,
}

impl AeroMoments {
    /// No aerodynamic moment.
    pub fn none() -> Self {
        AeroMoments {
            span_m: 0.0,
            chord_m: 0.0,
            cl: Quantity::Constant(0.0),
            cm: Quantity::Constant(0.0),
            cn: Quantity::Constant(0.0),
            clp_per_rad: 0.0,
            clr_per_rad: 0.0,
            cmq_per_rad: 0.0,
            cm_alpha_dot_per_rad: 0.0,
            cnp_per_rad: 0.0,
            cnr_per_rad: 0.0,
        }
    }

    /// Whether any coefficient can give a moment.
    pub fn any(&self) -> bool {
        let zero = |q: &Quantity| matches!(q, Quantity::Constant(c) if *c == 0.0);
        !(zero(&self.cl)
            && zero(&self.cm)
            && zero(&self.cn)
            && self.clp_per_rad == 0.0
            && self.clr_per_rad == 0.0
            && self.cmq_per_rad == 0.0
            && self.cm_alpha_dot_per_rad == 0.0
            && self.cnp_per_rad == 0.0
            && self.cnr_per_rad == 0.0)
    }
}

/// Which frame initial body rates are relative to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RatesRelativeTo {
    /// Inertial space.
    Inertial,
    /// The rotating central body.
    Earth,
}

/// Attitude and body rates at the start of the vehicle's first phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialRotation {
    /// Yaw, pitch, roll (3-2-1) of the body relative to local geodetic North-East-Down, rad;
    /// `None` keeps the attitude the vehicle's launch frame gives.
    pub euler_ned_rad: Option<[f64; 3]>,
    /// Body rates (p, q, r) in body axes, rad/s.
    pub rates_rad_s: [f64; 3],
    /// What the rates are relative to.
    pub rates_relative_to: RatesRelativeTo,
}

/// A vehicle's rigid-body data for 6DOF phases. The c.g. and centres of pressure are the
/// vehicle's (`crate::vehicle::Aero`); moments are taken about that c.g.
#[derive(Debug, Clone)]
pub struct RigidBodyConfig {
    /// Inertia tensor about the c.g., body axes.
    pub inertia: InertiaModel,
    /// Aerodynamic moment coefficients.
    pub aero: AeroMoments,
    /// Initial attitude and rates.
    pub initial: InitialRotation,
    /// The attitude autopilot that executes guidance attitude commands (`None`: a 6DOF phase
    /// refuses them).
    pub autopilot: Option<AutopilotConfig>,
}

impl RigidBodyConfig {
    /// Check the mass properties at the vehicle's initial `mass_kg` and state of the tables
    /// (`lookup` answers [`INERTIA_TABLE_ARGS`]): positive-definite, symmetric, triangle rule.
    pub fn check(&self, mass_kg: f64, lookup: &mut impl FnMut(Var) -> f64) -> Result<MassProperties, InertiaError> {
        MassProperties::new(mass_kg, self.inertia.tensor(lookup), Vector3::zeros())
    }
}
