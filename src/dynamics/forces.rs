//! The force models of a phase, built once at phase start from its `ForceConfig`.

use crate::body::CentralBody;
use crate::env::atmosphere::{self, Atmosphere, AtmosphereError};
use crate::env::gravity::{GravityError, GravityField, GravitySpec, PointMass, Zonal};
use crate::phase::{ForceConfig, GravityConfig};
use crate::vars::sample::Air;
use nalgebra::Vector3;

/// Why the forces of a phase could not be built or evaluated.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// The gravity model could not be built.
    #[error("gravity model: {0}")]
    Gravity(#[from] GravityError),
    /// The atmosphere model could not be built or evaluated.
    #[error("atmosphere model: {0}")]
    Atmosphere(#[from] AtmosphereError),
}

/// Central-body gravity, dispatched without a virtual call for the common models.
pub enum CentralGravity {
    /// μ/r².
    Point(PointMass),
    /// Zonal J2–J4; axisymmetric about z, so evaluated directly in inertial axes.
    Zonal(Zonal),
    /// Any other field, evaluated in body-fixed axes.
    Field(Box<dyn GravityField>),
}

impl CentralGravity {
    /// Acceleration in the integration frame (m/s²) at inertial position `r_m` and time `t_s`.
    #[inline]
    pub fn acceleration(&self, t_s: f64, r_m: &Vector3<f64>, body: &CentralBody) -> Vector3<f64> {
        match self {
            CentralGravity::Point(g) => g.acceleration(r_m),
            CentralGravity::Zonal(g) => g.acceleration(r_m),
            CentralGravity::Field(g) => {
                let r_bf = body.rotation.to_body_fixed(t_s, r_m);
                body.rotation.to_inertial(t_s, &g.acceleration(&r_bf))
            }
        }
    }
}

/// The force models active in a phase.
pub struct Forces {
    /// Central-body gravity.
    pub gravity: CentralGravity,
    /// Atmosphere for drag and air data (`None`: vacuum).
    pub atmosphere: Option<Box<dyn Atmosphere>>,
    /// Whether drag acts.
    pub drag: bool,
    /// Whether the air co-rotates with the body.
    pub corotating: bool,
}

impl Forces {
    /// Ambient air at geodetic altitude `alt_m`: zero above the model's top, an error below its
    /// bottom (the vehicle has gone underground of the model).
    #[inline]
    pub fn air(&self, alt_m: f64) -> Result<Air, AtmosphereError> {
        let Some(atm) = &self.atmosphere else { return Ok(Air::default()) };
        if alt_m > atm.valid_range_m().1 {
            return Ok(Air::default());
        }
        let s = atm.state(alt_m)?;
        Ok(Air {
            temperature_k: s.temperature_k,
            pressure_pa: s.pressure_pa,
            density_kg_m3: s.density_kg_m3,
            speed_of_sound_m_s: s.speed_of_sound_m_s,
        })
    }
}

/// Build the force models of a phase about `body`.
pub fn build_forces(cfg: &ForceConfig, body: &CentralBody) -> Result<Forces, DynamicsError> {
    let gravity = match &cfg.gravity {
        GravityConfig::Point => CentralGravity::Point(PointMass::new(body.mu_m3_s2)?),
        GravityConfig::Zonal { j, r_ref_m } => CentralGravity::Zonal(Zonal::new(body.mu_m3_s2, *r_ref_m, *j)?),
        GravityConfig::Harmonics { field, degree, order } => {
            let spec = GravitySpec::Harmonics { model: field.clone(), degree: *degree, order: Some(*order) };
            CentralGravity::Field(spec.build()?)
        }
    };
    let a = &cfg.atmosphere;
    let atmosphere: Box<dyn Atmosphere> = if a.model == "exponential" {
        Box::new(atmosphere::Exponential::new(a.rho0_kg_m3, a.scale_height_m, a.ref_alt_m, 288.15)?)
    } else {
        atmosphere::model_by_name(&a.model)?
    };
    Ok(Forces { gravity, atmosphere: Some(atmosphere), drag: cfg.drag, corotating: cfg.corotating_atmosphere })
}
