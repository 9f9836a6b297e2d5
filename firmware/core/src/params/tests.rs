#![allow(clippy::float_cmp)] // exact values set and read back
use super::*;
use crate::presets::{Preset, remus100};

fn param(name: &str) -> &'static Param {
    TABLE.iter().find(|p| p.name == name).unwrap()
}

#[test]
fn keys_are_unique_and_names_short_upper_case() {
    let mut keys: Vec<u16> = TABLE.iter().map(|p| p.key).collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), COUNT);
    for p in &TABLE {
        assert!(p.name.len() <= 16, "{}", p.name);
        assert!(
            p.name
                .chars()
                .all(|c| c.is_ascii_uppercase() || c == '_' || c.is_ascii_digit())
        );
        assert!(p.min < p.max, "{}", p.name);
        assert_eq!(find(p.key).map(|f| f.name), Some(p.name));
    }
}

#[test]
fn every_preset_default_is_of_its_type_and_within_its_bounds() {
    for preset in Preset::ALL {
        let config = preset.config();
        for p in &TABLE {
            let value = (p.get)(&config);
            assert!(p.admits(value), "{} {}: {value}", preset.name(), p.name);
            assert_eq!(
                apply(&config, p.key, value, false).map(|c| c == config),
                Ok(true)
            );
        }
    }
}

#[test]
fn an_accepted_value_reads_back_and_changes_only_its_field() {
    let config = remus100();
    for p in &TABLE {
        let default = (p.get)(&config);
        let candidates = [
            p.min,
            p.max,
            0.5 * (p.min + p.max),
            libm::roundf(0.5 * (p.min + p.max)),
        ];
        let mut accepted = 0;
        for value in candidates
            .into_iter()
            .filter(|v| *v != default && p.admits(*v))
        {
            let Ok(changed) = apply(&config, p.key, value, false) else {
                continue;
            };
            accepted += 1;
            assert_eq!(get(&changed, p.key), Ok(value), "{}", p.name);
            for other in TABLE.iter().filter(|o| o.key != p.key) {
                assert_eq!(
                    (other.get)(&changed),
                    (other.get)(&config),
                    "{} moved {}",
                    p.name,
                    other.name
                );
            }
        }
        assert!(accepted > 0, "{}: no candidate accepted", p.name);
    }
}

#[test]
fn the_bounds_themselves_are_accepted() {
    let config = remus100();
    for (key, value) in [
        (201, 0.0),
        (201, 5.0),
        (601, 1.0),
        (601, 1000.0),
        (209, 0.0),
    ] {
        assert_eq!(
            get(&apply(&config, key, value, false).unwrap(), key),
            Ok(value)
        );
    }
}

#[test]
fn values_outside_type_or_bounds_are_refused() {
    let config = remus100();
    let gain = param("DEP_GAIN");
    for value in [f32::NAN, f32::INFINITY, -0.1, 5.01] {
        assert_eq!(
            apply(&config, gain.key, value, false),
            Err(ParamError::OutOfRange(201))
        );
    }
    assert_eq!(
        apply(&config, 601, 2.5, false),
        Err(ParamError::OutOfRange(601))
    );
    assert_eq!(
        apply(&config, 601, 0.0, false),
        Err(ParamError::OutOfRange(601))
    );
    assert_eq!(
        apply(&config, 209, 0.5, false),
        Err(ParamError::OutOfRange(209))
    );
    assert_eq!(
        apply(&config, 209, 2.0, false),
        Err(ParamError::OutOfRange(209))
    );
    assert_eq!(
        apply(&config, 9999, 1.0, false),
        Err(ParamError::UnknownKey(9999))
    );
    assert_eq!(get(&config, 9999), Err(ParamError::UnknownKey(9999)));
}

#[test]
fn a_limit_is_refused_while_armed_and_a_gain_is_not() {
    let config = remus100();
    assert_eq!(apply(&config, 202, 0.4, true), Err(ParamError::Armed(202)));
    assert!(apply(&config, 202, 0.4, false).is_ok());
    let changed = apply(&config, 201, 0.3, true).unwrap();
    assert_eq!(changed.depth.depth_gain, 0.3);
    let off = apply(&config, 209, 0.0, false).unwrap();
    assert!(!off.depth.suction_enabled);
    assert_eq!(get(&off, 209), Ok(0.0));
    assert!(apply(&off, 209, 1.0, false).unwrap().depth.suction_enabled);
}

#[test]
fn a_value_within_bounds_that_breaks_a_relation_is_refused_by_the_config_check() {
    let config = remus100();
    // Surface pitch must stay below the pitch envelope (45°).
    assert!(matches!(
        apply(&config, 603, 1.0, false),
        Err(ParamError::Config(
            603,
            crate::ConfigError::OutOfRange("failsafe.surface_pitch")
        ))
    ));
    assert!(apply(&config, 603, 0.5, false).is_ok());
    // The tail fins must stay below 90° deflection and the allocation must exist.
    assert!(apply(&config, 501, 0.3, false).is_ok());
}

#[test]
fn a_saved_table_restores_whole_even_when_only_the_whole_is_consistent() {
    let base = remus100();
    let envelope = apply(&base, 608, 1.2, false).unwrap();
    let changed = apply(&envelope, 603, 1.0, false).unwrap();
    let saved = values(&changed);
    assert_eq!(saved.map(|(key, _)| key), TABLE.map(|p| p.key));
    // Pitch 1.0 comes before the envelope in table order: one by one it would fail.
    let (restored, report) = restore(&base, &saved);
    assert_eq!(restored, changed);
    assert_eq!(
        report,
        Restored {
            applied: u16::try_from(COUNT).unwrap(),
            refused: 0
        }
    );
}

#[test]
fn a_foreign_table_restores_what_it_can_and_counts_the_rest() {
    let base = remus100();
    let stored = [(201, 0.3), (9999, 1.0), (202, 99.0), (603, 1.2), (204, 0.1)];
    let (restored, report) = restore(&base, &stored);
    assert_eq!(restored.depth.depth_gain, 0.3);
    assert_eq!(restored.depth.depth_rate_integral_gain, 0.1);
    assert_eq!(restored.failsafe.surface_pitch, base.failsafe.surface_pitch);
    assert_eq!(
        report,
        Restored {
            applied: 2,
            refused: 3
        }
    );
    assert_eq!(restore(&base, &[]), (base, Restored::default()));
}

#[test]
fn errors_name_the_key() {
    extern crate std;
    use std::string::ToString;
    assert_eq!(
        ParamError::UnknownKey(7).to_string(),
        "no parameter has key 7"
    );
    assert_eq!(
        ParamError::OutOfRange(201).to_string(),
        "parameter 201: value out of its range"
    );
    assert_eq!(
        ParamError::Armed(202).to_string(),
        "parameter 202 cannot change while armed"
    );
    assert!(
        ParamError::Config(603, crate::ConfigError::OutOfRange("x"))
            .to_string()
            .starts_with("parameter 603: ")
    );
    assert_eq!(
        (ParamType::U16.name(), ArmedRule::InFlight.name()),
        ("u16", "any time")
    );
}
