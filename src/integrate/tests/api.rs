//! The API contract: validation, names, preconditions, limits, errors, rhs call counts.

use super::*;

/// `x'' = 2x³` from `[1, 1]`: `x = 1/(1 − t)` blows up at t = 1.
struct BlowUp;

impl OdeSystem for BlowUp {
    fn rhs(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = 2.0 * y[0].powi(3);
    }
}

/// The oscillator, poisoned with NaN after `t_bad`.
struct Poisoned {
    t_bad: f64,
}

impl OdeSystem for Poisoned {
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = if t > self.t_bad { f64::NAN } else { -y[0] };
    }
}

#[test]
fn regress_new_validates_control_and_dimension() {
    for step_s in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(Integrator::new(Method::Rkf78, fixed(step_s), 6), Err(IntegrateError::InvalidStep { .. })),
            "step {step_s}"
        );
    }
    let v = |initial_step_s, min_step_s, max_step_s, rel_tol, abs_tol| StepControl::Variable {
        initial_step_s,
        min_step_s,
        max_step_s,
        rel_tol,
        abs_tol,
    };
    assert!(matches!(
        Integrator::new(Method::Rkf78, v(1.0, 2.0, 1.5, 1e-9, 1e-9), 6),
        Err(IntegrateError::InvalidStepBounds { .. })
    ));
    assert!(matches!(
        Integrator::new(Method::Rkf78, v(5.0, 1.0, 2.0, 1e-9, 1e-9), 6),
        Err(IntegrateError::InvalidStepBounds { .. })
    ));
    assert!(matches!(
        Integrator::new(Method::Rkf78, v(1.0, 0.0, 2.0, 1e-9, 1e-9), 6),
        Err(IntegrateError::InvalidStep { .. })
    ));
    assert!(matches!(
        Integrator::new(Method::Rkf78, v(1.0, 0.1, 2.0, 0.0, 1e-9), 6),
        Err(IntegrateError::InvalidTolerance { .. })
    ));
    assert!(matches!(
        Integrator::new(Method::Rkf78, v(1.0, 0.1, 2.0, 1e-9, f64::NAN), 6),
        Err(IntegrateError::InvalidTolerance { .. })
    ));
    assert!(matches!(
        Integrator::new(Method::Rkf78, fixed(1.0), 0),
        Err(IntegrateError::InvalidDimension { dim: 0, .. })
    ));
    let e = Integrator::new(Method::GaussJackson8, fixed(1.0), 7).err().unwrap();
    assert!(matches!(e, IntegrateError::InvalidDimension { dim: 7, .. }));
    assert!(e.to_string().contains("dimension 7") && e.to_string().contains("gauss_jackson8"), "{e}");
    let e = Integrator::new(Method::Rkf78, v(1.0, 2.0, 1.5, 1e-9, 1e-9), 6).err().unwrap().to_string();
    assert!(e.contains("2e0 s") && e.contains("1.5e0 s"), "{e}");
    for m in Method::ALL {
        assert!(Integrator::new(m, v(1.0, 0.1, 2.0, 1e-9, 1e-9), 6).is_ok());
    }
}

#[test]
fn regress_method_names() {
    for m in Method::ALL {
        assert_eq!(m.to_string().parse::<Method>().unwrap(), m);
        let json = serde_json::to_string(&m).unwrap();
        assert_eq!(json, format!("\"{m}\""));
        assert_eq!(serde_json::from_str::<Method>(&json).unwrap(), m);
    }
    let names: Vec<String> = Method::ALL.iter().map(|m| m.to_string()).collect();
    assert_eq!(names, ["improved_euler", "rk_gill", "adams_moulton4", "gauss_jackson8", "rkf78", "dopri54"]);
    let e = "rk45".parse::<Method>().unwrap_err();
    assert_eq!(e, IntegrateError::UnknownMethod { name: "rk45".into() });
    assert!(e.to_string().contains("\"rk45\"") && e.to_string().contains("dopri54"), "{e}");
    #[derive(serde::Deserialize, serde::Serialize, Debug, PartialEq)]
    struct Deck {
        method: Method,
        step: StepControl,
    }
    let text = "method = \"gauss_jackson8\"\nstep = { variable = { initial_step_s = 10.0, min_step_s = 0.1, max_step_s = 600.0, rel_tol = 1e-12, abs_tol = 1e-6 } }";
    let deck: Deck = toml::from_str(text).unwrap();
    assert_eq!(
        deck,
        Deck {
            method: Method::GaussJackson8,
            step: StepControl::Variable {
                initial_step_s: 10.0,
                min_step_s: 0.1,
                max_step_s: 600.0,
                rel_tol: 1e-12,
                abs_tol: 1e-6
            }
        }
    );
    let back: Deck = toml::from_str(&toml::to_string(&deck).unwrap()).unwrap();
    assert_eq!(back, deck);
    assert!(
        toml::from_str::<Deck>("method = \"rkf78\"\nstep = { fixed = { step_s = 1.0, rel_tol = 1e-9 } }").is_err(),
        "unknown field accepted"
    );
}

#[test]
fn regress_start_and_step_preconditions() {
    let mut sys = Oscillator { omega: 1.0 };
    let mut it = Integrator::new(Method::Rkf78, fixed(0.1), 2).unwrap();
    assert_eq!(it.step(&mut sys, 1.0), Err(IntegrateError::NotStarted));
    let mut out = [0.0; 2];
    assert_eq!(it.state_at(&mut sys, 0.0, &mut out), Err(IntegrateError::NotStarted));
    assert_eq!(it.start(&mut sys, 0.0, &[1.0]), Err(IntegrateError::DimensionMismatch { expected: 2, got: 1 }));
    assert_eq!(it.start(&mut sys, 0.0, &[f64::NAN, 0.0]), Err(IntegrateError::NonFinite { t_s: 0.0 }));
    assert_eq!(it.start(&mut sys, f64::INFINITY, &[1.0, 0.0]), Err(IntegrateError::InvalidTime { t_s: f64::INFINITY }));
    it.start(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
    let before = it.stats();
    assert_eq!(it.step(&mut sys, 0.0), Ok(StepOutcome::ReachedLimit));
    assert_eq!(it.stats(), before, "a step to the current time must do nothing");
    assert!(matches!(it.step(&mut sys, f64::NAN), Err(IntegrateError::InvalidTime { .. })));
    assert_eq!(it.step(&mut sys, f64::MAX), Ok(StepOutcome::Stepped));
    assert_eq!(it.last_step_s(), 0.1);
    assert!(matches!(it.truncate_last_step(&mut sys, 0.2), Err(IntegrateError::OutsideLastStep { .. })));
    assert!(matches!(it.state_at(&mut sys, -0.01, &mut out), Err(IntegrateError::OutsideLastStep { .. })));
    assert!(matches!(it.state_at(&mut sys, 0.05, &mut [0.0; 3]), Err(IntegrateError::DimensionMismatch { .. })));
}

#[test]
fn regress_lands_exactly_on_limits() {
    // Every method, fixed and variable, lands bit-exactly on limits that are not multiples of
    // the step, forwards and then backwards, and reports ReachedLimit there and only there.
    for m in Method::ALL {
        for control in [fixed(0.07), variable(1e-8, 1e-10, 0.07, 0.5)] {
            let mut it = Integrator::new(m, control, 2).unwrap();
            let mut sys = Oscillator { omega: 1.0 };
            it.start(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
            for limit in [0.333, 1.0, 2.7, 1.5, -0.25] {
                loop {
                    let outcome = it.step(&mut sys, limit).unwrap();
                    if outcome == StepOutcome::ReachedLimit {
                        break;
                    }
                    assert_ne!(it.t(), limit);
                }
                assert_eq!(it.t(), limit, "{m}");
                let e = max_diff(it.y(), &oscillator_exact(1.0, limit));
                assert!(e < 1e-2, "{m} {control:?}: error {e:.3e} at {limit}");
            }
        }
    }
}

#[test]
fn regress_step_below_minimum() {
    // x = 1/(1 − t) blows up at t = 1: the controller shrinks the step until it would go below
    // min_step_s, and says where.
    for m in Method::ALL {
        let control = StepControl::Variable {
            initial_step_s: 0.01,
            min_step_s: 1e-6,
            max_step_s: 0.1,
            rel_tol: 1e-8,
            abs_tol: 1e-8,
        };
        match run(m, control, &mut BlowUp, 0.0, &[1.0, 1.0], 2.0) {
            Err(IntegrateError::StepBelowMinimum { step_s, min_step_s, t_s }) => {
                assert!(step_s < min_step_s && min_step_s == 1e-6, "{m}: {step_s:e} {min_step_s:e}");
                assert!(t_s > 0.9 && t_s < 1.0, "{m}: stopped at t = {t_s}");
            }
            other => panic!("{m}: expected StepBelowMinimum, got {other:?}"),
        }
    }
}

#[test]
fn regress_nan_is_an_error() {
    // NaN from the rhs after t = 0.5 stops every method, fixed and variable, near t = 0.5.
    for m in Method::ALL {
        for control in [fixed(0.01), variable(1e-8, 1e-10, 0.01, 0.1)] {
            match run(m, control, &mut Poisoned { t_bad: 0.5 }, 0.0, &[1.0, 0.0], 2.0) {
                Err(IntegrateError::NonFinite { t_s }) => {
                    assert!(t_s > 0.5 && t_s < 0.7, "{m} {control:?}: NaN reported at {t_s}")
                }
                other => panic!("{m} {control:?}: expected NonFinite, got {other:?}"),
            }
        }
    }
    let mut it = Integrator::new(Method::Rkf78, fixed(0.1), 2).unwrap();
    assert_eq!(it.start(&mut Poisoned { t_bad: -1.0 }, 0.0, &[1.0, 0.0]), Err(IntegrateError::NonFinite { t_s: 0.0 }));
}

#[test]
fn regress_rhs_evaluations_per_step() {
    // Fixed: 100 steps of 30 s on a LEO. Variable: every trial step costs the same number of
    // rhs calls (one-step methods), so calls = 1 + per_trial × (accepted + rejected).
    let orbit = Orbit::leo();
    let y0 = orbit.state(0.0);
    for (m, fixed_calls, variable_calls) in [
        (Method::ImprovedEuler, 2, 5),
        (Method::RungeKuttaGill, 4, 11),
        (Method::Rkf78, 11, 13),
        (Method::DormandPrince54, 6, 6),
    ] {
        let (_, st) = run(m, fixed(30.0), &mut TwoBody { mu: orbit.mu }, 0.0, &y0, 3_000.0).unwrap();
        assert_eq!(st.rhs_evaluations, 1 + fixed_calls * 100, "{m} fixed: {st:?}");
        let (_, st) =
            run(m, variable(1e-10, 1e-7, 10.0, 600.0), &mut TwoBody { mu: orbit.mu }, 0.0, &y0, 3_000.0).unwrap();
        assert_eq!(
            st.rhs_evaluations,
            1 + variable_calls * (st.accepted_steps + st.rejected_steps),
            "{m} variable: {st:?}"
        );
    }
    // Adams–Moulton: three Gill starter steps (4 calls), then PECE (2 calls).
    let (_, st) = run(Method::AdamsMoulton4, fixed(30.0), &mut TwoBody { mu: orbit.mu }, 0.0, &y0, 3_000.0).unwrap();
    assert_eq!(st.rhs_evaluations, 1 + 3 * 4 + 97 * 2, "{st:?}");
    // Gauss–Jackson: start-up (8 Gill steps and the iteration), then 2 to 3 calls per step.
    let (_, st_short) =
        run(Method::GaussJackson8, fixed(30.0), &mut TwoBody { mu: orbit.mu }, 0.0, &y0, 300.0).unwrap();
    let (_, st) = run(Method::GaussJackson8, fixed(30.0), &mut TwoBody { mu: orbit.mu }, 0.0, &y0, 3_000.0).unwrap();
    let per_step = (st.rhs_evaluations - st_short.rhs_evaluations) as f64 / 90.0;
    assert!((2.0..=3.0).contains(&per_step), "{per_step} calls per step ({st:?})");
    assert_eq!(st.accepted_steps, 100);
}
