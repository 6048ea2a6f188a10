//! Property tests over what users type: config text with one value replaced by anything, and
//! command lines of flags and values in any order. Never a panic or a hang; a bad config is an
//! error that names the file and the key.

use pipeline::config::{ConfigError, Figures, Profile};
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Values of every type and range, sane and not.
fn any_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("-1".to_string()),
        Just("0".to_string()),
        Just("1e400".to_string()),
        Just("18446744073709551616".to_string()),
        Just("\"edmd\"".to_string()),
        Just("\"\"".to_string()),
        Just("[]".to_string()),
        Just("[0.5, \"x\"]".to_string()),
        Just("{ from = 1, to = 0, steps = 0 }".to_string()),
        Just("true".to_string()),
        Just("\"unterminated".to_string()),
        (-1e6f64..1e6).prop_map(|x| format!("{x}")),
        (0u64..100_000).prop_map(|x| x.to_string()),
        "[a-z_]{1,8}".prop_map(|s| format!("\"{s}\"")),
    ]
}

/// The scratch directory of one case.
fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("usf-fuzz-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn a_runs_toml_with_any_value_replaced_loads_or_names_file_and_key(
        line_pick in any::<prop::sample::Index>(),
        value in any_value()
    ) {
        let text = std::fs::read_to_string(repo().join("figures/runs.toml")).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let assignments: Vec<usize> = (0..lines.len())
            .filter(|&i| !lines[i].starts_with('#') && lines[i].contains(" = ") && !lines[i].contains("\"\"\""))
            .collect();
        let i = assignments[line_pick.index(assignments.len())];
        let key = lines[i].split(" = ").next().unwrap();
        let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        edited[i] = format!("{key} = {value}");
        let d = scratch("runs");
        std::fs::write(d.join("runs.toml"), edited.join("\n")).unwrap();
        for f in ["fig1.toml", "fig5.toml"] {
            std::fs::copy(repo().join("figures").join(f), d.join(f)).unwrap();
        }
        let result = Figures::load(&d).and_then(|figs| {
            let chosen = figs.select(&[])?;
            for p in Profile::ALL {
                figs.runs_for(&chosen, p)?;
            }
            Ok(())
        });
        if let Err(e) = result {
            let msg = e.to_string();
            prop_assert!(msg.contains(&d.display().to_string()), "names the file: {msg}");
            match &e {
                ConfigError::Io { .. } => prop_assert!(false, "an I/O error for a readable file: {msg}"),
                _ => prop_assert!(e.key().is_some_and(|k| !k.is_empty()), "names the key: {msg}"),
            }
        }
        std::fs::remove_dir_all(&d).unwrap();
    }
}

/// Flags of the stage binaries and values for them, in any order.
fn any_args() -> impl Strategy<Value = Vec<String>> {
    let token = prop_oneof![
        Just("--profile".to_string()),
        Just("quick".to_string()),
        Just("bogus".to_string()),
        Just("--figures".to_string()),
        Just("fig1,fig9".to_string()),
        Just("--shard".to_string()),
        Just("0/0".to_string()),
        Just("3/2".to_string()),
        Just("1/18446744073709551616".to_string()),
        Just("--threads".to_string()),
        Just("99999999999".to_string()),
        Just("--data".to_string()),
        Just("/dev/null".to_string()),
        Just("--figures-dir".to_string()),
        Just("/proc".to_string()),
        Just("--".to_string()),
        Just("-1".to_string()),
        "[ -~]{0,12}",
    ];
    prop::collection::vec(token, 0..7)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn any_command_line_ends_quickly_without_a_panic(args in any_args(), stage in 0usize..3) {
        let bin = [env!("CARGO_BIN_EXE_simulate"), env!("CARGO_BIN_EXE_reduce"), env!("CARGO_BIN_EXE_predict")][stage];
        // the real figure configs under their default path, so that a command line can get far
        let d = scratch("args");
        std::fs::create_dir_all(d.join("figures")).unwrap();
        for e in std::fs::read_dir(repo().join("figures")).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                std::fs::copy(&p, d.join("figures").join(p.file_name().unwrap())).unwrap();
            }
        }
        let mut all = args.clone();
        if stage == 0 {
            all.push("--dry-run".into());
        }
        let mut child = Command::new(bin)
            .args(&all)
            .current_dir(&d)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        while child.try_wait().unwrap().is_none() {
            if start.elapsed() > Duration::from_secs(30) {
                child.kill().unwrap();
                prop_assert!(false, "{bin} {all:?} still running after 30 s");
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        prop_assert!(matches!(out.status.code(), Some(0..=2)), "{bin} {all:?}: {:?} {err}", out.status);
        prop_assert!(!err.contains("panicked"), "{bin} {all:?}: {err}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
