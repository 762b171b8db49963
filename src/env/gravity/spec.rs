//! Serde-able description of a gravity field, resolved once into a `Box<dyn GravityField>`.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::coefficients::EmbeddedModel;
use super::error::GravityError;
use super::harmonics::SphericalHarmonics;
use super::moon::MoonTriaxial;
use super::zonal::{Zonal, ZonalSet};
use super::{GravityField, PointMass};

/// A gravity field as written in a deck (tagged by `type`):
///
/// ```toml
/// gravity = { type = "point", mu_m3_s2 = 3.986004415e14 }
/// gravity = { type = "zonal", set = "egm96" }                       # wgs84 | egm96 | jgm3
/// gravity = { type = "zonal", mu_m3_s2 = 3.986e14, r_ref_m = 6378137.0, j2 = 1.0826e-3 }
/// gravity = { type = "harmonics", model = "egm96", degree = 12, order = 12 }
/// gravity = { type = "harmonics", model = "data/GGM05C.gfc", degree = 70 }  # order = degree
/// gravity = { type = "moon_triaxial" }                              # DE421 C20, C22
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum GravitySpec {
    /// Point mass of `mu_m3_s2` (m³/s²).
    Point {
        /// GM (m³/s²).
        mu_m3_s2: f64,
    },
    /// Closed-form zonal J2–J4: a named `set`, optionally with some values overridden, or all
    /// values given (`mu_m3_s2`, `r_ref_m`, `j2` required; `j3`, `j4` default to 0).
    Zonal {
        /// `wgs84`, `egm96` or `jgm3`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        set: Option<String>,
        /// GM (m³/s²).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        mu_m3_s2: Option<f64>,
        /// Reference radius (m).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        r_ref_m: Option<f64>,
        /// Unnormalised J2.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        j2: Option<f64>,
        /// Unnormalised J3.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        j3: Option<f64>,
        /// Unnormalised J4.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        j4: Option<f64>,
    },
    /// Spherical harmonics: an embedded `model` (`egm96`, `jgm3`, `eigen6s`; degree ≤ 12) or a
    /// path to an ICGEM `.gfc` file (any name containing `/` or `\` or ending in `.gfc`).
    Harmonics {
        /// Model name or file path.
        model: String,
        /// Truncation degree.
        degree: usize,
        /// Truncation order (≤ degree); defaults to the degree.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        order: Option<usize>,
    },
    /// The DE421 triaxial Moon (point mass + C20 + C22, lunar principal-axis frame).
    MoonTriaxial,
}

impl GravitySpec {
    /// Builds the field; relative `.gfc` paths are taken relative to the working directory.
    pub fn build(&self) -> Result<Box<dyn GravityField>, GravityError> {
        self.build_inner(None)
    }

    /// Builds the field; relative `.gfc` paths are taken relative to `base_dir` (e.g. the
    /// deck's folder).
    pub fn build_relative_to(&self, base_dir: &Path) -> Result<Box<dyn GravityField>, GravityError> {
        self.build_inner(Some(base_dir))
    }

    fn build_inner(&self, base_dir: Option<&Path>) -> Result<Box<dyn GravityField>, GravityError> {
        Ok(match self {
            Self::Point { mu_m3_s2 } => Box::new(PointMass::new(*mu_m3_s2)?),
            Self::Zonal { set, mu_m3_s2, r_ref_m, j2, j3, j4 } => {
                let (mu, r_ref, j) = match set {
                    Some(name) => {
                        let (mu, r, j) = ZonalSet::from_name(name)?.constants();
                        (
                            mu_m3_s2.unwrap_or(mu),
                            r_ref_m.unwrap_or(r),
                            [j2.unwrap_or(j[0]), j3.unwrap_or(j[1]), j4.unwrap_or(j[2])],
                        )
                    }
                    None => {
                        let need = |v: &Option<f64>, field| v.ok_or(GravityError::MissingZonalValue { field });
                        (
                            need(mu_m3_s2, "mu_m3_s2")?,
                            need(r_ref_m, "r_ref_m")?,
                            [need(j2, "j2")?, j3.unwrap_or(0.0), j4.unwrap_or(0.0)],
                        )
                    }
                };
                Box::new(Zonal::new(mu, r_ref, j)?)
            }
            Self::Harmonics { model, degree, order } => {
                Box::new(harmonics(model, *degree, order.unwrap_or(*degree), base_dir)?)
            }
            Self::MoonTriaxial => Box::new(MoonTriaxial::de421()),
        })
    }
}

/// Whether a harmonics model name is a file path rather than an embedded model's name.
fn is_path(name: &str) -> bool {
    name.contains(['/', '\\']) || name.to_ascii_lowercase().ends_with(".gfc")
}

fn harmonics(
    name: &str,
    degree: usize,
    order: usize,
    base_dir: Option<&Path>,
) -> Result<SphericalHarmonics, GravityError> {
    if is_path(name) {
        let path = Path::new(name);
        match base_dir {
            Some(base) if path.is_relative() => SphericalHarmonics::from_gfc_file(&base.join(path), degree, order),
            _ => SphericalHarmonics::from_gfc_file(path, degree, order),
        }
    } else {
        SphericalHarmonics::embedded(EmbeddedModel::from_name(name)?, degree, order)
    }
}

/// Spherical harmonics by name: `egm96`, `jgm3`, `eigen6s` (embedded, degree ≤ 12,
/// case-insensitive) or a path to an ICGEM `.gfc` file (relative to the working directory),
/// truncated to `degree` and `order` ≤ `degree`. Unknown names get a did-you-mean suggestion.
pub fn model_by_name(name: &str, degree: usize, order: usize) -> Result<SphericalHarmonics, GravityError> {
    harmonics(name, degree, order, None)
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;

    fn spec(toml_text: &str) -> GravitySpec {
        #[derive(Deserialize)]
        struct Deck {
            gravity: GravitySpec,
        }
        toml::from_str::<Deck>(toml_text).expect("valid deck").gravity
    }

    #[test]
    fn specs_build_the_named_fields() {
        let r = Vector3::new(6.9e6, -1.2e6, 2.1e6);
        let cases: [(&str, Box<dyn GravityField>); 6] = [
            (
                r#"gravity = { type = "point", mu_m3_s2 = 3.986004415e14 }"#,
                Box::new(PointMass::new(3.986004415e14).expect("valid")),
            ),
            (r#"gravity = { type = "zonal", set = "WGS84" }"#, Box::new(Zonal::wgs84())),
            (
                r#"gravity = { type = "zonal", mu_m3_s2 = 3.986004415e14, r_ref_m = 6378136.3, j2 = 1.08e-3 }"#,
                Box::new(Zonal::new(3.986004415e14, 6378136.3, [1.08e-3, 0.0, 0.0]).expect("valid")),
            ),
            (
                r#"gravity = { type = "harmonics", model = "eigen6s", degree = 8, order = 3 }"#,
                Box::new(SphericalHarmonics::eigen6s(8, 3).expect("embedded")),
            ),
            (
                r#"gravity = { type = "harmonics", model = "jgm3", degree = 6 }"#,
                Box::new(SphericalHarmonics::jgm3(6, 6).expect("embedded")),
            ),
            (r#"gravity = { type = "moon_triaxial" }"#, Box::new(MoonTriaxial::de421())),
        ];
        for (text, expected) in cases {
            let built = spec(text).build().expect("valid spec");
            assert_eq!(built.acceleration(&r), expected.acceleration(&r), "{text}");
            assert_eq!(built.reference_radius_m(), expected.reference_radius_m(), "{text}");
        }
        // A named set with one value overridden.
        let built = spec(r#"gravity = { type = "zonal", set = "egm96", j3 = 0.0 }"#).build().expect("valid");
        let expected =
            Zonal::new(3.986004415e14, 6378136.3, [1.082626683553e-3, 0.0, -1.619621591367e-6]).expect("valid");
        assert_eq!(built.acceleration(&r), expected.acceleration(&r));
    }

    #[test]
    fn spec_serde_roundtrip() {
        let original = GravitySpec::Harmonics { model: "egm96".into(), degree: 12, order: Some(4) };
        let json = serde_json::to_string(&original).expect("serialisable");
        assert_eq!(json, r#"{"type":"harmonics","model":"egm96","degree":12,"order":4}"#);
        assert_eq!(serde_json::from_str::<GravitySpec>(&json).expect("valid"), original);
    }

    #[test]
    fn spec_errors_name_the_problem() {
        let err = |text: &str| spec(text).build().err().expect("an error").to_string();
        assert_eq!(
            err(r#"gravity = { type = "harmonics", model = "EGM69", degree = 4 }"#),
            "unknown gravity model \"EGM69\" (did you mean \"egm96\"?); known: egm96, jgm3, eigen6s, or a path to an ICGEM .gfc file"
        );
        assert_eq!(
            err(r#"gravity = { type = "harmonics", model = "egm96", degree = 20 }"#),
            "gravity model EGM96: degree 20 requested but the model has degree 12 at most"
        );
        assert_eq!(
            err(r#"gravity = { type = "harmonics", model = "egm96", degree = 4, order = 6 }"#),
            "gravity model EGM96: order 6 is above degree 4"
        );
        assert_eq!(
            err(r#"gravity = { type = "zonal", set = "wgs48" }"#),
            "unknown zonal constant set \"wgs48\" (did you mean \"wgs84\"?); known: wgs84, egm96, jgm3"
        );
        assert_eq!(
            err(r#"gravity = { type = "zonal", mu_m3_s2 = 3.9e14, j2 = 1e-3 }"#),
            "zonal gravity without a named set needs r_ref_m"
        );
        assert_eq!(
            err(r#"gravity = { type = "point", mu_m3_s2 = 0.0 }"#),
            "gravity parameter mu_m3_s2 = 0e0 is invalid: must be positive and finite"
        );
        assert!(err(r#"gravity = { type = "harmonics", model = "xyz", degree = 2 }"#).contains("\"xyz\"; known"));
        let unknown_field = toml::from_str::<toml::Value>(
            r#"type = "point"
mu_m3_s2 = 1.0
radius = 2.0"#,
        )
        .expect("valid toml")
        .try_into::<GravitySpec>();
        assert!(unknown_field.unwrap_err().to_string().contains("unknown field `radius`"));
    }

    #[test]
    fn relative_gfc_paths_resolve_against_base_dir() {
        let dir = std::env::temp_dir().join(format!("mats_gravity_spec_{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir writable");
        let text = "begin_of_head\nearth_gravity_constant 3.986004415e14\nradius 6378136.3\nmax_degree 2\n\
                    end_of_head\ngfc 0 0 1 0\ngfc 2 0 -4.84165371736e-4 0\n";
        std::fs::write(dir.join("small.gfc"), text).expect("temp dir writable");
        let spec = spec(r#"gravity = { type = "harmonics", model = "small.gfc", degree = 2, order = 0 }"#);
        let built = spec.build_relative_to(&dir);
        std::fs::remove_dir_all(&dir).expect("just created");
        let r = Vector3::new(7.0e6, 1.0e5, -3.0e6);
        let expected = SphericalHarmonics::egm96(2, 0).expect("embedded").acceleration(&r);
        assert_eq!(built.expect("file exists").acceleration(&r), expected);
        assert!(model_by_name("no/such/dir/x.gfc", 2, 2).is_err());
        assert_eq!(model_by_name("JGM-3", 3, 1).expect("embedded").order(), 1);
    }
}
