//! The rules of the library on real folders: who may replace or add to one, the swap, the
//! clashes of a run's paths, and two writes onto one file.

use outputs::{check_add, check_replace, Command, Existing, Manifest, OutputError, RunPaths};
use std::path::Path;
use test_support::TempDir;

const STUDY: Command<'static> = Command {
    name: "study",
    option: "--out",
    force: Some("--force"),
};

const SWEEP: Command<'static> = Command {
    name: "sweep",
    option: "--out",
    force: None,
};

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

fn never(_: &[String]) -> bool {
    false
}

#[test]
fn a_folder_is_replaced_only_by_the_command_that_wrote_it() {
    let t = TempDir::new("outputs-replace");
    let out = t.0.join("out");
    assert!(matches!(
        check_replace(&out, &STUDY, false, &never),
        Ok(Existing::Nothing)
    ));
    std::fs::create_dir_all(&out).unwrap();
    assert!(matches!(
        check_replace(&out, &STUDY, false, &never),
        Ok(Existing::Nothing)
    ));
    write(&out.join("REPORT.md"), "r");
    Manifest::new("study", vec!["REPORT.md".into()], serde_json::Value::Null)
        .write(&out)
        .unwrap();
    assert!(matches!(
        check_replace(&out, &STUDY, false, &never),
        Ok(Existing::Ours(_))
    ));
    let accelerate = Command {
        name: "accelerate",
        ..STUDY
    };
    let e = check_replace(&out, &accelerate, false, &never).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("holds `REPORT.md`, in a folder written by `study`"),
        "{text}"
    );
    assert!(
        text.contains("`accelerate` replaces only its own output"),
        "{text}"
    );
    assert!(matches!(
        check_replace(&out, &accelerate, true, &never),
        Ok(Existing::Forced(Some(o))) if o.command == "study"
    ));
    // A file the manifest does not list is in the way, even of the same command.
    write(&out.join("notes/mine.txt"), "mine");
    let text = check_replace(&out, &STUDY, false, &never)
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("holds `notes/mine.txt`, which `study`"),
        "{text}"
    );
    // No manifest: not ours, unless the caller knows the layout.
    std::fs::remove_file(out.join(".hybrid-ems.json")).unwrap();
    let text = check_replace(&out, &STUDY, false, &never)
        .unwrap_err()
        .to_string();
    assert!(text.contains("this program did not write"), "{text}");
    assert!(matches!(
        check_replace(&out, &STUDY, false, &|_| true),
        Ok(Existing::Nothing)
    ));
    // An unreadable manifest names itself.
    std::fs::write(out.join(".hybrid-ems.json"), "{").unwrap();
    let e = check_replace(&out, &STUDY, false, &never).unwrap_err();
    assert!(matches!(e, OutputError::BadManifest { .. }), "{e}");
}

#[test]
fn a_sweep_adds_only_to_a_sweep_s_folder() {
    let t = TempDir::new("outputs-add");
    let dir = t.0.join("w");
    assert!(!check_add(&dir, &SWEEP, &["sweep"]).unwrap());
    write(
        &dir.join(".hybrid-ems-sweep.json"),
        r#"{"fingerprint": "f", "shard": "1/1"}"#,
    );
    assert!(check_add(&dir, &SWEEP, &["sweep"]).unwrap());
    let merge = Command {
        name: "sweep merge",
        ..SWEEP
    };
    let text = check_add(&dir, &merge, &["sweep merge"])
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("written by `sweep` (an earlier hybrid-ems)"),
        "{text}"
    );
    assert!(
        text.contains("`sweep merge` writes only into a new or empty directory"),
        "{text}"
    );
}

#[test]
fn a_swap_leaves_the_new_output_and_nothing_else() {
    let t = TempDir::new("outputs-swap");
    let out = t.0.join("out");
    write(&out.join("old.txt"), "old");
    let tmp = outputs::temp_beside(&out).unwrap();
    write(&tmp.path().join("new.txt"), "new");
    outputs::swap(tmp, &out).unwrap();
    assert!(out.join("new.txt").is_file() && !out.join("old.txt").exists());
    let names: Vec<String> = std::fs::read_dir(&t.0)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["out"]);
    // Dropped before the swap: removed.
    let tmp = outputs::temp_beside(&out).unwrap();
    let path = tmp.path().to_path_buf();
    drop(tmp);
    assert!(!path.exists());
}

#[test]
fn paths_of_a_run_that_meet_are_refused_and_special_files_never() {
    let t = TempDir::new("outputs-clash");
    let d = &t.0;
    write(&d.join("v.json"), "{}");
    std::fs::hard_link(d.join("v.json"), d.join("h.json")).unwrap();
    write(&d.join("D/in.json"), "{}");
    std::fs::create_dir_all(d.join("sub")).unwrap();
    let err = |p: &RunPaths| p.check().unwrap_err().to_string();
    let text = err(RunPaths::new()
        .input("--vehicle v.json", &d.join("v.json"))
        .output("--trajectory h.json", &d.join("h.json")));
    assert!(
        text.starts_with("--trajectory h.json is the same file as --vehicle v.json"),
        "{text}"
    );
    let text = err(RunPaths::new()
        .input("--vehicle D/in.json", &d.join("D/in.json"))
        .output_dir("--out D", &d.join("D/.")));
    assert!(
        text.starts_with("--out D holds --vehicle D/in.json"),
        "{text}"
    );
    let text = err(RunPaths::new()
        .output("--a x", &d.join("x"))
        .output("--b ./x", &d.join("./sub/../x")));
    assert!(text.contains("is the same file as"), "{text}");
    // A sweep's job directory may hold the shards its merge reads; a folder replaced whole not.
    let shards = [d.join("J/shards/1"), d.join("J/shards/2")];
    let mut merge = RunPaths::new();
    for s in &shards {
        merge.input_dir("a shard", s);
    }
    merge.output_dir_additive("--out J", &d.join("J"));
    assert!(merge.check().is_ok());
    let text = err(RunPaths::new()
        .input_dir("studies/", &d.join("J/shards"))
        .output_dir("--out J", &d.join("J")));
    assert!(text.starts_with("--out J holds studies/"), "{text}");
    assert!(RunPaths::new()
        .input("--vehicle /dev/null", Path::new("/dev/null"))
        .output("--trajectory /dev/null", Path::new("/dev/null"))
        .check()
        .is_ok());
}

#[test]
fn two_writes_onto_one_file_are_refused_before_either_lands() {
    let t = TempDir::new("outputs-two");
    let p = t.0.join("p");
    write(&p, "old");
    std::fs::hard_link(&p, t.0.join("q")).unwrap();
    let e = outputs::write_files(&[(&p, b"a"), (&t.0.join("q"), b"b")]).unwrap_err();
    assert!(matches!(e, OutputError::Clash { .. }), "{e}");
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
    assert_eq!(std::fs::read_dir(&t.0).unwrap().count(), 2);
}
