//! `edmd-bench`'s last line is one JSON object with the fields the
//! benchmark's users rely on (and `prefetch`, the policy that ran, which
//! `bench/scripts/instructions-per-collision` reads); bad arguments are
//! refused with the allowed values.

use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The value of `"key":` in a flat JSON object, as text.
fn field<'a>(json: &'a str, key: &str) -> Option<&'a str> {
    let at = json.find(&format!("\"{key}\":"))? + key.len() + 3;
    let rest = &json[at..];
    let end = rest.find([',', '}']).unwrap_or(rest.len());
    Some(rest[..end].trim_matches('"'))
}

#[test]
fn edmd_bench_ends_with_one_json_object_with_its_fields() {
    let out = Command::new(env!("CARGO_BIN_EXE_edmd-bench"))
        .args(["--n", "500", "--warmup", "1", "--collisions-per-particle", "4"])
        .output()
        .expect("edmd-bench runs");
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8(out.stdout).expect("utf-8");
    let last = stdout.lines().last().expect("a last line");
    assert!(last.starts_with('{') && last.ends_with('}'), "last line: {last}");
    for key in ["n", "alpha", "collisions", "events", "seconds", "collisions_per_second", "temperature", "max_overlap"] {
        let v = field(last, key).unwrap_or_else(|| panic!("no {key} in {last}"));
        v.parse::<f64>().unwrap_or_else(|e| panic!("{key} = {v}: {e}"));
    }
    assert_eq!(field(last, "n"), Some("500"));
    assert_eq!(field(last, "collisions"), Some("1000"), "4 collisions per particle of 500 disks");
    assert_eq!(field(last, "prefetch"), Some(sim::edmd::PrefetchPolicy::for_n(500).name()));
    serde_json::from_str::<serde_json::Value>(last).expect("valid JSON");
}

fn bounded(bin: &str, args: &[&str]) -> Output {
    let mut child =
        Command::new(bin).args(args).env("RUST_BACKTRACE", "1").stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(30) {
            child.kill().unwrap();
            panic!("{bin} {args:?} still running after 30 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Help on request; bad input refused with the flag or parameter named and
/// its allowed values, once, without a panic or a backtrace, and no JSON.
#[test]
fn the_bench_binaries_have_help_and_clean_errors() {
    let edmd = env!("CARGO_BIN_EXE_edmd-bench");
    let dsmc = env!("CARGO_BIN_EXE_dsmc-bench");
    for bin in [edmd, dsmc] {
        let out = bounded(bin, &["--help"]);
        assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).contains("--"), "{bin} --help");
    }
    for (bin, args, needle) in [
        (edmd, &["--density", "0"][..], "density"),
        (edmd, &["--alpha", "1.5"][..], "alpha"),
        (edmd, &["--alpha", "NaN"][..], "alpha"),
        (edmd, &["--n", "100000000000"][..], "n_particles"),
        (edmd, &["--collisions-per-particle", "NaN"][..], "allowed: a finite number > 0"),
        (edmd, &["--prefetch-ab", "hints,all"][..], "allowed: off, hints, deep, pipeline"),
        (edmd, &["--rounds", "0"][..], "--rounds"),
        (edmd, &["--queue", "tree"][..], "--queue"),
        (dsmc, &["--shear-rate", "1e300"][..], "shear_rate"),
        (dsmc, &["--collisions-per-particle", "NaN"][..], "--collisions-per-particle"),
    ] {
        let out = bounded(bin, args);
        let err = String::from_utf8_lossy(&out.stderr);
        let code = out.status.code();
        assert!(matches!(code, Some(1) | Some(2)), "{bin} {args:?}: exit {code:?}: {err}");
        assert!(err.contains(needle) && !err.contains("panicked") && !err.contains("internal engine error"), "{args:?}: {err}");
        assert!(!err.contains("stack backtrace"), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}: no JSON on an error");
    }
}

/// The two queues pop the same events in the hold model, and the prefetch
/// A/B run reports both policies by name.
#[test]
fn queues_and_prefetch_ab_modes_report_json() {
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_edmd-bench")).args(args).output().unwrap();
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8(out.stdout).unwrap();
        serde_json::from_str::<serde_json::Value>(text.lines().last().unwrap()).unwrap()
    };
    let q = run(&["--queues", "--n", "300"]);
    assert_eq!(q["same_pops"], true, "{q}");
    let ab = run(&["--n", "300", "--warmup", "1", "--prefetch-ab", "off,pipeline", "--rounds", "2", "--chunk", "1"]);
    assert_eq!(ab["prefetch_ab"], serde_json::json!(["off", "pipeline"]), "{ab}");
}
