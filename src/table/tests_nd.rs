//! Multi-dimensional tables against analytic functions and SciPy, and property tests.

use proptest::prelude::*;

use super::tests::{linspace, stored};
use super::*;

/// Builds a table sampling `f` on the given dimensions (values row-major in given order).
fn sample(axes: Vec<Axis>, f: impl Fn(&[f64]) -> f64) -> Table {
    let grids: Vec<Vec<f64>> = axes
        .iter()
        .map(|a| match &a.breakpoints {
            Breakpoints::Stored(v) => v.clone(),
            Breakpoints::Equal { start, step, count } => (0..*count).map(|i| start + i as f64 * step).collect(),
        })
        .collect();
    let mut values = Vec::new();
    let mut idx = vec![0_usize; grids.len()];
    'outer: loop {
        let x: Vec<f64> = idx.iter().zip(&grids).map(|(&i, g)| g[i]).collect();
        values.push(f(&x));
        for d in (0..idx.len()).rev() {
            idx[d] += 1;
            if idx[d] < grids[d].len() {
                continue 'outer;
            }
            idx[d] = 0;
        }
        break;
    }
    Table::new(axes, values).unwrap_or_else(|e| panic!("table: {e}"))
}

/// Deterministic quasi-random points in the box `lo..hi` per dimension (a Weyl sequence).
fn probes(lo: &[f64], hi: &[f64], n: usize) -> Vec<Vec<f64>> {
    const ALPHA: [f64; 4] = [0.754_877_666, 0.569_840_291, 0.438_128_78, 0.362_465_78];
    (0..n)
        .map(|k| {
            (0..lo.len())
                .map(|d| {
                    let u = (0.5 + k as f64 * ALPHA[d]).fract();
                    lo[d] + u * (hi[d] - lo[d])
                })
                .collect()
        })
        .collect()
}

/// Largest |table - f| over `pts`, and where; panics with the statistics above `tol`.
fn check(t: &Table, pts: &[Vec<f64>], f: impl Fn(&[f64]) -> f64, tol: f64, what: &str) {
    let mut worst = (0.0_f64, Vec::new());
    for p in pts {
        let e = (t.eval(p).unwrap_or_else(|e| panic!("{what}: {e}")) - f(p)).abs();
        if e.is_nan() || e > worst.0 {
            worst = (e, p.clone());
        }
    }
    assert!(
        worst.0 <= tol,
        "{what}: max error {:e} at {:?} (tolerance {tol:e}, {} points)",
        worst.0,
        worst.1,
        pts.len()
    );
}

fn ax(arg: &str, bp: Breakpoints, m: Method, e: Extremity) -> Axis {
    Axis::new(arg, bp, m, e)
}

#[test]
fn exact_bilinear_2d_with_descending_dimension() {
    let f = |x: &[f64]| 1.5 - 2.0 * x[0] + 0.25 * x[1] + 0.75 * x[0] * x[1];
    let t = sample(
        vec![
            ax("a", stored(&[-1.0, 0.0, 0.4, 2.0]), Method::Linear, Extremity::Extrapolate),
            ax("b", stored(&[9.0, 4.0, 3.5, 0.0]), Method::Linear, Extremity::Extrapolate),
        ],
        f,
    );
    check(&t, &probes(&[-2.0, -1.0], &[3.0, 10.0], 500), f, 1e-13, "bilinear incl. extrapolation");
}

#[test]
fn exact_tensor_polynomials_2d() {
    // Quadratic in x (method quadratic) times cubic in y (polynomial 3), plus x^2 y^3.
    let f = |x: &[f64]| (1.0 - x[0] + 0.5 * x[0] * x[0]) * (2.0 + x[1] - x[1].powi(3)) + x[0].powi(2) * x[1].powi(3);
    let t = sample(
        vec![
            ax("a", stored(&[0.0, 0.5, 1.5, 2.0, 3.1]), Method::Quadratic, Extremity::Extrapolate),
            ax(
                "b",
                Breakpoints::Equal { start: 1.0, step: -0.4, count: 7 },
                Method::Polynomial(3),
                Extremity::Extrapolate,
            ),
        ],
        f,
    );
    check(&t, &probes(&[-0.5, -2.0], &[3.5, 1.5], 500), f, 1e-11, "quadratic x cubic");
}

#[test]
fn exact_separable_3d_mixed_methods() {
    let f = |x: &[f64]| (1.0 + 3.0 * x[0]) * (2.0 - x[1] + x[1] * x[1]) * (x[2].powi(3) - x[2]);
    let t = sample(
        vec![
            ax("a", stored(&[0.0, 1.0, 1.5, 4.0]), Method::Linear, Extremity::Clamp),
            ax("b", stored(&[3.0, 2.0, 0.5, -1.0]), Method::Quadratic, Extremity::Error),
            ax("c", Breakpoints::Equal { start: -1.0, step: 0.5, count: 6 }, Method::Polynomial(3), Extremity::Error),
        ],
        f,
    );
    check(&t, &probes(&[0.0, -1.0, -1.0], &[4.0, 3.0, 1.5], 400), f, 1e-12, "3-D separable");
    // Clamped first dimension: beyond 4 the value is the one at 4.
    let g = |x: &[f64]| f(&[4.0, x[1], x[2]]);
    check(&t, &probes(&[4.0, -1.0, -1.0], &[9.0, 3.0, 1.5], 100), g, 1e-12, "3-D clamped");
}

#[test]
fn exact_multilinear_4d() {
    let f = |x: &[f64]| 1.0 + x[0] - 2.0 * x[1] + 0.5 * x[2] * x[3] + x[0] * x[1] * x[2] * x[3] - x[1] * x[3];
    let t = sample(
        vec![
            ax("a", stored(&[0.0, 0.5, 2.0]), Method::Linear, Extremity::Error),
            ax("b", Breakpoints::Equal { start: 3.0, step: -1.0, count: 4 }, Method::Linear, Extremity::Error),
            ax("c", stored(&[-1.0, 1.0]), Method::Akima, Extremity::Error),
            ax("d", stored(&[10.0, 11.0, 15.0, 20.0, 21.0]), Method::Polynomial(1), Extremity::Error),
        ],
        f,
    );
    check(&t, &probes(&[0.0, 0.0, -1.0, 10.0], &[2.0, 3.0, 1.0, 21.0], 400), f, 1e-11, "4-D multilinear");
}

#[test]
fn exact_akima_2d_on_bilinear_data() {
    let f = |x: &[f64]| 1.0 + 2.0 * x[0] - 3.0 * x[1] + 0.5 * x[0] * x[1];
    let t = sample(
        vec![
            ax("a", stored(&[0.0, 1.0, 1.3, 2.0, 3.5, 4.0, 6.0]), Method::Akima, Extremity::Extrapolate),
            ax("b", stored(&[5.0, 3.0, 2.5, 1.0, -1.0]), Method::Akima, Extremity::Extrapolate),
        ],
        f,
    );
    check(&t, &probes(&[-1.0, -2.0], &[7.0, 6.0], 500), f, 1e-12, "akima x akima, bilinear");
}

#[test]
fn exact_nd_nodes_reproduce_values() {
    let f = |x: &[f64]| (x[0] * 1.7).sin() + x[1] * x[1] * x[2] - (x[2] * 0.3).exp();
    let b = [
        vec![0.0, 0.3, 0.9, 1.2, 2.0, 2.2],
        vec![4.0, 3.0, 1.0, 0.0, -2.0],
        vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
    ];
    let t = sample(
        vec![
            ax("a", Breakpoints::Stored(b[0].clone()), Method::Akima, Extremity::Error),
            ax("b", Breakpoints::Stored(b[1].clone()), Method::Quadratic, Extremity::Error),
            ax("c", Breakpoints::Equal { start: 0.0, step: 1.0, count: 8 }, Method::Polynomial(7), Extremity::Error),
        ],
        f,
    );
    for &x in &b[0] {
        for &y in &b[1] {
            for &z in &b[2] {
                let (got, want) = (t.eval(&[x, y, z]).unwrap(), f(&[x, y, z]));
                assert!((got - want).abs() <= 1e-13 * want.abs().max(1.0), "({x}, {y}, {z}): {got} vs {want}");
            }
        }
    }
}

#[test]
fn error_out_of_range_names_the_dimension() {
    let t = sample(
        vec![
            ax("mach", stored(&[0.0, 1.0, 2.0]), Method::Linear, Extremity::Clamp),
            ax("alt_m", stored(&[0.0, 1e4, 2e4]), Method::Linear, Extremity::Error),
        ],
        |x| x[0] + x[1],
    );
    assert!(t.eval(&[5.0, 1e4]).is_ok());
    let e = t.eval(&[5.0, 3e4]).unwrap_err();
    assert_eq!(e.to_string(), "table `unnamed`: argument `alt_m` = 30000 is outside the breakpoint range [0, 20000]");
    assert_eq!(t.settings(1), Some((Method::Linear, Extremity::Error)));
    assert_eq!(t.range(1), Some((0.0, 2e4)));
}

/// One case of `tests/reference/data/table_scipy.tsv` (see `gen_table.py`).
struct Case {
    name: String,
    methods: Vec<Method>,
    extremity: Extremity,
    bps: Vec<Vec<f64>>,
    values: Vec<f64>,
    pts: Vec<(Vec<f64>, f64)>,
}

fn scipy_cases() -> Vec<Case> {
    let text = include_str!("../../tests/reference/data/table_scipy.tsv");
    let num = |s: &str| s.parse::<f64>().unwrap_or_else(|e| panic!("{s}: {e}"));
    let mut cases: Vec<Case> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let cols: Vec<&str> = line.split('\t').collect();
        if cols[0] == "case" {
            let methods = cols[2]
                .split(',')
                .map(|m| match m {
                    "akima" => Method::Akima,
                    "linear" => Method::Linear,
                    other => panic!("method {other}"),
                })
                .collect();
            let extremity = match cols[3] {
                "extrapolate" => Extremity::Extrapolate,
                "error" => Extremity::Error,
                other => panic!("extremity {other}"),
            };
            cases.push(Case { name: cols[1].into(), methods, extremity, bps: vec![], values: vec![], pts: vec![] });
            continue;
        }
        let case = cases.last_mut().expect("a case line comes first");
        match cols[0] {
            "bp" => case.bps.push(cols[2..].iter().map(|s| num(s)).collect()),
            "values" => case.values = cols[1..].iter().map(|s| num(s)).collect(),
            "pt" => {
                let v: Vec<f64> = cols[1..].iter().map(|s| num(s)).collect();
                case.pts.push((v[..v.len() - 1].to_vec(), v[v.len() - 1]));
            }
            other => panic!("unknown line kind {other}"),
        }
    }
    cases
}

fn case_table(c: &Case) -> Table {
    let axes = c
        .bps
        .iter()
        .zip(&c.methods)
        .enumerate()
        .map(|(d, (b, &m))| Axis::new(format!("x{d}"), Breakpoints::Stored(b.clone()), m, c.extremity))
        .collect();
    Table::new(axes, c.values.clone()).unwrap_or_else(|e| panic!("{}: {e}", c.name))
}

#[test]
fn val_scipy_akima_and_linear_cases() {
    let cases = scipy_cases();
    assert_eq!(cases.len(), 7, "cases in table_scipy.tsv");
    for c in &cases {
        let t = case_table(c);
        let scale = c.values.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
        let mut worst = (0.0_f64, Vec::new());
        for (p, want) in &c.pts {
            let e = (t.eval(p).unwrap() - want).abs();
            if e.is_nan() || e > worst.0 {
                worst = (e, p.clone());
            }
        }
        let tol = 1e-13 * scale;
        println!("{}: max error {:e} (values up to {scale}) at {:?}", c.name, worst.0, worst.1);
        assert!(
            worst.0 <= tol,
            "{}: max error {:e} at {:?} over {} points (tolerance {tol:e})",
            c.name,
            worst.0,
            worst.1,
            c.pts.len()
        );
    }
}

#[test]
fn val_akima_example_plateau_is_flat() {
    // Akima (1970) built the method so that a plateau stays flat where a cubic spline
    // overshoots: on this data set the curve is exactly 10 on [0, 8].
    let cases = scipy_cases();
    let c = cases.iter().find(|c| c.name == "akima_example").expect("akima_example case");
    let t = case_table(c);
    for x in linspace(0.0, 8.0, 801) {
        assert_eq!(t.eval(&[x]).unwrap(), 10.0, "x = {x}");
    }
}

#[test]
fn val_scipy_cases_reversed_dimensions() {
    // Every dimension given descending: same answers as SciPy on the ascending form.
    for c in &scipy_cases() {
        let dims = c.bps.len();
        let sizes: Vec<usize> = c.bps.iter().map(Vec::len).collect();
        let t = case_table(c);
        let mut rev = Vec::with_capacity(c.values.len());
        let mut idx = vec![0_usize; dims];
        for _ in 0..c.values.len() {
            let mut f = 0;
            for d in 0..dims {
                f = f * sizes[d] + (sizes[d] - 1 - idx[d]);
            }
            rev.push(c.values[f]);
            for d in (0..dims).rev() {
                idx[d] += 1;
                if idx[d] < sizes[d] {
                    break;
                }
                idx[d] = 0;
            }
        }
        let axes = (0..dims)
            .map(|d| {
                let b: Vec<f64> = c.bps[d].iter().rev().copied().collect();
                Axis::new(format!("x{d}"), Breakpoints::Stored(b), c.methods[d], c.extremity)
            })
            .collect();
        let r = Table::new(axes, rev).unwrap();
        for (p, _) in &c.pts {
            assert_eq!(t.eval(p).unwrap(), r.eval(p).unwrap(), "{} at {p:?}", c.name);
        }
    }
}

fn method_strategy() -> impl Strategy<Value = Method> {
    prop_oneof![
        Just(Method::Constant),
        Just(Method::Step),
        Just(Method::Linear),
        Just(Method::Quadratic),
        Just(Method::Akima),
        (0_u8..10).prop_map(Method::Polynomial),
    ]
}

fn extremity_strategy() -> impl Strategy<Value = Extremity> {
    prop_oneof![Just(Extremity::Clamp), Just(Extremity::Extrapolate), Just(Extremity::Error)]
}

fn wild_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -10.0..10.0_f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => prop::num::f64::ANY,
        1 => Just(0.0),
    ]
}

fn breakpoints_strategy() -> impl Strategy<Value = Breakpoints> {
    prop_oneof![
        1 => prop::collection::vec(wild_f64(), 0..7).prop_map(Breakpoints::Stored),
        // Sorted, possibly with repeats, ascending or descending.
        4 => (prop::collection::vec(-100_i32..100, 1..9), any::<bool>()).prop_map(|(mut v, down)| {
            v.sort_unstable();
            if down {
                v.reverse();
            }
            Breakpoints::Stored(v.into_iter().map(f64::from).collect())
        }),
        2 => (wild_f64(), wild_f64(), prop_oneof![8 => 1_usize..9, 1 => Just(0), 1 => Just(usize::MAX)])
            .prop_map(|(start, step, count)| Breakpoints::Equal { start, step, count }),
    ]
}

fn spec_strategy() -> impl Strategy<Value = (TableSpec, Vec<Vec<f64>>)> {
    prop_oneof![9 => 1_usize..5, 1 => 0_usize..6]
        .prop_flat_map(|dims| prop::collection::vec(breakpoints_strategy(), dims))
        .prop_flat_map(|breakpoints| {
            let dims = breakpoints.len();
            // Mostly the right number of values, so that many specs get past the count check.
            let right = breakpoints.iter().try_fold(1_usize, |a, b| a.checked_mul(b.len())).filter(|&n| n <= 400);
            let count = match right {
                Some(n) => prop_oneof![6 => Just(n), 1 => 0_usize..400].boxed(),
                None => (0_usize..400).boxed(),
            };
            (
                Just(breakpoints),
                count.prop_flat_map(|n| {
                    prop_oneof![
                        3 => prop::collection::vec(-1e3..1e3_f64, n),
                        1 => prop::collection::vec(wild_f64(), n),
                    ]
                }),
                prop_oneof![
                    4 => method_strategy().prop_map(PerDim::All),
                    2 => prop::collection::vec(method_strategy(), dims).prop_map(PerDim::Each),
                    1 => prop::collection::vec(method_strategy(), 0..6).prop_map(PerDim::Each),
                ],
                prop_oneof![
                    extremity_strategy().prop_map(PerDim::All),
                    prop::collection::vec(extremity_strategy(), dims).prop_map(PerDim::Each),
                ],
                prop::collection::vec(prop::collection::vec(wild_f64(), dims), 1..8),
                prop_oneof![9 => Just(dims), 1 => 0_usize..6],
            )
        })
        .prop_map(|(breakpoints, values, method, extremity, args, nargs)| {
            let spec = TableSpec {
                name: None,
                units: None,
                args: (0..nargs).map(|i| format!("v{i}")).collect(),
                breakpoints,
                values: Values::Flat(values),
                method,
                extremity,
            };
            (spec, args)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn prop_random_specs_never_panic((spec, args) in spec_strategy()) {
        if let Ok(t) = Table::from_spec(&spec) {
            for a in &args {
                let _ = t.eval(a);
            }
            let _ = t.eval(&[]);
        }
    }
}

/// Valid random tables: 1..=3 dimensions, sorted breakpoints, finite values.
fn valid_table_strategy() -> impl Strategy<Value = (Table, Vec<Vec<f64>>, f64, f64)> {
    let dim = (2_usize..7, any::<bool>(), method_strategy(), extremity_strategy(), -50.0..50.0_f64, 0.1..5.0_f64)
        .prop_map(|(n, down, m, e, start, step)| {
            let m = match m {
                Method::Constant => Method::Linear,
                Method::Polynomial(k) => Method::Polynomial((k % 7 + 1).min(n as u8 - 1)),
                Method::Quadratic if n < 3 => Method::Linear,
                other => other,
            };
            let step = if down { -step } else { step };
            ax("x", Breakpoints::Equal { start, step, count: n }, m, e)
        });
    prop::collection::vec(dim, 1..4)
        .prop_flat_map(|axes| {
            let count: usize = axes.iter().map(|a| a.breakpoints.len()).product();
            let dims = axes.len();
            (
                Just(axes),
                prop::collection::vec(-1e3..1e3_f64, count),
                prop::collection::vec(prop::collection::vec(0.0..1.0_f64, dims), 1..20),
            )
        })
        .prop_map(|(axes, values, unit_pts)| {
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let t = Table::new(axes, values).expect("valid by construction");
            let pts = unit_pts
                .into_iter()
                .map(|u| {
                    u.iter()
                        .enumerate()
                        .map(|(d, &u)| {
                            let (a, b) = t.range(d).unwrap();
                            a + u * (b - a)
                        })
                        .collect()
                })
                .collect();
            (t, pts, lo, hi)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn prop_in_range_evaluation_succeeds_and_linear_is_bounded((t, pts, lo, hi) in valid_table_strategy()) {
        let bounded = (0..t.dims()).all(|d| matches!(t.settings(d), Some((Method::Linear | Method::Step, _))));
        for p in &pts {
            let v = t.eval(p);
            prop_assert!(v.is_ok(), "in-range point {:?} refused: {:?}", p, v);
            let v = v.unwrap();
            prop_assert!(v.is_finite());
            if bounded {
                // Multilinear and step values are convex combinations of table values.
                let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
                prop_assert!(v >= lo - slack && v <= hi + slack, "{} outside [{}, {}]", v, lo, hi);
            }
        }
    }
}
