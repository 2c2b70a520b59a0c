//! The field tables of the vehicle file itself (`vehicle`, `body`), registered beside the
//! components' so that `kinds --schema vehicle` and the Python package's `schema("vehicle")`
//! find them.

use components::schema::{Bound as B, Field as F, Presence as P, Schema, Shape as S};

components::inventory::submit! { Schema { role: "vehicle", tag: "vehicle", notes: &[
    "Each component names its model by a \"type\" tag (`cargo xtask kinds`); `cargo xtask kinds --schema TAG` lists that kind's fields.",
    "Leave out motor and battery for a conventional car. Unknown fields are errors.",
], fields: &[
    F::new("name", S::Text, "-", B::None, P::Required, "Display name."),
    F::new("notes", S::Lines, "-", B::None, P::Value("[]"), "Sources and assumptions, for the reader."),
    F::new("body", S::Object, "-", B::None, P::Required, "Road load and wheels (`kinds --schema body`)."),
    F::new("architecture", S::Object, "-", B::None, P::Required, "Layout, a kind of role architecture (`kinds` lists them)."),
    F::new("engine", S::Object, "-", B::None, P::Required, "A kind of role engine."),
    F::new("motor", S::Object, "-", B::None, P::Computed("none: a conventional car"), "A kind of role motor."),
    F::new("generator", S::Object, "-", B::None, P::Computed("none"), "A kind of role motor: the second machine of a power split (EM1 on the sun gear)."),
    F::new("battery", S::Object, "-", B::None, P::Computed("none: a conventional car"), "A kind of role battery."),
    F::new("transmission", S::Object, "-", B::None, P::Required, "A kind of role transmission."),
    F::new("clutch", S::Object, "-", B::None, P::Computed("none"), "A kind of role clutch."),
]}}

components::inventory::submit! { Schema { role: "body", tag: "body", notes: &[
    "Road load F = m·g·c_r + ½·ρ·c_d·A_f·v² + (m + J_w/r_w² + shaft inertias)·a, grade included (thesis eq. 2.20-2.33).",
], fields: &[
    F::new("mass_kg", S::Number, "kg", B::Positive, P::Required, "Vehicle test mass."),
    F::new("drag_coefficient", S::Number, "-", B::Positive, P::Required, "Aerodynamic drag coefficient c_d (cars about 0.25-0.40)."),
    F::new("frontal_area_m2", S::Number, "m²", B::Positive, P::Required, "Frontal area A_f."),
    F::new("air_density_kg_m3", S::Number, "kg/m³", B::Positive, P::Value("1.22"), "Air density ρ."),
    F::new("rolling_resistance", S::Number, "-", B::NonNegative, P::Required, "Rolling resistance coefficient c_r (about 0.007-0.015)."),
    F::new("wheel_radius_m", S::Number, "m", B::Positive, P::Required, "Dynamic wheel radius r_w."),
    F::new("wheel_inertia_kg_m2", S::Number, "kg·m²", B::NonNegative, P::Required, "Inertia of all wheels together J_w."),
    F::new("aux_power_w", S::Number, "W", B::NonNegative, P::Required, "Constant auxiliary load (electrical in a hybrid, on the crank in a conventional car)."),
    F::new("aux_drive", S::Text, "-", B::None, P::Value("\"bus\""), "What drives a hybrid's auxiliaries: \"bus\" (electrical, on the battery bus) or \"crank\" (belt-driven: engine or motor pays them while the shaft turns, they stop with the engine when the clutch is open). A car without a battery has them on the crank."),
    F::new("ber_fraction", S::Number, "-", B::Closed(0.0, 1.0), P::Required, "Share of the braking power at the wheels that may go back through the drivetrain (front-axle stability)."),
    F::new("gravity_m_s2", S::Number, "m/s²", B::Positive, P::Value("9.81"), "Gravity."),
]}}
