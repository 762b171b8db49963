//! Parsers: ICGEM `.gfc` files and the plain coefficient tables embedded in the binary.
//!
//! ICGEM format (Barthelmes & Förste, "The ICGEM-format", GFZ Potsdam, 2011 and the 2.0 update
//! of 2023): a header of `keyword value` lines ending with `end_of_head` (only lines after an
//! optional `begin_of_head` count), then data lines `gfc n m C S [σC σS]`, `gfct n m C S [σC σS]
//! t0 [t1]`, and time-variable lines `trnd`/`dot`/`acos`/`asin`. Required header keywords:
//! `earth_gravity_constant` (m³/s²), `radius` (m), `max_degree`. `norm` defaults to
//! `fully_normalized`; `unnormalized` is converted on load. Fortran `D` exponents are accepted.
//!
//! Time-variable files: the `gfct` value is kept and `trnd`/`dot`/`acos`/`asin` lines are
//! counted and dropped, so the field is the mean field at t0 (periodic terms average out).
//! pyshtools' `read_icgem_gfc` at its default epoch instead returns G(t0) = gfct + Σ acos
//! (cos 0 = 1), which for EIGEN-6S differs by 7e-11 in C̄20. Several `gfct` intervals for one
//! coefficient (ICGEM 2.0 piecewise fields) are rejected as duplicates.

use super::coefficients::{tri, GravityCoefficients, TideSystem};
use super::error::{GfcErrorKind, GravityError};

fn gfc_error(source_name: &str, line: usize, kind: GfcErrorKind) -> GravityError {
    GravityError::Gfc { source_name: source_name.to_owned(), line, kind }
}

/// Parses a real number, accepting a Fortran `D` exponent (`0.1D-05`).
fn parse_real(text: &str) -> Option<f64> {
    match text.parse::<f64>() {
        Ok(v) => Some(v),
        Err(_) if text.contains(['D', 'd']) => text.replace(['D', 'd'], "E").parse().ok(),
        Err(_) => None,
    }
}

struct Header {
    gm: Option<f64>,
    radius: Option<f64>,
    max_degree: Option<usize>,
    unnormalized: bool,
    tide: TideSystem,
    name: Option<String>,
}

impl Header {
    fn empty() -> Self {
        Self { gm: None, radius: None, max_degree: None, unnormalized: false, tide: TideSystem::Unknown, name: None }
    }
}

fn positive_real(key: &'static str, value: &str) -> Result<f64, GfcErrorKind> {
    match parse_real(value) {
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(GfcErrorKind::BadHeaderValue { key, text: value.to_owned() }),
    }
}

/// Reads one header line into `header`.
fn header_line(header: &mut Header, key: &str, value: &str) -> Result<(), GfcErrorKind> {
    match key {
        "earth_gravity_constant" => header.gm = Some(positive_real("earth_gravity_constant", value)?),
        "radius" => header.radius = Some(positive_real("radius", value)?),
        "max_degree" => {
            header.max_degree = Some(
                value
                    .parse()
                    .map_err(|_| GfcErrorKind::BadHeaderValue { key: "max_degree", text: value.to_owned() })?,
            )
        }
        "norm" => match value.to_ascii_lowercase().as_str() {
            "fully_normalized" | "fully_normalised" => header.unnormalized = false,
            "unnormalized" | "unnormalised" => header.unnormalized = true,
            _ => return Err(GfcErrorKind::UnsupportedNorm { text: value.to_owned() }),
        },
        "tide_system" => header.tide = TideSystem::from_icgem(value),
        "modelname" if !value.is_empty() => header.name = Some(value.to_owned()),
        _ => {}
    }
    Ok(())
}

/// C̄nm from the unnormalised Cnm: C̄ = C·√[(n+m)! / ((2−δm0)(2n+1)(n−m)!)].
fn normalise(value: f64, n: usize, m: usize) -> f64 {
    let k = if m == 0 { 1.0 } else { 2.0 };
    let mut v = value / (k * (2 * n + 1) as f64).sqrt();
    for f in (n - m + 1)..=(n + m) {
        v *= (f as f64).sqrt();
    }
    v
}

fn parse_index(field: &'static str, text: &str) -> Result<usize, GfcErrorKind> {
    text.parse().map_err(|_| GfcErrorKind::BadNumber { field, text: text.to_owned() })
}

fn parse_coefficient(field: &'static str, text: &str) -> Result<f64, GfcErrorKind> {
    match parse_real(text) {
        Some(v) if v.is_finite() => Ok(v),
        _ => Err(GfcErrorKind::BadNumber { field, text: text.to_owned() }),
    }
}

/// Parses ICGEM `.gfc` text; see the module documentation for the accepted format.
pub(crate) fn parse_icgem(
    text: &str,
    source_name: &str,
    keep_degree: Option<usize>,
) -> Result<GravityCoefficients, GravityError> {
    let err = |line: usize, kind| gfc_error(source_name, line, kind);
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let mut head = Vec::new();
    let mut end_line = None;
    for (line_no, line) in lines.by_ref() {
        let mut tokens = line.split_whitespace();
        let Some(key) = tokens.next() else { continue };
        let key = key.to_ascii_lowercase();
        if key == "end_of_head" {
            end_line = Some(line_no);
            break;
        }
        if key == "begin_of_head" {
            head.clear(); // free text before `begin_of_head` is not header
            continue;
        }
        head.push((line_no, key, tokens.next().unwrap_or("")));
    }
    let mut header = Header::empty();
    for (line_no, key, value) in head {
        header_line(&mut header, &key, value).map_err(|kind| err(line_no, kind))?;
    }
    let end_line = end_line.ok_or_else(|| err(text.lines().count(), GfcErrorKind::MissingEndOfHead))?;
    let missing = |key| err(end_line, GfcErrorKind::MissingHeaderKey { key });
    let gm = header.gm.ok_or_else(|| missing("earth_gravity_constant"))?;
    let radius = header.radius.ok_or_else(|| missing("radius"))?;
    let max_degree = header.max_degree.ok_or_else(|| missing("max_degree"))?;
    let kept = keep_degree.map_or(max_degree, |k| k.min(max_degree));
    let name = header.name.unwrap_or_else(|| source_name.to_owned());
    let mut set = GravityCoefficients::new(&name, gm, radius, kept, header.tide)?;
    let mut first_line = vec![0usize; tri(kept, kept) + 1];
    let mut ignored = 0;
    for (line_no, line) in lines {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let Some(keyword) = fields.first() else {
            continue;
        };
        match keyword.to_ascii_lowercase().as_str() {
            "gfc" | "gfct" => {}
            "trnd" | "dot" | "acos" | "asin" => {
                ignored += 1;
                continue;
            }
            other => return Err(err(line_no, GfcErrorKind::UnknownKeyword { keyword: other.to_owned() })),
        }
        if fields.len() < 5 {
            let kind = GfcErrorKind::TooFewFields { found: fields.len(), expected: 5 };
            return Err(err(line_no, kind));
        }
        let n = parse_index("n", fields[1]).map_err(|k| err(line_no, k))?;
        let m = parse_index("m", fields[2]).map_err(|k| err(line_no, k))?;
        if n > max_degree {
            return Err(err(line_no, GfcErrorKind::DegreeAboveMax { n, max_degree }));
        }
        if m > n {
            return Err(err(line_no, GfcErrorKind::OrderAboveDegree { n, m }));
        }
        if n > kept {
            continue;
        }
        let mut c = parse_coefficient("C", fields[3]).map_err(|k| err(line_no, k))?;
        let mut s = parse_coefficient("S", fields[4]).map_err(|k| err(line_no, k))?;
        let slot = &mut first_line[tri(n, m)];
        if *slot != 0 {
            let kind = GfcErrorKind::Duplicate { n, m, first_line: *slot };
            return Err(err(line_no, kind));
        }
        *slot = line_no;
        if header.unnormalized {
            c = normalise(c, n, m);
            s = normalise(s, n, m);
        }
        set.set(n, m, c, s)?;
    }
    set.set_ignored_time_terms(ignored);
    Ok(set)
}

/// Parses an embedded coefficient table: `#` header lines (`# earth_gravity_constant v`,
/// `# radius v`, `# GM = v`, `# R = v`, `# tide_system t`; others are comments), then rows
/// `n m C̄ S̄ [σC σS]`, fully normalised. The degree is the highest n found. `tide` applies when
/// the header does not state a tide system.
pub(crate) fn parse_table(text: &str, name: &str, tide: TideSystem) -> Result<GravityCoefficients, GravityError> {
    let err = |line: usize, kind| gfc_error(name, line, kind);
    let (mut gm, mut radius, mut tide) = (None, None, tide);
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        if let Some(comment) = line.trim_start().strip_prefix('#') {
            let tokens: Vec<&str> = comment.split_whitespace().filter(|t| *t != "=").collect();
            match tokens.as_slice() {
                ["earth_gravity_constant" | "GM", v, ..] => {
                    gm = Some(positive_real("earth_gravity_constant", v).map_err(|k| err(line_no, k))?)
                }
                ["radius" | "R", v, ..] => radius = Some(positive_real("radius", v).map_err(|k| err(line_no, k))?),
                ["tide_system", v, ..] => tide = TideSystem::from_icgem(v),
                _ => {}
            }
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.is_empty() {
            continue;
        }
        if fields.len() < 4 {
            let kind = GfcErrorKind::TooFewFields { found: fields.len(), expected: 4 };
            return Err(err(line_no, kind));
        }
        let n = parse_index("n", fields[0]).map_err(|k| err(line_no, k))?;
        let m = parse_index("m", fields[1]).map_err(|k| err(line_no, k))?;
        if m > n {
            return Err(err(line_no, GfcErrorKind::OrderAboveDegree { n, m }));
        }
        let c = parse_coefficient("C", fields[2]).map_err(|k| err(line_no, k))?;
        let s = parse_coefficient("S", fields[3]).map_err(|k| err(line_no, k))?;
        rows.push((n, m, c, s));
    }
    let last = text.lines().count();
    let missing = |key| err(last, GfcErrorKind::MissingHeaderKey { key });
    let gm = gm.ok_or_else(|| missing("earth_gravity_constant"))?;
    let radius = radius.ok_or_else(|| missing("radius"))?;
    let degree = rows.iter().map(|r| r.0).max().unwrap_or(0);
    let mut set = GravityCoefficients::new(name, gm, radius, degree, tide)?;
    for (n, m, c, s) in rows {
        set.set(n, m, c, s)?;
    }
    Ok(set)
}

#[cfg(test)]
mod tests {
    use super::super::{EmbeddedModel, GfcErrorKind, GravityCoefficients, GravityError, GravityField};
    use super::super::{SphericalHarmonics, TideSystem};

    const HEADER: &str = "radius is free text here: before begin_of_head it is not header\n\
        begin_of_head\n\
        product_type          gravity_field\n\
        modelname             TESTFIELD\n\
        earth_gravity_constant 0.3986004415E+15\n\
        radius                0.6378136300E+07\n\
        max_degree            4\n\
        errors                formal\n\
        norm                  fully_normalized\n\
        tide_system           zero_tide\n\
        key   L    M         C                  S                sigma C      sigma S\n\
        end_of_head ==========================================================\n";

    fn parse(body: &str) -> Result<GravityCoefficients, GravityError> {
        GravityCoefficients::from_gfc_str(&format!("{HEADER}{body}"), "test.gfc", None)
    }

    /// The (line, kind) of a parse error.
    fn gfc_error(result: Result<GravityCoefficients, GravityError>) -> (usize, GfcErrorKind) {
        match result {
            Err(GravityError::Gfc { line, kind, .. }) => (line, kind),
            other => panic!("expected a gfc error, got {other:?}"),
        }
    }

    #[test]
    fn parses_gfc_gfct_and_drops_time_terms() {
        let set = parse(
            "gfc   0    0  1.000000000000E+00  0.0 0.0 0.0\n\
             \n\
             gfct  2    0 -0.484165371736D-03  0.000000000000E+00  3.5E-11  0.0 20050101.0000\n\
             trnd  2    0  1.16e-11  0.0 1e-13 0.0\n\
             acos  2    0  1.0e-11  0.0 1e-13 0.0 1.0\n\
             asin  2    0  1.0e-11  0.0 1e-13 0.0 1.0\n\
             gfc   2    2  0.243914352398E-05 -0.140016683654E-05\r\n\
             gfc   4    3  1.5e-7 -2.5e-7\n",
        )
        .expect("valid file");
        assert_eq!(set.name(), "TESTFIELD");
        assert_eq!((set.mu_m3_s2(), set.reference_radius_m()), (3.986004415e14, 6378136.3));
        assert_eq!((set.max_degree(), set.tide_system()), (4, TideSystem::ZeroTide));
        assert_eq!(set.c_bar(2, 0), Some(-0.484165371736e-3));
        assert_eq!((set.c_bar(2, 2), set.s_bar(2, 2)), (Some(0.243914352398e-5), Some(-0.140016683654e-5)));
        assert_eq!((set.c_bar(4, 3), set.s_bar(4, 3)), (Some(1.5e-7), Some(-2.5e-7)));
        assert_eq!((set.c_bar(3, 1), set.c_bar(5, 0)), (Some(0.0), None));
        assert_eq!(set.ignored_time_terms(), 3);
    }

    #[test]
    fn keeps_only_requested_degree() {
        let text = format!("{HEADER}gfc 2 0 -4.8e-4 0\ngfc 4 4 1e-7 2e-7\n");
        let set = GravityCoefficients::from_gfc_str(&text, "t", Some(2)).expect("valid");
        assert_eq!((set.max_degree(), set.c_bar(2, 0), set.c_bar(4, 4)), (2, Some(-4.8e-4), None));
        let err = SphericalHarmonics::new(&set, 3, 0).unwrap_err().to_string();
        assert_eq!(err, "gravity model TESTFIELD: degree 3 requested but the model has degree 2 at most");
    }

    #[test]
    fn unnormalized_coefficients_are_normalised() {
        let text = HEADER.replace("fully_normalized", "unnormalized");
        // Unnormalised C20 = −J2, C22: C̄20 = C20/√5, C̄22 = C22·√(4!/(2·5)).
        let body = "gfc 2 0 -1.082626683553E-03 0\ngfc 2 2 1.574460e-6 -9.038e-7\n";
        let set = GravityCoefficients::from_gfc_str(&format!("{text}{body}"), "t", None).expect("valid");
        let c20 = set.c_bar(2, 0).expect("present");
        assert!((c20 + 1.082626683553e-3 / 5.0_f64.sqrt()).abs() < 1e-18);
        assert!((set.j(2).expect("present") - 1.082626683553e-3).abs() < 1e-18);
        let c22 = set.c_bar(2, 2).expect("present");
        assert!((c22 - 1.574460e-6 * 2.4_f64.sqrt()).abs() < 1e-20);
    }

    #[test]
    fn gfc_file_roundtrip_matches_embedded_egm96() {
        let embedded = GravityCoefficients::embedded(EmbeddedModel::Egm96).expect("embedded");
        let mut text = String::from(
            "begin_of_head\nmodelname EGM96\nearth_gravity_constant 3.986004415e14\nradius 6378136.3\n\
             max_degree 12\nnorm fully_normalized\ntide_system tide_free\nend_of_head\n",
        );
        for n in 0..=12 {
            for m in 0..=n {
                let (c, s) = (embedded.c_bar(n, m).expect("in range"), embedded.s_bar(n, m).expect("in range"));
                text.push_str(&format!("gfc {n} {m} {c:e} {s:e} 0 0\n"));
            }
        }
        let path = std::env::temp_dir().join(format!("mats_gravity_test_{}.gfc", std::process::id()));
        std::fs::write(&path, text).expect("temp dir writable");
        let from_file = SphericalHarmonics::from_gfc_file(&path, 12, 12);
        std::fs::remove_file(&path).expect("just written");
        let from_file = from_file.expect("valid file");
        assert_eq!(from_file.coefficients().tide_system(), TideSystem::TideFree);
        let embedded = SphericalHarmonics::egm96(12, 12).expect("embedded");
        let r = nalgebra::Vector3::new(-4.1e6, 3.3e6, 4.7e6);
        assert_eq!(from_file.acceleration(&r), embedded.acceleration(&r));
        let missing = std::env::temp_dir().join("mats_gravity_no_such_file.gfc");
        let err = SphericalHarmonics::from_gfc_file(&missing, 2, 2).unwrap_err().to_string();
        assert!(err.starts_with("cannot read gravity file") && err.contains("no_such_file"), "{err}");
    }

    #[test]
    fn errors_carry_line_numbers() {
        // The header is 12 lines, so the first data line is line 13.
        assert_eq!(
            gfc_error(parse("gfc 2 0 -4.8e-4 0\ngfc 3 1 1e-6 x2\n")),
            (14, GfcErrorKind::BadNumber { field: "S", text: "x2".into() })
        );
        assert_eq!(gfc_error(parse("gfx 2 0 1 0\n")), (13, GfcErrorKind::UnknownKeyword { keyword: "gfx".into() }));
        assert_eq!(gfc_error(parse("gfc 2 3 1 0\n")), (13, GfcErrorKind::OrderAboveDegree { n: 2, m: 3 }));
        assert_eq!(gfc_error(parse("gfc 5 0 1 0\n")), (13, GfcErrorKind::DegreeAboveMax { n: 5, max_degree: 4 }));
        assert_eq!(gfc_error(parse("gfc 2 0 1\n")), (13, GfcErrorKind::TooFewFields { found: 4, expected: 5 }));
        assert_eq!(
            gfc_error(parse("gfc 2 1 1 0\n\ngfct 2 1 1 0 0 0 20050101\n")),
            (15, GfcErrorKind::Duplicate { n: 2, m: 1, first_line: 13 })
        );
        let no_radius = HEADER.replace("radius                0.6378136300E+07\n", "");
        let result = GravityCoefficients::from_gfc_str(&no_radius, "t", None);
        assert_eq!(gfc_error(result), (11, GfcErrorKind::MissingHeaderKey { key: "radius" }));
        let no_end = HEADER.replace("end_of_head", "end_of_header");
        assert_eq!(gfc_error(GravityCoefficients::from_gfc_str(&no_end, "t", None)).1, GfcErrorKind::MissingEndOfHead);
        let bad_norm = HEADER.replace("fully_normalized", "semi");
        let result = GravityCoefficients::from_gfc_str(&bad_norm, "t", None);
        assert_eq!(gfc_error(result), (9, GfcErrorKind::UnsupportedNorm { text: "semi".into() }));
        let bad_gm = HEADER.replace("0.3986004415E+15", "-1.0");
        let result = GravityCoefficients::from_gfc_str(&bad_gm, "t", None);
        let kind = GfcErrorKind::BadHeaderValue { key: "earth_gravity_constant", text: "-1.0".into() };
        assert_eq!(gfc_error(result), (5, kind));
        let message = parse("gfc 2 3 1 0\n").unwrap_err().to_string();
        assert_eq!(message, "gravity file test.gfc, line 13: order 3 above degree 2");
    }

    #[test]
    fn embedded_tables_parse_with_their_constants() {
        for (model, r_ref, tide) in [
            (EmbeddedModel::Egm96, 6378136.3, TideSystem::TideFree),
            (EmbeddedModel::Jgm3, 6378136.3, TideSystem::Unknown),
            (EmbeddedModel::Eigen6s, 6378136.46, TideSystem::TideFree),
        ] {
            let set = GravityCoefficients::embedded(model).expect("embedded tables are valid");
            assert_eq!((set.mu_m3_s2(), set.reference_radius_m()), (3.986004415e14, r_ref));
            assert_eq!((set.max_degree(), set.tide_system(), set.c_bar(0, 0)), (12, tide, Some(1.0)));
        }
    }
}
