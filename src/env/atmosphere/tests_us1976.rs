//! USSA-1976 validation: against PyPI `ussa1976` and `ambiance` (committed TSV from
//! tests/reference/gen_atmosphere_us1976.py), against the Standard's printed tables, and
//! convergence of the upper-atmosphere precomputation.

use super::tests::{Stats, Table};
use super::us1976::molecular_weight_ratio;
use super::us1976_upper::Upper1976;
use super::*;

const REFERENCE: &str = include_str!("../../../tests/reference/data/atmosphere_us1976.tsv");
const PUBLISHED: &str = include_str!("../../../tests/reference/data/atmosphere_us1976_published.tsv");

struct Columns {
    table: Table,
}

impl Columns {
    fn load() -> Self {
        Self { table: Table::parse(REFERENCE) }
    }

    /// (z, value) for rows where column `name` is present and `keep(z)`.
    fn series(&self, name: &str, keep: impl Fn(f64) -> bool) -> Vec<(f64, f64)> {
        let (cz, c) = (self.table.col("z_m"), self.table.col(name));
        self.table.rows.iter().filter(|r| r[c].is_finite() && keep(r[cz])).map(|r| (r[cz], r[c])).collect()
    }
}

fn compare(
    m: &UsStandard1976,
    cols: &Columns,
    column: &str,
    label: &'static str,
    keep: impl Fn(f64) -> bool,
    pick: fn(&AtmosphereState, f64) -> f64,
) -> Stats {
    let mut s = Stats::new(label);
    for (z, v) in cols.series(column, keep) {
        s.rel(pick(&m.state(z).unwrap(), z), v, z);
    }
    s
}

fn p(s: &AtmosphereState, _z: f64) -> f64 {
    s.pressure_pa
}
fn rho(s: &AtmosphereState, _z: f64) -> f64 {
    s.density_kg_m3
}
fn a(s: &AtmosphereState, _z: f64) -> f64 {
    s.speed_of_sound_m_s
}
/// The packages report TM as temperature below 86 km; ours is kinetic (TM·M/M0) above 80 km.
fn tm(s: &AtmosphereState, z: f64) -> f64 {
    s.temperature_k / molecular_weight_ratio(z)
}

#[test]
fn val_ussa1976_ambiance_below_81km() {
    // ambiance 1.3.1 (ICAO 1993 = USSA-1976 below 80 km'), -5 to 81.02 km. Tolerance 1e-5: the
    // package takes its base pressures from the printed ICAO table (6 digits, up to 5e-6) and
    // uses M0 = 28.964420. TM: rounding only (1e-10). a: ambiance uses the ICAO
    // R = 287.05287 against R*/M0 = 287.05306 here, 3.3e-7 in a; tolerance 5e-7.
    let m = UsStandard1976::new();
    let c = Columns::load();
    let all = |_z: f64| true;
    compare(&m, &c, "p_pa_ambiance", "us1976 p vs ambiance", all, p).check(1e-5);
    compare(&m, &c, "rho_kg_m3_ambiance", "us1976 rho vs ambiance", all, rho).check(1e-5);
    compare(&m, &c, "t_k_ambiance", "us1976 TM vs ambiance", all, tm).check(1e-10);
    compare(&m, &c, "a_m_s_ambiance", "us1976 a vs ambiance", all, a).check(5e-7);
}

#[test]
fn val_ussa1976_package_below_86km() {
    // ussa1976 0.3.4, 0 to 86 km. The TSV carries 11 significant digits (5e-11), hence 2e-10
    // where the agreement is exact. As released the package uses M0 = 28.964425 (computed from
    // the Table 3 composition) instead of the Standard's adopted 28.9644, which shifts its
    // pressure by -ln(p0/p)·dM and its density by (1 - ln(p0/p))·dM, dM = 8.7e-7: 1.1e-5 in p
    // and 1.0e-5 in rho at 86 km. The `_fixed` columns have M0 = 28.9644 patched in.
    let m = UsStandard1976::new();
    let c = Columns::load();
    let low = |z: f64| z <= 86e3;
    compare(&m, &c, "p_pa_ussa1976_fixed", "us1976 p vs ussa1976 (M0 fixed)", low, p).check(2e-10);
    compare(&m, &c, "rho_kg_m3_ussa1976_fixed", "us1976 rho vs ussa1976 (M0 fixed)", low, rho).check(2e-10);
    let dm = 28.964425278793997 / M0_KG_KMOL - 1.0;
    let mut raw_p = Stats::new("us1976 p vs ussa1976 as released");
    let mut raw_rho = Stats::new("us1976 rho vs ussa1976 as released");
    let mut res_p = Stats::new("us1976 p vs ussa1976 as released, less the M0 shift");
    let mut res_rho = Stats::new("us1976 rho vs ussa1976 as released, less the M0 shift");
    let released = c.series("p_pa_ussa1976", low).into_iter().zip(c.series("rho_kg_m3_ussa1976", low));
    for ((z, pr), (_, rr)) in released {
        let s = m.state(z).unwrap();
        let ln_ratio = (P0_PA / s.pressure_pa).ln();
        raw_p.rel(s.pressure_pa, pr, z);
        raw_rho.rel(s.density_kg_m3, rr, z);
        res_p.add(s.pressure_pa / pr - 1.0 - ln_ratio * dm, z);
        res_rho.add(s.density_kg_m3 / rr - 1.0 - (ln_ratio - 1.0) * dm, z);
    }
    res_p.check(2e-10);
    res_rho.check(2e-10);
    // the raw differences are bounded by the M0 shift at 86 km (ln(p0/p) = 12.51)
    let l86 = (P0_PA / m.state(86e3).unwrap().pressure_pa).ln();
    raw_p.check(l86 * dm + 2e-10);
    raw_rho.check((l86 - 1.0) * dm + 2e-10);
    compare(&m, &c, "t_k_ussa1976", "us1976 TM vs ussa1976", low, tm).check(1e-10);
    // a = sqrt(gamma R* TM / M0): the package's M0 shifts it by dM/2 = 4.4e-7
    compare(&m, &c, "a_m_s_ussa1976", "us1976 a vs ussa1976", low, a).check(0.5 * dm + 2e-10);
}

#[test]
fn val_ussa1976_package_above_86km() {
    // 86-1000 km, at nodes of ussa1976's own grid (no interpolation error on its side).
    let m = UsStandard1976::new();
    let c = Columns::load();
    let high = |z: f64| z > 86e3;
    // With M0 and the atomic-oxygen eddy term fixed (see the generator): 7e-4. What remains is
    // the package's trapezoid quadrature (refining its grid 20x/50x brings the residual to
    // <= 4e-5 up to 400 km) and, above 500 km, its eddy-term weight for Ar and He (M(N2)
    // instead of the N2+O+O2 mixture, p. 14; its He is 2e-3 off the Standard's Table VIII,
    // ours 4e-5). Tolerance 1e-3.
    compare(&m, &c, "p_pa_ussa1976_fixed", "us1976 p vs ussa1976 fixed, 86-1000 km", high, p).check(1e-3);
    compare(&m, &c, "rho_kg_m3_ussa1976_fixed", "us1976 rho vs ussa1976 fixed, 86-1000 km", high, rho).check(1e-3);
    // As released: its n(O) is 7 % high from ~100 km up (M(N2) in the O eddy term), which
    // dominates p and rho above ~200 km. Tolerance 7e-2 documents that, nothing finer.
    compare(&m, &c, "p_pa_ussa1976", "us1976 p vs ussa1976 released, 86-1000 km", high, p).check(7e-2);
    compare(&m, &c, "rho_kg_m3_ussa1976", "us1976 rho vs ussa1976 released, 86-1000 km", high, rho).check(7e-2);
    // Kinetic temperature: the package uses the printed (rounded) ellipse constants, 2.7e-4 K
    // low at 110 km, i.e. 1.2e-6.
    compare(&m, &c, "t_k_ussa1976", "us1976 T vs ussa1976, 86-1000 km", high, |s, _| s.temperature_k).check(1.2e-6);
}

/// One printed value: the value and one unit of its last digit.
fn printed(text: &str) -> (f64, f64) {
    let (mantissa, exponent) = match text.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().unwrap()),
        None => (text, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len() as i32);
    (text.parse().unwrap(), 10f64.powi(exponent - decimals))
}

struct Published {
    source: String,
    z_m: f64,
    quantity: String,
    value: f64,
    unit: f64,
}

fn published() -> Vec<Published> {
    PUBLISHED
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("source") && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            let (value, unit) = printed(f[3]);
            Published { source: f[0].to_string(), z_m: f[1].parse().unwrap(), quantity: f[2].to_string(), value, unit }
        })
        .collect()
}

fn model_value(m: &UsStandard1976, z: f64, quantity: &str) -> f64 {
    let s = m.state(z).unwrap();
    match quantity {
        "t_k" => s.temperature_k,
        "p_mbar" => s.pressure_pa / 100.0,
        "rho_kg_m3" => s.density_kg_m3,
        "a_m_s" => s.speed_of_sound_m_s,
        q => {
            let n = m.number_densities_m3(z).unwrap();
            match q {
                "n_n2_m3" => n.n2_m3,
                "n_o_m3" => n.o_m3,
                "n_o2_m3" => n.o2_m3,
                "n_ar_m3" => n.ar_m3,
                "n_he_m3" => n.he_m3,
                "n_h_m3" => n.h_m3,
                _ => panic!("unknown quantity {q}"),
            }
        }
    }
}

#[test]
fn val_ussa1976_printed_tables() {
    // The Standard's printed values (atmosphere_us1976_published.tsv), in units of the last
    // printed digit. Rules, from how the tables are printed:
    // - T, a, rho (Tables I, III, report values): rounded, |err| <= 0.5 unit;
    // - Curtis's densities (a secondary 4-figure transcription): within 1 unit;
    // - p below 86 km (Table I): truncated, 0 <= err < 1 unit (the 10 km row, 264.999 mb
    //   printed 264.99, is only consistent with truncation);
    // - p above 86 km: the Standard sums N k T from species good to 4 figures, so 1e-4 relative;
    // - Table VIII number densities (4 figures): within 1 unit, the tables' own integration
    //   differing from an exact one by a fraction of a unit.
    // Curtis prints 5.606e-7 at 100 km where Table I prints 5.604e-7; the model follows Table I
    // (checked here), so that one Curtis row is excluded.
    let m = UsStandard1976::new();
    let mut rounded = Stats::new("rounded values (units of last digit)");
    let mut truncated = Stats::new("truncated p below 86 km (units, offset by -0.5)");
    let mut upper_p = Stats::new("p above 86 km (relative)");
    let mut species = Stats::new("Table VIII number densities (units)");
    let mut curtis = Stats::new("Curtis densities (units)");
    for row in published() {
        if row.source == "CURTIS" && row.z_m == 100e3 {
            continue;
        }
        let v = model_value(&m, row.z_m, &row.quantity);
        let units = (v - row.value) / row.unit;
        match row.quantity.as_str() {
            "p_mbar" if row.z_m <= 86e3 => truncated.add(units - 0.5, row.z_m),
            "p_mbar" => upper_p.rel(v, row.value, row.z_m),
            q if q.starts_with("n_") => species.add(units, row.z_m),
            _ if row.source == "CURTIS" => curtis.add(units, row.z_m),
            _ => rounded.add(units, row.z_m),
        }
    }
    rounded.check(0.5);
    truncated.check(0.5);
    upper_p.check(1e-4);
    species.check(1.0);
    curtis.check(1.0);
    // the Curtis / Table I disagreement at 100 km
    let rho100 = UsStandard1976::new().state(100e3).unwrap().density_kg_m3;
    assert!((rho100 - 5.604e-7).abs() <= 0.5e-10 && (rho100 - 5.606e-7).abs() > 1e-10);
}

#[test]
fn conv_us1976_upper_grid_refinement() {
    // The upper atmosphere is integrated at construction (RK4) and interpolated (cubic Hermite
    // with exact node derivatives). Halving the node spacing and using 8x as many RK4 steps
    // changes p and rho by at most 2.1e-8 (near the 110 km ellipse end); tolerance 5e-8.
    let coarse = UsStandard1976::new();
    let fine = UsStandard1976::with_upper(Upper1976::with_substeps(16, 2));
    let mut sp = Stats::new("us1976 upper p, default vs refined grid");
    let mut sr = Stats::new("us1976 upper rho, default vs refined grid");
    let mut z = 86_013.7;
    while z <= 1.0e6 {
        let a = coarse.state(z).unwrap();
        let b = fine.state(z).unwrap();
        sp.rel(a.pressure_pa, b.pressure_pa, z);
        sr.rel(a.density_kg_m3, b.density_kg_m3, z);
        z += 733.1;
    }
    sp.check(5e-8);
    sr.check(5e-8);
}

#[test]
fn us1976_upper_temperature_constants() {
    let upper = Upper1976::new();
    let t = upper.temperature_model();
    let (tc, a_k, a_m) = t.ellipse_constants();
    // printed Appendix B constants are these rounded to 4 decimals
    assert_eq!((tc * 1e4).round() / 1e4, 263.1905);
    assert_eq!((a_k * 1e4).round() / 1e4, -76.3232);
    assert_eq!((a_m * 1e-3 * 1e4).round() / 1e4, -19.9429);
    // continuity of T and dT/dZ at the segment joints, and T11 = 999.2356 K (p. 14)
    for (z, slope) in [(91e3, 0.0), (110e3, 12e-3), (120e3, 12e-3)] {
        let (t0, d0) = t.eval(z - 1e-6);
        let (t1, d1) = t.eval(z);
        assert!(
            (t0 + 1e-6 * d0 - t1).abs() < 1e-10 && (d0 - slope).abs() < 1e-10 && (d1 - slope).abs() < 1e-12,
            "{z}: {t0} {t1} {d0} {d1}"
        );
    }
    assert!((t.eval(500e3).0 - 999.2356).abs() < 5e-5);
    // dT/dZ is the derivative of T
    for z in [95e3, 105e3, 115e3, 200e3, 800e3] {
        let h = 1.0;
        let numeric = (t.eval(z + h).0 - t.eval(z - h).0) / (2.0 * h);
        assert!((t.eval(z).1 / numeric - 1.0).abs() < 1e-6, "{z}");
    }
}

#[test]
fn us1976_boundaries_86_and_150_km_and_table_8() {
    let m = UsStandard1976::new();
    // The Standard's own step at 86 km between the hydrostatic lower part and the Table 9
    // number densities: about 1e-5 (Appendix A), no more.
    let lo = m.state(86e3).unwrap();
    let hi = m.state(86e3 + 1e-6).unwrap();
    assert!((hi.pressure_pa / lo.pressure_pa - 1.0).abs() < 1.2e-5);
    assert!((hi.density_kg_m3 / lo.density_kg_m3 - 1.0).abs() < 1.0e-5);
    assert!((hi.temperature_k / lo.temperature_k - 1.0).abs() < 1e-6);
    assert!((hi.speed_of_sound_m_s / lo.speed_of_sound_m_s - 1.0).abs() < 1e-5);
    // mean molar mass at 86 km from the species: 28.9522 kg/kmol (Table 26 via Appendix A)
    let n = m.number_densities_m3(86e3).unwrap();
    let ns = [n.n2_m3, n.o_m3, n.o2_m3, n.ar_m3, n.he_m3, n.h_m3];
    let ntot: f64 = ns.iter().sum();
    let mass: f64 = ns.iter().zip(super::us1976_upper::MOLAR_MASS).map(|(n, mm)| n * mm).sum();
    assert!((mass / ntot - 28.9522).abs() < 1e-4, "{}", mass / ntot);
    // H joins at 150 km: pressure steps up by n_H/N = 7.3e-6, density by n_H·M_H/(ρ·N_A) = 3e-7
    let below = m.state(150e3 - 1e-6).unwrap();
    let at = m.state(150e3).unwrap();
    let step = at.pressure_pa / below.pressure_pa - 1.0;
    assert!(step > 7.0e-6 && step < 7.5e-6, "{step}");
    let rho_step = at.density_kg_m3 / below.density_kg_m3 - 1.0;
    assert!(rho_step > 2.5e-7 && rho_step < 3.5e-7, "{rho_step}");
    assert_eq!(m.number_densities_m3(149e3).unwrap().h_m3, 0.0);
    assert!((m.number_densities_m3(500e3).unwrap().h_m3 / 8.0e10 - 1.0).abs() < 1e-12);
    // 80-86 km: kinetic T = TM·M/M0 with Table 8's ratio (0.999579 at 86 km)
    let tm86 = m.state(86e3).unwrap().temperature_k / 0.999579;
    assert!((tm86 - 186.946).abs() < 1e-3);
    assert_eq!(molecular_weight_ratio(80e3), 1.0);
    assert_eq!(molecular_weight_ratio(83e3), 0.999870);
    assert!((molecular_weight_ratio(83.25e3) - 0.5 * (0.999870 + 0.999829)).abs() < 1e-15);
}

#[test]
fn val_ussa1976_table_4_base_pressures() {
    // Table 4 base pressures, Pa, as printed (6 figures; poliastro `earth/atmosphere/util.py`
    // transcription, P_b): the chained bases must round to them.
    let printed = [101325.0, 22632.1, 5474.89, 868.019, 110.906, 66.9389, 3.95642];
    let m = UsStandard1976::new();
    let mut s = Stats::new("us1976 Table 4 base pressures (relative)");
    for ((hb, tmb, pb), p) in m.lower_bases().zip(printed) {
        assert!([288.15, 216.65, 228.65, 270.65, 214.65].iter().any(|t| (t - tmb).abs() < 1e-9));
        s.rel(pb, p, hb);
    }
    s.check(5e-6);
    // and 84.852 km' (86 km): 0.37338 Pa
    let p86 = m.state(86e3).unwrap().pressure_pa;
    assert!((p86 - 0.37338).abs() < 0.5e-5, "{p86}");
}

#[test]
fn us1976_range_and_errors() {
    let m = UsStandard1976::new();
    assert!(m.state(-5e3).is_ok() && m.state(1e6).is_ok());
    for z in [-5000.001, 1_000_000.001, f64::NAN, f64::NEG_INFINITY] {
        assert!(m.state(z).is_err(), "{z}");
    }
    assert_eq!(
        m.state(1.2e6).unwrap_err().to_string(),
        "altitude 1200000 m is outside the us1976 atmosphere range [-5000, 1000000] m"
    );
    assert!(m.number_densities_m3(85e3).is_err() && m.number_densities_m3(1e6).is_ok());
    assert_eq!(m.state(f64::NAN).unwrap_err().to_string(), "altitude NaN m is not a finite number (model us1976)");
}

#[test]
fn us1976_dense_scan_is_finite_and_monotonic() {
    // -5 to 1000 km every 97 m: finite, positive, p and rho strictly falling except at the
    // Standard's two steps (86 and 150 km).
    let m = UsStandard1976::new();
    let mut prev = m.state(-5e3).unwrap();
    let mut z = -5e3 + 97.0;
    while z <= 1e6 {
        let s = m.state(z).unwrap();
        for v in [s.temperature_k, s.pressure_pa, s.density_kg_m3, s.speed_of_sound_m_s] {
            assert!(v.is_finite() && v > 0.0, "{z}: {s:?}");
        }
        let crosses = |b: f64| z - 97.0 < b && z >= b;
        if !crosses(86e3) && !crosses(150e3) {
            assert!(s.pressure_pa < prev.pressure_pa && s.density_kg_m3 < prev.density_kg_m3, "{z}");
        }
        prev = s;
        z += 97.0;
    }
}
