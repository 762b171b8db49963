//! Aerodynamic coefficients beyond drag, mass-property locations and ablation of a vehicle.
//!
//! Body axes: x forward along the vehicle axis, y to the right, z down; locations are in
//! metres from the body reference point along those axes. In 3DOF the normal and side forces
//! act on the point mass (they turn the velocity); the centre of gravity, its pitch and yaw
//! offsets and the centres of pressure do not change any 3DOF force: they are carried for the
//! 6DOF moment ([`Aero::moment_about_cg_body_n_m`]).

use super::Quantity;
use crate::vars::Var;
use nalgebra::Vector3;

/// Aerodynamic force coefficients and the locations 6DOF needs for moments.
#[derive(Debug, Clone, Default)]
pub struct Aero {
    /// Normal-force coefficient CN (force q·S·CN along −z body, "up" for a positive pitch angle
    /// of attack); `None`: no normal force.
    pub cn: Option<Quantity>,
    /// Side-force coefficient CY (force q·S·CY along +y body); `None`: no side force.
    pub cy: Option<Quantity>,
    /// Centre of gravity along body x, m (`None`: at the reference point).
    pub cg_x_m: Option<Quantity>,
    /// Centre-of-gravity offset in the pitch plane (along body z), m.
    pub cg_offset_pitch_m: Option<Quantity>,
    /// Centre-of-gravity offset in the yaw plane (along body y), m.
    pub cg_offset_yaw_m: Option<Quantity>,
    /// Centre of pressure in the pitch plane (where the normal force and drag act), body x, m.
    pub cp_pitch_x_m: Option<Quantity>,
    /// Centre of pressure in the yaw plane (where the side force acts), body x, m.
    pub cp_yaw_x_m: Option<Quantity>,
}

fn opt(q: &Option<Quantity>, lookup: &mut impl FnMut(Var) -> f64) -> f64 {
    q.as_ref().map_or(0.0, |q| q.value(lookup))
}

impl Aero {
    /// Whether any force coefficient besides drag is given.
    pub fn has_forces(&self) -> bool {
        self.cn.is_some() || self.cy.is_some()
    }

    /// Normal and side force in body axes (N) at dynamic pressure `q_pa` on area `area_m2`:
    /// `(0, q·S·CY, −q·S·CN)`.
    #[inline]
    pub fn force_body_n(&self, q_pa: f64, area_m2: f64, lookup: &mut impl FnMut(Var) -> f64) -> Vector3<f64> {
        let qs = q_pa * area_m2;
        Vector3::new(0.0, qs * opt(&self.cy, lookup), -qs * opt(&self.cn, lookup))
    }

    /// Centre of gravity in body axes, m: `(cg_x, cg_offset_yaw, cg_offset_pitch)`.
    pub fn cg_body_m(&self, lookup: &mut impl FnMut(Var) -> f64) -> Vector3<f64> {
        Vector3::new(
            opt(&self.cg_x_m, lookup),
            opt(&self.cg_offset_yaw_m, lookup),
            opt(&self.cg_offset_pitch_m, lookup),
        )
    }

    /// Aerodynamic moment about the centre of gravity, body axes, N·m, for a body-axis
    /// aerodynamic force `f_body_n`: its z and x parts (normal force and axial drag) act at the
    /// pitch centre of pressure `(cp_pitch_x, 0, 0)`, its y part (side force) at the yaw centre
    /// of pressure `(cp_yaw_x, 0, 0)`. For the 6DOF equations; unused in 3DOF.
    pub fn moment_about_cg_body_n_m(
        &self,
        f_body_n: &Vector3<f64>,
        lookup: &mut impl FnMut(Var) -> f64,
    ) -> Vector3<f64> {
        let cg = self.cg_body_m(lookup);
        let cp_pitch = Vector3::new(opt(&self.cp_pitch_x_m, lookup), 0.0, 0.0);
        let cp_yaw = Vector3::new(opt(&self.cp_yaw_x_m, lookup), 0.0, 0.0);
        let pitch_part = Vector3::new(f_body_n.x, 0.0, f_body_n.z);
        let yaw_part = Vector3::new(0.0, f_body_n.y, 0.0);
        (cp_pitch - cg).cross(&pitch_part) + (cp_yaw - cg).cross(&yaw_part)
    }
}

/// Ablation: mass lost at a rate and reference area lost, each a constant or a table of any
/// variable; active in phases with `ablation = true`.
#[derive(Debug, Clone)]
pub struct Ablation {
    /// Ablative mass-loss rate, kg/s (≥ 0); the mass decreases by its integral.
    pub mass_rate_kg_s: Quantity,
    /// Reference area lost, m² (0 ≤ loss ≤ reference area); the drag, normal- and side-force
    /// area is the reference area minus this, never below 0.
    pub area_loss_m2: Option<Quantity>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Normal force q·S·CN along −z and side force q·S·CY along +y, by hand; the moment of a
    /// normal force 2 m behind the c.g. (cp at x = −3 m, c.g. at x = −1 m) is r × F about +y.
    #[test]
    fn forces_and_moment_by_hand() {
        let aero = Aero {
            cn: Some(Quantity::Constant(0.5)),
            cy: Some(Quantity::Constant(-0.25)),
            cg_x_m: Some(Quantity::Constant(-1.0)),
            cp_pitch_x_m: Some(Quantity::Constant(-3.0)),
            cp_yaw_x_m: Some(Quantity::Constant(-3.0)),
            ..Aero::default()
        };
        let f = aero.force_body_n(1000.0, 2.0, &mut |_| 0.0);
        assert_eq!(f, Vector3::new(0.0, -500.0, -1000.0));
        // r = (−2, 0, 0): r × (0, 0, −1000) = (0, −2000, 0); r × (0, −500, 0) = (0, 0, 1000).
        let m = aero.moment_about_cg_body_n_m(&f, &mut |_| 0.0);
        assert_eq!(m, Vector3::new(0.0, -2000.0, 1000.0));
        // A c.g. offset in pitch makes axial drag pitch the body: r = (0, 0, −0.1), F = (−100, 0, 0).
        let off = Aero { cg_offset_pitch_m: Some(Quantity::Constant(0.1)), ..Aero::default() };
        let m = off.moment_about_cg_body_n_m(&Vector3::new(-100.0, 0.0, 0.0), &mut |_| 0.0);
        assert_eq!(m, Vector3::new(0.0, 10.0, 0.0));
    }
}
