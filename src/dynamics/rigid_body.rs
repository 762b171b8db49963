//! Rigid-body rotational dynamics: mass properties, quaternion attitude kinematics, Euler's
//! equations with the full inertia tensor, and Euler-angle and body-rate conversions.
//!
//! Pure math on `nalgebra` types; no frames module, no environment. The rotational state is
//! `q = [qw, qx, qy, qz]` (Hamilton, scalar first) rotating body axes into inertial axes
//! (`v_i = q ⊗ v_b ⊗ q*`), and `ω = [p, q, r]`, the body's angular velocity relative to inertial
//! space in body axes (rad/s). Kinematics `q̇ = ½ q ⊗ (0, ω)`; dynamics
//! `ω̇ = I⁻¹ (M − ω × (I ω) − İ ω)` with `I` and `M` about the centre of mass in body axes.
//!
//! **Renormalisation strategy: project after each accepted step.** The exact flow of
//! `q̇ = ½ q ⊗ (0, ω)` keeps `|q|` constant, so the rhs here carries no correction term; the
//! caller calls [`renormalize_quaternion`] on the state once per *accepted* step (never on trial
//! stages). This cannot bias the attitude: the kinematics are linear in `q` and
//! [`dcm_from_quat`] divides by `|q|²`, so a one-step method maps `c·q` to `c·q'` and scaling
//! `q` changes no attitude, then or later, as long as the moment model reads the attitude
//! through [`dcm_from_quat`]. Projection only stops the norm drift (3e-9 after 2000 RK4 steps
//! in the test) from reaching code that assumes a unit quaternion. Tests:
//! `val_renormalisation_does_not_bias_attitude` (identical attitude error with and without),
//! `val_renormalisation_keeps_order_4`. A Baumgarte term `k (1 − |q|²) q` was rejected: it
//! adds a real eigenvalue −2k that bounds the step of every explicit method (`k·h ≲ 1`),
//! which a long coast with large steps would violate.
//!
//! What this is not: translational dynamics, aerodynamic or thrust models (they supply `M`),
//! or the Earth-relative attitude output (use [`euler_321_from_dcm`] with a NED rotation).

use nalgebra::{Matrix3, Vector3};

/// Relative tolerance on symmetry (`|I_ij − I_ji| ≤ tol · trace`) and on the triangle
/// inequality of the principal moments; entries within it are accepted (and symmetrised).
const INERTIA_REL_TOL: f64 = 1e-9;

/// Below this `cos(pitch)` the 3-2-1 angles are in gimbal lock: roll is set to 0 and yaw
/// carries `yaw ∓ roll`. The attitude error of that choice is at most this value (rad).
const GIMBAL_LOCK_COS_PITCH: f64 = 1e-12;

/// Why mass properties were rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InertiaError {
    /// Mass not finite and positive.
    #[error("mass {mass_kg} kg must be finite and positive")]
    BadMass {
        /// The mass given, kg.
        mass_kg: f64,
    },
    /// A non-finite entry in the inertia tensor, its rate or the c.g. position.
    #[error("{what} has a non-finite entry at [{row}][{col}]: {value}")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// Row index.
        row: usize,
        /// Column index (0 for a vector).
        col: usize,
        /// The value found.
        value: f64,
    },
    /// `I_ij ≠ I_ji` beyond the relative tolerance.
    #[error("{what} not symmetric: [{row}][{col}] = {a} but [{col}][{row}] = {b} (kg·m² or kg·m²/s)")]
    NotSymmetric {
        /// Which tensor (`inertia` or `inertia rate`).
        what: &'static str,
        /// Row index of the first entry.
        row: usize,
        /// Column index of the first entry.
        col: usize,
        /// `I[row][col]`.
        a: f64,
        /// `I[col][row]`.
        b: f64,
    },
    /// A principal moment is zero or negative.
    #[error("inertia tensor not positive definite: principal moments {principal_kg_m2:?} kg·m²")]
    NotPositiveDefinite {
        /// Eigenvalues, ascending, kg·m².
        principal_kg_m2: [f64; 3],
    },
    /// The two smaller principal moments sum to less than the largest: no real mass
    /// distribution has such a tensor.
    #[error(
        "inertia violates the triangle inequality: principal moments {:?} kg·m², {} + {} < {}",
        .principal_kg_m2, .principal_kg_m2[0], .principal_kg_m2[1], .principal_kg_m2[2]
    )]
    TriangleInequality {
        /// Eigenvalues, ascending, kg·m².
        principal_kg_m2: [f64; 3],
    },
}

/// A quaternion that cannot be normalised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AttitudeError {
    /// Norm zero or not finite.
    #[error("attitude quaternion {q:?} has norm {norm}: cannot renormalise")]
    DegenerateQuaternion {
        /// The quaternion `[qw, qx, qy, qz]`.
        q: [f64; 4],
        /// Its norm.
        norm: f64,
    },
}

/// Validated mass properties of a rigid body: mass, inertia tensor about the centre of mass
/// in body axes (full, products included), c.g. position in body axes, and the inertia's time
/// derivative (zero unless set). The inverse inertia is cached at construction.
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    mass_kg: f64,
    inertia_body_kg_m2: Matrix3<f64>,
    inertia_inv_body: Matrix3<f64>,
    inertia_rate_body_kg_m2_s: Matrix3<f64>,
    cg_body_m: Vector3<f64>,
}

impl MassProperties {
    /// Checks and stores mass (kg), inertia about the c.g. in body axes (kg·m²; the tensor, so
    /// off-diagonal entries are −I_xy etc., see [`inertia_tensor`]) and the c.g. position from
    /// the body-axes origin (m). Rejects a non-positive mass, non-finite entries, asymmetry,
    /// a tensor that is not positive definite, or one violating the triangle inequality.
    pub fn new(mass_kg: f64, inertia_body_kg_m2: Matrix3<f64>, cg_body_m: Vector3<f64>) -> Result<Self, InertiaError> {
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(InertiaError::BadMass { mass_kg });
        }
        if let Some(row) = cg_body_m.iter().position(|v| !v.is_finite()) {
            let value = cg_body_m[row];
            return Err(InertiaError::NotFinite { what: "c.g. position", row, col: 0, value });
        }
        let inertia = checked_symmetric("inertia", &inertia_body_kg_m2)?;
        let eig = inertia.symmetric_eigenvalues();
        let mut p = [eig[0], eig[1], eig[2]];
        p.sort_by(f64::total_cmp);
        if p[0] <= 0.0 {
            return Err(InertiaError::NotPositiveDefinite { principal_kg_m2: p });
        }
        if p[0] + p[1] < p[2] * (1.0 - INERTIA_REL_TOL) {
            return Err(InertiaError::TriangleInequality { principal_kg_m2: p });
        }
        let inertia_inv_body = inertia.try_inverse().expect("a positive definite 3x3 matrix is invertible");
        Ok(Self {
            mass_kg,
            inertia_body_kg_m2: inertia,
            inertia_inv_body,
            inertia_rate_body_kg_m2_s: Matrix3::zeros(),
            cg_body_m,
        })
    }

    /// The same mass properties with inertia changing at `rate` (kg·m²/s, body axes, about the
    /// c.g.); the rate must be finite and symmetric. Enters Euler's equations as `−İ ω`.
    pub fn with_inertia_rate(mut self, rate: Matrix3<f64>) -> Result<Self, InertiaError> {
        self.inertia_rate_body_kg_m2_s = checked_symmetric("inertia rate", &rate)?;
        Ok(self)
    }

    /// Mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// Inertia tensor about the c.g. in body axes, kg·m² (symmetrised).
    pub fn inertia_body_kg_m2(&self) -> &Matrix3<f64> {
        &self.inertia_body_kg_m2
    }

    /// Inverse of the inertia tensor, 1/(kg·m²).
    pub fn inertia_inv_body(&self) -> &Matrix3<f64> {
        &self.inertia_inv_body
    }

    /// Time derivative of the inertia tensor, kg·m²/s (zero unless set).
    pub fn inertia_rate_body_kg_m2_s(&self) -> &Matrix3<f64> {
        &self.inertia_rate_body_kg_m2_s
    }

    /// Centre of mass in body axes from the body-axes origin, m.
    pub fn cg_body_m(&self) -> &Vector3<f64> {
        &self.cg_body_m
    }
}

fn check_finite(what: &'static str, m: &Matrix3<f64>) -> Result<(), InertiaError> {
    for row in 0..3 {
        for col in 0..3 {
            let value = m[(row, col)];
            if !value.is_finite() {
                return Err(InertiaError::NotFinite { what, row, col, value });
            }
        }
    }
    Ok(())
}

fn checked_symmetric(what: &'static str, m: &Matrix3<f64>) -> Result<Matrix3<f64>, InertiaError> {
    check_finite(what, m)?;
    let scale = m.diagonal().abs().sum().max(f64::MIN_POSITIVE);
    for (row, col) in [(0, 1), (0, 2), (1, 2)] {
        let (a, b) = (m[(row, col)], m[(col, row)]);
        if (a - b).abs() > INERTIA_REL_TOL * scale {
            return Err(InertiaError::NotSymmetric { what, row, col, a, b });
        }
    }
    Ok((m + m.transpose()) * 0.5)
}

/// Inertia tensor from moments and products of inertia (kg·m²) with the flight-mechanics sign
/// convention: `I_xy = ∫ x y dm` etc., tensor `[[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz],
/// [−Ixz, −Iyz, Izz]]` (as DAVE-ML's `XIXY`, `XIZX`, `XIYZ` and Stevens, Lewis & Johnson,
/// *Aircraft Control and Simulation*, 3rd ed., 2016, ch. 1).
pub fn inertia_tensor(ixx: f64, iyy: f64, izz: f64, ixy: f64, ixz: f64, iyz: f64) -> Matrix3<f64> {
    Matrix3::new(ixx, -ixy, -ixz, -ixy, iyy, -iyz, -ixz, -iyz, izz)
}

/// Moment about the c.g. (N·m, body axes) of a force `force_body_n` acting with moment
/// `moment_ref_body_n_m` about a reference point at `r_ref_body_m` (aerodynamic moment
/// reference point, or an engine location with zero own moment): `M_ref + (r_ref − r_cg) × F`.
pub fn moment_about_cg(
    moment_ref_body_n_m: &Vector3<f64>,
    force_body_n: &Vector3<f64>,
    r_ref_body_m: &Vector3<f64>,
    cg_body_m: &Vector3<f64>,
) -> Vector3<f64> {
    moment_ref_body_n_m + (r_ref_body_m - cg_body_m).cross(force_body_n)
}

/// Gravity-gradient moment about the c.g. (N·m, body axes) on a body of inertia
/// `inertia_body_kg_m2` at position `r_body_m` from a point mass of gravitational parameter
/// `mu_m3_s2` (the position in body axes): `M = 3 μ / r⁵ · r × (I r)` (MacCullagh's
/// approximation, the leading term of the torque; Hughes, *Spacecraft Attitude Dynamics*,
/// 1986, §8.1).
pub fn gravity_gradient_moment(
    mu_m3_s2: f64,
    r_body_m: &Vector3<f64>,
    inertia_body_kg_m2: &Matrix3<f64>,
) -> Vector3<f64> {
    let r2 = r_body_m.norm_squared();
    let scale = 3.0 * mu_m3_s2 / (r2 * r2 * r2.sqrt());
    r_body_m.cross(&(inertia_body_kg_m2 * r_body_m)) * scale
}

/// Hamilton product `a ⊗ b` of scalar-first quaternions.
pub fn quat_multiply(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// Conjugate `q*` (the inverse rotation for a unit quaternion).
pub fn quat_conjugate(q: &[f64; 4]) -> [f64; 4] {
    [q[0], -q[1], -q[2], -q[3]]
}

/// Quaternion of a rotation by `angle_rad` about the unit axis `axis` (scalar first).
pub fn quat_from_axis_angle(axis: &Vector3<f64>, angle_rad: f64) -> [f64; 4] {
    let (s, c) = (0.5 * angle_rad).sin_cos();
    [c, s * axis[0], s * axis[1], s * axis[2]]
}

/// Rotation matrix `C_a←b` of the quaternion `q` (b→a): `v_a = C v_b`. Divides by `|q|²`, so
/// it is a proper rotation for any non-zero `q` (the rotation of `q/|q|`).
pub fn dcm_from_quat(q: &[f64; 4]) -> Matrix3<f64> {
    let [w, x, y, z] = *q;
    let s = 2.0 / (w * w + x * x + y * y + z * z);
    Matrix3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y - w * z),
        s * (x * z + w * y),
        s * (x * y + w * z),
        1.0 - s * (x * x + z * z),
        s * (y * z - w * x),
        s * (x * z - w * y),
        s * (y * z + w * x),
        1.0 - s * (x * x + y * y),
    )
}

/// Unit quaternion (b→a, `qw ≥ 0`) of the rotation matrix `C_a←b`, by Shepperd's method
/// (S. W. Shepperd, "Quaternion from rotation matrix", J. Guidance Control 1(3), 1978): the
/// largest of `qw², qx², qy², qz²` is taken from the diagonal, the rest from off-diagonal sums.
pub fn quat_from_dcm(c: &Matrix3<f64>) -> [f64; 4] {
    let tr = c.trace();
    let d = [tr, c[(0, 0)], c[(1, 1)], c[(2, 2)]];
    let k = (0..4).fold(0, |best, i| if d[i] > d[best] { i } else { best });
    let q = match k {
        0 => {
            let w = 0.5 * (1.0 + tr).sqrt();
            let f = 0.25 / w;
            [w, f * (c[(2, 1)] - c[(1, 2)]), f * (c[(0, 2)] - c[(2, 0)]), f * (c[(1, 0)] - c[(0, 1)])]
        }
        1 => {
            let x = 0.5 * (1.0 + c[(0, 0)] - c[(1, 1)] - c[(2, 2)]).sqrt();
            let f = 0.25 / x;
            [f * (c[(2, 1)] - c[(1, 2)]), x, f * (c[(0, 1)] + c[(1, 0)]), f * (c[(0, 2)] + c[(2, 0)])]
        }
        2 => {
            let y = 0.5 * (1.0 - c[(0, 0)] + c[(1, 1)] - c[(2, 2)]).sqrt();
            let f = 0.25 / y;
            [f * (c[(0, 2)] - c[(2, 0)]), f * (c[(0, 1)] + c[(1, 0)]), y, f * (c[(1, 2)] + c[(2, 1)])]
        }
        _ => {
            let z = 0.5 * (1.0 - c[(0, 0)] - c[(1, 1)] + c[(2, 2)]).sqrt();
            let f = 0.25 / z;
            [f * (c[(1, 0)] - c[(0, 1)]), f * (c[(0, 2)] + c[(2, 0)]), f * (c[(1, 2)] + c[(2, 1)]), z]
        }
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let sgn = if q[0] < 0.0 { -1.0 } else { 1.0 };
    q.map(|v| sgn * v / n)
}

/// Scales `q` to unit norm in place and returns the norm it had. Call once per accepted step
/// (see the module doc). Errors on a zero or non-finite norm, leaving `q` unchanged.
pub fn renormalize_quaternion(q: &mut [f64; 4]) -> Result<f64, AttitudeError> {
    let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(AttitudeError::DegenerateQuaternion { q: *q, norm });
    }
    q.iter_mut().for_each(|v| *v /= norm);
    Ok(norm)
}

/// Attitude kinematics `q̇ = ½ q ⊗ (0, ω)` for `q` body→inertial and `ω` the body rate relative
/// to inertial space in body axes (rad/s). Linear in `q`; no normalisation term.
pub fn quat_derivative(q: &[f64; 4], omega_body_rad_s: &[f64; 3], q_dot: &mut [f64; 4]) {
    let [w, x, y, z] = *q;
    let [p, qq, r] = *omega_body_rad_s;
    q_dot[0] = 0.5 * (-x * p - y * qq - z * r);
    q_dot[1] = 0.5 * (w * p + y * r - z * qq);
    q_dot[2] = 0.5 * (w * qq + z * p - x * r);
    q_dot[3] = 0.5 * (w * r + x * qq - y * p);
}

/// Euler's equations with the full inertia tensor: `ω̇ = I⁻¹ (M − ω × (I ω) − İ ω)` (rad/s²),
/// `ω` relative to inertial space and `M` about the c.g., both in body axes.
pub fn angular_acceleration(
    omega_body_rad_s: &Vector3<f64>,
    moment_body_n_m: &Vector3<f64>,
    mass: &MassProperties,
) -> Vector3<f64> {
    let h = mass.inertia_body_kg_m2 * omega_body_rad_s;
    mass.inertia_inv_body
        * (moment_body_n_m - omega_body_rad_s.cross(&h) - mass.inertia_rate_body_kg_m2_s * omega_body_rad_s)
}

/// Rigid-body rotational derivative: from the state blocks `q` (body→inertial,
/// `[qw, qx, qy, qz]`) and `ω` (body rate relative to inertial, body axes, rad/s), the moment
/// about the c.g. in body axes (N·m) and the mass properties, writes `q̇` and `ω̇`. No
/// allocation. For a flat state vector take the blocks with `split_at_mut` and `try_into`.
pub fn rigid_body_derivative(
    q: &[f64; 4],
    omega_body_rad_s: &[f64; 3],
    moment_body_n_m: &Vector3<f64>,
    mass: &MassProperties,
    q_dot: &mut [f64; 4],
    omega_dot: &mut [f64; 3],
) {
    quat_derivative(q, omega_body_rad_s, q_dot);
    let w_dot = angular_acceleration(&Vector3::from(*omega_body_rad_s), moment_body_n_m, mass);
    omega_dot.copy_from_slice(w_dot.as_slice());
}

/// Yaw ψ, pitch θ, roll φ (rad) of the 3-2-1 sequence: the body is reached from the reference
/// axes (NED for the usual aircraft angles) by ψ about z, then θ about the new y, then φ about
/// the new x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Euler321 {
    /// Yaw (heading) ψ in (−π, π], rad.
    pub yaw_rad: f64,
    /// Pitch θ in [−π/2, π/2], rad.
    pub pitch_rad: f64,
    /// Roll (bank) φ in (−π, π], rad.
    pub roll_rad: f64,
}

/// Quaternion body→reference (e.g. body→NED) of the 3-2-1 angles:
/// `q = q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ)`, so `C_ref←b = R_z(ψ) R_y(θ) R_x(φ)`.
pub fn quat_from_euler_321(yaw_rad: f64, pitch_rad: f64, roll_rad: f64) -> [f64; 4] {
    let (sy, cy) = (0.5 * yaw_rad).sin_cos();
    let (sp, cp) = (0.5 * pitch_rad).sin_cos();
    let (sr, cr) = (0.5 * roll_rad).sin_cos();
    [cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr, cy * sp * cr + sy * cp * sr, sy * cp * cr - cy * sp * sr]
}

/// 3-2-1 angles of the rotation `C_ref←b` (body→reference, `v_ref = C v_b`), 1-based `Cᵢⱼ`.
/// Pitch `θ = atan2(−C₃₁, √(C₁₁² + C₂₁²))` and yaw `ψ = atan2(C₂₁, C₁₁)`; roll is taken from
/// the first two rows given ψ, `φ = atan2(sψ C₁₃ − cψ C₂₃, cψ C₂₂ − sψ C₁₂)`, so the three
/// angles reproduce the attitude even near ±90° pitch, where ψ and φ are individually
/// ill-conditioned (error ≈ 1e-16 / cos θ rad). In gimbal lock (`cos θ < 1e-12`) roll is set
/// to 0 and yaw = `atan2(−C₁₂, C₂₂)` (= ψ − φ at +90°, ψ + φ at −90°), an attitude error below
/// 1e-12 rad.
pub fn euler_321_from_dcm(c_ref_from_body: &Matrix3<f64>) -> Euler321 {
    let c = c_ref_from_body;
    let cos_pitch = c[(0, 0)].hypot(c[(1, 0)]);
    let pitch_rad = (-c[(2, 0)]).atan2(cos_pitch);
    if cos_pitch < GIMBAL_LOCK_COS_PITCH {
        return Euler321 { yaw_rad: (-c[(0, 1)]).atan2(c[(1, 1)]), pitch_rad, roll_rad: 0.0 };
    }
    let yaw_rad = c[(1, 0)].atan2(c[(0, 0)]);
    let (sy, cy) = yaw_rad.sin_cos();
    let roll_rad = (sy * c[(0, 2)] - cy * c[(1, 2)]).atan2(cy * c[(1, 1)] - sy * c[(0, 1)]);
    Euler321 { yaw_rad, pitch_rad, roll_rad }
}

/// 3-2-1 angles of the quaternion body→reference; see [`euler_321_from_dcm`].
pub fn euler_321_from_quat(q_ref_from_body: &[f64; 4]) -> Euler321 {
    euler_321_from_dcm(&dcm_from_quat(q_ref_from_body))
}

/// Earth's angular velocity in local NED axes at geodetic latitude `lat_rad` for rotation rate
/// `omega_earth_rad_s`: `(ω cos φ, 0, −ω sin φ)` rad/s.
pub fn earth_rate_ned(lat_rad: f64, omega_earth_rad_s: f64) -> Vector3<f64> {
    let (s, c) = lat_rad.sin_cos();
    Vector3::new(omega_earth_rad_s * c, 0.0, -omega_earth_rad_s * s)
}

/// Body rate relative to inertial space from the rate relative to the Earth (both body axes,
/// rad/s): `ω_b/i = ω_b/e + C_b←x ω_e/i,x`, with the Earth's rate given in any frame x
/// (e.g. NED with [`earth_rate_ned`], or ECI) and `c_body_from_x` rotating x into body axes.
pub fn body_rate_wrt_inertial(
    omega_body_wrt_earth_rad_s: &Vector3<f64>,
    c_body_from_x: &Matrix3<f64>,
    omega_earth_x_rad_s: &Vector3<f64>,
) -> Vector3<f64> {
    omega_body_wrt_earth_rad_s + c_body_from_x * omega_earth_x_rad_s
}

/// Body rate relative to the Earth from the rate relative to inertial space (inverse of
/// [`body_rate_wrt_inertial`]): `ω_b/e = ω_b/i − C_b←x ω_e/i,x`.
pub fn body_rate_wrt_earth(
    omega_body_wrt_inertial_rad_s: &Vector3<f64>,
    c_body_from_x: &Matrix3<f64>,
    omega_earth_x_rad_s: &Vector3<f64>,
) -> Vector3<f64> {
    omega_body_wrt_inertial_rad_s - c_body_from_x * omega_earth_x_rad_s
}

#[cfg(test)]
#[path = "rigid_body/tests.rs"]
mod tests;
