//! Dense output, truncation, exact evaluation inside a step, landing, backward integration.

use super::*;

/// Max interpolation error against the exact oscillator over interior points of every step
/// after the first `skip` steps.
fn dense_error(m: Method, n: usize, skip: usize) -> f64 {
    let t1 = 2.0 * std::f64::consts::PI;
    let mut it = Integrator::new(m, fixed(t1 / n as f64), 2).unwrap();
    let mut sys = Oscillator { omega: 1.0 };
    it.start(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
    let mut out = [0.0; 2];
    let (mut worst, mut k) = (0.0f64, 0);
    while it.t() != t1 {
        it.step(&mut sys, t1).unwrap();
        k += 1;
        if k <= skip {
            continue;
        }
        for j in 1..8 {
            let t = it.t_prev() + (it.t() - it.t_prev()) * j as f64 / 8.0;
            it.interpolate(t, &mut out);
            worst = worst.max(max_diff(&out, &oscillator_exact(1.0, t)));
        }
    }
    worst
}

#[test]
fn conv_dense_output_order() {
    // Interpolation error over whole steps against the exact oscillator, halving the step.
    // Expected order: the method's global order, or the interpolant's where lower (quintic
    // Hermite through three nodes: 6). The first step of a one-step method has only two nodes
    // (cubic Hermite, order 4) and is checked on its own below.
    let cases: [(Method, f64, [usize; 2]); 6] = [
        (Method::ImprovedEuler, 2.0, [200, 400]),
        (Method::RungeKuttaGill, 4.0, [40, 80]),
        (Method::AdamsMoulton4, 4.0, [80, 160]),
        (Method::GaussJackson8, 10.0, [20, 40]),
        (Method::Rkf78, 6.0, [20, 40]),
        (Method::DormandPrince54, 5.0, [40, 80]),
    ];
    for (m, q, [n1, n2]) in cases {
        let (e1, e2) = (dense_error(m, n1, 1), dense_error(m, n2, 1));
        let order = (e1 / e2).log2();
        assert!(order >= q - 0.3, "{m}: dense output errors {e1:.3e} ({n1} steps), {e2:.3e} ({n2} steps): order {order:.2}, expected ≥ {q} − 0.3");
    }
}

#[test]
fn conv_dense_output_first_step_cubic() {
    // The first step after a start interpolates with cubic Hermite: error ∝ h^4 · max|y⁗| / 384.
    for m in [Method::Rkf78, Method::DormandPrince54] {
        for n in [20usize, 40] {
            let h = 2.0 * std::f64::consts::PI / n as f64;
            let mut it = Integrator::new(m, fixed(h), 2).unwrap();
            let mut sys = Oscillator { omega: 1.0 };
            it.start(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
            it.step(&mut sys, 10.0).unwrap();
            let mut out = [0.0; 2];
            let worst = (1..16)
                .map(|j| {
                    let t = h * j as f64 / 16.0;
                    it.interpolate(t, &mut out);
                    max_diff(&out, &oscillator_exact(1.0, t))
                })
                .fold(0.0, f64::max);
            let bound = h.powi(4) / 384.0 + max_diff(it.y(), &oscillator_exact(1.0, h));
            assert!(
                worst <= bound,
                "{m} h = {h:.3}: first-step interpolation error {worst:.3e} above the cubic Hermite bound {bound:.3e}"
            );
        }
    }
}

#[test]
fn val_dense_output_leo_rkf78() {
    // RKF7(8) at rel_tol 1e-10 on a LEO (steps of ~3 minutes), one orbit: the interpolated
    // position is within 1 m of Kepler's equation everywhere after the first step (1 m is
    // 0.13 ms of flight at 7.5 km/s, what event location needs); the first step (cubic) within
    // 50 m.
    let orbit = Orbit::leo();
    let t1 = orbit.period();
    let mut it = Integrator::new(Method::Rkf78, variable(1e-10, 1e-7, 10.0, 3_600.0), 6).unwrap();
    let mut sys = TwoBody { mu: orbit.mu };
    it.start(&mut sys, 0.0, &orbit.state(0.0)).unwrap();
    let mut out = [0.0; 6];
    let (mut worst_first, mut worst, mut worst_t, mut k) = (0.0f64, 0.0f64, 0.0, 0);
    while it.t() != t1 {
        it.step(&mut sys, t1).unwrap();
        k += 1;
        for j in 1..16 {
            let t = it.t_prev() + it.last_step_s() * j as f64 / 16.0;
            it.interpolate(t, &mut out);
            let e = max_diff(&out[..3], &orbit.state(t)[..3]);
            if k == 1 {
                worst_first = worst_first.max(e);
            } else if e > worst {
                (worst, worst_t) = (e, t);
            }
        }
    }
    assert!(worst < 1.0, "interpolated position error {worst:.3} m at t = {worst_t:.1} s over {k} steps");
    assert!(worst_first < 50.0, "first-step interpolated position error {worst_first:.3} m");
}

/// A few steps of `m`, then the last step's start and length.
fn stepped(m: Method, control: StepControl, steps: usize) -> (Integrator, TwoBody) {
    let orbit = Orbit::unit(0.3);
    let mut it = Integrator::new(m, control, 6).unwrap();
    let mut sys = TwoBody { mu: 1.0 };
    it.start(&mut sys, 0.0, &orbit.state(0.0)).unwrap();
    for _ in 0..steps {
        it.step(&mut sys, 100.0).unwrap();
    }
    (it, sys)
}

#[test]
fn regress_truncate_equals_fresh_step() {
    // One-step methods: truncating the last step to t_new gives exactly what a fresh
    // integrator started at (t_prev, y_prev) gets with one step to t_new (bit for bit; Gill's
    // carry of rounding error from earlier steps allows a few ulps). state_at gives the same
    // without changing anything.
    for m in [Method::ImprovedEuler, Method::RungeKuttaGill, Method::Rkf78, Method::DormandPrince54] {
        for variable_step in [false, true] {
            let control = if variable_step { variable(1e-9, 1e-12, 0.01, 1.0) } else { fixed(0.05) };
            let (mut it, mut sys) = stepped(m, control, 5);
            let (t0, y0, t_end, y_end) = (it.t_prev(), it.y_prev().to_vec(), it.t(), it.y().to_vec());
            let t_new = t0 + 0.37 * (t_end - t0);
            let mut exact = [0.0; 6];
            it.state_at(&mut sys, t_new, &mut exact).unwrap();
            assert_eq!((it.t(), it.y()), (t_end, &y_end[..]), "{m}: state_at changed the state");
            it.truncate_last_step(&mut sys, t_new).unwrap();
            assert_eq!(it.y(), &exact[..], "{m}: state_at and truncate_last_step differ");
            assert_eq!((it.t(), it.t_prev(), it.y_prev()), (t_new, t0, &y0[..]));
            let fresh_control =
                if variable_step { variable(1e-9, 1e-12, (t_new - t0).abs(), 1.0) } else { fixed((t_new - t0).abs()) };
            let mut fresh = Integrator::new(m, fresh_control, 6).unwrap();
            fresh.start(&mut sys, t0, &y0).unwrap();
            fresh.step(&mut sys, t_new).unwrap();
            assert_eq!(fresh.stats().accepted_steps, 1);
            let scale = y0.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let d = max_diff(fresh.y(), it.y());
            let allowed = if m == Method::RungeKuttaGill { 8.0 * f64::EPSILON * scale } else { 0.0 };
            assert!(
                d <= allowed,
                "{m} (variable {variable_step}): truncated step differs from a fresh step by {d:.3e}"
            );
            // The integrator goes on from the truncated point.
            it.step(&mut sys, 100.0).unwrap();
            assert_eq!(it.t_prev(), t_new);
        }
    }
}

#[test]
fn regress_multistep_truncate_takes_polynomial_and_restarts() {
    for m in [Method::AdamsMoulton4, Method::GaussJackson8] {
        let (mut it, mut sys) = stepped(m, fixed(0.05), 12);
        let (t0, t_end) = (it.t_prev(), it.t());
        let t_new = t0 + 0.6 * (t_end - t0);
        let mut poly = [0.0; 6];
        it.interpolate(t_new, &mut poly);
        let mut at = [0.0; 6];
        it.state_at(&mut sys, t_new, &mut at).unwrap();
        assert_eq!(at, poly, "{m}: state_at is the polynomial");
        let restarts = it.stats().restarts;
        let orbit = Orbit::unit(0.3);
        let grid_err = max_diff(it.y_prev(), &orbit.state(t0)).max(max_diff(it.y(), &orbit.state(t_end)));
        it.truncate_last_step(&mut sys, t_new).unwrap();
        assert_eq!(it.y(), &poly[..], "{m}");
        let e = max_diff(it.y(), &orbit.state(t_new));
        assert!(e <= 2.0 * grid_err, "{m}: truncated state off by {e:.3e}, the grid states by {grid_err:.3e}");
        it.step(&mut sys, 100.0).unwrap();
        assert_eq!(it.stats().restarts, restarts + 1, "{m}: no restart after truncation");
        assert_eq!(it.t_prev(), t_new);
    }
}

#[test]
fn regress_landing_leaves_grid_untouched() {
    // Multistep methods land on t_limit with their polynomial and keep the grid: stopping at
    // intermediate non-grid limits on the way (after the starter steps) changes nothing at the
    // end (bit for bit). A landing extrapolates less than a step past the grid with the
    // predictor polynomial, whose truncation error is at most `k` times the corrector's
    // (error-constant ratios: Adams 251/19 ≈ 13.2; Gauss–Jackson velocity ≈ 41.3, position
    // ≈ 32.3), so it is within (1 + k) × the grid's own error.
    let orbit = Orbit::unit(0.3);
    for (m, h, k) in [(Method::AdamsMoulton4, 0.01, 13.2), (Method::GaussJackson8, 0.05, 41.3)] {
        let t1 = 40.0 * h;
        let (plain, _) = run(m, fixed(h), &mut TwoBody { mu: 1.0 }, 0.0, &orbit.state(0.0), t1).unwrap();
        let mut it = Integrator::new(m, fixed(h), 6).unwrap();
        let mut sys = TwoBody { mu: 1.0 };
        it.start(&mut sys, 0.0, &orbit.state(0.0)).unwrap();
        for stop in [0.13 * t1, 0.371 * t1, 0.45 * t1, 0.6172 * t1, t1] {
            let mut grid_err: f64 = 0.0;
            while it.t() != stop {
                grid_err = grid_err.max(max_diff(it.y(), &orbit.state(it.t())));
                it.step(&mut sys, stop).unwrap();
            }
            let e = max_diff(it.y(), &orbit.state(stop));
            assert!(
                e <= (1.0 + k) * grid_err + 1e-14,
                "{m}: landing at {stop} off by {e:.3e}, grid before it by {grid_err:.3e}"
            );
        }
        assert_eq!(it.y(), &plain[..], "{m}: intermediate landings changed the final state");
    }
}

#[test]
fn val_backward_integration() {
    // From the exact state at T back to 0, for every method, fixed and variable: the error
    // against Kepler's equation is of the size of the forward one.
    let orbit = Orbit::unit(0.3);
    let t1 = 2.0;
    for m in Method::ALL {
        for control in [fixed(if m == Method::ImprovedEuler { 0.002 } else { 0.02 }), variable(1e-9, 1e-12, 0.01, 1.0)]
        {
            let (fwd, _) = run(m, control, &mut TwoBody { mu: 1.0 }, 0.0, &orbit.state(0.0), t1).unwrap();
            let (back, st) = run(m, control, &mut TwoBody { mu: 1.0 }, t1, &orbit.state(t1), 0.0).unwrap();
            let (e_fwd, e_back) = (max_diff(&fwd, &orbit.state(t1)), max_diff(&back, &orbit.state(0.0)));
            assert!(
                e_back <= 3.0 * e_fwd + 1e-13,
                "{m} {control:?}: backward error {e_back:.3e} vs forward {e_fwd:.3e} ({st:?})"
            );
        }
    }
}
