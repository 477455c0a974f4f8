//! STATE.json parsing and the `gaitlab fpe` report.

use gaitlab::balance::fpe::FpeOptions;
use gaitlab::balance::fpe3d::fpe_3d;
use gaitlab::balance::{BalanceError, fpe_report_from_json, parse_fpe_state};

const GOOD: &str = r#"{
  "mass": 75.0, "gravity": 9.81,
  "com": [0.1, 0.2, 1.0], "com_velocity": [0.6, 0.2, -0.05],
  "inertia_about_com": [[12, 0.5, 0], [0.5, 13, 0], [0, 0, 3]],
  "angular_velocity": [0.05, 0.2, 0.01],
  "ground_point": [0, 0, 0], "ground_normal": [0, 0, 2]
}"#;

fn field_of(e: BalanceError) -> String {
    match e {
        BalanceError::Field { field, .. } => field,
        other => panic!("expected a field error, got {other:?}"),
    }
}

#[test]
fn report_has_exactly_the_listed_keys_and_matches_the_library() {
    let r = fpe_report_from_json(GOOD).unwrap();
    let v = serde_json::to_value(&r).unwrap();
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|s| s.as_str()).collect();
    keys.sort();
    assert_eq!(
        keys,
        ["capture_point", "energy", "fpe", "h", "phi", "plane_spin", "projection_error", "projection_error_sin", "sensitivities", "u"]
    );
    let s = v["sensitivities"].as_object().unwrap();
    assert_eq!(s.len(), 4);
    let input = parse_fpe_state(GOOD).unwrap();
    let lib = fpe_3d(&input.state, &input.ground, input.gravity, &FpeOptions::default()).unwrap();
    assert_eq!(r.phi, lib.step().map(|s| s.phi));
    assert!((r.h - 1.0).abs() < 1e-15); // normal normalised
}

#[test]
fn angular_momentum_input_is_equivalent() {
    let a = parse_fpe_state(GOOD).unwrap();
    let h = a.state.angular_momentum_about_com;
    let text =
        GOOD.replace(r#""angular_velocity": [0.05, 0.2, 0.01]"#, &format!(r#""angular_momentum_about_com": [{}, {}, {}]"#, h.x, h.y, h.z));
    let b = parse_fpe_state(&text).unwrap();
    assert_eq!(a, b);
    let vec_g = GOOD.replace(r#""gravity": 9.81"#, r#""gravity": [0, 0, -9.81]"#);
    assert!((parse_fpe_state(&vec_g).unwrap().gravity - 9.81).abs() < 1e-15);
}

#[test]
fn errors_name_the_field() {
    assert_eq!(field_of(parse_fpe_state(&GOOD.replace(r#""mass": 75.0"#, r#""mass": -1"#)).unwrap_err()), "mass");
    assert_eq!(field_of(parse_fpe_state(&GOOD.replace("[0.6, 0.2, -0.05]", "[0.6, 0.2]")).unwrap_err()), "com_velocity");
    assert_eq!(field_of(parse_fpe_state(&GOOD.replace("[0.1, 0.2, 1.0]", r#"[0.1, "x", 1.0]"#)).unwrap_err()), "com[1]");
    assert_eq!(field_of(parse_fpe_state(&GOOD.replace("[0, 0, 3]]", "[0, 0, -3]]")).unwrap_err()), "inertia_about_com");
    assert_eq!(field_of(parse_fpe_state(&GOOD.replace(r#""gravity": 9.81"#, r#""gravity": [9.81, 0, 0]"#)).unwrap_err()), "gravity");
    assert_eq!(field_of(parse_fpe_state(&GOOD.replace("[0, 0, 2]", "[0, 0, 0]")).unwrap_err()), "ground_normal");
    assert_eq!(field_of(parse_fpe_state(&GOOD.replace("[0.1, 0.2, 1.0]", "[0.1, 0.2, -1.0]")).unwrap_err()), "com");
    let both = GOOD.replace(r#""mass": 75.0,"#, r#""mass": 75.0, "angular_momentum_about_com": [0,0,0],"#);
    assert_eq!(field_of(parse_fpe_state(&both).unwrap_err()), "angular_velocity");
    let neither = GOOD.replace(r#""angular_velocity": [0.05, 0.2, 0.01],"#, "");
    assert_eq!(field_of(parse_fpe_state(&neither).unwrap_err()), "angular_velocity");
    let missing = GOOD.replace(r#""com": [0.1, 0.2, 1.0], "#, "");
    assert_eq!(field_of(parse_fpe_state(&missing).unwrap_err()), "com");
    let unknown = GOOD.replace(r#""mass": 75.0,"#, r#""mass": 75.0, "masss": 1,"#);
    assert_eq!(field_of(parse_fpe_state(&unknown).unwrap_err()), "masss");
    assert!(matches!(parse_fpe_state("{ not json"), Err(BalanceError::Json(_))));
}

#[test]
fn repeated_keys_and_values_out_of_range_are_refused_by_name() {
    let twice = GOOD.replace(r#""mass": 75.0,"#, r#""mass": 75.0, "mass": 80.0,"#);
    let e = parse_fpe_state(&twice).unwrap_err();
    assert_eq!(field_of(e.clone()), "mass", "{e}");
    assert!(e.to_string().contains("duplicate"), "{e}");
    // Squares of these would overflow: refused at the field, not as a bad inertia later.
    let fast = GOOD.replace("[0.6, 0.2, -0.05]", "[1e154, 0.2, -0.05]");
    let e = parse_fpe_state(&fast).unwrap_err();
    assert_eq!(field_of(e.clone()), "com_velocity[0]", "{e}");
    assert!(e.to_string().contains("1e154") || e.to_string().contains("100000000"), "{e}");
    let heavy = GOOD.replace(r#""mass": 75.0"#, r#""mass": 1e160"#);
    assert_eq!(field_of(parse_fpe_state(&heavy).unwrap_err()), "mass");
}

#[test]
fn an_inertia_the_urdf_loader_refuses_is_refused_here_too() {
    // Principal moments 1, 1, 3: 1 + 1 < 3, no rigid body has them.
    let text = GOOD.replace("[[12, 0.5, 0], [0.5, 13, 0], [0, 0, 3]]", "[[1, 0, 0], [0, 1, 0], [0, 0, 3]]");
    let e = parse_fpe_state(&text).unwrap_err();
    assert_eq!(field_of(e.clone()), "inertia_about_com");
    assert!(e.to_string().contains("triangle"), "{e}");
    let urdf = r#"<robot name="r"><link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="3"/></inertial></link></robot>"#;
    let model = gaitlab::model::load_str(urdf, &gaitlab::model::LoadOptions::default()).unwrap_err();
    assert!(model.to_string().contains("triangle"), "{model}");
}

#[test]
fn a_body_at_rest_steps_under_itself_and_says_why_it_has_no_sensitivities() {
    let rest = GOOD.replace("[0.6, 0.2, -0.05]", "[0, 0, 0]").replace("[0.05, 0.2, 0.01]", "[0, 0, 0]");
    let r = fpe_report_from_json(&rest).unwrap();
    // No momentum: the FPE is the COM's ground projection, φ = 0.
    assert!(r.phi.unwrap().abs() < 1e-9, "{:?}", r.phi);
    let fpe = r.fpe.unwrap();
    assert!((fpe[0] - 0.1).abs() < 1e-9 && (fpe[1] - 0.2).abs() < 1e-9, "{fpe:?}");
    assert!(r.sensitivities.is_none());
    assert!(r.no_sensitivities.as_deref().is_some_and(|w| w.contains("double root")));
    // A moving body has all four, finite.
    let moving = fpe_report_from_json(GOOD).unwrap();
    assert!(moving.sensitivities.is_some_and(|s| s.is_finite()) && moving.no_sensitivities.is_none());
}
