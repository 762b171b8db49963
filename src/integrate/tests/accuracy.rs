//! Convergence orders, tolerance proportionality, the meaning of the tolerance, round-off.

use super::*;

/// Observed orders `log2(e(h)/e(h/2))` over a sequence of step counts that double.
fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

fn check_orders(what: &str, method: Method, expected: f64, slack: f64, counts: &[usize], errors: &[f64]) {
    let orders = observed_orders(errors);
    let ok = orders.iter().all(|o| (o - expected).abs() <= slack);
    assert!(
        ok,
        "{what}, {method}: steps {counts:?}, errors {}, observed orders {orders:.2?}, expected {expected} ± {slack}",
        sci(errors)
    );
}

/// The expected global order and its slack. Gauss–Jackson's nominal order is 8 (eighth
/// differences), but in the summed form the window truncation errors are shift-invariant and
/// cancel in the step increments, which are exact for accelerations of degree 9 (velocity)
/// and 10 (position, through the second sum): the global order is 10 to 11, depending on
/// whether velocity or position errors dominate.
fn expected(method: Method) -> (f64, f64) {
    match method {
        Method::GaussJackson8 => (10.5, 0.8),
        m => (f64::from(m.order()), 0.3),
    }
}

#[test]
fn conv_fixed_step_decay() {
    // y' = −y, y(0) = 1, to t = 2: exact e^(−2).
    let cases: [(Method, [usize; 3]); 5] = [
        (Method::ImprovedEuler, [40, 80, 160]),
        (Method::RungeKuttaGill, [20, 40, 80]),
        (Method::AdamsMoulton4, [40, 80, 160]),
        (Method::Rkf78, [5, 10, 20]),
        (Method::DormandPrince54, [20, 40, 80]),
    ];
    for (m, counts) in cases {
        let errors: Vec<f64> = counts
            .iter()
            .map(|&n| {
                (run(m, fixed(2.0 / n as f64), &mut Decay { lambda: -1.0 }, 0.0, &[1.0], 2.0).unwrap().0[0]
                    - (-2.0f64).exp())
                .abs()
            })
            .collect();
        let (p, slack) = expected(m);
        check_orders("decay", m, p, slack, &counts, &errors);
    }
}

#[test]
fn conv_fixed_step_oscillator() {
    // x'' = −x from [1, 0] over 50 periods: exact [cos t, −sin t].
    let periods = 50.0;
    let t1 = periods * 2.0 * std::f64::consts::PI;
    let cases: [(Method, [usize; 3]); 6] = [
        (Method::ImprovedEuler, [400, 800, 1600]),
        (Method::RungeKuttaGill, [20, 40, 80]),
        (Method::AdamsMoulton4, [40, 80, 160]),
        (Method::GaussJackson8, [20, 40, 80]),
        (Method::Rkf78, [10, 20, 40]),
        (Method::DormandPrince54, [40, 80, 160]),
    ];
    for (m, counts) in cases {
        let errors: Vec<f64> = counts
            .iter()
            .map(|&n| {
                let (y, _) =
                    run(m, fixed(t1 / (periods * n as f64)), &mut Oscillator { omega: 1.0 }, 0.0, &[1.0, 0.0], t1)
                        .unwrap();
                max_diff(&y, &oscillator_exact(1.0, t1))
            })
            .collect();
        let (p, slack) = expected(m);
        check_orders("oscillator", m, p, slack, &counts, &errors);
    }
}

#[test]
fn conv_fixed_step_kepler() {
    // Kepler ellipses against Kepler's equation: e = 0.3 over one orbit, and e = 0.5 over eight
    // orbits for the methods that reach round-off too fast on the first.
    let cases: [(Method, f64, f64, [usize; 3]); 6] = [
        (Method::ImprovedEuler, 0.3, 1.0, [400, 800, 1600]),
        (Method::RungeKuttaGill, 0.3, 1.0, [400, 800, 1600]),
        (Method::AdamsMoulton4, 0.3, 1.0, [400, 800, 1600]),
        (Method::GaussJackson8, 0.3, 1.0, [200, 283, 400]),
        (Method::Rkf78, 0.5, 8.0, [100, 200, 400]),
        (Method::DormandPrince54, 0.5, 8.0, [400, 800, 1600]),
    ];
    for (m, e, orbits, counts) in cases {
        let orbit = Orbit::unit(e);
        let t1 = orbits * orbit.period();
        let errors: Vec<f64> = counts
            .iter()
            .map(|&n| {
                let (y, _) =
                    run(m, fixed(t1 / (orbits * n as f64)), &mut TwoBody { mu: 1.0 }, 0.0, &orbit.state(0.0), t1)
                        .unwrap();
                max_diff(&y, &orbit.state(t1))
            })
            .collect();
        // Gauss–Jackson's counts grow by √2: halve the orders to compare per halving.
        let errors = if m == Method::GaussJackson8 { errors.iter().map(|e| e * e).collect::<Vec<_>>() } else { errors };
        let (p, slack) = expected(m);
        check_orders("kepler", m, p, slack, &counts, &errors);
    }
}

/// Least-squares slope of log10(error) against log10(tol).
fn slope(tols: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = tols.iter().map(|t| t.log10()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.log10()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / xs.len() as f64, ys.iter().sum::<f64>() / ys.len() as f64);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

#[test]
fn conv_tolerance_proportionality_embedded_pairs() {
    // Global error after one e = 0.3 orbit for rel_tol 1e-6 … 1e-12. Error-per-step control
    // gives error ∝ tol^(p/(p+1)) for RKF7(8) propagating its 7th-order solution (7/8), and
    // ∝ tol for DOPRI5(4) (5th order propagated, 4th-order estimate: 6/5 · 5/6).
    let orbit = Orbit::unit(0.3);
    let t1 = orbit.period();
    let tols: Vec<f64> = (6..=12).map(|k| 10f64.powi(-k)).collect();
    for (m, expect) in [(Method::Rkf78, 7.0 / 8.0), (Method::DormandPrince54, 1.0)] {
        let errs: Vec<f64> = tols
            .iter()
            .map(|&tol| {
                let (y, _) =
                    run(m, variable(tol, 1e-3 * tol, 1e-3, 1.0), &mut TwoBody { mu: 1.0 }, 0.0, &orbit.state(0.0), t1)
                        .unwrap();
                max_diff(&y, &orbit.state(t1))
            })
            .collect();
        let s = slope(&tols, &errs);
        assert!(
            (s - expect).abs() <= 0.1,
            "{m}: errors {} for tolerances {}: slope {s:.3}, expected {expect:.3} ± 0.1",
            sci(&errs),
            sci(&tols)
        );
        // And the error is not far above the tolerance times the number of steps (≤ 200 here).
        for (tol, err) in tols.iter().zip(&errs) {
            assert!(*err < 200.0 * tol, "{m}: error {err:.2e} at rel_tol {tol:.0e}");
        }
    }
}

#[test]
fn val_local_error_within_tolerance() {
    // Every accepted variable step of the one-step methods is compared with the exact Kepler
    // flow from its own start (elements from the state, then Kepler's equation): the actual
    // local error, in the documented norm, must stay within the tolerance (ratio ≤ 1.5: the
    // estimates are asymptotically exact for RKF7(8) and step doubling, pessimistic for DOPRI).
    let orbit = Orbit::unit(0.3);
    let t1 = orbit.period();
    for m in [Method::ImprovedEuler, Method::RungeKuttaGill, Method::Rkf78, Method::DormandPrince54] {
        for tol in [1e-7, 1e-10] {
            let tolv = Tol { rel: tol, abs: 1e-3 * tol };
            let mut it = Integrator::new(m, variable(tol, 1e-3 * tol, 1e-4, 1.0), 6).unwrap();
            let mut sys = TwoBody { mu: 1.0 };
            it.start(&mut sys, 0.0, &orbit.state(0.0)).unwrap();
            let (mut worst, mut worst_t, mut steps) = (0.0f64, 0.0, 0);
            while it.t() != t1 {
                it.step(&mut sys, t1).unwrap();
                let exact = Orbit::through(1.0, it.y_prev(), it.t_prev()).state(it.t());
                let ratio =
                    (0..6).map(|i| tolv.ratio(it.y()[i] - exact[i], it.y_prev()[i], it.y()[i])).fold(0.0, f64::max);
                if ratio > worst {
                    (worst, worst_t) = (ratio, it.t());
                }
                steps += 1;
            }
            assert!(worst <= 1.5, "{m} rel_tol {tol:e}: worst local error / tolerance = {worst:.3} at t = {worst_t:.4} over {steps} steps");
        }
    }
}

#[test]
fn val_multistep_variable_step_tracks_tolerance() {
    // Adams–Moulton and Gauss–Jackson with variable steps on an e = 0.6 orbit (perigee needs
    // steps ~10× shorter than apogee): the step is halved and doubled, the global error stays
    // within 10 N·tol (N accepted steps, each with local error ≤ tol) and falls with the
    // tolerance.
    let orbit = Orbit::unit(0.6);
    let t1 = 2.0 * orbit.period();
    for m in [Method::AdamsMoulton4, Method::GaussJackson8] {
        let mut errs = Vec::new();
        for tol in [1e-7, 1e-9, 1e-11] {
            let mut it = Integrator::new(m, variable(tol, 1e-3 * tol, 1e-3, 1.0), 6).unwrap();
            let mut sys = TwoBody { mu: 1.0 };
            it.start(&mut sys, 0.0, &orbit.state(0.0)).unwrap();
            let (mut h_min, mut h_max) = (f64::INFINITY, 0.0f64);
            while it.t() != t1 {
                it.step(&mut sys, t1).unwrap();
                h_min = h_min.min(it.last_step_s().abs());
                h_max = h_max.max(it.last_step_s().abs());
            }
            let err = max_diff(it.y(), &orbit.state(t1));
            let st = it.stats();
            assert!(h_max > 4.0 * h_min, "{m} tol {tol:e}: steps {h_min:.2e}..{h_max:.2e} do not adapt");
            assert!(st.restarts >= 2, "{m} tol {tol:e}: {} restarts", st.restarts);
            let bound = 10.0 * st.accepted_steps as f64 * tol;
            assert!(err < bound, "{m} tol {tol:e}: error {err:.2e} above 10 N tol = {bound:.2e} ({st:?})");
            errs.push(err);
        }
        assert!(
            errs[0] > 5.0 * errs[1] && errs[1] > 5.0 * errs[2],
            "{m}: errors {} do not fall with the tolerance",
            sci(&errs)
        );
    }
}

#[test]
fn val_rkf78_roundoff_floor() {
    // One day of a LEO (15.5 orbits) against Kepler's equation, pure relative tolerance.
    // Measured: the position error falls about 7× per decade of rel_tol down to 1e-17
    // (1e-9: 34 m, 1e-12: 0.10 m, 1e-15: 2.4e-4 m, 1e-17: 1.2e-6 m); at 1e-18 the error no
    // longer falls (round-off, ~N ε |r|) while the step count triples.
    let orbit = Orbit::leo();
    let t1 = 86_400.0;
    let mut rows = Vec::new();
    for k in [9, 12, 15, 17, 18] {
        let tol = 10f64.powi(-k);
        let (y, st) = run(
            Method::Rkf78,
            variable(tol, 1e-3 * tol, 10.0, 3_600.0),
            &mut TwoBody { mu: orbit.mu },
            0.0,
            &orbit.state(0.0),
            t1,
        )
        .unwrap();
        rows.push((k, max_diff(&y[..3], &orbit.state(t1)[..3]), st.accepted_steps));
    }
    let table =
        rows.iter().map(|(k, e, n)| format!("rel_tol 1e-{k}: {e:.3e} m, {n} steps")).collect::<Vec<_>>().join("\n");
    let row = |k: i32| *rows.iter().find(|r| r.0 == k).unwrap();
    assert!(
        row(9).1 > 1e4 * row(15).1 && row(15).1 > 30.0 * row(17).1,
        "error stopped falling above rel_tol 1e-17:\n{table}"
    );
    assert!(row(18).1 > 0.3 * row(17).1 && row(18).2 > 2 * row(17).2, "no round-off floor at rel_tol 1e-18:\n{table}");
}
