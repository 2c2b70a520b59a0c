//! Loader frictions a first user hit: a row with an extra cell, the `secs` alias.

use std::path::PathBuf;

use cycles::{load, CycleError, LoadOptions};

fn file(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cycles-newcomer");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_row_with_an_extra_cell_is_an_error_naming_its_line() {
    let path = file("extra.csv", "t,speed_kmh\n0,0\n1,3.6,9\n2,7.2\n");
    let err = load(&path, &LoadOptions::default()).unwrap_err();
    assert!(matches!(err, CycleError::Syntax { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        msg.starts_with(&format!("{} line 3:", path.display())),
        "{msg}"
    );
    assert!(
        msg.contains("3 cells") && msg.contains("2 columns") && msg.contains("'9'"),
        "{msg}"
    );
    // Trailing separators with nothing in them are not cells.
    let path = file("trailing.csv", "t,speed_kmh\n0,0,\n1,3.6,,\n2,3.6\n");
    assert_eq!(load(&path, &LoadOptions::default()).unwrap().n_steps(), 2);
}

#[test]
fn secs_is_a_time_column_and_the_hint_lists_it() {
    let path = file("secs.csv", "secs,speed_m_s\n0,0\n1,1\n2,0\n");
    assert_eq!(load(&path, &LoadOptions::default()).unwrap().n_steps(), 2);
    let path = file("no_time.csv", "clock,speed_m_s\n0,0\n1,1\n");
    let msg = load(&path, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("secs"), "{msg}");
}
