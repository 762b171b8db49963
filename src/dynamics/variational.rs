//! Variational equations: the 6×6 state transition matrix Φ(t, t₀) = ∂x(t)/∂x(t₀) of the
//! translational state x = (r, v), integrated with the equations of motion, as MATS did for
//! differential correction and midcourse targeting.
//!
//! `Φ̇ = A Φ` with `A = [[0, I], [G, 0]]` and `G = ∂a/∂r` the gradient of the position-dependent
//! accelerations: central-body gravity (any field) and third bodies, by central differences
//! with a step of 1e-5 |r| (truncation ~1e-10, rounding ~1e-11 relative). Velocity-dependent
//! forces (drag, thrust, radiation pressure) are not differentiated: Φ is the conservative
//! part, exact for coasting in vacuum. The 36 entries follow the base state in the state
//! vector, row-major.

use super::PointMass3Dof;
use nalgebra::{Matrix3, Vector3};

/// Number of STM entries in the state vector.
pub const STM_LEN: usize = 36;

/// Relative step of the central differences of the acceleration.
const GRADIENT_REL_STEP: f64 = 1e-5;

/// The 6×6 identity, row-major.
pub fn identity() -> [f64; STM_LEN] {
    let mut phi = [0.0; STM_LEN];
    for i in 0..6 {
        phi[i * 6 + i] = 1.0;
    }
    phi
}

/// ∂a/∂r (1/s²) of the position-dependent accelerations at `r_m`, time `t_s`.
pub fn gravity_gradient(tr: &PointMass3Dof, t_s: f64, r_m: &Vector3<f64>) -> Matrix3<f64> {
    let accel = |r: &Vector3<f64>| {
        let mut a = tr.forces.gravity.acceleration(t_s, r, tr.body);
        if !tr.forces.third_bodies.is_empty() {
            a += tr.forces.third_body_accel(tr.ctx, t_s, r).unwrap_or_else(|_| Vector3::repeat(f64::NAN));
        }
        a
    };
    let h = GRADIENT_REL_STEP * r_m.norm();
    let mut g = Matrix3::zeros();
    for j in 0..3 {
        let mut dr = Vector3::zeros();
        dr[j] = h;
        let col = (accel(&(r_m + dr)) - accel(&(r_m - dr))) / (2.0 * h);
        g.set_column(j, &col);
    }
    g
}

/// Φ̇ = A Φ for row-major `phi` with gradient `g`: rows 0–2 of Φ̇ are rows 3–5 of Φ, rows 3–5
/// are G times rows 0–2.
pub fn stm_derivative(g: &Matrix3<f64>, phi: &[f64], dphi: &mut [f64]) {
    dphi[..18].copy_from_slice(&phi[18..36]);
    for i in 0..3 {
        for j in 0..6 {
            dphi[18 + i * 6 + j] = (0..3).map(|k| g[(i, k)] * phi[k * 6 + j]).sum();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::gravity::GravityField;

    /// For a point mass G = μ/r⁵ (3 r rᵀ − r² I) (Vallado §9.4): the central differences match
    /// it to 1e-9 relative.
    #[test]
    fn val_point_mass_gradient_closed_form() {
        let mu = 3.986004418e14;
        let r = Vector3::new(7.0e6, -1.2e6, 2.5e6);
        let field = crate::env::gravity::PointMass::new(mu).unwrap();
        let h = GRADIENT_REL_STEP * r.norm();
        let mut g = Matrix3::zeros();
        for j in 0..3 {
            let mut dr = Vector3::zeros();
            dr[j] = h;
            g.set_column(j, &((field.acceleration(&(r + dr)) - field.acceleration(&(r - dr))) / (2.0 * h)));
        }
        let rn = r.norm();
        let want = (3.0 * r * r.transpose() - rn * rn * Matrix3::identity()) * (mu / rn.powi(5));
        let err = (g - want).norm() / want.norm();
        assert!(err < 1e-9, "relative error {err:.3e}");
    }

    /// Φ̇ of the identity is A itself.
    #[test]
    fn derivative_of_identity_is_a() {
        let g = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
        let mut d = [0.0; STM_LEN];
        stm_derivative(&g, &identity(), &mut d);
        for i in 0..6 {
            for j in 0..6 {
                let want = match (i < 3, j < 3) {
                    (true, false) => f64::from(u8::from(j - 3 == i)),
                    (false, true) => g[(i - 3, j)],
                    _ => 0.0,
                };
                assert_eq!(d[i * 6 + j], want, "({i}, {j})");
            }
        }
    }
}
