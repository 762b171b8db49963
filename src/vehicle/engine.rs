//! One rocket engine.

use crate::constants::G0_M_S2;
use crate::table::Table;
use crate::vars::Var;
use nalgebra::{Unit, Vector3};

/// A quantity given as a constant or as a table of variables.
#[derive(Debug, Clone)]
pub enum Quantity {
    /// A constant value.
    Constant(f64),
    /// A table whose arguments are the listed variables.
    Table {
        /// The table.
        table: Table,
        /// The variable of each dimension.
        args: Vec<Var>,
    },
}

impl Quantity {
    /// The value, given a lookup of variable values.
    #[inline]
    pub fn value(&self, lookup: &mut impl FnMut(Var) -> f64) -> f64 {
        match self {
            Quantity::Constant(x) => *x,
            Quantity::Table { table, args } => {
                let mut a = [0.0; crate::table::MAX_DIMS];
                for (slot, v) in a.iter_mut().zip(args) {
                    *slot = lookup(*v);
                }
                table.eval(&a[..args.len()]).unwrap_or(f64::NAN)
            }
        }
    }
}

/// A rocket engine: thrust along `direction_body` applied at `location_body_m`.
///
/// Thrust and flow: any two of vacuum thrust F, mass flow ṁ and specific impulse Isp determine
/// the third through F = Isp·g0·ṁ (vacuum values). With an exit area Ae the delivered thrust is
/// F_vac − Ae·p_ambient (never below zero), at the same flow.
#[derive(Debug, Clone)]
pub struct Engine {
    /// Name as in the deck.
    pub name: String,
    /// Vacuum thrust, N (if given).
    pub thrust_vac_n: Option<Quantity>,
    /// Vacuum specific impulse, s (if given).
    pub isp_vac_s: Option<Quantity>,
    /// Mass flow, kg/s (if given).
    pub mass_flow_kg_s: Option<Quantity>,
    /// Nozzle exit area for the pressure correction, m² (0: no correction).
    pub exit_area_m2: f64,
    /// Thrust direction in body axes (unit).
    pub direction_body: Unit<Vector3<f64>>,
    /// Thrust application point in body axes, m (for moments and misalignment).
    pub location_body_m: Vector3<f64>,
}

/// The thrust direction in body axes (unit) of an engine canted by `pitch_rad` and `yaw_rad`
/// from body x: `(cos p·cos y, cos p·sin y, −sin p)`. Positive pitch cant points the thrust
/// toward −z (nose up), positive yaw cant toward +y (right); the thrust components are
/// T·cos p·cos y, T·cos p·sin y and −T·sin p.
pub fn cant_direction(pitch_rad: f64, yaw_rad: f64) -> Unit<Vector3<f64>> {
    let (sp, cp) = pitch_rad.sin_cos();
    let (sy, cy) = yaw_rad.sin_cos();
    Unit::new_normalize(Vector3::new(cp * cy, cp * sy, -sp))
}

/// What an engine delivers at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EngineOutput {
    /// Delivered thrust magnitude, N.
    pub thrust_n: f64,
    /// Mass flow, kg/s (≥ 0).
    pub mass_flow_kg_s: f64,
    /// Thrust force in body axes, N (along the engine's `direction_body`).
    pub force_body_n: Vector3<f64>,
    /// Where the force acts: the engine's location in body axes, m.
    pub point_body_m: Vector3<f64>,
}

impl EngineOutput {
    /// Moment of this thrust about the point `cg_body_m` (body axes), N·m: (point − cg) × F.
    /// For 6DOF; a 3DOF point mass takes only the force.
    pub fn moment_about_body_n_m(&self, cg_body_m: &Vector3<f64>) -> Vector3<f64> {
        (self.point_body_m - cg_body_m).cross(&self.force_body_n)
    }
}

impl Engine {
    /// The engine's output at `throttle` (0–1) in ambient pressure `p_ambient_pa`.
    #[inline]
    pub fn output(&self, throttle: f64, p_ambient_pa: f64, lookup: &mut impl FnMut(Var) -> f64) -> EngineOutput {
        if throttle <= 0.0 {
            return EngineOutput { point_body_m: self.location_body_m, ..EngineOutput::default() };
        }
        let f = self.thrust_vac_n.as_ref().map(|q| q.value(lookup));
        let isp = self.isp_vac_s.as_ref().map(|q| q.value(lookup));
        let mdot = self.mass_flow_kg_s.as_ref().map(|q| q.value(lookup));
        let (f_vac, mdot) = match (f, isp, mdot) {
            (Some(f), _, Some(m)) => (f, m),
            (Some(f), Some(i), None) => (f, f / (i * G0_M_S2)),
            (None, Some(i), Some(m)) => (i * G0_M_S2 * m, m),
            _ => (f64::NAN, f64::NAN),
        };
        let f_vac = f_vac * throttle;
        let mdot = mdot * throttle;
        let thrust = (f_vac - self.exit_area_m2 * p_ambient_pa).max(0.0);
        EngineOutput {
            thrust_n: thrust,
            mass_flow_kg_s: mdot,
            force_body_n: self.direction_body.into_inner() * thrust,
            point_body_m: self.location_body_m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine(exit_area_m2: f64) -> Engine {
        Engine {
            name: "e".into(),
            thrust_vac_n: Some(Quantity::Constant(1.0e6)),
            isp_vac_s: Some(Quantity::Constant(300.0)),
            mass_flow_kg_s: None,
            exit_area_m2,
            direction_body: Vector3::x_axis(),
            location_body_m: Vector3::zeros(),
        }
    }

    /// Hand computation: F = 1e6 − 0.5 m² × 101325 Pa = 949337.5 N; ṁ = 1e6/(300 g0).
    #[test]
    fn pressure_correction_against_hand_computation() {
        let out = engine(0.5).output(1.0, 101_325.0, &mut |_| 0.0);
        assert_eq!(out.thrust_n, 1.0e6 - 0.5 * 101_325.0);
        assert!((out.mass_flow_kg_s - 1.0e6 / (300.0 * 9.806_65)).abs() < 1e-9);
        let half = engine(0.0).output(0.5, 0.0, &mut |_| 0.0);
        assert_eq!(half.thrust_n, 5.0e5);
        assert_eq!(engine(0.0).output(0.0, 0.0, &mut |_| 0.0).force_body_n, Vector3::zeros());
    }

    /// A canted engine's thrust components are T·cos p·cos y, T·cos p·sin y, −T·sin p, and its
    /// moment about the c.g. is (location − cg) × F, by hand.
    #[test]
    fn canted_engine_components_and_moment() {
        let (p, y) = (2f64.to_radians(), -0.5f64.to_radians());
        let e = Engine {
            direction_body: cant_direction(p, y),
            location_body_m: Vector3::new(-10.0, 0.0, 0.2),
            ..engine(0.0)
        };
        let out = e.output(1.0, 0.0, &mut |_| 0.0);
        let t = 1.0e6;
        let want = Vector3::new(t * p.cos() * y.cos(), t * p.cos() * y.sin(), -t * p.sin());
        assert!((out.force_body_n - want).norm() < 1e-9, "{:?} vs {want:?}", out.force_body_n);
        let cg = Vector3::new(-4.0, 0.0, 0.0);
        let r = Vector3::new(-6.0, 0.0, 0.2);
        let f = want;
        let m_hand = Vector3::new(r.y * f.z - r.z * f.y, r.z * f.x - r.x * f.z, r.x * f.y - r.y * f.x);
        assert!((out.moment_about_body_n_m(&cg) - m_hand).norm() < 1e-6);
    }
}
