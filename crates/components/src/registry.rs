//! The list of registered component kinds, for `cargo xtask kinds` and for tests.

use serde::Serialize;

/// One registered kind: its JSON `type` tag, the role it plays and a one-line summary.
///
/// Every `#[typetag::serde(name = "...")]` implementation also submits one of these with
/// [`inventory::submit!`], so a kind that is linked is listed; one whose crate is not linked
/// registers nothing, which the exact-list test catches.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Eq, PartialOrd, Ord)]
pub struct Kind {
    /// The `"type"` tag in JSON.
    pub tag: &'static str,
    /// `engine`, `motor`, `battery`, `transmission`, `clutch`, `architecture`, `controller`...
    pub role: &'static str,
    /// One line on what it models.
    pub summary: &'static str,
}

inventory::collect!(Kind);

/// Every kind linked into this binary, sorted by role then tag.
pub fn kinds() -> Vec<Kind> {
    let mut all: Vec<Kind> = inventory::iter::<Kind>.into_iter().copied().collect();
    all.sort_by(|a, b| (a.role, a.tag).cmp(&(b.role, b.tag)));
    all
}
