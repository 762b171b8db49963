//! Tests of the atmosphere module: US 1962 against its published bases and a computed
//! reference, ARDC 1959 and the exponential model against their defining properties, gas-law
//! completion of user tables, winds, names and errors. USSA-1976 is in `tests_us1976.rs`.

use super::*;

/// A whitespace-separated table with `#` comments and one header line; "nan" = missing.
pub(super) struct Table {
    cols: Vec<String>,
    pub(super) rows: Vec<Vec<f64>>,
}

impl Table {
    pub(super) fn parse(text: &str) -> Self {
        let numeric = |l: &str| l.split_whitespace().all(|v| v.parse::<f64>().is_ok());
        let mut header: Option<Vec<String>> = None;
        let mut last_comment = "";
        let mut rows = Vec::new();
        for line in text.lines().map(str::trim).filter(|l| !l.is_empty()) {
            if let Some(comment) = line.strip_prefix('#') {
                last_comment = comment;
            } else if header.is_none() && !numeric(line) {
                header = Some(line.split_whitespace().map(String::from).collect());
            } else {
                // a table whose header is its last comment line
                header.get_or_insert_with(|| last_comment.split_whitespace().map(String::from).collect());
                rows.push(line.split_whitespace().map(|v| v.parse().unwrap()).collect());
            }
        }
        Self { cols: header.expect("table has a header"), rows }
    }

    /// Index of column `name`.
    pub(super) fn col(&self, name: &str) -> usize {
        self.cols.iter().position(|c| c == name).unwrap_or_else(|| panic!("column {name} missing"))
    }
}

/// Maximum error and where it occurs; printed, and in the panic message on failure.
pub(super) struct Stats {
    name: &'static str,
    max: f64,
    at_m: f64,
    n: usize,
}

impl Stats {
    pub(super) fn new(name: &'static str) -> Self {
        Self { name, max: 0.0, at_m: f64::NAN, n: 0 }
    }

    pub(super) fn add(&mut self, err: f64, at_m: f64) {
        self.n += 1;
        if err.is_nan() || err.abs() > self.max {
            self.max = err.abs();
            self.at_m = at_m;
        }
    }

    pub(super) fn rel(&mut self, value: f64, reference: f64, at_m: f64) {
        self.add(value / reference - 1.0, at_m);
    }

    pub(super) fn check(&self, tol: f64) {
        println!(
            "{}: max |err| {:.3e} at {:.1} m over {} points (tol {:.1e})",
            self.name, self.max, self.at_m, self.n, tol
        );
        assert!(self.n > 0, "{}: no points compared", self.name);
        assert!(
            self.max <= tol,
            "{}: max |err| {:.3e} at {} m over {} points exceeds {:.1e}",
            self.name,
            self.max,
            self.at_m,
            self.n,
            tol
        );
    }
}

const US1962_LAYERS: &str = include_str!("../../../tests/reference/data/atmosphere_us1962_layers.tsv");
const US1962_COMPUTED: &str = include_str!("../../../tests/reference/data/atmosphere_us1962_computed.tsv");

fn us1962_layer_rows() -> Vec<Vec<f64>> {
    US1962_LAYERS
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn val_us1962_published_base_pressures_to_79km() {
    // Published base pressures (mbar, poliastro coesa62.dat as corrected) to ≤ 2e-5:
    // the tables print 5–6 significant digits.
    let m = UsStandard1962::new();
    let rows = us1962_layer_rows();
    let mut p = Stats::new("us1962 base p vs published, 0-79 km'");
    for ((hb, tmb, pb), row) in m.lower_bases().zip(&rows) {
        assert!((hb - row[2] * 1e3).abs() < 1e-9, "Hb {hb}");
        assert!((tmb - row[3]).abs() < 1e-9, "TMb {tmb} vs {}", row[3]);
        // the table's geometric Zb (3 decimals) is r0·Hb/(r0 − Hb)
        let zb = R0_GEOPOTENTIAL_M * hb / (R0_GEOPOTENTIAL_M - hb);
        assert!((zb - row[1] * 1e3).abs() <= 0.5, "Zb {zb} vs {}", row[1]);
        p.rel(pb, row[5] * 100.0, hb);
    }
    p.check(2e-5);
}

#[test]
fn val_us1962_published_base_pressures_90_to_700km() {
    // Above 90 km the published bases run systematically high, 4-7e-5 to 190 km, 1e-4 at
    // 300 km, 5.7e-4 at 700 km (research notes §1; cause not identified), so the tolerances
    // are those documented bounds, not a tuning.
    let m = UsStandard1962::new();
    let rows = us1962_layer_rows();
    let mut low = Stats::new("us1962 base p vs published, 90-300 km");
    let mut high = Stats::new("us1962 base p vs published, 400-700 km");
    for ((zb, tmb, pb), row) in m.upper_bases().zip(&rows[8..]) {
        assert!((zb - row[1] * 1e3).abs() < 1e-9);
        assert!((tmb - row[3]).abs() < 1e-9, "TMb {tmb} vs {}", row[3]);
        let stats = if zb <= 300e3 { &mut low } else { &mut high };
        stats.rel(pb, row[5] * 100.0, zb);
    }
    low.check(1.5e-4);
    high.check(1e-3);
}

#[test]
fn val_us1962_computed_reference() {
    // atmosphere_us1962_computed.tsv: the defining equations evaluated independently (Python,
    // numerical quadrature to 1e-13 above 90 km), printed to 7 significant digits (half a unit
    // ≤ 5e-7 relative) and TM, a to 1e-3.
    let m = UsStandard1962::new();
    let t = Table::parse(US1962_COMPUTED);
    let (cz, ct, cp, cr, ca) = (t.col("Z_km"), t.col("TM_K"), t.col("p_Pa"), t.col("rho_kg_m3"), t.col("a_m_s"));
    let mut sp = Stats::new("us1962 p vs computed");
    let mut sr = Stats::new("us1962 rho vs computed");
    let mut st = Stats::new("us1962 TM vs computed (K)");
    let mut sa = Stats::new("us1962 a vs computed (m/s)");
    for row in &t.rows {
        let z = row[cz] * 1e3;
        let s = m.state(z).unwrap();
        sp.rel(s.pressure_pa, row[cp], z);
        sr.rel(s.density_kg_m3, row[cr], z);
        st.add(s.temperature_k - row[ct], z);
        if row.len() > ca {
            sa.add(s.speed_of_sound_m_s - row[ca], z);
        }
    }
    sp.check(6e-7);
    sr.check(6e-7);
    st.check(5.1e-4);
    sa.check(5.1e-4);
}

#[test]
fn us1962_is_continuous_at_90km_and_layer_bases() {
    let m = UsStandard1962::new();
    for z in [11_019.07, 47_350.0, 79_994.0, 90_000.0, 150_000.0, 600_000.0] {
        let a = m.state(z - 1e-4).unwrap();
        let b = m.state(z + 1e-4).unwrap();
        assert!((a.pressure_pa / b.pressure_pa - 1.0).abs() < 1e-7, "p at {z}");
        assert!((a.temperature_k - b.temperature_k).abs() < 1e-5, "T at {z}");
    }
    // speed of sound continued above 90 km as sqrt(gamma p / rho)
    let s = m.state(300e3).unwrap();
    let a = (GAMMA_AIR * s.pressure_pa / s.density_kg_m3).sqrt();
    assert!((s.speed_of_sound_m_s / a - 1.0).abs() < 1e-12);
}

#[test]
fn us1962_range_is_enforced() {
    let m = UsStandard1962::new();
    assert!(m.state(-5e3).is_ok() && m.state(700e3).is_ok());
    for z in [-5000.001, 700_000.001, f64::NAN, f64::INFINITY] {
        assert!(m.state(z).is_err(), "{z}");
    }
    let e = m.state(701e3).unwrap_err().to_string();
    assert_eq!(e, "altitude 701000 m is outside the us1962 atmosphere range [-5000, 700000] m");
}

/// dp/dZ = −ρ·g with g = g0·(r0/(r0+Z))², by a centred difference over ±1 m.
fn hydrostatic_residual(m: &dyn Atmosphere, z: f64) -> f64 {
    let h = 1.0;
    let lo = m.state(z - h).unwrap();
    let hi = m.state(z + h).unwrap();
    let mid = m.state(z).unwrap();
    let g = G0_M_S2 * (R0_GEOPOTENTIAL_M / (R0_GEOPOTENTIAL_M + z)).powi(2);
    ((hi.pressure_pa - lo.pressure_pa) / (2.0 * h)) / (-mid.density_kg_m3 * g) - 1.0
}

#[test]
fn conv_hydrostatic_balance_of_layered_models() {
    // Conservation law: every standard model is hydrostatic with inverse-square gravity
    // (geopotential layers are the same thing). Centred difference over 1 m: truncation
    // ~(h/H)² ~ 1e-8; tolerance 1e-6.
    let models: [Box<dyn Atmosphere>; 3] =
        [Box::new(UsStandard1962::new()), Box::new(UsStandard1976::new()), Box::new(Ardc1959::new())];
    for m in &models {
        let mut s = Stats::new("hydrostatic residual");
        let top = m.valid_range_m().1.min(86e3);
        let mut z = 500.0;
        while z < top - 1.0 {
            s.add(hydrostatic_residual(m.as_ref(), z), z);
            z += 3_333.0;
        }
        println!("model {}", m.name());
        s.check(1e-6);
    }
    // US 1962 above 90 km too (geometric layers, closed-form integral)
    let m = UsStandard1962::new();
    let mut s = Stats::new("us1962 hydrostatic residual 90-700 km");
    for z in [95e3, 130e3, 200e3, 333e3, 450e3, 650e3] {
        s.add(hydrostatic_residual(&m, z), z);
    }
    s.check(1e-6);
}

#[test]
fn ardc1959_cited_structure_and_sea_level() {
    let m = Ardc1959::new();
    let sl = m.state(0.0).unwrap();
    assert_eq!(sl.temperature_k, 288.16);
    assert_eq!(sl.pressure_pa, 101_325.0);
    assert!((sl.density_kg_m3 - 1.2250).abs() < 1e-12);
    // isothermal layers at the cited temperatures; Z from H by the geopotential relation
    let z_of = |h_km: f64| R0_GEOPOTENTIAL_M * h_km * 1e3 / (R0_GEOPOTENTIAL_M - h_km * 1e3);
    for (h_km, t) in
        [(11.0, 216.66), (18.0, 216.66), (25.0, 216.66), (47.0, 282.66), (53.0, 282.66), (79.0, 165.66), (90.0, 165.66)]
    {
        let s = m.state(z_of(h_km)).unwrap();
        assert!((s.temperature_k - t).abs() < 1e-9, "T({h_km} km') = {}", s.temperature_k);
    }
    // +4 K/km' above 90 km': 225.66 K would be reached at 105 km', beyond the sourced top
    let s = m.state(105e3).unwrap();
    let h = geopotential_m(105e3);
    assert!((s.temperature_k - (165.66 + 4e-3 * (h - 90e3))).abs() < 1e-9);
    assert!((m.gas_constant_j_kg_k() - 287.0429).abs() < 1e-4);
    assert_eq!(Ardc1959::sourced_range_m(), (0.0, 105e3));
    assert_eq!(m.valid_range_m(), Ardc1959::sourced_range_m());
    assert!(matches!(m.state(105_000.1), Err(AtmosphereError::OutOfRange { .. })));
    assert!(matches!(m.state(-1.0), Err(AtmosphereError::OutOfRange { .. })));
}

#[test]
fn exponential_earth_default_is_hydrostatic_and_gas_law_consistent() {
    let m = Exponential::earth();
    let s0 = m.state(0.0).unwrap();
    assert!((s0.pressure_pa / P0_PA - 1.0).abs() < 1e-15);
    assert!((s0.density_kg_m3 - 1.225).abs() < 1e-6);
    assert!((m.scale_height_m - 8434.5).abs() < 0.1);
    // closed form: rho(H) = rho0/e, and dp/dh = -rho g0 exactly (isothermal, H = RT/g0)
    let s = m.state(m.scale_height_m).unwrap();
    assert!((s.density_kg_m3 * std::f64::consts::E / s0.density_kg_m3 - 1.0).abs() < 1e-14);
    for z in [1e3, 30e3, 200e3] {
        let h = 0.5;
        let dp = (m.state(z + h).unwrap().pressure_pa - m.state(z - h).unwrap().pressure_pa) / (2.0 * h);
        let st = m.state(z).unwrap();
        assert!((dp / (-st.density_kg_m3 * G0_M_S2) - 1.0).abs() < 1e-8, "z {z}");
        assert!((st.pressure_pa / (st.density_kg_m3 * R_AIR_J_KG_K * st.temperature_k) - 1.0).abs() < 1e-15);
    }
    assert!(Exponential::new(-1.0, 7e3, 0.0, 250.0).is_err());
    assert!(Exponential::new(1.0, 0.0, 0.0, 250.0).is_err());
    let bad = Exponential { temperature_k: f64::NAN, ..Exponential::earth() };
    assert!(matches!(bad.state(0.0), Err(AtmosphereError::InvalidParameter { parameter: "temperature_k", .. })));
}

#[test]
fn model_by_name_resolves_and_suggests() {
    for (name, expect) in
        [("us1962", "us1962"), (" US1976 ", "us1976"), ("ardc1959", "ardc1959"), ("exponential", "exponential")]
    {
        assert_eq!(model_by_name(name).unwrap().name(), expect);
    }
    let e = model_by_name("us1961").err().unwrap();
    assert_eq!(e, AtmosphereError::UnknownModel { name: "us1961".into(), suggestion: Some("us1962") });
    assert_eq!(
        e.to_string(),
        "unknown atmosphere model 'us1961' (did you mean 'us1962'?); \
         known models: exponential, us1962, us1976, ardc1959"
    );
    let e = model_by_name("ardc59").err().unwrap();
    assert!(e.to_string().contains("did you mean 'ardc1959'"), "{e}");
    let e = model_by_name("expo").err().unwrap();
    assert!(e.to_string().contains("did you mean 'exponential'"), "{e}");
    let e = model_by_name("jacchia71").err().unwrap();
    assert!(matches!(e, AtmosphereError::UnknownModel { suggestion: None, .. }), "{e}");
}

// ---------------------------------------------------------------------------------------------
// Tabulated atmospheres: gas-law completion
// ---------------------------------------------------------------------------------------------

/// A base model that must not be consulted.
struct NoBase;

impl Atmosphere for NoBase {
    fn state(&self, alt_m: f64) -> Result<AtmosphereState, AtmosphereError> {
        Err(AtmosphereError::OutOfRange { model: "nobase", alt_m, min_m: 0.0, max_m: 0.0 })
    }
    fn name(&self) -> &'static str {
        "nobase"
    }
    fn valid_range_m(&self) -> (f64, f64) {
        (-5e3, 100e3)
    }
}

/// Profiles taken from US 1976 for the quantities selected by `mask` (bit 0 T, 1 p, 2 ρ, 3 a).
fn profiles_from_us1976(mask: u8) -> Profiles {
    let f = |pick: fn(&AtmosphereState) -> f64| -> AltitudeFn {
        let m = UsStandard1976::new();
        Box::new(move |z| pick(&m.state(z).unwrap()))
    };
    Profiles {
        temperature_k: (mask & 1 != 0).then(|| f(|s| s.temperature_k)),
        pressure_pa: (mask & 2 != 0).then(|| f(|s| s.pressure_pa)),
        density_kg_m3: (mask & 4 != 0).then(|| f(|s| s.density_kg_m3)),
        speed_of_sound_m_s: (mask & 8 != 0).then(|| f(|s| s.speed_of_sound_m_s)),
    }
}

#[test]
fn tabulated_gas_law_completion_reproduces_a_consistent_atmosphere() {
    // Below 80 km USSA-1976 satisfies p = rho R T and a = sqrt(gamma R T) with R = R*/M0
    // exactly, so any subset of its profiles completed by the gas laws must give it back
    // (rounding only). Subsets that cannot fix T and p take the rest from the base (US 1976
    // again), so every one of the 15 subsets reproduces the state.
    let reference = UsStandard1976::new();
    for mask in 1u8..16 {
        let tab = TabulatedAtmosphere::new(Box::new(UsStandard1976::new()), profiles_from_us1976(mask));
        let mut s = Stats::new("tabulated completion");
        for z in [0.0, 5e3, 11e3, 25e3, 47.5e3, 60e3, 79e3] {
            let a = tab.state(z).unwrap();
            let b = reference.state(z).unwrap();
            s.rel(a.temperature_k, b.temperature_k, z);
            s.rel(a.pressure_pa, b.pressure_pa, z);
            s.rel(a.density_kg_m3, b.density_kg_m3, z);
            s.rel(a.speed_of_sound_m_s, b.speed_of_sound_m_s, z);
        }
        println!("mask {mask:04b}");
        s.check(1e-13);
    }
}

#[test]
fn tabulated_rules_and_when_the_base_is_used() {
    // Analytic profiles: T = 250 K, p = 5e4·exp(−z/7000) Pa, ρ chosen inconsistent on purpose
    // (twice the gas-law value) to show which one each rule uses.
    let r = R_AIR_J_KG_K;
    let t = |_z: f64| 250.0;
    let p = |z: f64| 5e4 * (-z / 7000.0).exp();
    let rho2 = move |z: f64| 2.0 * p(z) / (r * 250.0);
    let a = |_z: f64| (GAMMA_AIR * R_AIR_J_KG_K * 250.0_f64).sqrt();
    let z = 3_000.0;
    let build = |tk: bool, pp: bool, rr: bool, aa: bool| Profiles {
        temperature_k: tk.then(|| Box::new(t) as AltitudeFn),
        pressure_pa: pp.then(|| Box::new(p) as AltitudeFn),
        density_kg_m3: rr.then(|| Box::new(rho2) as AltitudeFn),
        speed_of_sound_m_s: aa.then(|| Box::new(a) as AltitudeFn),
    };
    let close = |x: f64, y: f64| (x / y - 1.0).abs() < 1e-14;
    // complete sets never touch the base
    for (tk, pp, rr, aa) in [
        (true, true, false, false),
        (true, false, true, false),
        (false, true, true, false),
        (false, true, false, true),
        (false, false, true, true),
        (true, true, true, true),
        (true, true, false, true),
        (true, false, true, true),
        (false, true, true, true),
        (true, true, true, false),
    ] {
        let tab = TabulatedAtmosphere::new(Box::new(NoBase), build(tk, pp, rr, aa));
        let s = tab.state(z).unwrap_or_else(|e| panic!("{tk} {pp} {rr} {aa}: {e}"));
        if pp {
            assert!(close(s.pressure_pa, p(z)));
        }
        if rr {
            assert!(close(s.density_kg_m3, rho2(z)));
        }
        if tk || (aa && !(pp && rr)) {
            assert!(close(s.temperature_k, 250.0));
        }
        if pp && rr && !tk {
            // rule 1: T from p and rho (here the inconsistent rho halves it)
            assert!(close(s.temperature_k, 125.0));
        }
        if !aa {
            assert!(close(s.speed_of_sound_m_s, (GAMMA_AIR * r * s.temperature_k).sqrt()));
        }
        if !rr {
            assert!(close(s.density_kg_m3, s.pressure_pa / (r * s.temperature_k)));
        }
        if !pp {
            assert!(close(s.pressure_pa, s.density_kg_m3 * r * s.temperature_k));
        }
    }
    // incomplete sets consult the base: T and a only -> p from the base
    let us76 = UsStandard1976::new();
    let tab = TabulatedAtmosphere::new(Box::new(UsStandard1976::new()), build(true, false, false, true));
    let s = tab.state(z).unwrap();
    let b = us76.state(z).unwrap();
    assert!(close(s.pressure_pa, b.pressure_pa) && close(s.density_kg_m3, b.pressure_pa / (r * 250.0)));
    // p only -> T from the base
    let tab = TabulatedAtmosphere::new(Box::new(UsStandard1976::new()), build(false, true, false, false));
    let s = tab.state(z).unwrap();
    assert!(close(s.temperature_k, b.temperature_k) && close(s.pressure_pa, p(z)));
    // and with NoBase they fail with the base's error
    let tab = TabulatedAtmosphere::new(Box::new(NoBase), build(true, false, false, false));
    assert!(matches!(tab.state(z), Err(AtmosphereError::OutOfRange { model: "nobase", .. })));
}

#[test]
fn tabulated_range_and_bad_values() {
    let complete = || Profiles {
        temperature_k: Some(Box::new(|_| 1000.0)),
        density_kg_m3: Some(Box::new(|z| 1e-12 * (-(z - 700e3) / 80e3).exp())),
        ..Profiles::default()
    };
    // ARDC above its sourced 105 km from user tables: allowed because the tables are complete
    let tab = TabulatedAtmosphere::new(Box::new(Ardc1959::new()), complete()).with_valid_range_m(0.0, 1.0e6).unwrap();
    let s = tab.state(700e3).unwrap();
    assert!((s.pressure_pa / (1e-12 * R_AIR_J_KG_K * 1000.0) - 1.0).abs() < 1e-14);
    assert!(tab.state(1.1e6).is_err());
    // an incomplete set cannot outrun its base
    let only_t = Profiles { temperature_k: Some(Box::new(|_| 1000.0)), ..Profiles::default() };
    let e = TabulatedAtmosphere::new(Box::new(Ardc1959::new()), only_t).with_valid_range_m(0.0, 200e3);
    assert!(matches!(e, Err(AtmosphereError::RangeNeedsBase { .. })));
    assert!(matches!(
        TabulatedAtmosphere::new(Box::new(Ardc1959::new()), complete()).with_valid_range_m(5.0, 5.0),
        Err(AtmosphereError::InvalidRange { .. })
    ));
    // a profile value that is not finite and positive is an error, not a NaN
    let neg = Profiles { pressure_pa: Some(Box::new(|z| 100.0 - z)), ..Profiles::default() };
    let tab = TabulatedAtmosphere::new(Box::new(UsStandard1976::new()), neg);
    assert!(tab.state(50.0).is_ok());
    let e = tab.state(150.0).unwrap_err();
    assert_eq!(e.to_string(), "pressure_pa profile returned -50 at altitude 150 m (must be finite and positive)");
    // gas constants
    let tab =
        TabulatedAtmosphere::new(Box::new(UsStandard1976::new()), complete()).with_gas_constants(188.9, 1.29).unwrap();
    let s = tab.state(1e3).unwrap();
    assert!((s.speed_of_sound_m_s - (1.29f64 * 188.9 * 1000.0).sqrt()).abs() < 1e-12);
    assert!(TabulatedAtmosphere::new(Box::new(UsStandard1976::new()), Profiles::default())
        .with_gas_constants(287.0, 0.9)
        .is_err());
}

// ---------------------------------------------------------------------------------------------
// Winds
// ---------------------------------------------------------------------------------------------

#[test]
fn winds_none_constant_profile_and_direction_convention() {
    assert_eq!(Wind::default().wind_ned_m_s(1e4), [0.0; 3]);
    assert_eq!(Wind::Constant { ned_m_s: [3.0, -4.0, 0.5] }.wind_ned_m_s(7.0), [3.0, -4.0, 0.5]);
    // linear jet profile in east, none north, slight subsidence
    let w = Wind::Profile(WindProfile::new(None, Some(Box::new(|z| 2e-3 * z)), Some(Box::new(|_| 0.1))));
    assert_eq!(w.wind_ned_m_s(10e3), [0.0, 20.0, 0.1]);
    // meteorological "from" direction: from north blows south, from 90 deg blows west
    let speed_dir = |from: f64| {
        WindProfile::from_speed_and_direction(Box::new(|_| 10.0), Box::new(move |_| from)).wind_ned_m_s(0.0)
    };
    let n = speed_dir(0.0);
    assert!((n[0] + 10.0).abs() < 1e-12 && n[1].abs() < 1e-12 && n[2] == 0.0);
    let e = speed_dir(90.0);
    assert!(e[0].abs() < 1e-12 && (e[1] + 10.0).abs() < 1e-12);
    let sw = speed_dir(225.0);
    let c = 10.0 / 2f64.sqrt();
    assert!((sw[0] - c).abs() < 1e-12 && (sw[1] - c).abs() < 1e-12);
    // a non-finite component is caught by the checked accessor
    let bad = Wind::Profile(WindProfile::new(Some(Box::new(|z| 1.0 / z)), None, None));
    assert!(bad.checked_wind_ned_m_s(1.0).is_ok());
    assert!(matches!(
        bad.checked_wind_ned_m_s(0.0),
        Err(AtmosphereError::InvalidWindValue { component: "north_m_s", .. })
    ));
}

#[test]
fn models_are_object_safe_send_and_sync() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Box<dyn Atmosphere>>();
    assert_send_sync::<Wind>();
    assert_send_sync::<TabulatedAtmosphere>();
    for name in MODEL_NAMES {
        let m = model_by_name(name).unwrap();
        let (lo, hi) = m.valid_range_m();
        for z in [lo, 0.5 * (lo + hi), hi] {
            let s = m.state(z).unwrap();
            for v in [s.temperature_k, s.pressure_pa, s.density_kg_m3, s.speed_of_sound_m_s] {
                assert!(v.is_finite() && v > 0.0, "{name} at {z}: {s:?}");
            }
        }
        assert!(matches!(m.state(f64::NAN), Err(AtmosphereError::NonFiniteAltitude { .. })));
    }
}
