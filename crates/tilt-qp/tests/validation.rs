//! Bad vehicles and settings are refused with an error naming the parameter and its value.

use tilt_qp::{ThrustSet, TiltAllocator, TiltError, TiltRelaxed, TiltRotorVehicle, TiltSettings};

fn paper() -> TiltRotorVehicle {
    TiltRotorVehicle::nery_bezerra_santos().unwrap()
}

/// The `(name, value)` of an `InvalidParameter`, and a check that Display shows both.
fn named(err: TiltError) -> (String, String) {
    let shown = err.to_string();
    match err {
        TiltError::InvalidParameter {
            name,
            value,
            requirement,
        } => {
            assert_eq!(
                shown,
                format!("invalid parameter {name} = {value}: must be {requirement}")
            );
            (name, value)
        }
        other => panic!("not an InvalidParameter: {other:?}"),
    }
}

fn refused_settings(settings: TiltSettings) -> (String, String) {
    named(TiltAllocator::new(paper(), settings).unwrap_err())
}

#[test]
fn rotor_errors_name_the_parameter_and_its_value() {
    let regular = |omega_min: f64, tilt_max: f64| {
        TiltRotorVehicle::regular(6, 0.25, 2.5e-5, 5e-7, omega_min, 500.0, tilt_max).unwrap_err()
    };
    assert_eq!(
        named(regular(600.0, 1.0)),
        ("rotors[0].omega_max".into(), "500.0".into())
    );
    assert_eq!(
        named(regular(100.0, 1.6)),
        ("rotors[0].tilt_max".into(), "1.6".into())
    );
    assert_eq!(
        named(TiltRotorVehicle::regular(6, f64::NAN, 2.5e-5, 5e-7, 100.0, 500.0, 1.0).unwrap_err()),
        ("arm".into(), "NaN".into())
    );
    let mut rotors = paper().rotors().to_vec();
    rotors[3].spin = 0.5;
    assert_eq!(
        named(TiltRotorVehicle::new(rotors).unwrap_err()),
        ("rotors[3].spin".into(), "0.5".into())
    );
}

#[test]
fn settings_errors_name_the_parameter_and_its_value() {
    let default = TiltSettings::default;
    let cases = [
        (
            default().with_thrust_set(ThrustSet::Polytope { facets: 0 }),
            "facets",
            "0",
        ),
        (
            default().with_rotor_weights(vec![1.0; 5]),
            "rotor_weights",
            "5 weights for 6 rotors",
        ),
        (
            default().with_rotor_weights(vec![1.0, 1.0, -2.0, 1.0, 1.0, 1.0]),
            "rotor_weights[2]",
            "-2.0",
        ),
        (default().with_smoothing(f64::NAN), "smoothing", "NaN"),
        (
            default().with_wrench_weights([1.0, 1.0, 1.0, 1.0, 0.0, 1.0]),
            "wrench_weights[4]",
            "0.0",
        ),
        (
            TiltSettings {
                regularization: -1.0,
                ..default()
            },
            "regularization",
            "-1.0",
        ),
        (
            TiltSettings {
                max_iter: 0,
                ..default()
            },
            "max_iter",
            "0",
        ),
        (
            TiltSettings {
                tolerance: 2.0,
                ..default()
            },
            "tolerance",
            "2.0",
        ),
        (
            TiltSettings {
                time_limit: 0.0,
                ..default()
            },
            "time_limit",
            "0.0",
        ),
    ];
    for (settings, name, value) in cases {
        assert_eq!(refused_settings(settings), (name.into(), value.into()));
    }
}

fn regular(
    n: usize,
    arm: f64,
    kf: f64,
    kt: f64,
    omega_max: f64,
) -> Result<TiltRotorVehicle, TiltError> {
    TiltRotorVehicle::regular(n, arm, kf, kt, 100.0, omega_max, 1.0)
}

/// Vehicles whose derived quantities overflow or underflow (which once hung the SVD or gave
/// infinite bounds) are refused, naming the derived quantity.
#[test]
fn vehicles_with_non_finite_derived_quantities_are_refused() {
    let cases = [
        (
            regular(6, 0.25, 2.5e-5, 1e308, 500.0),
            "rotors[0].kt/kf",
            "inf",
        ),
        (
            regular(6, 0.25, 1e-320, 5e-7, 500.0),
            "rotors[0].kt/kf",
            "inf",
        ),
        (
            regular(6, 0.25, 1e-320, 0.0, 500.0),
            "rotors[0].thrust_max (kf omega_max²)",
            &format!("{:?}", 1e-320 * 500.0 * 500.0),
        ),
        (
            regular(6, 0.25, 2.5e-5, 5e-7, 1e200),
            "rotors[0].omega_max²",
            "inf",
        ),
        (
            regular(6, 0.25, 10.0, 5e-7, 1e154),
            "rotors[0].thrust_max (kf omega_max²)",
            "inf",
        ),
    ];
    for (result, name, value) in cases {
        assert_eq!(named(result.unwrap_err()), (name.into(), value.into()));
    }
    let (name, _) = named(
        TiltRotorVehicle::regular(6, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, f64::INFINITY).unwrap_err(),
    );
    assert_eq!(name, "rotors[0].tilt_max");
    // A position near f64::MAX on both axes: finite, but `ℓ × y_r` in Γ overflows.
    let mut rotors = paper().rotors().to_vec();
    rotors[2].position = [1.7e308, 1.7e308, 0.0];
    rotors[2].orientation = tilt_qp::Rotor::radial_orientation(rotors[2].position).unwrap();
    let (name, value) = named(TiltRotorVehicle::new(rotors).unwrap_err());
    assert_eq!(name, "effectiveness Γ, column 4 (rotors[2])");
    assert!(value.contains("inf"), "{value}");
    // Γ is finite but the torque an arm of 1.7e308 m gives is not.
    let (name, value) = named(regular(6, 1.7e308, 2.5e-5, 5e-7, 500.0).unwrap_err());
    assert!(name.starts_with("largest wrench |Γ| T_max"), "{name}");
    assert_eq!(value, "inf");
    // Γ is finite but a thrust of 2.5e303 N times the arm is not.
    let (name, value) = named(regular(6, 1e10, 1e3, 5e-7, 1e150).unwrap_err());
    assert!(name.starts_with("largest wrench |Γ| T_max"), "{name}");
    assert_eq!(value, "inf");
}

/// Arms whose squared norm overflows or underflows once panicked in the radial frame; now
/// they give a frame and the vehicle is judged on its rank.
#[test]
fn huge_and_tiny_arms_build_or_are_rank_deficient() {
    for arm in [1e155, 1e-170, 1e300, 1e-300, 5e-324] {
        match regular(6, arm, 2.5e-5, 5e-7, 500.0) {
            Ok(_) | Err(TiltError::RankDeficient { .. }) => {}
            Err(other) => panic!("arm {arm}: {other}"),
        }
    }
}

#[test]
fn the_radial_frame_is_orthonormal_for_any_finite_position_off_the_axis() {
    let huge = 1.7e308;
    let tiny = 5e-324;
    for position in [
        [huge, huge, 0.0],
        [-huge, huge, huge],
        [huge, tiny, 0.0],
        [tiny, 0.0, 0.0],
        [-tiny, tiny, -1.0],
        [1e-170, -1e-170, 0.0],
        [1e155, 2e155, 0.0],
        [0.3, -0.4, 0.0],
    ] {
        let frame = tilt_qp::Rotor::radial_orientation(position).unwrap();
        let [x, y, z] = frame;
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        for (a, b, want) in [
            (x, x, 1.0),
            (y, y, 1.0),
            (z, z, 1.0),
            (x, y, 0.0),
            (x, z, 0.0),
            (y, z, 0.0),
        ] {
            assert!((dot(a, b) - want).abs() < 1e-15, "{position:?}: {frame:?}");
        }
        // x_r points at the axis, against the horizontal position (scaled to stay finite).
        let scale = position[0].abs().max(position[1].abs());
        let (px, py) = (position[0] / scale, position[1] / scale);
        assert!(
            (x[0] * py - x[1] * px).abs() < 1e-15,
            "{position:?}: {frame:?}"
        );
        assert!(x[0] * px + x[1] * py < 0.0, "{position:?}: {frame:?}");
        assert_eq!(z, [0.0, 0.0, 1.0]);
    }
    assert_eq!(tilt_qp::Rotor::radial_orientation([0.0, -0.0, 4.0]), None);
}

#[test]
fn rotor_counts_are_capped_before_any_allocation() {
    assert_eq!(tilt_qp::MAX_ROTORS, 256);
    for n in [0, 1, tilt_qp::MAX_ROTORS + 1, usize::MAX] {
        assert_eq!(
            named(regular(n, 0.25, 2.5e-5, 5e-7, 500.0).unwrap_err()),
            ("n".into(), n.to_string())
        );
    }
    assert!(regular(tilt_qp::MAX_ROTORS, 0.25, 2.5e-5, 5e-7, 500.0).is_ok());
    let rotor = paper().rotors()[0].clone();
    for n in [1, tilt_qp::MAX_ROTORS + 1] {
        assert_eq!(
            named(TiltRotorVehicle::new(vec![rotor.clone(); n]).unwrap_err()),
            ("rotors".into(), n.to_string())
        );
    }
}

#[test]
fn the_paper_vehicle_is_a_result() {
    let vehicle: Result<TiltRotorVehicle, TiltError> = TiltRotorVehicle::nery_bezerra_santos();
    assert_eq!(vehicle.unwrap().len(), 6);
}

#[test]
fn the_wrench_of_a_wrongly_sized_thrust_vector_is_nan() {
    let vehicle = paper();
    assert!(vehicle.wrench(&[1.0; 11]).iter().all(|w| w.is_nan()));
    assert!(vehicle.wrench(&[1.0; 13]).iter().all(|w| w.is_nan()));
    assert!(vehicle.wrench(&[0.0; 12]).iter().all(|&w| w == 0.0));
}

/// One chord over ±1.55 rad lies at `f_z = T_max cos 1.55 ≈ 0.13 N`, below the least thrust
/// 0.25 N: that `C_i` is empty, and once was built silently.
#[test]
fn a_polytope_too_coarse_to_hold_the_upright_thrust_is_refused() {
    let wide = TiltRotorVehicle::regular(6, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 1.55).unwrap();
    let coarse = TiltSettings::default().with_thrust_set(ThrustSet::Polytope { facets: 1 });
    let expected = ("facets".to_string(), "1".to_string());
    assert_eq!(named(coarse.validate(&wide).unwrap_err()), expected);
    assert_eq!(
        named(TiltAllocator::new(wide.clone(), coarse.clone()).unwrap_err()),
        expected
    );
    assert_eq!(
        named(TiltRelaxed::new(wide.clone(), coarse.clone()).unwrap_err()),
        expected
    );
    // Two chords hold it, and so does one on the paper's ±60°.
    let finer = TiltSettings::default().with_thrust_set(ThrustSet::Polytope { facets: 2 });
    assert!(TiltAllocator::new(wide, finer).is_ok());
    assert!(TiltAllocator::new(paper(), coarse).is_ok());
}

/// Settings whose programs could overflow over `C` (so a cost could be NaN) are refused,
/// naming the bound or the weight.
#[test]
fn settings_whose_objective_could_overflow_are_refused() {
    let default = TiltSettings::default;
    let (name, value) = refused_settings(default().with_smoothing(1e307));
    assert_eq!(name, "Problem 2's objective bound Σ (D + 2λ) T_max²");
    assert_eq!(value, "inf");
    let (name, value) = refused_settings(default().with_wrench_weights([1e154; 6]));
    assert_eq!(name, "fallback objective bound ½ tᵀ|P|t + tᵀ|q|");
    assert_eq!(value, "inf");
    // W² underflows: the fallback would ignore the command.
    let mut weights = [1.0; 6];
    weights[1] = 1e-160;
    assert_eq!(
        refused_settings(default().with_wrench_weights(weights)),
        ("wrench_weights[1]".into(), "1e-160".into())
    );
    // D⁻¹ overflows in the closed form.
    let (name, _) = refused_settings(default().with_rotor_weights(vec![1e-320; 6]));
    assert!(name.starts_with("shortcut matrix"), "{name}");
}
