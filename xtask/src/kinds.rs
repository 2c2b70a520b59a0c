//! `cargo xtask kinds`: every registered kind, and `--schema KIND` (the field table, or a JSON
//! Schema with `--json`); the tables of the vehicle file itself (`vehicle`, `body`) are
//! registered in `hybrid_ems`'s schema.

use hybrid_ems::SchemaLookup;

/// `kinds [--json]`: every kind with its role and summary, columns sized to the longest entry.
pub fn kinds(json: bool) -> Result<(), String> {
    let kinds = hybrid_ems::kinds();
    if json {
        say!(
            "{}",
            serde_json::to_string_pretty(&kinds).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    let wr = kinds.iter().map(|k| k.role.len()).max().unwrap_or(4);
    let wt = kinds.iter().map(|k| k.tag.len()).max().unwrap_or(4);
    for k in kinds {
        say!("{:<wr$}  {:<wt$}  {}", k.role, k.tag, k.summary);
    }
    say!("");
    say!("Fields of a kind: cargo xtask kinds --schema TAG (also `vehicle`, `body`; --json for a JSON Schema).");
    Ok(())
}

/// `kinds --schema TAG [--json]`.
pub fn schema(tag: &str, json: bool) -> Result<(), String> {
    let found = hybrid_ems::schema(tag).map_err(|e| e.to_string())?;
    let tables = match &found {
        SchemaLookup::Unregistered { kind, described } => {
            // Registered without a field table: say where it is described rather than fail.
            say!("{} `{}`: {}", kind.role, kind.tag, kind.summary);
            say!("  no field table registered; {described}");
            return Ok(());
        }
        SchemaLookup::Tables(tables) => tables,
    };
    if json {
        let v = found.json().unwrap_or_default();
        say!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
    } else {
        for s in tables {
            say!("{}", s.text);
        }
    }
    Ok(())
}
