//! Every crate that registers kinds is linked: the full, sorted list is exactly this.

#[test]
fn all_registered_kinds_are_exactly_these() {
    // Touch each registering crate so the linker keeps its inventory entries.
    let _ = (rules::CONTROLLER_NAMES, drivetrain::PRESETS.len());
    let got: Vec<(&str, &str)> = components::kinds()
        .iter()
        .map(|k| (k.role, k.tag))
        .collect();
    let expected = vec![
        ("architecture", "cvt"),
        ("architecture", "parallel"),
        ("battery", "internal_resistance_battery"),
        ("clutch", "friction_clutch"),
        ("controller", "charge_sustaining"),
        ("controller", "power_split"),
        ("controller", "torque_split"),
        ("engine", "tabulated_engine"),
        ("engine", "willans_engine"),
        ("motor", "loss_model_motor"),
        ("motor", "tabulated_motor"),
        ("transmission", "cvt"),
        ("transmission", "manual_transmission"),
    ];
    assert_eq!(got, expected);
    assert!(components::kinds().iter().all(
        |k| !k.summary.is_empty() && k.tag.chars().all(|c| c.is_ascii_lowercase() || c == '_')
    ));
}
