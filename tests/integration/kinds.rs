//! Every crate that registers kinds is linked, and each role's list of kinds is exactly what
//! typetag registered for it (derived, so a new kind needs no edit here).

use std::collections::BTreeSet;

/// The tags serde accepts for a trait object, read off its "unknown variant" message.
fn accepted<T: serde::de::DeserializeOwned>() -> BTreeSet<String> {
    let msg = match serde_json::from_str::<T>(r#"{"type": "-"}"#) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("`-` is no tag"),
    };
    let list = msg.split_once("expected").map_or("", |(_, r)| r);
    let list = list.split(" at line").next().unwrap_or("");
    list.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

#[test]
fn every_role_lists_exactly_its_registered_kinds() {
    // Touch each registering crate so the linker keeps its inventory entries.
    let _ = (rules::CONTROLLER_NAMES, drivetrain::PRESETS.len());
    let roles = [
        (
            "architecture",
            accepted::<Box<dyn drivetrain::Architecture>>(),
        ),
        ("battery", accepted::<Box<dyn components::Battery>>()),
        ("clutch", accepted::<Box<dyn components::Clutch>>()),
        ("controller", accepted::<Box<dyn rules::Controller>>()),
        ("engine", accepted::<Box<dyn components::Engine>>()),
        ("motor", accepted::<Box<dyn components::Motor>>()),
        (
            "transmission",
            accepted::<Box<dyn components::Transmission>>(),
        ),
    ];
    let listed: BTreeSet<(String, String)> = components::kinds()
        .iter()
        .map(|k| (k.role.to_string(), k.tag.to_string()))
        .collect();
    let registered: BTreeSet<(String, String)> = roles
        .iter()
        .flat_map(|(role, tags)| tags.iter().map(|t| (role.to_string(), t.clone())))
        .collect();
    assert_eq!(listed, registered);
    assert!(roles.iter().all(|(_, tags)| !tags.is_empty()));
    assert!(components::kinds().iter().all(
        |k| !k.summary.is_empty() && k.tag.chars().all(|c| c.is_ascii_lowercase() || c == '_')
    ));
}
