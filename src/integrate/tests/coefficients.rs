//! The coefficient sets themselves: Butcher order conditions, Gauss–Jackson against the
//! published tables, Adams weights, Gill's two forms and its round-off reduction, Hermite.

use super::super::poly::{gj_error_constants, gj_ratio, hermite2, hermite3, lagrange_integrals, Ratio};
use super::super::tableau::{gill_butcher, Tableau, DOPRI54, DOPRI54_B4, RKF78, RKF78_B8};
use super::*;

/// A rooted tree as the list of its children.
#[derive(Clone)]
struct Tree(Vec<Tree>);

impl Tree {
    fn order(&self) -> usize {
        1 + self.0.iter().map(Tree::order).sum::<usize>()
    }
    fn gamma(&self) -> f64 {
        self.order() as f64 * self.0.iter().map(Tree::gamma).product::<f64>()
    }
    /// Elementary weights over the stages: `Φ_i = Π_children Σ_j a_ij Φ_j(child)`.
    fn phi(&self, a: &[Vec<f64>]) -> Vec<f64> {
        let s = a.len();
        let mut v = vec![1.0; s];
        for c in &self.0 {
            let w = c.phi(a);
            for i in 0..s {
                v[i] *= (0..s).map(|j| a[i][j] * w[j]).sum::<f64>();
            }
        }
        v
    }
}

/// All rooted trees with up to `max` nodes (1, 1, 2, 4, 9, 20, 48, 115 of each order).
fn rooted_trees(max: usize) -> Vec<Tree> {
    let mut all: Vec<Tree> = vec![Tree(vec![])];
    for n in 2..=max {
        // Children: a multiset of earlier trees (non-decreasing index) with orders summing to n − 1.
        fn extend(all: &[Tree], rem: usize, from: usize, acc: &mut Vec<Tree>, out: &mut Vec<Tree>) {
            if rem == 0 {
                out.push(Tree(acc.clone()));
                return;
            }
            for i in from..all.len() {
                let o = all[i].order();
                if o <= rem {
                    acc.push(all[i].clone());
                    extend(all, rem - o, i, acc, out);
                    acc.pop();
                }
            }
        }
        let mut new = Vec::new();
        extend(&all, n - 1, 0, &mut Vec::new(), &mut new);
        all.extend(new);
    }
    all
}

fn full_a(t: &Tableau) -> Vec<Vec<f64>> {
    (0..t.stages).map(|i| (0..t.stages).map(|j| t.a[i].get(j).copied().unwrap_or(0.0)).collect()).collect()
}

/// Largest residual `|Σ b Φ(t) − 1/γ(t)|` over the trees of exactly order `p` … and below.
fn worst_residual(a: &[Vec<f64>], b: &[f64], trees: &[Tree], orders: std::ops::RangeInclusive<usize>) -> f64 {
    trees
        .iter()
        .filter(|t| orders.contains(&t.order()))
        .map(|t| {
            let phi = t.phi(a);
            (b.iter().zip(&phi).map(|(b, p)| b * p).sum::<f64>() - 1.0 / t.gamma()).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn val_butcher_order_conditions() {
    // Fehlberg's Table X and Dormand–Prince's tableau satisfy every order condition of their
    // orders (200 trees up to order 8), and fail the next order (486 trees up to order 9).
    let trees = rooted_trees(9);
    assert_eq!(trees.iter().filter(|t| t.order() <= 8).count(), 200);
    assert_eq!(trees.len(), 486);
    let pad = |b: &[f64], s: usize| (0..s).map(|i| b.get(i).copied().unwrap_or(0.0)).collect::<Vec<_>>();
    let (a78, a54) = (full_a(&RKF78), full_a(&DOPRI54));
    type Case<'a> = (&'a str, &'a [Vec<f64>], Vec<f64>, usize);
    let cases: [Case; 4] = [
        ("RKF78 b (7th)", &a78, pad(RKF78.b, 13), 7),
        ("RKF78 b̂ (8th)", &a78, RKF78_B8.to_vec(), 8),
        ("DOPRI54 b (5th)", &a54, pad(DOPRI54.b, 7), 5),
        ("DOPRI54 b̂ (4th)", &a54, DOPRI54_B4.to_vec(), 4),
    ];
    for (name, a, b, p) in cases {
        let r = worst_residual(a, &b, &trees, 1..=p);
        assert!(r < 1e-13, "{name}: order-condition residual {r:.3e} up to order {p}");
        let next = worst_residual(a, &b, &trees, p + 1..=p + 1);
        assert!(next > 1e-6, "{name}: order {} conditions also hold ({next:.3e})", p + 1);
    }
    // Row sums equal the nodes, and the error weights are b − b̂.
    for t in [&RKF78, &DOPRI54] {
        for i in 0..t.stages {
            let s: f64 = t.a[i].iter().sum();
            assert!((s - t.c[i]).abs() < 1e-14, "row {i}: Σa = {s}, c = {}", t.c[i]);
        }
    }
    for (t, bhat) in [(&RKF78, &RKF78_B8[..]), (&DOPRI54, &DOPRI54_B4[..])] {
        for (i, bh) in bhat.iter().enumerate() {
            let d = t.b.get(i).copied().unwrap_or(0.0) - bh - t.e[i];
            assert!(d.abs() < 1e-16, "stage {i}: e ≠ b − b̂ by {d:e}");
        }
    }
}

#[test]
fn val_gauss_jackson_coefficients_berry_healy() {
    // Anchors from Berry & Healy (2004), Tables 5 (b) and 6 (a), rows j = −4..4 (the table rows
    // are also transcribed in public implementations of the paper). The derivation here is
    // exact, so the rationals must match exactly.
    let r = |n: i128, d: i128| Ratio::new(n, d);
    let a_anchors = [
        (4, 4, r(3_250_433, 53_222_400)),
        (-4, -4, r(3_250_433, 53_222_400)),
        (0, 0, r(14_797, 152_064)),
        (4, 0, r(-917_039, 3_193_344)),
        (4, 3, r(572_741, 5_702_400)),
        (-3, -3, r(530_113, 6_652_800)),
        (5, -4, r(3_250_433, 53_222_400)),
        (5, 4, r(103_798_439, 159_667_200)),
    ];
    for (j, m, want) in a_anchors {
        assert_eq!(gj_ratio(j, m).0, want, "a[{j}][{m}]");
    }
    let b_anchors = [
        (4, 4, r(-19_087, 89_600)),
        (-4, -4, r(19_087, 89_600)),
        (-4, 0, r(6_467, 5_670)),
        (0, -1, r(252_769, 3_628_800)),
        (1, 1, r(-2_497, 57_600)),
        (0, 0, r(0, 1)),
    ];
    for (j, m, want) in b_anchors {
        assert_eq!(gj_ratio(j, m).1, want, "b[{j}][{m}]");
    }
    // The predictor row (j = 5) of b carries P(5)/2, as printed: b[5][−4] = 25713/89600,
    // b[5][4] = 3288521/1036800.
    assert_eq!(gj_ratio(5, -4).1, r(25_713, 89_600));
    assert_eq!(gj_ratio(5, 4).1, r(3_288_521, 1_036_800));
    // Consistency: Σ_m a[j][m] = 1/12 (α(D) of a constant) and Σ_m b[j][m] = 0 (½ at j = 5).
    for j in -4..=5 {
        let (sa, sb) = (-4..=4).fold((r(0, 1), r(0, 1)), |(sa, sb), m| {
            let (a, b) = gj_ratio(j, m);
            (sa.add(a), sb.add(b))
        });
        assert_eq!(sa, r(1, 12), "Σ a[{j}]");
        assert_eq!(sb, if j == 5 { r(1, 2) } else { r(0, 1) }, "Σ b[{j}]");
    }
    // Error constants: the velocity corrector and predictor are the 10th Adams–Moulton and
    // Adams–Bashforth backward-difference coefficients (γ*₁₀ = −3250433/479001600,
    // γ₁₀ = 26842253/95800320; Hairer, Nørsett & Wanner, Table III.1.1/1.2) times 9!.
    let [(cr, cv), (pr, pv)] = gj_error_constants();
    assert_eq!(cv, r(-3_250_433 * 362_880, 479_001_600));
    assert_eq!(pv, r(26_842_253 * 362_880, 95_800_320));
    assert_eq!((cr, pr), (r(-73_131, 110), r(1_891_755, 88)));
}

#[test]
fn val_adams_weights() {
    // The integrated 4-point derivative polynomial over one step is the Adams–Bashforth
    // predictor (nodes 0, −1, −2, −3) and the Adams–Moulton corrector (nodes 1, 0, −1, −2).
    let (mut w1, mut w2) = ([0.0; 4], [0.0; 4]);
    lagrange_integrals(&[0.0, -1.0, -2.0, -3.0], 1.0, &mut w1, &mut w2);
    let ab = [55.0 / 24.0, -59.0 / 24.0, 37.0 / 24.0, -9.0 / 24.0];
    assert!(max_diff(&w1, &ab) < 1e-15, "{w1:?}");
    lagrange_integrals(&[1.0, 0.0, -1.0, -2.0], 1.0, &mut w1, &mut w2);
    let am = [9.0 / 24.0, 19.0 / 24.0, -5.0 / 24.0, 1.0 / 24.0];
    assert!(max_diff(&w1, &am) < 1e-15, "{w1:?}");
    // Double integral: ∫₀¹ (1 − u) du = ½ for a constant.
    assert!((w2.iter().sum::<f64>() - 0.5).abs() < 1e-15);
}

/// A nonlinear test system (a pendulum with a forcing term).
struct Pendulum;

impl OdeSystem for Pendulum {
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = -y[0].sin() + 0.3 * t.cos();
    }
}

#[test]
fn regress_gill_register_form_is_gill_tableau() {
    // One step of the register (q) form equals one step of Gill's Butcher tableau.
    let (a, b) = gill_butcher();
    let c = [0.0, 0.5, 0.5, 1.0];
    let (t0, y0, h) = (0.4, [0.7, -0.2], 0.3);
    let mut sys = Pendulum;
    let mut k = [[0.0; 2]; 4];
    for i in 0..4 {
        let mut yi = y0;
        for j in 0..i {
            for (d, v) in yi.iter_mut().enumerate() {
                *v += h * a[i][j] * k[j][d];
            }
        }
        sys.rhs(t0 + c[i] * h, &yi, &mut k[i]);
    }
    let butcher: Vec<f64> = (0..2).map(|d| y0[d] + h * (0..4).map(|i| b[i] * k[i][d]).sum::<f64>()).collect();
    let (y, _) = run(Method::RungeKuttaGill, fixed(h), &mut sys, t0, &y0, t0 + h).unwrap();
    assert!(max_diff(&y, &butcher) < 4.0 * f64::EPSILON, "register form {y:?} vs tableau {butcher:?}");
}

/// `y' = c`: the solution grows linearly, and all the error is rounding.
struct Constant(f64);

impl OdeSystem for Constant {
    fn rhs(&mut self, _t: f64, _y: &[f64], dydt: &mut [f64]) {
        dydt[0] = self.0;
    }
}

#[test]
fn val_gill_roundoff_reduction() {
    // 10⁶ steps of y' = 0.1 with h = 1e-3 from y = 1: truncation error is zero, so the final
    // error is accumulated rounding. Gill's carried q keeps it at a few ulps of y(end) ≈ 101;
    // the same method in Butcher form (no carry) drifts by orders of magnitude more.
    let (c, h, n) = (0.1, 1e-3, 1_000_000u32);
    let p = c * h;
    let exact = 1.0 + f64::from(n) * p + f64::from(n) * c.mul_add(h, -p);
    let mut it = Integrator::new(Method::RungeKuttaGill, fixed(h), 1).unwrap();
    let mut sys = Constant(c);
    it.start(&mut sys, 0.0, &[1.0]).unwrap();
    for _ in 0..n {
        it.step(&mut sys, f64::MAX).unwrap();
    }
    let gill_err = (it.y()[0] - exact).abs();
    let (_, b) = gill_butcher();
    let mut y = 1.0f64;
    for _ in 0..n {
        y += h * (b[0] * c + b[1] * c + b[2] * c + b[3] * c);
    }
    let plain_err = (y - exact).abs();
    let ulp = f64::EPSILON * exact;
    assert!(gill_err <= 4.0 * ulp, "Gill register form: error {gill_err:.3e} ({:.1} ulp)", gill_err / ulp);
    assert!(
        plain_err > 100.0 * gill_err.max(ulp),
        "plain form error {plain_err:.3e} not far above Gill's {gill_err:.3e}"
    );
}

#[test]
fn val_hermite_exact_for_polynomials() {
    // Cubic Hermite reproduces cubics; quintic Hermite on three uneven nodes reproduces quintics.
    let p3 = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x + 0.7 * x.powi(3);
    let d3 = |x: f64| -2.0 + x + 2.1 * x * x;
    let h = 0.8;
    for s in [0.1, 0.37, 0.79] {
        let v = hermite2(h, p3(0.0), p3(h), d3(0.0), d3(h), s);
        assert!((v - p3(s)).abs() < 1e-14);
    }
    let p5 = |x: f64| 0.3 + x - 0.4 * x * x + 0.2 * x.powi(3) - 0.9 * x.powi(4) + 0.35 * x.powi(5);
    let d5 = |x: f64| 1.0 - 0.8 * x + 0.6 * x * x - 3.6 * x.powi(3) + 1.75 * x.powi(4);
    let ts = [-1.3, 0.0, 0.6];
    for s in [-0.5, 0.1, 0.3, 0.55] {
        let v = hermite3(&ts, [p5(ts[0]), p5(ts[1]), p5(ts[2])], [d5(ts[0]), d5(ts[1]), d5(ts[2])], s);
        assert!((v - p5(s)).abs() < 1e-13, "s = {s}: {v} vs {}", p5(s));
    }
}
