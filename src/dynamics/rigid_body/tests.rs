//! Tests of the rigid-body module: conservation laws, closed-form precession, products of
//! inertia, the inertia-rate term, renormalisation, Euler-angle and quaternion round trips.
use super::*;
use std::f64::consts::PI;

/// State `[qw, qx, qy, qz, p, q, r]`; classical RK4 with mass properties given per time.
fn rk4_step(y: &mut [f64; 7], t: f64, h: f64, mp: &dyn Fn(f64) -> MassProperties) {
    let f = |t: f64, y: &[f64; 7]| {
        let mut d = [0.0; 7];
        let (dq, dw) = d.split_at_mut(4);
        rigid_body_derivative(
            y[..4].try_into().unwrap(),
            y[4..].try_into().unwrap(),
            &Vector3::zeros(),
            &mp(t),
            dq.try_into().unwrap(),
            dw.try_into().unwrap(),
        );
        d
    };
    let add = |y: &[f64; 7], k: &[f64; 7], s: f64| -> [f64; 7] { std::array::from_fn(|i| y[i] + s * k[i]) };
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = f(t + h, &add(y, &k3, h));
    for i in 0..7 {
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

fn integrate(y0: [f64; 7], h: f64, n: usize, renorm: bool, mp: &dyn Fn(f64) -> MassProperties) -> [f64; 7] {
    let mut y = y0;
    for k in 0..n {
        rk4_step(&mut y, k as f64 * h, h, mp);
        if renorm {
            let mut q: [f64; 4] = y[..4].try_into().unwrap();
            renormalize_quaternion(&mut q).unwrap();
            y[..4].copy_from_slice(&q);
        }
    }
    y
}

fn q_of(y: &[f64; 7]) -> [f64; 4] {
    y[..4].try_into().unwrap()
}

fn w_of(y: &[f64; 7]) -> Vector3<f64> {
    Vector3::new(y[4], y[5], y[6])
}

/// Angle (rad) of the rotation between two attitudes (either may be non-unit).
fn attitude_error_rad(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let d = quat_multiply(&quat_conjugate(a), b);
    let v = (d[1] * d[1] + d[2] * d[2] + d[3] * d[3]).sqrt();
    2.0 * v.atan2(d[0].abs())
}

fn full_inertia() -> Matrix3<f64> {
    inertia_tensor(2.0, 3.0, 4.0, 0.3, -0.2, 0.1)
}

#[test]
fn val_torque_free_conserves_energy_and_angular_momentum() {
    let mp = MassProperties::new(10.0, full_inertia(), Vector3::zeros()).unwrap();
    let i = *mp.inertia_body_kg_m2();
    let y0 = [1.0, 0.0, 0.0, 0.0, 0.3, 1.0, -0.5];
    let energy = |y: &[f64; 7]| 0.5 * w_of(y).dot(&(i * w_of(y)));
    let h_inertial = |y: &[f64; 7]| dcm_from_quat(&q_of(y)) * (i * w_of(y));
    let (e0, h0) = (energy(&y0), h_inertial(&y0));
    let y = integrate(y0, 1e-3, 20_000, true, &|_| mp.clone());
    let de = (energy(&y) - e0).abs() / e0;
    let dh = (h_inertial(&y) - h0).norm() / h0.norm();
    assert!(de < 1e-11 && dh < 1e-11, "after 20 s: energy rel. err {de:.2e}, |ΔH|/|H| {dh:.2e} (tol 1e-11)");
}

#[test]
fn val_axisymmetric_precession_matches_closed_form() {
    // I1 = I2 = 2, I3 = 3: ω⊥ turns in body axes at λ = (I3 − I1)/I1 · ω3 (ω̇1 = −λω2,
    // ω̇2 = λω1); the attitude is q(t) = exp_i(Ĥ Ω t) ⊗ q0 ⊗ exp_b(−λ ẑ t), Ω = |H|/I1.
    let (i1, i3, w3, wp) = (2.0, 3.0, 1.5, 0.4);
    let mp = MassProperties::new(1.0, inertia_tensor(i1, i1, i3, 0.0, 0.0, 0.0), Vector3::zeros()).unwrap();
    let q0 = quat_from_euler_321(0.3, -0.2, 0.1);
    let y0 = [q0[0], q0[1], q0[2], q0[3], wp, 0.0, w3];
    let lambda = (i3 - i1) / i1 * w3;
    let h_i = dcm_from_quat(&q0) * Vector3::new(i1 * wp, 0.0, i3 * w3);
    let big_omega = h_i.norm() / i1;
    let (h, n) = (1e-3, 20_000);
    let t = h * n as f64;
    let y = integrate(y0, h, n, true, &|_| mp.clone());
    let w_exact = Vector3::new(wp * (lambda * t).cos(), wp * (lambda * t).sin(), w3);
    let q_exact = quat_multiply(
        &quat_multiply(&quat_from_axis_angle(&h_i.normalize(), big_omega * t), &q0),
        &quat_from_axis_angle(&Vector3::z(), -lambda * t),
    );
    let (ew, eq) = ((w_of(&y) - w_exact).norm(), attitude_error_rad(&q_of(&y), &q_exact));
    assert!(
        ew < 1e-11 && eq < 1e-10,
        "t = {t} s: |Δω| = {ew:.2e} rad/s (tol 1e-11), attitude {eq:.2e} rad (tol 1e-10)"
    );
}

#[test]
fn val_products_of_inertia_match_rotated_principal_body() {
    // The same body described in principal axes p and in axes b' = R p (products non-zero):
    // ω_b' must equal R ω_p at all times.
    let d = inertia_tensor(1.0, 2.5, 3.0, 0.0, 0.0, 0.0);
    let r = dcm_from_quat(&quat_from_euler_321(0.7, -0.4, 1.1));
    let full = r * d * r.transpose();
    assert!(full[(0, 1)].abs() > 0.1 && full[(1, 2)].abs() > 0.1);
    let mp_p = MassProperties::new(1.0, d, Vector3::zeros()).unwrap();
    let mp_b = MassProperties::new(1.0, full, Vector3::zeros()).unwrap();
    let w_p = Vector3::new(0.2, 1.3, -0.4);
    let w_b = r * w_p;
    let yp = integrate([1.0, 0.0, 0.0, 0.0, w_p[0], w_p[1], w_p[2]], 1e-3, 10_000, true, &|_| mp_p.clone());
    let yb = integrate([1.0, 0.0, 0.0, 0.0, w_b[0], w_b[1], w_b[2]], 1e-3, 10_000, true, &|_| mp_b.clone());
    let err = (w_of(&yb) - r * w_of(&yp)).norm();
    assert!(err < 1e-12, "|ω_b' − R ω_p| = {err:.2e} rad/s after 10 s (tol 1e-12)");
}

#[test]
fn val_inertia_rate_term_conserves_angular_momentum() {
    // I(t) = I0 + t B, no moment: H = C_i←b I(t) ω stays constant in inertial space.
    let i0 = full_inertia();
    let b = inertia_tensor(-0.05, -0.08, -0.1, 0.01, 0.0, -0.02);
    let mp =
        move |t: f64| MassProperties::new(1.0, i0 + b * t, Vector3::zeros()).unwrap().with_inertia_rate(b).unwrap();
    let y0 = [1.0, 0.0, 0.0, 0.0, 0.5, -0.7, 0.9];
    let h_of = |y: &[f64; 7], t: f64| dcm_from_quat(&q_of(y)) * (mp(t).inertia_body_kg_m2() * w_of(y));
    let y = integrate(y0, 1e-3, 10_000, true, &mp);
    let (h0, h1) = (h_of(&y0, 0.0), h_of(&y, 10.0));
    let dh = (h1 - h0).norm() / h0.norm();
    assert!(dh < 1e-11, "|ΔH|/|H| = {dh:.2e} after 10 s with İ ≠ 0 (tol 1e-11)");
    // Uniform shrink about a principal axis: ω_z(t) = ω0 I0 / I(t).
    let shrink = |t: f64| {
        let i = inertia_tensor(2.0, 2.0, 3.0, 0.0, 0.0, 0.0);
        MassProperties::new(1.0, i * (1.0 - 0.05 * t), Vector3::zeros()).unwrap().with_inertia_rate(i * -0.05).unwrap()
    };
    let y = integrate([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0], 1e-3, 10_000, true, &shrink);
    let err = (y[6] - 2.0 / (1.0 - 0.05 * 10.0)).abs();
    assert!(err < 1e-12, "ω_z error {err:.2e} rad/s vs ω0·I0/I(t) (tol 1e-12)");
}

#[test]
fn val_renormalisation_does_not_bias_attitude() {
    // Constant ω: the exact attitude is q0 ⊗ exp(ω t / 2). Compare with and without
    // projection; then the asymmetric tumbling body against a step/8 reference.
    let mp = MassProperties::new(1.0, inertia_tensor(1.0, 1.0, 1.0, 0.0, 0.0, 0.0), Vector3::zeros()).unwrap();
    let w = Vector3::new(0.5, -0.3, 0.8);
    let (h, n) = (0.05, 2000);
    let y0 = [1.0, 0.0, 0.0, 0.0, w[0], w[1], w[2]];
    let exact = quat_from_axis_angle(&w.normalize(), w.norm() * h * n as f64);
    let plain = integrate(y0, h, n, false, &|_| mp.clone());
    let proj = integrate(y0, h, n, true, &|_| mp.clone());
    let (ep, er) = (attitude_error_rad(&q_of(&plain), &exact), attitude_error_rad(&q_of(&proj), &exact));
    let drift = (q_of(&plain).iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs();
    let norm_err = (q_of(&proj).iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs();
    assert!(drift > 1e-9, "plain RK4 should drift in norm here, drift = {drift:.2e}");
    assert!(norm_err < 1e-15, "renormalised |q| − 1 = {norm_err:.2e}");
    assert!((er - ep).abs() <= 1e-3 * ep, "attitude error renormalised {er:.3e} vs plain {ep:.3e} rad");
    let mp = MassProperties::new(1.0, full_inertia(), Vector3::zeros()).unwrap();
    let y0 = [1.0, 0.0, 0.0, 0.0, 0.3, 1.5, -0.9];
    let reference = integrate(y0, h / 8.0, 8 * n, true, &|_| mp.clone());
    let plain = integrate(y0, h, n, false, &|_| mp.clone());
    let proj = integrate(y0, h, n, true, &|_| mp.clone());
    let (ep, er) =
        (attitude_error_rad(&q_of(&plain), &q_of(&reference)), attitude_error_rad(&q_of(&proj), &q_of(&reference)));
    assert!(er <= 1.01 * ep, "tumbling body: renormalised error {er:.3e} rad exceeds plain {ep:.3e} rad by > 1 %");
}

#[test]
fn val_renormalisation_keeps_order_4() {
    let mp = MassProperties::new(1.0, full_inertia(), Vector3::zeros()).unwrap();
    let y0 = [1.0, 0.0, 0.0, 0.0, 0.3, 1.5, -0.9];
    let reference = integrate(y0, 0.1 / 64.0, 64 * 100, true, &|_| mp.clone());
    let err = |m: usize| {
        attitude_error_rad(&q_of(&integrate(y0, 0.1 / m as f64, 100 * m, true, &|_| mp.clone())), &q_of(&reference))
    };
    let (e1, e2) = (err(1), err(2));
    let order = (e1 / e2).log2();
    assert!((3.8..4.2).contains(&order), "observed order {order:.3} (errors {e1:.2e}, {e2:.2e} rad); expected 4 ± 0.2");
}

fn dcm_321_independent(yaw: f64, pitch: f64, roll: f64) -> Matrix3<f64> {
    let rz = Matrix3::new(yaw.cos(), -yaw.sin(), 0.0, yaw.sin(), yaw.cos(), 0.0, 0.0, 0.0, 1.0);
    let ry = Matrix3::new(pitch.cos(), 0.0, pitch.sin(), 0.0, 1.0, 0.0, -pitch.sin(), 0.0, pitch.cos());
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, roll.cos(), -roll.sin(), 0.0, roll.sin(), roll.cos());
    rz * ry * rx
}

fn wrap_pi(a: f64) -> f64 {
    let r = (a + PI).rem_euclid(2.0 * PI) - PI;
    if r <= -PI {
        r + 2.0 * PI
    } else {
        r
    }
}

#[test]
fn conv_euler_321_round_trip_incl_gimbal_lock() {
    let pitches_deg = [-90.0, -90.0 + 1e-6, -89.99, -60.0, -30.0, 0.0, 30.0, 60.0, 89.99, 90.0 - 1e-6, 90.0];
    let (mut worst_dcm, mut worst_angle, mut n) = (0.0f64, 0.0f64, 0);
    for yaw_deg in (-179..=180).step_by(7).map(f64::from).chain([180.0, -179.999]) {
        for &pitch_deg in &pitches_deg {
            for roll_deg in (-180..=180).step_by(11).map(f64::from) {
                let (y, p, r) = (yaw_deg.to_radians(), f64::to_radians(pitch_deg), roll_deg.to_radians());
                let q = quat_from_euler_321(y, p, r);
                let c = dcm_from_quat(&q);
                worst_dcm = worst_dcm.max((c - dcm_321_independent(y, p, r)).abs().max());
                let e = euler_321_from_dcm(&c);
                let back = dcm_from_quat(&quat_from_euler_321(e.yaw_rad, e.pitch_rad, e.roll_rad));
                worst_dcm = worst_dcm.max((back - c).abs().max());
                let cos_p = p.cos().abs();
                if cos_p > 1e-7 {
                    let tol = 1e-15 / cos_p + 1e-14;
                    let d = [wrap_pi(e.yaw_rad - y), e.pitch_rad - p, wrap_pi(e.roll_rad - r)];
                    let worst = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    assert!(
                        worst < tol,
                        "ψ,θ,φ = {yaw_deg}, {pitch_deg}, {roll_deg} deg: angle error {worst:.2e} rad (tol {tol:.1e})"
                    );
                    worst_angle = worst_angle.max(worst * cos_p);
                } else if cos_p < 1e-12 {
                    assert_eq!(e.roll_rad, 0.0, "gimbal lock at θ = {pitch_deg} deg sets roll to 0");
                }
                n += 1;
            }
        }
    }
    assert!(worst_dcm < 2e-15, "worst DCM element error {worst_dcm:.2e} over {n} attitudes (tol 2e-15)");
    assert!(worst_angle < 2e-14, "worst scaled angle error {worst_angle:.2e}");
}

#[test]
fn conv_quat_dcm_round_trip_all_branches() {
    // Rotations by ~π about each axis exercise every Shepperd branch.
    for (axis, angle) in
        [(Vector3::x(), 3.1), (Vector3::y(), 3.1), (Vector3::z(), 3.1), (Vector3::new(1.0, 2.0, -2.0).normalize(), 0.4)]
    {
        let q = quat_from_axis_angle(&axis, angle);
        let back = quat_from_dcm(&dcm_from_quat(&q));
        let err = attitude_error_rad(&q, &back);
        assert!(err < 1e-15 && back[0] >= 0.0, "axis {axis:?} angle {angle}: {err:.2e} rad");
    }
    // dcm_from_quat rotates like q ⊗ v ⊗ q*.
    let q = quat_from_euler_321(0.4, 0.2, -1.0);
    let v = [0.0, 1.0, -2.0, 0.5];
    let r = quat_multiply(&quat_multiply(&q, &v), &quat_conjugate(&q));
    let c = dcm_from_quat(&q) * Vector3::new(1.0, -2.0, 0.5);
    assert!((c - Vector3::new(r[1], r[2], r[3])).norm() < 1e-15);
}

#[test]
fn conv_body_rates_earth_inertial() {
    // NESC dropped sphere: body = NED at the equator, zero inertial rate, so relative to
    // the Earth it rolls at −ω_e about body x (north).
    let w_e = 7.292_115e-5;
    let c_b_n = Matrix3::identity();
    let w_bi = body_rate_wrt_inertial(&Vector3::new(-w_e, 0.0, 0.0), &c_b_n, &earth_rate_ned(0.0, w_e));
    assert!(w_bi.norm() < 1e-20);
    let c_b_n = dcm_from_quat(&quat_from_euler_321(1.0, 0.3, -0.2)).transpose();
    let w_be = Vector3::new(0.1, -0.2, 0.3);
    let back = body_rate_wrt_earth(
        &body_rate_wrt_inertial(&w_be, &c_b_n, &earth_rate_ned(0.7, w_e)),
        &c_b_n,
        &earth_rate_ned(0.7, w_e),
    );
    assert!((back - w_be).norm() < 1e-17);
}

#[test]
fn conv_moment_transfer_to_cg() {
    // Thrust 100 N along +x from an engine 2 m aft of the c.g. and 0.1 m below: pitch-up
    // moment M_y = r_z F_x ... = (−2, 0, 0.1) × (100, 0, 0) = (0, 10, 0) N·m.
    let m = moment_about_cg(
        &Vector3::zeros(),
        &Vector3::new(100.0, 0.0, 0.0),
        &Vector3::new(-1.0, 0.0, 0.1),
        &Vector3::new(1.0, 0.0, 0.0),
    );
    assert!((m - Vector3::new(0.0, 10.0, 0.0)).norm() < 1e-14, "{m:?}");
}

#[test]
fn err_inertia_validation_says_which_and_numbers() {
    let z = Vector3::zeros();
    let mut asym = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 2.5));
    asym[(0, 1)] = 0.1;
    asym[(1, 0)] = 0.2;
    let e = MassProperties::new(1.0, asym, z).unwrap_err();
    assert!(matches!(e, InertiaError::NotSymmetric { row: 0, col: 1, .. }), "{e}");
    assert!(e.to_string().contains("0.1") && e.to_string().contains("0.2"), "{e}");
    let e = MassProperties::new(1.0, Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -0.5)), z).unwrap_err();
    assert!(matches!(e, InertiaError::NotPositiveDefinite { .. }) && e.to_string().contains("-0.5"), "{e}");
    let e = MassProperties::new(1.0, Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0)), z).unwrap_err();
    assert!(matches!(e, InertiaError::TriangleInequality { .. }), "{e}");
    assert!(e.to_string().contains("1 + 1 < 3"), "{e}");
    assert!(matches!(MassProperties::new(0.0, full_inertia(), z), Err(InertiaError::BadMass { .. })));
    assert!(matches!(
        MassProperties::new(1.0, full_inertia(), Vector3::new(f64::NAN, 0.0, 0.0)),
        Err(InertiaError::NotFinite { .. })
    ));
    let thin_plate = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    assert!(MassProperties::new(1.0, thin_plate, z).is_ok(), "a flat plate (I1 + I2 = I3) is valid");
    let mut q = [0.0; 4];
    assert!(renormalize_quaternion(&mut q).is_err());
}

/// The gravity-gradient moment is minus the gradient of MacCullagh's potential
/// `U = −μ/(2 r³) (tr I − 3 r̂ᵀ I r̂)` with respect to a small rotation of the body (which
/// turns the position in body axes by the opposite rotation), by a 4th-order central
/// difference. Tolerance 1e-9 relative to the moment.
#[test]
fn gravity_gradient_moment_is_the_potential_gradient() {
    let mu = 3.986004418e14;
    let inertia = inertia_tensor(150.0, 120.0, 50.0, 4.0, -7.0, 2.5);
    let r = Vector3::new(4.1e6, -3.3e6, 4.4e6);
    let potential = |r_b: &Vector3<f64>| {
        let d = r_b.norm();
        let u = r_b / d;
        -mu / (2.0 * d.powi(3)) * (inertia.trace() - 3.0 * u.dot(&(inertia * u)))
    };
    let rotated = |axis: usize, angle: f64| {
        let mut phi = Vector3::zeros();
        phi[axis] = -angle;
        nalgebra::Rotation3::new(phi) * r
    };
    let h = 1e-3;
    let moment = gravity_gradient_moment(mu, &r, &inertia);
    let mut from_potential = Vector3::zeros();
    for k in 0..3 {
        let du = (-potential(&rotated(k, 2.0 * h)) + 8.0 * potential(&rotated(k, h))
            - 8.0 * potential(&rotated(k, -h))
            + potential(&rotated(k, -2.0 * h)))
            / (12.0 * h);
        from_potential[k] = -du;
    }
    let err = (moment - from_potential).norm() / moment.norm();
    assert!(err < 1e-9, "moment {moment} vs −∇U {from_potential}: {err:e}");
    // Along a principal axis there is no torque.
    let principal = gravity_gradient_moment(
        mu,
        &Vector3::new(7e6, 0.0, 0.0),
        &Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)),
    );
    assert_eq!(principal, Vector3::zeros());
}
