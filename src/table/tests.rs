//! 1-D behaviour of every method, the extremity rules, construction errors and the deck form.
//! Multi-dimensional tests, the SciPy references and the property tests are in `tests_nd.rs`.

use super::*;

pub(super) fn stored(v: &[f64]) -> Breakpoints {
    Breakpoints::Stored(v.to_vec())
}

pub(super) fn table1(bp: Breakpoints, y: Vec<f64>, m: Method, e: Extremity) -> Table {
    Table::new(vec![Axis::new("x", bp, m, e)], y).unwrap_or_else(|e| panic!("table: {e}"))
}

/// Largest |error| over `xs` and where, for failure messages.
pub(super) fn max_err(xs: &[f64], f: impl Fn(f64) -> (f64, f64)) -> (f64, f64) {
    let mut worst = (0.0_f64, f64::NAN);
    for &x in xs {
        let (got, want) = f(x);
        let e = (got - want).abs();
        if e.is_nan() || e > worst.0 {
            worst = (e, x);
        }
    }
    worst
}

/// `n` points from `a` to `b` inclusive.
pub(super) fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect()
}

const IRREGULAR: [f64; 11] = [-1.0, -0.6, 0.0, 0.3, 1.1, 1.5, 2.6, 3.0, 3.2, 4.5, 5.0];

fn poly(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

const ALL_METHODS: [Method; 11] = [
    Method::Step,
    Method::Linear,
    Method::Quadratic,
    Method::Akima,
    Method::Polynomial(1),
    Method::Polynomial(2),
    Method::Polynomial(3),
    Method::Polynomial(4),
    Method::Polynomial(5),
    Method::Polynomial(6),
    Method::Polynomial(7),
];

#[test]
fn exact_constant_ignores_argument() {
    for e in [Extremity::Clamp, Extremity::Extrapolate, Extremity::Error] {
        let t = table1(stored(&[2.0]), vec![7.5], Method::Constant, e);
        for x in [-1e300, -3.0, 2.0, 1e6] {
            assert_eq!(t.eval(&[x]).unwrap(), 7.5, "extremity {e:?}, x = {x}");
        }
    }
}

#[test]
fn exact_step_ascending_holds_breakpoint_at_or_below() {
    let t = table1(stored(&[0.0, 1.0, 3.0]), vec![10.0, 20.0, 30.0], Method::Step, Extremity::Extrapolate);
    let cases = [(-5.0, 10.0), (0.0, 10.0), (0.999, 10.0), (1.0, 20.0), (2.999, 20.0), (3.0, 30.0), (9.0, 30.0)];
    for (x, want) in cases {
        assert_eq!(t.eval(&[x]).unwrap(), want, "x = {x}");
    }
}

#[test]
fn exact_step_descending_holds_breakpoint_at_or_above() {
    // Table order 3, 1, 0: the value of 3 holds down to (not including) 1, and so on.
    let t = table1(stored(&[3.0, 1.0, 0.0]), vec![30.0, 20.0, 10.0], Method::Step, Extremity::Extrapolate);
    let cases = [(9.0, 30.0), (3.0, 30.0), (1.001, 30.0), (1.0, 20.0), (0.001, 20.0), (0.0, 10.0), (-5.0, 10.0)];
    for (x, want) in cases {
        assert_eq!(t.eval(&[x]).unwrap(), want, "x = {x}");
    }
}

#[test]
fn exact_step_equal_spacing_at_breakpoints() {
    // 0.1 is not exact in binary: the O(1) guess must be corrected at every breakpoint.
    let bp = Breakpoints::Equal { start: -0.3, step: 0.1, count: 40 };
    let y: Vec<f64> = (0..40).map(f64::from).collect();
    let t = table1(bp, y, Method::Step, Extremity::Error);
    for i in 0..40 {
        let x = -0.3 + i as f64 * 0.1;
        assert_eq!(t.eval(&[x]).unwrap(), i as f64, "breakpoint {i}, x = {x}");
    }
}

/// Each method on polynomial data `c` over the irregular grid, with extrapolation to one unit
/// beyond the ends; returns the largest error relative to the largest |value|, and where.
fn poly_error(m: Method, c: &[f64]) -> (f64, f64) {
    let y = IRREGULAR.iter().map(|&x| poly(c, x)).collect();
    let t = table1(stored(&IRREGULAR), y, m, Extremity::Extrapolate);
    let xs = linspace(-2.0, 6.0, 401);
    let scale = xs.iter().fold(0.0_f64, |a, &x| a.max(poly(c, x).abs()));
    let (e, at) = max_err(&xs, |x| (t.eval(&[x]).unwrap(), poly(c, x)));
    (e / scale, at)
}

#[test]
fn exact_linear_and_akima_reproduce_linear_data() {
    for m in [Method::Linear, Method::Akima, Method::Polynomial(1)] {
        let (e, at) = poly_error(m, &[3.0, -2.0]);
        assert!(e <= 1e-15, "{m}: max relative error {e:e} at x = {at}");
    }
}

#[test]
fn exact_quadratic_reproduces_quadratics() {
    let (e, at) = poly_error(Method::Quadratic, &[1.0, -2.0, 0.75]);
    assert!(e <= 1e-15, "max relative error {e:e} at x = {at}");
}

#[test]
fn exact_polynomial_order_k_reproduces_degree_k() {
    for k in 1..=7_u8 {
        let c: Vec<f64> = (0..=k).map(|j| 1.0 - 0.3 * f64::from(j)).collect();
        let (e, at) = poly_error(Method::Polynomial(k), &c);
        println!("order {k}: max relative error {e:e} at x = {at}");
        assert!(e <= 1e-14, "order {k}: max relative error {e:e} at x = {at}");
        // One degree more is not reproduced: the order is k, not higher.
        let mut c1 = c.clone();
        c1.push(1.0);
        let (e1, _) = poly_error(Method::Polynomial(k), &c1);
        assert!(e1 > 1e-3, "order {k} reproduced degree {}: {e1:e}", k + 1);
    }
}

#[test]
fn exact_aliases_agree() {
    // Quadratic is Polynomial(2); Polynomial(1) is linear to rounding.
    let y: Vec<f64> = IRREGULAR.iter().map(|x| (x * 1.3).sin()).collect();
    let q = table1(stored(&IRREGULAR), y.clone(), Method::Quadratic, Extremity::Extrapolate);
    let p2 = table1(stored(&IRREGULAR), y.clone(), Method::Polynomial(2), Extremity::Extrapolate);
    let l = table1(stored(&IRREGULAR), y.clone(), Method::Linear, Extremity::Extrapolate);
    let p1 = table1(stored(&IRREGULAR), y, Method::Polynomial(1), Extremity::Extrapolate);
    for x in linspace(-2.0, 6.0, 333) {
        assert_eq!(q.eval(&[x]).unwrap(), p2.eval(&[x]).unwrap(), "x = {x}");
        let (a, b) = (l.eval(&[x]).unwrap(), p1.eval(&[x]).unwrap());
        assert!((a - b).abs() <= 1e-15 * (1.0 + a.abs()), "x = {x}: {a} vs {b}");
    }
}

#[test]
fn exact_every_method_passes_through_data() {
    let y: Vec<f64> = IRREGULAR.iter().map(|x| (x * 1.3).sin() + x).collect();
    for m in ALL_METHODS {
        let t = table1(stored(&IRREGULAR), y.clone(), m, Extremity::Error);
        for (x, want) in IRREGULAR.iter().zip(&y) {
            let got = t.eval(&[*x]).unwrap();
            assert!((got - want).abs() <= 1e-15 * want.abs().max(1.0), "{m} at {x}: {got} vs {want}");
        }
    }
}

#[test]
fn exact_quadratic_uses_nearest_three() {
    // Data 0, 0, 0, 1 at x = 0, 1, 2, 3: on [1, 2] the nearest three are {0,1,2} below the
    // midpoint (all zero) and {1,2,3} from the midpoint on, where p(x) = (x-1)(x-2)/2.
    let t = table1(stored(&[0.0, 1.0, 2.0, 3.0]), vec![0.0, 0.0, 0.0, 1.0], Method::Quadratic, Extremity::Error);
    assert_eq!(t.eval(&[1.49]).unwrap(), 0.0);
    for x in [1.5, 1.75, 2.5] {
        let want = (x - 1.0) * (x - 2.0) / 2.0;
        assert!((t.eval(&[x]).unwrap() - want).abs() < 1e-15, "x = {x}");
    }
}

/// SciPy's own regression values for Akima1DInterpolator (scipy/interpolate/tests/
/// test_interpolate.py, TestAkima1DInterpolator.test_eval; the same numbers appear in the
/// DataInterpolations.jl test suite).
#[test]
fn val_scipy_akima_published_test_eval() {
    let y = vec![0.0, 2.0, 1.0, 3.0, 2.0, 6.0, 5.5, 5.5, 2.7, 5.1, 3.0];
    let x: Vec<f64> = (0..11).map(f64::from).collect();
    let t = table1(Breakpoints::Stored(x), y, Method::Akima, Extremity::Error);
    let reference = [
        (0.0, 0.0),
        (0.5, 1.375),
        (1.0, 2.0),
        (1.5, 1.5),
        (2.5, 1.953125),
        (3.5, 2.484375),
        (4.5, 4.136363636363637),
        (5.1, 5.980362391033624),
        (6.5, 5.506729151646239),
        (7.2, 5.203136745974525),
        (8.6, 4.179655415901708),
        (9.9, 3.411038659793813),
        (10.0, 3.0),
    ];
    let xs: Vec<f64> = reference.iter().map(|r| r.0).collect();
    let (e, at) = max_err(&xs, |x| {
        let want = reference.iter().find(|r| r.0 == x).map_or(f64::NAN, |r| r.1);
        (t.eval(&[x]).unwrap(), want)
    });
    println!("scipy test_eval: max error {e:e} at x = {at}");
    assert!(e <= 1e-14, "max error {e:e} at x = {at}");
}

/// Observed order of the max error when the spacing halves, from `n0` intervals on [a, b].
fn observed_orders(m: Method, f: fn(f64) -> f64, a: f64, b: f64, n0: usize) -> Vec<f64> {
    let mut errs = Vec::new();
    for level in 0..4 {
        let n = n0 << level;
        let x = linspace(a, b, n + 1);
        let y = x.iter().map(|&x| f(x)).collect();
        let t = table1(Breakpoints::Stored(x), y, m, Extremity::Error);
        errs.push(max_err(&linspace(a, b, 2001), |x| (t.eval(&[x]).unwrap(), f(x))).0);
    }
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn conv_lagrange_error_falls_as_h_to_order_plus_one() {
    // Interpolation error of order k is O(h^(k+1)) for smooth f.
    for k in 1..=7_u8 {
        let p = observed_orders(Method::Polynomial(k), f64::exp, 0.0, 2.0, 8);
        println!("order {k}: observed orders {p:?}");
        let last = p[p.len() - 1];
        let want = f64::from(k) + 1.0;
        assert!((last - want).abs() < 0.25, "order {k}: observed orders {p:?}, want {want}");
    }
}

#[test]
fn conv_akima_error_falls_at_least_as_h_squared() {
    // Akima's tangents are first-order-accurate weighted slopes, so the error is expected to
    // fall at least as h^2 (sin has inflections at 0 and pi inside [0, 4], where the weights
    // are least accurate).
    let p = observed_orders(Method::Akima, f64::sin, 0.0, 4.0, 8);
    println!("akima on sin: observed orders {p:?}");
    assert!(p.iter().all(|&q| q >= 1.9), "observed orders {p:?}");
}

#[test]
fn exact_descending_matches_ascending() {
    let y: Vec<f64> = IRREGULAR.iter().map(|x| (x * 0.9).cos() * 3.0 + x).collect();
    let mut xr = IRREGULAR.to_vec();
    xr.reverse();
    let mut yr = y.clone();
    yr.reverse();
    for m in ALL_METHODS.into_iter().filter(|&m| m != Method::Step) {
        let up = table1(stored(&IRREGULAR), y.clone(), m, Extremity::Extrapolate);
        let down = table1(Breakpoints::Stored(xr.clone()), yr.clone(), m, Extremity::Extrapolate);
        for x in linspace(-2.0, 6.0, 801).into_iter().chain(IRREGULAR) {
            assert_eq!(up.eval(&[x]).unwrap(), down.eval(&[x]).unwrap(), "{m}, x = {x}");
        }
    }
}

#[test]
fn exact_equal_spacing_matches_stored() {
    for (start, step) in [(1.0, 0.25), (-0.3, 0.1), (2.0, -0.7)] {
        let count = 12;
        let xs: Vec<f64> = (0..count).map(|i| start + i as f64 * step).collect();
        let y: Vec<f64> = xs.iter().map(|x| (2.0 * x).sin() + 0.1 * x * x).collect();
        let (lo, hi) = (xs[0].min(xs[count - 1]), xs[0].max(xs[count - 1]));
        let probe: Vec<f64> = linspace(lo - 1.0, hi + 1.0, 997).into_iter().chain(xs.clone()).collect();
        for m in ALL_METHODS {
            let eq = table1(Breakpoints::Equal { start, step, count }, y.clone(), m, Extremity::Extrapolate);
            let st = table1(Breakpoints::Stored(xs.clone()), y.clone(), m, Extremity::Extrapolate);
            for &x in &probe {
                assert_eq!(eq.eval(&[x]).unwrap(), st.eval(&[x]).unwrap(), "{m}, step {step}, x = {x}");
            }
        }
    }
}

#[test]
fn exact_clamp_holds_end_values() {
    let y: Vec<f64> = IRREGULAR.iter().map(|x| x * x - 1.0).collect();
    for m in ALL_METHODS {
        let t = table1(stored(&IRREGULAR), y.clone(), m, Extremity::Clamp);
        assert_eq!(t.eval(&[-7.0]).unwrap(), t.eval(&[-1.0]).unwrap(), "{m} below");
        assert_eq!(t.eval(&[1e9]).unwrap(), t.eval(&[5.0]).unwrap(), "{m} above");
        assert_eq!(t.eval(&[5.0]).unwrap(), 24.0, "{m} at the end");
    }
}

#[test]
fn exact_extrapolate_continues_end_piece() {
    let x = [0.0, 1.0, 2.0, 4.0];
    let y = vec![1.0, 3.0, 2.0, 6.0];
    let lin = table1(stored(&x), y.clone(), Method::Linear, Extremity::Extrapolate);
    assert!((lin.eval(&[5.0]).unwrap() - 8.0).abs() < 1e-14);
    assert!((lin.eval(&[-1.0]).unwrap() - -1.0).abs() < 1e-14);
    // Quadratic through (1,3), (2,2), (4,6): p(x) = x^2 - 4x + 6, p(6) = 18.
    let q = table1(stored(&x), y.clone(), Method::Quadratic, Extremity::Extrapolate);
    assert!((q.eval(&[6.0]).unwrap() - 18.0).abs() < 1e-13);
    let st = table1(stored(&x), y, Method::Step, Extremity::Extrapolate);
    assert_eq!(st.eval(&[-3.0]).unwrap(), 1.0);
    assert_eq!(st.eval(&[30.0]).unwrap(), 6.0);
}

#[test]
fn error_extremity_reports_value_and_range() {
    let t = Table::from_spec(&TableSpec {
        name: Some("cd".into()),
        units: None,
        args: vec!["mach".into()],
        breakpoints: vec![stored(&[0.5, 1.0, 4.0])],
        values: Values::Flat(vec![0.3, 0.6, 0.4]),
        method: PerDim::All(Method::Linear),
        extremity: PerDim::All(Extremity::Error),
    })
    .unwrap();
    assert!(t.eval(&[0.5]).is_ok() && t.eval(&[4.0]).is_ok(), "ends are inside");
    let e = t.eval(&[4.25]).unwrap_err();
    match &e {
        TableError::OutOfRange { arg, dim, value, min, max, .. } => {
            assert_eq!((&**arg, *dim, *value, *min, *max), ("mach", 0, 4.25, 0.5, 4.0));
        }
        other => panic!("wrong error {other:?}"),
    }
    assert_eq!(e.to_string(), "table `cd`: argument `mach` = 4.25 is outside the breakpoint range [0.5, 4]");
    assert!(matches!(t.eval(&[f64::NAN]), Err(TableError::NonFiniteArg { .. })));
    assert!(matches!(t.eval(&[1.0, 2.0]), Err(TableError::ArgCount { dims: 1, got: 2, .. })));
}

fn build(bp: Breakpoints, y: Vec<f64>, m: Method) -> Result<Table, TableError> {
    Table::new(vec![Axis::new("alt_m", bp, m, Extremity::Clamp)], y)
}

#[test]
fn error_bad_breakpoints() {
    let e = build(stored(&[0.0, 1.0, 0.5]), vec![0.0; 3], Method::Linear).unwrap_err();
    assert_eq!(e, TableError::NotMonotonic { dim: 0, arg: "alt_m".into(), index: 2, prev: 1.0, value: 0.5 });
    assert!(e.to_string().contains("breakpoint 2 = 0.5 follows 1"), "{e}");
    let e = build(stored(&[3.0, 2.0, 2.0]), vec![0.0; 3], Method::Linear).unwrap_err();
    assert!(matches!(e, TableError::NotMonotonic { index: 2, .. }), "{e}");
    let e = build(stored(&[0.0, f64::NAN]), vec![0.0; 2], Method::Linear).unwrap_err();
    assert!(matches!(e, TableError::NonFiniteBreakpoint { index: 1, .. }), "{e}");
    for (start, step) in [(0.0, 0.0), (f64::NAN, 1.0), (0.0, f64::INFINITY), (0.0, 1e308)] {
        let e = build(Breakpoints::Equal { start, step, count: 4 }, vec![0.0; 4], Method::Linear).unwrap_err();
        assert!(matches!(e, TableError::BadSpacing { .. }), "{start} {step}: {e}");
    }
    // Equal spacing too fine for f64 gives repeated breakpoints.
    let e = build(Breakpoints::Equal { start: 1e17, step: 1.0, count: 3 }, vec![0.0; 3], Method::Step).unwrap_err();
    assert!(matches!(e, TableError::NotMonotonic { .. }), "{e}");
    let e = build(stored(&[]), vec![], Method::Step).unwrap_err();
    assert!(matches!(e, TableError::EmptyAxis { .. }), "{e}");
}

#[test]
fn error_method_needs() {
    let e = build(stored(&[0.0, 1.0]), vec![0.0; 2], Method::Quadratic).unwrap_err();
    assert_eq!(
        e.to_string(),
        "dimension 0 (`alt_m`): method quadratic needs at least 3 breakpoints, the dimension has 2"
    );
    let e = build(stored(&[0.0, 1.0, 2.0]), vec![0.0; 3], Method::Polynomial(3)).unwrap_err();
    assert!(matches!(e, TableError::TooFewBreakpoints { needed: 4, have: 3, .. }), "{e}");
    for order in [0, 8] {
        let e = build(stored(&IRREGULAR), vec![0.0; 11], Method::Polynomial(order)).unwrap_err();
        assert!(matches!(e, TableError::BadOrder { .. }), "{e}");
    }
    let e = build(stored(&[0.0, 1.0]), vec![0.0; 2], Method::Constant).unwrap_err();
    assert!(matches!(e, TableError::ConstantSize { have: 2, .. }), "{e}");
    assert!(build(stored(&[0.0]), vec![1.0], Method::Step).is_ok());
    assert!(build(stored(&[0.0]), vec![1.0], Method::Linear).is_err());
}

#[test]
fn error_values() {
    let e = build(stored(&[0.0, 1.0, 2.0]), vec![0.0; 4], Method::Linear).unwrap_err();
    assert_eq!(e.to_string(), "table has 4 values but breakpoint counts [3] need 3");
    let e = build(stored(&[0.0, 1.0, 2.0]), vec![0.0, f64::INFINITY, 1.0], Method::Linear).unwrap_err();
    assert_eq!(e, TableError::NonFiniteValue { index: vec![1], value: f64::INFINITY });
    assert!(matches!(Table::new(vec![], vec![]), Err(TableError::DimensionCount { dims: 0 })));
    let five = vec![Axis::new("a", stored(&[0.0]), Method::Step, Extremity::Clamp); 5];
    assert!(matches!(Table::new(five, vec![0.0]), Err(TableError::DimensionCount { dims: 5 })));
    let e = Table::new(vec![Axis::new("", stored(&[0.0]), Method::Step, Extremity::Clamp)], vec![1.0]);
    assert!(matches!(e, Err(TableError::EmptyArgName { dim: 0 })));
}

const TOML_NESTED: &str = r#"
name = "cd"
units = "1"
args = ["mach", "alpha_deg"]
breakpoints = [[2.0, 1.2, 0.8, 0.0], { start = 0.0, step = 5.0, count = 3 }]
values = [[0.45, 0.50, 0.58], [0.60, 0.66, 0.75], [0.32, 0.38, 0.46], [0.30, 0.35, 0.42]]
method = ["least_oscillatory", { polynomial = 2 }]
extremity = ["clamp", "error"]
"#;

const TOML_FLAT: &str = r#"
name = "cd"
units = "1"
args = ["mach", "alpha_deg"]
breakpoints = [[2, 1.2, 0.8, 0], { start = 0, step = 5, count = 3 }]
values = [0.45, 0.50, 0.58, 0.60, 0.66, 0.75, 0.32, 0.38, 0.46, 0.30, 0.35, 0.42]
method = ["akima", "quadratic"]
extremity = ["clamp", "error"]
"#;

#[test]
fn toml_flat_and_nested_layouts_agree() {
    // The flat form also writes its breakpoints as TOML integers.
    let nested: TableSpec = toml::from_str(TOML_NESTED).unwrap();
    let flat: TableSpec = toml::from_str(TOML_FLAT).unwrap();
    assert!(matches!(nested.values, Values::Nested(ref v) if v.len() == 4));
    assert_eq!(nested.method, PerDim::Each(vec![Method::Akima, Method::Polynomial(2)]));
    let (a, b) = (Table::from_spec(&nested).unwrap(), Table::from_spec(&flat).unwrap());
    assert_eq!(a.dims(), 2);
    assert_eq!(&*a.arg_names()[1], "alpha_deg");
    assert_eq!((a.name(), a.units()), (Some("cd"), Some("1")));
    for mach in linspace(-0.5, 2.5, 31) {
        for alpha in linspace(0.0, 10.0, 21) {
            assert_eq!(a.eval(&[mach, alpha]).unwrap(), b.eval(&[mach, alpha]).unwrap());
        }
    }
    // Row 2 of the table (mach 0.8) at alpha 5.
    assert!((a.eval(&[0.8, 5.0]).unwrap() - 0.38).abs() < 1e-15);
    assert!(matches!(a.eval(&[1.0, 10.5]), Err(TableError::OutOfRange { dim: 1, .. })));
}

#[test]
fn toml_errors_name_the_problem() {
    let typo = TOML_FLAT.replace("\"akima\"", "\"akmia\"");
    let e = toml::from_str::<TableSpec>(&typo).unwrap_err().to_string();
    assert!(e.contains("unknown variant `akmia`"), "{e}");
    let extra = format!("{TOML_FLAT}\ninterp = 1\n");
    let e = toml::from_str::<TableSpec>(&extra).unwrap_err().to_string();
    assert!(e.contains("unknown field `interp`"), "{e}");
    let bad_eq = TOML_FLAT.replace("count = 3", "count = 3, stop = 10.0");
    let e = toml::from_str::<TableSpec>(&bad_eq).unwrap_err().to_string();
    assert!(e.contains("unknown field `stop`"), "{e}");
    let mixed = TOML_NESTED.replace("[0.45, 0.50, 0.58]", "0.45");
    let e = toml::from_str::<TableSpec>(&mixed).unwrap_err().to_string();
    assert!(e.contains("mix numbers and arrays"), "{e}");
    // Ragged nesting is caught when the table is built, with the path.
    let ragged = TOML_NESTED.replace("[0.60, 0.66, 0.75]", "[0.60, 0.66]");
    let spec: TableSpec = toml::from_str(&ragged).unwrap();
    let e = Table::from_spec(&spec).unwrap_err();
    assert_eq!(e.to_string(), "values[1] has 2 entries but dimension 1 has 3 breakpoints");
    let mut spec: TableSpec = toml::from_str(TOML_FLAT).unwrap();
    spec.extremity = PerDim::Each(vec![Extremity::Clamp]);
    assert!(matches!(Table::from_spec(&spec), Err(TableError::PerDimCount { what: "extremity", got: 1, dims: 2 })));
    spec.args.pop();
    assert!(matches!(Table::from_spec(&spec), Err(TableError::ArgNameCount { args: 1, dims: 2 })));
}

#[test]
fn toml_and_json_round_trip() {
    let spec: TableSpec = toml::from_str(TOML_NESTED).unwrap();
    let json = serde_json::to_string(&spec).unwrap();
    assert_eq!(serde_json::from_str::<TableSpec>(&json).unwrap(), spec);
    let text = toml::to_string(&spec).unwrap();
    assert_eq!(toml::from_str::<TableSpec>(&text).unwrap(), spec, "{text}");
}
