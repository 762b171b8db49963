//! `mats env` run as a binary: its CSV checked against the models' independent reference data
//! (the references, their generators and tolerances are those of the model tests in `src/env/`;
//! here they check that the command evaluates the named model and prints every digit), and its
//! errors checked for the numbers and hints they must carry.
//!
//! DE421 tests need de421.bsp: env var `MATS_DE421`, else
//! `/work/scratch/venv/lib/python3.11/site-packages/skyfield_data/data/de421.bsp`
//! (`pip install skyfield-data==7.0.0`); without it they print a message and pass.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const DEFAULT_DE421: &str = "/work/scratch/venv/lib/python3.11/site-packages/skyfield_data/data/de421.bsp";

/// Runs `mats env ARGS`; returns (success, stdout, stderr).
fn mats_env(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mats")).arg("env").args(args).output().expect("mats runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// Runs `mats env ARGS`, which must succeed; returns (comment lines, column names, rows).
fn table(args: &[&str]) -> (Vec<String>, Vec<String>, Vec<Vec<f64>>) {
    let (ok, out, err) = mats_env(args);
    assert!(ok, "mats env {args:?} failed: {err}");
    let comments = out.lines().filter(|l| l.starts_with('#')).map(String::from).collect();
    let mut lines = out.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().expect("header line").split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|x| x.parse().expect("number")).collect()).collect();
    (comments, header, rows)
}

/// Rows of a tab-separated reference file under tests/reference/data, with its column names.
fn reference(name: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/data").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let split = |l: &str| l.split('\t').map(|f| f.trim().to_string()).collect::<Vec<_>>();
    let mut header = Vec::new();
    let mut rows = Vec::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        if let Some(comment) = line.strip_prefix('#') {
            // a commented header line is the only comment with tabs
            if comment.contains('\t') {
                header = split(comment);
            }
        } else if header.is_empty() {
            header = split(line);
        } else {
            rows.push(split(line));
        }
    }
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// Largest value and where it occurred.
#[derive(Default)]
struct Worst {
    value: f64,
    at: String,
}

impl Worst {
    /// Keeps the largest `value`; a NaN counts as infinitely large, so it can never pass.
    fn add(&mut self, value: f64, at: impl std::fmt::Display) {
        let value = if value.is_nan() { f64::INFINITY } else { value };
        if value > self.value || self.at.is_empty() {
            self.value = value;
            self.at = at.to_string();
        }
    }
}

#[test]
fn val_cli_env_us1962_matches_computed_table() {
    // atmosphere_us1962_computed.tsv: the COESA 1962 defining equations evaluated independently
    // in Python, printed to 7 significant digits (≤ 5e-7 relative; 6e-7 allowed) and TM, a to
    // 1e-3 (5.1e-4 allowed), as in the module's val_us1962_computed_reference.
    let (h, rows) = reference("atmosphere_us1962_computed.tsv");
    let (cz, ct, cp, cr, ca) =
        (col(&h, "Z_km"), col(&h, "TM_K"), col(&h, "p_Pa"), col(&h, "rho_kg_m3"), col(&h, "a_m_s"));
    let alts: Vec<String> = rows.iter().map(|r| format!("{}", r[cz].parse::<f64>().expect("z") * 1e3)).collect();
    let (comments, header, out) = table(&["atmosphere", "--model", "us1962", "--alt-m", &alts.join(",")]);
    assert_eq!(header, ["alt_m", "temperature_k", "pressure_pa", "density_kg_m3", "speed_of_sound_m_s"]);
    assert!(comments.iter().any(|c| c.contains("-5000 m to 700000 m")), "{comments:?}");
    assert_eq!(out.len(), rows.len());
    let (mut p, mut rho, mut t, mut a) = (Worst::default(), Worst::default(), Worst::default(), Worst::default());
    for (o, r) in out.iter().zip(&rows) {
        let v = |c: usize| r[c].parse::<f64>().expect("number");
        p.add((o[2] / v(cp) - 1.0).abs(), o[0]);
        rho.add((o[3] / v(cr) - 1.0).abs(), o[0]);
        t.add((o[1] - v(ct)).abs(), o[0]);
        if r.len() > ca && !r[ca].is_empty() {
            a.add((o[4] - v(ca)).abs(), o[0]);
        }
    }
    let report = format!(
        "p rel {:.2e} at {} m, rho rel {:.2e} at {} m, T {:.2e} K at {} m, a {:.2e} m/s at {} m",
        p.value, p.at, rho.value, rho.at, t.value, t.at, a.value, a.at
    );
    println!("{report}");
    assert!(p.value <= 6e-7 && rho.value <= 6e-7 && t.value <= 5.1e-4 && a.value <= 5.1e-4, "{report}");
}

#[test]
fn val_cli_env_us1976_matches_ussa1976_package_below_86km() {
    // atmosphere_us1976.tsv, ussa1976 0.3.4 with the Standard's M0 patched in (`_fixed`
    // columns): exact agreement up to the file's 11 digits (2e-10), as in the module test.
    let (h, rows) = reference("atmosphere_us1976.tsv");
    let (cz, cp, cr) = (col(&h, "z_m"), col(&h, "p_pa_ussa1976_fixed"), col(&h, "rho_kg_m3_ussa1976_fixed"));
    let picked: Vec<&Vec<String>> =
        rows.iter().filter(|r| r[cp] != "nan" && r[cz].parse::<f64>().expect("z") <= 86e3).step_by(7).collect();
    assert!(picked.len() > 20);
    let alts: Vec<&str> = picked.iter().map(|r| r[cz].as_str()).collect();
    let (_, _, out) = table(&["atmosphere", "--model", "us1976", "--alt-m", &alts.join(",")]);
    let (mut p, mut rho) = (Worst::default(), Worst::default());
    for (o, r) in out.iter().zip(&picked) {
        assert_eq!(o[0], r[cz].parse::<f64>().expect("z"));
        p.add((o[2] / r[cp].parse::<f64>().expect("p") - 1.0).abs(), o[0]);
        rho.add((o[3] / r[cr].parse::<f64>().expect("rho") - 1.0).abs(), o[0]);
    }
    let report = format!("p rel {:.2e} at {} m, rho rel {:.2e} at {} m", p.value, p.at, rho.value, rho.at);
    println!("{} altitudes: {report}", picked.len());
    assert!(p.value <= 2e-10 && rho.value <= 2e-10, "{report}");
}

#[test]
fn cli_env_ardc1959_states_its_sourced_range_and_refuses_above_it() {
    let (comments, _, out) = table(&["atmosphere", "--model", "ardc1959", "--alt-m", "0,105000"]);
    let text = comments.join("\n");
    assert!(text.contains("sourced only from 0 to 105 km") && text.contains("0 m to 105000 m"), "{text}");
    // ARDC 1959 sea level T0 = 288.16 K, p0 = 101325 Pa, rho0 = 1.2250 (cited in the model) and
    // 225.66 K at 105 km (the +4 K/km' layer from 165.66 K at 90 km').
    assert_eq!((out[0][1], out[0][2], out[0][3]), (288.16, 101_325.0, 1.225));
    let h105 = 6_356_766.0 * 105e3 / (6_356_766.0 + 105e3);
    assert!((out[1][1] - (165.66 + 4.0 * (h105 / 1e3 - 90.0))).abs() < 1e-9, "{:?}", out[1]);
    let (ok, stdout, err) = mats_env(&["atmosphere", "--model", "ardc1959", "--alt-m", "1000,105000.5"]);
    assert!(!ok && stdout.is_empty(), "no partial table on error");
    assert!(err.contains("altitude 105000.5 m is outside the ardc1959 atmosphere range [0, 105000] m"), "{err}");
}

#[test]
fn cli_env_atmosphere_errors_name_the_problem() {
    let (ok, _, err) = mats_env(&["atmosphere", "--model", "us1967", "--alt-m", "0"]);
    assert!(!ok && err.contains("unknown atmosphere model 'us1967' (did you mean 'us1976'?)"), "{err}");
    let (ok, _, err) = mats_env(&["atmosphere", "--model", "us1976", "--alt-m", "-6000"]);
    assert!(!ok && err.contains("altitude -6000 m is outside the us1976 atmosphere range [-5000, 1000000] m"), "{err}");
    let (ok, _, err) = mats_env(&["atmosphere", "--model", "us1976", "--alt-m", "1e3,abc"]);
    assert!(!ok && err.contains("abc"), "{err}");
}

#[test]
fn val_cli_env_gravity_point_mass_closed_form() {
    let mu = 3.986_004_418e14_f64;
    let points: [[f64; 3]; 3] = [[7.0e6, 0.0, 0.0], [-1.2e6, 6.5e6, -2.25e6], [3.0e7, -4.0e7, 1.0e5]];
    let args: Vec<String> = points.iter().map(|p| format!("{},{},{}", p[0], p[1], p[2])).collect();
    let mut cmd = vec!["gravity", "--model", "point"];
    for a in &args {
        cmd.extend(["--r-m", a.as_str()]);
    }
    let (comments, header, out) = table(&cmd);
    assert_eq!(header, ["x_m", "y_m", "z_m", "ax_m_s2", "ay_m_s2", "az_m_s2", "potential_m2_s2"]);
    assert!(comments.iter().any(|c| c.contains("GM = 3.986004418e14")), "{comments:?}");
    for (o, p) in out.iter().zip(&points) {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        for k in 0..3 {
            let exact = -mu * p[k] / (r * r * r);
            assert!((o[3 + k] - exact).abs() <= 4.0 * f64::EPSILON * mu / (r * r), "{o:?}");
        }
        assert!((o[6] / (mu / r) - 1.0).abs() <= 2.0 * f64::EPSILON, "{o:?}");
    }
}

#[test]
fn val_cli_env_gravity_harmonics_match_mpmath_reference() {
    // gravity_sh.tsv: mpmath evaluation without any Legendre recursion (gen_gravity.py); the
    // module's tolerance is 1e-12 of |a| for the acceleration, 1e-13 for the potential.
    let (h, rows) = reference("gravity_sh.tsv");
    let c = |n: &str| col(&h, n);
    let mut groups: BTreeMap<(String, String, String), Vec<&Vec<String>>> = BTreeMap::new();
    for r in &rows {
        groups.entry((r[c("model")].clone(), r[c("degree")].clone(), r[c("order")].clone())).or_default().push(r);
    }
    let mut checked = 0;
    let mut report = Vec::new();
    for ((model, degree, order), rows) in &groups {
        let mut args: Vec<String> = match model.as_str() {
            "moon_de421" => vec!["--model".into(), "moon_triaxial".into()],
            "synthetic" => continue,
            m => vec!["--model".into(), m.into(), "--degree".into(), degree.clone(), "--order".into(), order.clone()],
        };
        for r in rows {
            args.push("--r-m".into());
            args.push(format!("{},{},{}", r[c("x_m")], r[c("y_m")], r[c("z_m")]));
        }
        let mut cmd = vec!["gravity"];
        cmd.extend(args.iter().map(String::as_str));
        let (_, _, out) = table(&cmd);
        let (mut wa, mut wu) = (Worst::default(), Worst::default());
        for (o, r) in out.iter().zip(rows) {
            let v = |n: &str| r[c(n)].parse::<f64>().expect("number");
            let (ax, ay, az) = (v("ax_m_s2"), v("ay_m_s2"), v("az_m_s2"));
            let da = ((o[3] - ax).powi(2) + (o[4] - ay).powi(2) + (o[5] - az).powi(2)).sqrt();
            let a = (ax * ax + ay * ay + az * az).sqrt();
            wa.add(da / a, format!("{},{},{}", o[0], o[1], o[2]));
            wu.add((o[6] / v("u_m2_s2") - 1.0).abs(), format!("{},{},{}", o[0], o[1], o[2]));
            checked += 1;
        }
        report.push(format!("{model} {degree}x{order}: |da|/|a| {:.2e} at {}, dU/U {:.2e}", wa.value, wa.at, wu.value));
        assert!(wa.value <= 1e-12 && wu.value <= 1e-13, "{}", report.join("\n"));
    }
    println!("{}", report.join("\n"));
    assert!(checked > 150, "only {checked} reference points");
}

#[test]
fn cli_env_gravity_errors_name_the_problem() {
    let r = ["--r-m", "7e6,0,0"];
    let err = |args: &[&str]| {
        let mut a = vec!["gravity"];
        a.extend_from_slice(args);
        a.extend_from_slice(&r);
        let (ok, out, err) = mats_env(&a);
        assert!(!ok && out.is_empty(), "{args:?} should fail");
        err
    };
    assert!(err(&["--model", "egm69"]).contains("unknown gravity model `egm69` (did you mean `egm96`?)"));
    assert!(err(&["--model", "egm96", "--degree", "13"])
        .contains("degree 13 requested but the model has degree 12 at most"));
    assert!(err(&["--model", "eigen6s", "--degree", "4", "--order", "6"]).contains("order 6 is above degree 4"));
    assert!(err(&["--model", "point", "--degree", "3"]).contains("--degree does not apply to gravity model `point`"));
    assert!(err(&["--model", "zonal", "--set", "wgs48"]).contains("did you mean \"wgs84\"?"));
    assert!(err(&["--model", "data/none.gfc"]).contains("--degree"));
    assert!(err(&["--model", "data/none.gfc", "--degree", "4"]).contains("cannot read gravity file data/none.gfc"));
    let (ok, _, e) = mats_env(&["gravity", "--model", "point", "--r-m", "7e6,0"]);
    assert!(!ok && e.contains("three comma-separated numbers"), "{e}");
    let (ok, _, e) = mats_env(&["gravity", "--model", "point", "--r-m", "0,0,0"]);
    assert!(!ok && e.contains("not the body's centre"), "{e}");
}

fn de421() -> Option<PathBuf> {
    let path = std::env::var_os("MATS_DE421").map_or_else(|| PathBuf::from(DEFAULT_DE421), PathBuf::from);
    if path.is_file() {
        Some(path)
    } else {
        eprintln!(
            "skipping: de421.bsp not found at {} (set MATS_DE421 or pip install skyfield-data==7.0.0)",
            path.display()
        );
        None
    }
}

/// `JD <days> TDB` text for TDB seconds past J2000 `et` (whole and half seconds are exact).
fn jd_tdb(et: f64) -> String {
    let days = (et / 86_400.0).floor();
    let frac = (et - days * 86_400.0) / 86_400.0;
    let frac = format!("{frac:.15}");
    format!("JD {}{} TDB", 2_451_545 + days as i64, frac.trim_start_matches('0'))
}

/// The DE421 checkpoint rows: (et, moon_m, sun_m).
fn checkpoints() -> Vec<(f64, [f64; 3], [f64; 3])> {
    let (_, rows) = reference("ephem_de421_geocentric_checkpoints.tsv");
    rows.iter()
        .map(|r| {
            let v: Vec<f64> = r.iter().map(|x| x.parse().expect("number")).collect();
            (v[0], [v[1] * 1e3, v[2] * 1e3, v[3] * 1e3], [v[4] * 1e3, v[5] * 1e3, v[6] * 1e3])
        })
        .collect()
}

fn dist(a: &[f64], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Runs `mats env ephemeris` for `body` at every checkpoint epoch, with extra arguments.
fn ephemeris(body: &str, extra: &[&str]) -> Vec<Vec<f64>> {
    let epochs: Vec<String> = checkpoints().iter().map(|c| jd_tdb(c.0)).collect();
    let mut args = vec!["ephemeris", "--body", body];
    for e in &epochs {
        args.extend(["--epoch", e.as_str()]);
    }
    args.extend_from_slice(extra);
    let (comments, header, out) = table(&args);
    assert_eq!(header, ["tdb_s_past_j2000", "x_m", "y_m", "z_m"], "{comments:?}");
    for (o, c) in out.iter().zip(checkpoints()) {
        assert!((o[0] - c.0).abs() < 1e-5, "epoch {} read back as {}", c.0, o[0]);
    }
    out
}

#[test]
fn val_cli_env_ephemeris_de421_checkpoints() {
    // ephem_de421_geocentric_checkpoints.tsv: jplephem 2.24 on the same de421.bsp, printed to
    // 1 mm; anise reproduced them to < 4 mm (file header). Tolerance 5 mm.
    let Some(spk) = de421() else { return };
    let spk = spk.to_string_lossy().into_owned();
    let moon = ephemeris("moon", &["--spk", &spk]);
    let sun = ephemeris("sun", &["--spk", &spk, "--center", "earth"]);
    let mut worst = Worst::default();
    for ((m, s), c) in moon.iter().zip(&sun).zip(checkpoints()) {
        worst.add(dist(&m[1..], &c.1), format!("moon at et {}", c.0));
        worst.add(dist(&s[1..], &c.2), format!("sun at et {}", c.0));
    }
    println!("spk vs jplephem: max {:.2e} m ({})", worst.value, worst.at);
    assert!(worst.value < 5e-3, "spk vs jplephem: {:.3e} m ({})", worst.value, worst.at);
}

#[test]
fn val_cli_env_ephemeris_analytic_within_documented_accuracy() {
    // The embedded series is documented (AnalyticSunMoon) at Moon max 498 km over 1950-2050 and
    // 304 km at 1910, Sun direction max 0.57'; the module test allows 650 km and 1.2'.
    let moon = ephemeris("moon", &[]);
    let sun = ephemeris("sun", &[]);
    let (mut wm, mut ws) = (Worst::default(), Worst::default());
    for ((m, s), c) in moon.iter().zip(&sun).zip(checkpoints()) {
        wm.add(dist(&m[1..], &c.1), c.0);
        let dot = s[1] * c.2[0] + s[2] * c.2[1] + s[3] * c.2[2];
        let cos = dot / (dist(&s[1..], &[0.0; 3]) * dist(&c.2, &[0.0; 3]));
        ws.add(cos.min(1.0).acos().to_degrees() * 60.0, c.0);
    }
    println!("analytic vs de421: moon max {:.0} m at et {}, sun max {:.3}' at et {}", wm.value, wm.at, ws.value, ws.at);
    assert!(wm.value < 650e3 && ws.value < 1.2, "moon {} m, sun {}'", wm.value, ws.value);
}

#[test]
fn val_cli_env_ephemeris_mean_of_1950_rotations() {
    // J2000 -> B1950 matrices typed from their sources (shared/notes/environment.md §4):
    // FK4 (Murray 1989 eq. 28, B1950 -> J2000, transposed here) and SPICE "B1950" (IAU 1976
    // precession, J2000 -> B1950, from the Picante test of InertialFrames.B1950).
    let fk4_to_j2000 = [
        [0.9999256794956877, -0.0111814832204662, -0.0048590038153592],
        [0.0111814832391717, 0.9999374848933135, -0.0000271625947142],
        [0.0048590037723143, -0.0000271702937440, 0.9999881946023742],
    ];
    let j2000_to_b1950_iau = [
        [0.9999257079523629, 0.011178938126427692, 0.0048590038414544285],
        [-0.011178938137770135, 0.9999375133499887, -2.7157926258510777e-5],
        [-0.00485900381535927, -2.716259471424704e-5, 0.9999881946023742],
    ];
    let j2000 = ephemeris("moon", &[]);
    let fk4 = ephemeris("moon", &["--frame", "mean_of_1950"]);
    let iau = ephemeris("moon", &["--frame", "mean_of_1950", "--b1950", "iau1976"]);
    let (mut w_fk4, mut w_iau) = (Worst::default(), Worst::default());
    for ((j, f), i) in j2000.iter().zip(&fk4).zip(&iau) {
        let r = dist(&j[1..], &[0.0; 3]);
        let want_fk4: Vec<f64> = (0..3).map(|k| (0..3).map(|l| fk4_to_j2000[l][k] * j[1 + l]).sum()).collect();
        let want_iau: Vec<f64> = (0..3).map(|k| (0..3).map(|l| j2000_to_b1950_iau[k][l] * j[1 + l]).sum()).collect();
        w_fk4.add(dist(&f[1..], &[want_fk4[0], want_fk4[1], want_fk4[2]]) / r, j[0]);
        w_iau.add(dist(&i[1..], &[want_iau[0], want_iau[1], want_iau[2]]) / r, j[0]);
    }
    println!("mean_of_1950 fk4: {:.2e} rel, iau1976: {:.2e} rel", w_fk4.value, w_iau.value);
    // FK4: the typed matrix is the source's to 1e-16; IAU 1976: the source equals pmat76 to 2.5e-11.
    assert!(w_fk4.value < 1e-14 && w_iau.value < 5e-11, "fk4 {:e}, iau1976 {:e}", w_fk4.value, w_iau.value);
}

#[test]
fn cli_env_ephemeris_errors_name_the_problem() {
    let e = ["--epoch", "JD 2451545.0 TDB"];
    let run = |args: &[&str]| {
        let mut a = vec!["ephemeris"];
        a.extend_from_slice(args);
        a.extend_from_slice(&e);
        let (ok, out, err) = mats_env(&a);
        assert!(!ok && out.is_empty(), "{args:?} should fail");
        err
    };
    let missing = run(&["--body", "moon", "--spk", "/no/such/dir/de421.bsp"]);
    assert!(missing.contains("spk kernel /no/such/dir/de421.bsp not found"), "{missing}");
    assert!(run(&["--body", "mooon"]).contains("unknown body `mooon` (did you mean `moon`?)"));
    assert!(run(&["--body", "mars"]).contains("needs a jpl spk kernel"));
    assert!(run(&["--body", "moon", "--frame", "b1950"]).contains("possible values: j2000, mean_of_1950"));
    let (ok, _, err) = mats_env(&["ephemeris", "--body", "moon", "--epoch", "2000-01-01"]);
    assert!(!ok && err.contains("has no time scale"), "{err}");
}

#[test]
fn cli_env_alone_lists_models_and_bodies() {
    let (ok, out, err) = mats_env(&[]);
    assert!(ok, "{err}");
    for name in ["us1962", "us1976", "ardc1959", "exponential", "eigen6s", "moon_triaxial", "earth_moon_barycenter"] {
        assert!(out.contains(name), "{name} missing from:\n{out}");
    }
    assert!(out.contains("0 m to 105000 m"), "{out}");
}
