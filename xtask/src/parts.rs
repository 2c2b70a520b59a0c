//! `cargo xtask kinds --parts`: the component library shipped in the binary, one line per
//! part (kind and key ratings), for use as `{"part": "advisor/NAME"}` in a vehicle file.

use serde_json::{json, Value};

/// `kinds --parts [--json]`.
pub fn parts(as_json: bool) -> Result<(), String> {
    let rows = hybrid_ems::library_parts().map_err(|e| e.to_string())?;
    if as_json {
        let list: Vec<Value> = rows
            .iter()
            .map(|p| json!({"part": p.part, "role": p.role, "type": p.kind, "summary": p.summary}))
            .collect();
        say!(
            "{}",
            serde_json::to_string_pretty(&list).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    let wn = rows.iter().map(|r| r.part.len()).max().unwrap_or(4);
    let wt = rows.iter().map(|r| r.kind.len()).max().unwrap_or(4);
    for p in &rows {
        say!(
            "{:<wn$}  {:<7}  {:<wt$}  {}",
            p.part,
            p.role,
            p.kind,
            p.summary
        );
    }
    say!("");
    say!("In a vehicle file: \"engine\": {{\"part\": \"advisor/FC_PRIUS_JPN\"}}, optionally with \"scale\" ({{\"displacement_l\": x}}, {{\"rated_power_w\": P}}, {{\"modules\": n}}) and \"set\" (fields to override); each part's \"source\" names its origin (data/advisor/LICENSE-ADVISOR.txt).");
    Ok(())
}
