//! Bad vehicles and settings are refused with an error naming the parameter and its value.

use tilt_qp::{ThrustSet, TiltAllocator, TiltError, TiltRotorVehicle, TiltSettings};

fn paper() -> TiltRotorVehicle {
    TiltRotorVehicle::nery_bezerra_santos()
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
