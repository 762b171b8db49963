//! Radiation tests: closed-form magnitudes and shadow fractions, and an independent numerical
//! integration of the disk overlap.

use nalgebra::Vector3;

use super::*;

const R_EARTH_M: f64 = 6_378_137.0;
const R_MOON_M: f64 = 1_737_400.0;

fn earth() -> [Occulter; 1] {
    [Occulter { center_m: Vector3::zeros(), radius_m: R_EARTH_M }]
}

fn geom(r_sat_m: Vector3<f64>, occulters: &[Occulter]) -> SrpGeometry<'_> {
    SrpGeometry { r_sat_m, r_sun_m: Vector3::new(AU_M, 0.0, 0.0), v_sat_rel_sun_m_s: Vector3::zeros(), occulters }
}

/// Visible fraction of the disk (radius a at the origin) past a disk of radius b at (c, 0), by
/// counting cell centres of an n × n grid over the first disk: independent of the lens formula.
fn grid_fraction(a: f64, b: f64, c: f64, n: usize) -> f64 {
    let h = 2.0 * a / n as f64;
    let (mut inside, mut visible) = (0usize, 0usize);
    for i in 0..n {
        let x = -a + (i as f64 + 0.5) * h;
        for j in 0..n {
            let y = -a + (j as f64 + 0.5) * h;
            if x * x + y * y <= a * a {
                inside += 1;
                if (x - c).powi(2) + y * y > b * b {
                    visible += 1;
                }
            }
        }
    }
    visible as f64 / inside as f64
}

#[test]
fn val_mg_srp_magnitude_and_direction_at_1au() {
    // At exactly 1 AU from the Sun in full sunlight |a| = P Cr A / m [M&G eq. 3.75].
    let srp = SolarRadiation::new(1.3, 10.0).unwrap();
    let g = SrpGeometry {
        r_sat_m: Vector3::zeros(),
        r_sun_m: Vector3::new(0.0, AU_M, 0.0),
        v_sat_rel_sun_m_s: Vector3::zeros(),
        occulters: &[],
    };
    let out = srp.acceleration(&g, 1000.0).unwrap();
    let expected = 4.56e-6 * 1.3 * 10.0 / 1000.0;
    assert!((out.accel_m_s2.norm() - expected).abs() < 1e-22, "{}", out.accel_m_s2.norm());
    assert!((out.accel_m_s2.normalize() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
    assert_eq!(out.nu, 1.0);
    // Inverse square: twice as far, a quarter.
    let g2 = SrpGeometry { r_sun_m: Vector3::new(0.0, 2.0 * AU_M, 0.0), ..g };
    let a2 = srp.acceleration(&g2, 1000.0).unwrap().accel_m_s2.norm();
    assert!((a2 / expected - 0.25).abs() < 1e-14);
}

#[test]
fn val_shadow_full_sun_and_umbra_leo() {
    for model in [ShadowModel::Cylindrical, ShadowModel::Conical] {
        let srp = SolarRadiation { shadow: model, ..SolarRadiation::new(1.0, 1.0).unwrap() };
        let occ = earth();
        // Sunward side of the Earth, and over a pole.
        assert_eq!(srp.sunlit_fraction(&geom(Vector3::new(7.0e6, 0.0, 0.0), &occ)), 1.0);
        assert_eq!(srp.sunlit_fraction(&geom(Vector3::new(0.0, 0.0, 7.0e6), &occ)), 1.0);
        // Directly behind the Earth at LEO height: umbra.
        assert_eq!(srp.sunlit_fraction(&geom(Vector3::new(-7.0e6, 0.0, 0.0), &occ)), 0.0);
        let out = srp.acceleration(&geom(Vector3::new(-7.0e6, 0.0, 0.0), &occ), 100.0).unwrap();
        assert_eq!(out.accel_m_s2, Vector3::zeros());
    }
    let none = SolarRadiation { shadow: ShadowModel::None, ..SolarRadiation::new(1.0, 1.0).unwrap() };
    assert_eq!(none.sunlit_fraction(&geom(Vector3::new(-7.0e6, 0.0, 0.0), &earth())), 1.0);
}

#[test]
fn val_closed_form_disk_fractions() {
    // Equal disks whose centres are one radius apart: the lens is 2a²(π/3) − a²√3/2, so the
    // visible fraction is 1/3 + √3/(2π).
    let exact = 1.0 / 3.0 + 3f64.sqrt() / (2.0 * std::f64::consts::PI);
    assert!((disk_visible_fraction(1e-3, 1e-3, 1e-3) - exact).abs() < 1e-12);
    // Annular: 1 − b²/a².
    assert!((disk_visible_fraction(5e-3, 3e-3, 1e-3) - (1.0 - 0.36)).abs() < 1e-15);
    // Total when the occulter covers the Sun; full when clear; continuous at the contacts.
    assert_eq!(disk_visible_fraction(4.6e-3, 1.1, 0.5), 0.0);
    assert_eq!(disk_visible_fraction(4.6e-3, 1.1, 1.2), 1.0);
    let (a, b) = (4.6e-3, 1.1);
    assert!(disk_visible_fraction(a, b, a + b - 1e-12) > 1.0 - 1e-6);
    assert!(disk_visible_fraction(a, b, b - a + 1e-12) < 1e-6);
}

#[test]
fn val_lens_formula_against_grid_integration() {
    let mut worst = 0.0_f64;
    for (a, b, c) in
        [(1.0, 1.0, 1.0), (1.0, 0.6, 0.9), (1.0, 3.0, 2.5), (1.0, 50.0, 50.2), (1.0, 0.3, 1.1), (1.0, 2.0, 1.5)]
    {
        let f = disk_visible_fraction(a, b, c);
        let g = grid_fraction(a, b, c, 1500);
        worst = worst.max((f - g).abs());
        // Grid of 1500² cells: counting error ~ perimeter × cell / area ≈ 1e-3.
        assert!((f - g).abs() < 2e-3, "a {a} b {b} c {c}: lens {f} vs grid {g}");
    }
    eprintln!("lens formula vs grid: max difference {worst:.1e}");
}

#[test]
fn val_half_occulted_at_the_limb() {
    // Find the point on y (x = −7000 km) where the Sun's centre sits exactly on the Earth's limb;
    // there, with the Sun's disk 250 times smaller than the Earth's, half of it is hidden.
    let occ = earth();
    let srp = SolarRadiation::new(1.0, 1.0).unwrap();
    let limb_excess = |y: f64| {
        let p = Vector3::new(-7.0e6, y, 0.0);
        let to_sun = Vector3::new(AU_M, 0.0, 0.0) - p;
        // Distance from the Earth's centre to the line of sight, minus the radius.
        p.cross(&to_sun.normalize()).norm() - R_EARTH_M
    };
    let (mut lo, mut hi) = (6.0e6, 7.0e6);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if limb_excess(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let nu = srp.sunlit_fraction(&geom(Vector3::new(-7.0e6, lo, 0.0), &occ));
    // The limb's curvature over the Sun's disk shifts the fraction by O(a/b) ≈ 4e-3.
    assert!((nu - 0.5).abs() < 5e-3, "nu at the limb {nu}");
    // Cylindrical: the same point is lit (its shadow edge is at y = R_E, inside the penumbra).
    let cyl = SolarRadiation { shadow: ShadowModel::Cylindrical, ..srp };
    assert_eq!(cyl.sunlit_fraction(&geom(Vector3::new(-7.0e6, lo, 0.0), &occ)), 1.0);
    // Conical and cylindrical agree away from the penumbra.
    for y in [3.0e6, 9.0e6] {
        let g = geom(Vector3::new(-7.0e6, y, 0.0), &occ);
        assert_eq!(srp.sunlit_fraction(&g), cyl.sunlit_fraction(&g));
    }
}

#[test]
fn val_lunar_annular_eclipse_beyond_umbra() {
    // The Moon at full-moon position, 380 000 km from the Earth on the night side; behind it,
    // 500 000 km from it along the Sun–Moon line, past the umbra's tip (≈ 374 000 km), so
    // annular: ν = 1 − b²/a² with a, b the apparent radii.
    let moon_center = Vector3::new(-3.8e8, 0.0, 0.0);
    let occ = [Occulter { center_m: moon_center, radius_m: R_MOON_M }];
    let sat = moon_center - Vector3::new(5.0e8, 0.0, 0.0);
    let srp = SolarRadiation::new(1.0, 1.0).unwrap();
    let nu = srp.sunlit_fraction(&geom(sat, &occ));
    let a = (R_SUN_M / (AU_M - sat.x)).asin();
    let b = (R_MOON_M / 5.0e8).asin();
    assert!(b < a && nu > 0.0 && nu < 1.0, "{nu}");
    assert!((nu - (1.0 - b * b / (a * a))).abs() < 1e-12, "{nu}");
    // 100 000 km behind the Moon: inside the umbra.
    let sat = moon_center - Vector3::new(1.0e8, 0.0, 0.0);
    assert_eq!(srp.sunlit_fraction(&geom(sat, &occ)), 0.0);
    // Earth and Moon shadows multiply.
    let both = [occ[0], earth()[0]];
    assert_eq!(srp.sunlit_fraction(&geom(Vector3::new(-7.0e6, 0.0, 0.0), &both)), 0.0);
}

#[test]
fn val_poynting_robertson_direction_and_size() {
    // Burns, Lamy & Soter 1979 eq. 5: the extra term is −(F/c)(ṙ ŝ + v). On a circular
    // heliocentric orbit (ṙ = 0) it is a drag antiparallel to v of size (v/c)·|a_srp|.
    let srp = SolarRadiation::new(1.5, 4.0).unwrap();
    let pr = SolarRadiation { poynting_robertson: true, ..srp };
    let v = Vector3::new(0.0, 29_784.7, 0.0);
    let g = SrpGeometry {
        r_sat_m: Vector3::new(AU_M, 0.0, 0.0),
        r_sun_m: Vector3::zeros(),
        v_sat_rel_sun_m_s: v,
        occulters: &[],
    };
    let a0 = srp.acceleration(&g, 500.0).unwrap().accel_m_s2;
    let a1 = pr.acceleration(&g, 500.0).unwrap().accel_m_s2;
    let d = a1 - a0;
    assert!((d.normalize() + v.normalize()).norm() < 1e-12, "{d:?}");
    assert!((d.norm() / a0.norm() - v.norm() / C_M_S).abs() < 1e-15);
    // Moving straight away from the Sun: the term is −2(ṙ/c) ŝ, a radial decrease.
    let g_out = SrpGeometry { v_sat_rel_sun_m_s: Vector3::new(1.0e4, 0.0, 0.0), ..g };
    let d = pr.acceleration(&g_out, 500.0).unwrap().accel_m_s2 - a0;
    assert!((d.x / a0.x + 2.0e4 / C_M_S).abs() < 1e-15 && d.y == 0.0);
}

#[test]
fn bad_input_is_an_error() {
    assert!(matches!(SolarRadiation::new(-0.1, 1.0), Err(RadiationError::OutOfRange { what: "cr", .. })));
    assert!(matches!(SolarRadiation::new(1.0, f64::NAN), Err(RadiationError::OutOfRange { what: "area_m2", .. })));
    let srp = SolarRadiation::new(1.0, 1.0).unwrap();
    let g = geom(Vector3::zeros(), &[]);
    let e = srp.acceleration(&g, 0.0).unwrap_err();
    assert!(e.to_string().contains("mass_kg = 0"), "{e}");
    let at_sun = SrpGeometry { r_sat_m: g.r_sun_m, ..g };
    assert!(matches!(srp.acceleration(&at_sun, 1.0), Err(RadiationError::BadGeometry { .. })));
    let s: ShadowModel = serde_json::from_str("\"cylindrical\"").unwrap();
    assert_eq!(s, ShadowModel::Cylindrical);
}
