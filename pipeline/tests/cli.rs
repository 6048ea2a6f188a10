//! The stage binaries end to end: `predict` both ways, bad input writes
//! nothing, and a tiny simulate -> reduce run on the DSMC engine (resumed,
//! sharded and reduced).

use pipeline::table::{read_reduced, read_theory};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("usf-cli-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }
    fn path(&self, p: &str) -> PathBuf {
        self.0.join(p)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn run(bin: &str, args: &[&str], cwd: &Path) -> Output {
    Command::new(bin).args(args).current_dir(cwd).output().expect("binary runs")
}

fn files_under(d: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(d) {
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files_under(&p));
            } else {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

const PREDICT: &str = env!("CARGO_BIN_EXE_predict");
const SIMULATE: &str = env!("CARGO_BIN_EXE_simulate");
const REDUCE: &str = env!("CARGO_BIN_EXE_reduce");

#[test]
fn predict_stdout_matches_the_library() {
    let d = Scratch::new("stdout");
    let out = run(PREDICT, &["--alpha", "0.5,0.8,0.9", "--routes", "exact", "--quantities", "B22_0,c4"], &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("route,alpha,quantity,s,value"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6);
    let cond = theory::Conditions::default();
    for r in &rows {
        assert_eq!(r[0], "exact");
        assert_eq!(r[3], "", "one-time s is empty");
        let alpha: f64 = r[1].parse().unwrap();
        let q = theory::Quantity::from_name(r[2]).unwrap();
        let want = theory::evaluate(theory::Route::Exact, alpha, q, None, &cond).unwrap().unwrap();
        let got: f64 = r[4].parse().unwrap();
        assert_eq!(got, want, "CSV must carry the full f64");
    }
    assert!(files_under(&d.0).is_empty(), "stdout mode writes no file");
}

#[test]
fn predict_rejects_bad_input_and_writes_nothing() {
    let d = Scratch::new("bad");
    for (args, needles) in [
        (vec!["--alpha", "0.5,1.5"], vec!["--alpha[1]", "(0, 1]"]),
        (vec!["--alpha", "0.5", "--routes", "exact,fast"], vec!["--routes[1]", "paper, exact, printed"]),
        (vec!["--alpha", "0.5", "--quantities", "B22"], vec!["--quantities[0]", "B22_0"]),
        (vec!["--alpha", "0.5", "--quantities", "B22_s"], vec!["--s", "s grid"]),
    ] {
        let out = run(PREDICT, &args, &d.0);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
        }
        assert!(out.stdout.is_empty());
    }
    let cfg = d.path("t.toml");
    std::fs::write(&cfg, "routes = [\"exact\"]\nquantities = [\"c4\"]\nalpha = []\n").unwrap();
    let out = run(PREDICT, &["--config", cfg.to_str().unwrap(), "--out", "theory"], &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("t.toml") && err.contains("`alpha`") && err.contains("non-empty"), "{err}");
    assert!(!d.path("theory").exists(), "a bad config writes nothing");
}

#[test]
fn a_user_error_prints_once_without_a_backtrace_whatever_rust_backtrace_says() {
    let d = Scratch::new("backtrace");
    for bt in ["0", "1", "full"] {
        let out =
            Command::new(PREDICT).args(["--alpha", "0.5,1.5"]).env("RUST_BACKTRACE", bt).current_dir(&d.0).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "RUST_BACKTRACE={bt}: {err}");
        assert_eq!(err.matches("--alpha[1]").count(), 1, "RUST_BACKTRACE={bt}: the message once: {err}");
        assert!(!err.contains("backtrace") && !err.contains("main.rs") && !err.contains(" at "), "RUST_BACKTRACE={bt}: {err}");
    }
}

#[test]
fn predict_config_writes_csv_and_parquet() {
    let d = Scratch::new("config");
    let cfg = d.path("curves.toml");
    std::fs::write(
        &cfg,
        "routes = [\"paper\", \"exact\"]\nquantities = [\"B22_s_norm\", \"lambda2\"]\nalpha = [0.8, 0.9]\ns = { from = 0, to = \
        4, steps = 5 }\n",
    )
    .unwrap();
    let out = run(PREDICT, &["--config", cfg.to_str().unwrap(), "--out", "theory"], &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = read_theory(&d.path("theory/curves.csv")).unwrap();
    let pq = read_theory(&d.path("theory/curves.parquet")).unwrap();
    assert_eq!(csv, pq);
    // 2 routes x (2 alphas x 5 s + 2 alphas x 1).
    assert_eq!(csv.len(), 2 * (10 + 2));
    for r in csv.iter().filter(|r| r.quantity == "B22_s_norm" && r.s == Some(0.0)) {
        assert!((r.value - 1.0).abs() < 1e-12, "normalised at s = 0: {r:?}");
    }
}

const TINY_RUNS: &str = r#"
[runs.scan]
engine = "dsmc"
n_particles = 200
density = 0.02
shear_rate = 6.32e-3
alpha = [0.7, 0.9]
base_seed = 11
trajectories = 4
transient_relaxation_times = 3.0
measure_collisions_per_particle = 40
sample_every_s = 0.5

[runs.tt]
engine = "dsmc"
n_particles = 200
density = 0.02
shear_rate = 6.32e-3
alpha = [0.9]
base_seed = 12
trajectories = 3
transient_relaxation_times = 3.0
measure_collisions_per_particle = 40
sample_every_s = 0.2
max_lag_s = 2.0
"#;

const TINY_FIG1: &str = r#"
runs = ["scan"]
[reduced]
quantities = ["B22_0", "B33_0", "c4"]
[plot]
"#;

const TINY_FIG5: &str = r#"
runs = ["tt"]
[reduced]
quantities = ["B22_s", "B22_s_norm", "B33_s_norm"]
"#;

/// `figs/` in `d`: the tiny runs and two figures on them.
fn tiny_figures(d: &Scratch) {
    std::fs::create_dir_all(d.path("figs")).unwrap();
    std::fs::write(d.path("figs/runs.toml"), TINY_RUNS).unwrap();
    std::fs::write(d.path("figs/fig1.toml"), TINY_FIG1).unwrap();
    std::fs::write(d.path("figs/fig5.toml"), TINY_FIG5).unwrap();
}

#[test]
fn simulate_resume_shard_and_reduce_on_dsmc() {
    let d = Scratch::new("e2e");
    tiny_figures(&d);
    let common = ["--figures-dir", "figs", "--profile", "quick"];

    // Full run with 2 threads.
    let mut a = common.to_vec();
    a.extend(["--data", "full", "--threads", "2"]);
    let a_args = a.clone();
    let out = run(SIMULATE, &a, &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let trajs: Vec<_> =
        files_under(&d.path("full/runs")).into_iter().filter(|p| p.extension().is_some_and(|e| e == "parquet")).collect();
    assert_eq!(trajs.len(), 2 * 4 + 3);

    // Resume: nothing left to run.
    let out = run(SIMULATE, &a, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.contains("11 cached") && err.contains("0 to run"), "{err}");

    // Two shards with one thread each into another cache: same trajectories.
    for k in ["1/2", "2/2"] {
        let mut s = common.to_vec();
        s.extend(["--data", "sharded", "--threads", "1", "--shard", k]);
        let out = run(SIMULATE, &s, &d.0);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    for p in &trajs {
        let rel = p.strip_prefix(d.path("full")).unwrap();
        let q = d.path("sharded").join(rel);
        let (ta, ia, _) = pipeline::trajectory_io::read_trajectory(p).unwrap();
        let (tb, ib, _) = pipeline::trajectory_io::read_trajectory(&q).unwrap();
        assert_eq!(ia, ib);
        assert_eq!(ta, tb, "{rel:?} depends on threads or shards");
    }

    // Reduce; a partial cache is refused.
    let mut r = common.to_vec();
    r.extend(["--data", "full", "--out", "reduced"]);
    let out = run(REDUCE, &r, &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = read_reduced(&d.path("reduced/fig1.parquet")).unwrap();
    assert_eq!(rows, read_reduced(&d.path("reduced/fig1.csv")).unwrap());
    for alpha in [0.7, 0.9] {
        let get = |q: &str| rows.iter().find(|x| x.alpha == alpha && x.quantity == q).unwrap_or_else(|| panic!("{q}"));
        let b22 = get("B22_0");
        assert_eq!((b22.source.as_str(), b22.n_traj), ("dsmc", 4));
        assert!(b22.value.is_finite() && b22.value > 0.0 && b22.stderr.unwrap() > 0.0, "{b22:?}");
        assert!(get("c4").value > 1.0);
        assert_eq!(get("n_unstable").value, 0.0, "DSMC is homogeneous");
        assert_eq!(get("n_failed").value, 0.0);
        // Independent route: pool the raw samples here and recompute T_s and
        // B22_0 = Var(sum c^2) / N directly.
        let dir = std::fs::read_dir(d.path("full/runs"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| {
                let m = pipeline::cache::read_manifest(p).unwrap();
                m.spec.system.alpha == alpha && m.info.run == "scan"
            })
            .unwrap();
        let (mut n, mut sx, mut sxx, mut count) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..4 {
            let (tr, _, checked) = pipeline::trajectory_io::read_trajectory(&pipeline::cache::trajectory_path(&dir, i)).unwrap();
            assert_eq!(checked, pipeline::trajectory_io::Checked::Verified);
            for smp in &tr.samples {
                n += 1.0;
                sx += smp.moments.v2;
                sxx += smp.moments.v2 * smp.moments.v2;
                count += smp.moments.count;
            }
        }
        let particles = count / n;
        let vs2 = sx / count;
        let t_direct = vs2 / 2.0;
        let b22_direct = (sxx / n - (sx / n).powi(2)) / (particles * vs2 * vs2);
        let ts = get("T_s");
        assert!((ts.value / t_direct - 1.0).abs() < 1e-12, "{ts:?} vs {t_direct}");
        assert!((b22.value / b22_direct - 1.0).abs() < 1e-9, "{b22:?} vs {b22_direct}");
        // Units sanity: DSMC solves the Boltzmann equation, whose T_s the
        // theory's Grad-type steady state gives to ~10% at alpha = 0.7.
        let t_theory = theory::steady_temperature(alpha, &theory::Conditions::default()).unwrap();
        assert!((ts.value / t_theory - 1.0).abs() < 0.25, "{ts:?} vs {t_theory}");
    }
    let rows = read_reduced(&d.path("reduced/fig5.parquet")).unwrap();
    let norm: Vec<_> = rows.iter().filter(|x| x.quantity == "B22_s_norm").collect();
    assert_eq!(norm.len(), 11, "lags 0..=2.0/0.2");
    assert_eq!(norm[0].s, Some(0.0));
    assert!((norm[0].value - 1.0).abs() < 1e-12);
    assert!(norm.windows(2).all(|w| w[1].s > w[0].s));
    assert!(d.path("reduced/fig5.meta.toml").is_file());

    // A trajectory of another alpha copied over one of this run: refused, naming the file.
    let (a, b) =
        (&trajs[0], trajs.iter().find(|p| p.parent() != trajs[0].parent() && p.file_name() == trajs[0].file_name()).unwrap());
    let saved = std::fs::read(a).unwrap();
    std::fs::copy(b, a).unwrap();
    let out = run(REDUCE, &r, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success()
            && err.contains("foreign or misplaced")
            && err.contains(&a.strip_prefix(&d.0).unwrap().display().to_string()),
        "{err}"
    );
    // Half a file: refused with the remedy.
    std::fs::write(a, &saved[..saved.len() / 2]).unwrap();
    let out = run(REDUCE, &r, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("delete the file and rerun `simulate`"), "{err}");
    // simulate checks what it finds cached: the half file and a foreign one are moved aside (kept)
    // and simulated again, to the same bytes
    let other = trajs.iter().find(|p| p.parent() == a.parent() && *p != a).unwrap();
    let other_saved = std::fs::read(other).unwrap();
    std::fs::copy(b, other).unwrap();
    let out = run(SIMULATE, &a_args, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(err.matches("moved aside").count(), 2, "one line per file: {err}");
    assert!(err.contains("2 to run") && err.contains("2 trajectories written"), "{err}");
    assert_eq!(std::fs::read(a).unwrap(), saved, "re-simulated to the same bytes");
    assert_eq!(std::fs::read(other).unwrap(), other_saved, "re-simulated to the same bytes");
    let kept: Vec<_> = files_under(a.parent().unwrap())
        .into_iter()
        .filter(|p| p.file_name().unwrap().to_string_lossy().contains(".corrupt-"))
        .collect();
    assert_eq!(kept.len(), 2, "moved aside, never deleted: {kept:?}");
    assert!(kept.iter().any(|k| std::fs::read(k).unwrap() == saved[..saved.len() / 2]));
    for k in kept {
        std::fs::remove_file(k).unwrap();
    }

    // An edited manifest is refused by reduce and by simulate; a deleted one is rewritten by simulate.
    let manifest = a.parent().unwrap().join("manifest.toml");
    let text = std::fs::read_to_string(&manifest).unwrap();
    let seed_line = text.lines().find(|l| l.starts_with("base_seed")).unwrap().to_string();
    std::fs::write(&manifest, text.replace(&seed_line, "base_seed = 424242")).unwrap();
    let out = run(REDUCE, &r, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("different run"), "{err}");
    assert_eq!(err.matches("different run").count(), 1, "the message once: {err}");
    let out = run(SIMULATE, &a_args, &d.0);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("different run"));
    std::fs::remove_file(&manifest).unwrap();
    let out = run(REDUCE, &r, &d.0);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("manifest"));
    let out = run(SIMULATE, &a_args, &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(&manifest).unwrap(), text, "simulate rewrites the same manifest");
    let out = run(REDUCE, &r, &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    std::fs::remove_file(&trajs[0]).unwrap();
    let out = run(REDUCE, &r, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("missing"), "{err}");
}

/// Fresh data roots written by processes started together: every trajectory exactly once in
/// all, and the same bytes as one process alone.
#[test]
fn concurrent_runs_and_shards_split_the_work_and_agree_with_one_run() {
    let d = Scratch::new("concurrent");
    tiny_figures(&d);
    let args = |data: &str, extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = ["--figures-dir", "figs", "--profile", "quick", "--threads", "1", "--data", data, "--quiet"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let out = run(SIMULATE, &args("single", &[]).iter().map(String::as_str).collect::<Vec<_>>(), &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let single = files_under(&d.path("single/runs"));
    assert_eq!(single.iter().filter(|p| p.extension().is_some_and(|e| e == "parquet")).count(), 11);
    let written = |err: &str| -> u64 {
        err.lines().find_map(|l| l.strip_prefix("simulate: ")?.split_once(" trajectories written")?.0.parse().ok()).unwrap_or(0)
    };
    for attempt in 0..4 {
        for extra in [[].as_slice(), &["--shard"]] {
            let data = format!("try{attempt}-{}", extra.len());
            let pair: Vec<_> = (0..2)
                .map(|k| {
                    let shard = format!("{}/2", k + 1);
                    let mut a = args(&data, &[]);
                    if !extra.is_empty() {
                        a.extend(["--shard".to_string(), shard]);
                    }
                    Command::new(SIMULATE)
                        .args(&a)
                        .current_dir(&d.0)
                        .stderr(std::process::Stdio::piped())
                        .stdout(std::process::Stdio::null())
                        .spawn()
                        .unwrap()
                })
                .collect();
            let outs: Vec<_> = pair.into_iter().map(|c| c.wait_with_output().unwrap()).collect();
            let mut total = 0;
            for o in &outs {
                let err = String::from_utf8_lossy(&o.stderr);
                assert!(o.status.success(), "try {attempt} {extra:?}: {err}");
                total += written(&err);
            }
            assert_eq!(total, 11, "try {attempt} {extra:?}: each trajectory simulated once in all");
            let files = files_under(&d.path(&data).join("runs"));
            assert_eq!(files.len(), single.len(), "no temporaries or claims left: {files:?}");
            for (p, q) in single.iter().zip(&files) {
                assert_eq!(p.strip_prefix(d.path("single")).unwrap(), q.strip_prefix(d.path(&data)).unwrap());
                assert_eq!(std::fs::read(p).unwrap(), std::fs::read(q).unwrap(), "{q:?}");
            }
        }
    }
}

#[test]
fn failed_trajectories_give_a_nonzero_exit_with_the_count() {
    let d = Scratch::new("collapse");
    std::fs::create_dir_all(d.path("figs")).unwrap();
    // alpha = 0.05 at density 0.5: inelastic collapse within a few hundred collisions
    std::fs::write(
        d.path("figs/runs.toml"),
        TINY_RUNS
            .replacen("engine = \"dsmc\"", "engine = \"edmd\"", 1)
            .replacen("density = 0.02", "density = 0.5", 1)
            .replacen("alpha = [0.7, 0.9]", "alpha = [0.05]", 1)
            .replacen("trajectories = 4", "trajectories = 2", 1),
    )
    .unwrap();
    std::fs::write(d.path("figs/fig1.toml"), TINY_FIG1).unwrap();
    let args = ["--figures-dir", "figs", "--profile", "quick", "--data", "data", "--figures", "fig1"];
    let out = run(SIMULATE, &args, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("2 of 2 trajectories failed") && err.contains("inelastic collapse"), "{err}");
    let out = run(SIMULATE, &args, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "a rerun does not hide them: {err}");
    assert!(err.contains("2 trajectories failed in an earlier run"), "{err}");
}

#[test]
fn paper_check_refuses_an_empty_or_foreign_page() {
    let d = Scratch::new("paper-check");
    std::fs::write(d.path("hello.html"), "<html>hello</html>").unwrap();
    for page in ["/dev/null", "hello.html"] {
        let out = run(env!("CARGO_BIN_EXE_paper"), &["--check", page], &d.0);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{page}: {err}");
        assert!(err.contains("not a page of this report") && err.contains("1 check failure"), "{page}: {err}");
    }
}

/// Runs `bin` and kills it after `secs`: a hang is a test failure, not a stuck suite.
fn run_bounded(bin: &str, args: &[&str], cwd: &Path, secs: u64) -> Output {
    let mut child = Command::new(bin)
        .args(args)
        .current_dir(cwd)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed().as_secs() >= secs {
            child.kill().unwrap();
            panic!("{bin} {args:?} still running after {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn bad_input_is_refused_quickly_with_the_file_key_or_range() {
    let d = Scratch::new("bounded");
    tiny_figures(&d);
    let fifo = d.path("fifo.toml");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let big = d.path("big.toml");
    std::fs::write(&big, "# padding\n".repeat(200_000)).unwrap();
    let zero_dir = d.path("zero");
    std::fs::create_dir_all(&zero_dir).unwrap();
    std::os::unix::fs::symlink("/dev/zero", zero_dir.join("runs.toml")).unwrap();
    std::fs::create_dir_all(d.path("empty")).unwrap();
    std::fs::copy(d.path("figs/runs.toml"), d.path("empty/runs.toml")).unwrap();
    let sim = |extra: &[&str]| {
        let mut a = vec!["--data", "data", "--dry-run"];
        if !extra.contains(&"--profile") {
            a.extend(["--profile", "quick"]);
        }
        a.extend_from_slice(extra);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let cases: Vec<(&str, Vec<String>, Vec<&str>)> = vec![
        (PREDICT, vec!["--config".into(), fifo.display().to_string()], vec!["fifo.toml", "not a regular file"]),
        (PREDICT, vec!["--config".into(), big.display().to_string()], vec!["big.toml", "at most 1048576 bytes"]),
        (SIMULATE, sim(&["--figures-dir", "zero"]), vec!["runs.toml", "not a regular file"]),
        (SIMULATE, sim(&["--figures-dir", "empty"]), vec!["empty", "at least one figure config"]),
        (SIMULATE, sim(&["--figures-dir", "figs", "--threads", "1000000000"]), vec!["--threads", "allowed: 1 to 1024"]),
        (SIMULATE, sim(&["--figures-dir", "figs", "--threads", "0"]), vec!["--threads", "allowed: 1 to 1024"]),
        (SIMULATE, sim(&["--figures-dir", "figs", "--figures", "fig9"]), vec!["--figures", "fig1, fig5"]),
        (SIMULATE, sim(&["--figures-dir", "figs", "--profile", "bogus"]), vec!["unknown profile", "paper, quick"]),
        (
            env!("CARGO_BIN_EXE_check-figures"),
            vec!["--profile".into(), "quick".into(), "--curve-rtol".into(), "inf".into()],
            vec!["--curve-rtol", "finite number > 0"],
        ),
        (
            env!("CARGO_BIN_EXE_check-figures"),
            vec!["--profile".into(), "quick".into(), "--z-max=-1".into()],
            vec!["--z-max", "finite number > 0"],
        ),
    ];
    for (bin, args, needles) in cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = run_bounded(bin, &a, &d.0, 20);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded: {err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
        }
        assert!(!d.path("data").exists(), "{args:?}: nothing written");
    }
}

#[test]
fn simulate_into_a_log_prints_progress_lines() {
    let d = Scratch::new("log");
    tiny_figures(&d);
    let args = ["--figures-dir", "figs", "--profile", "quick", "--data", "data", "--threads", "1", "--log-every", "0.001"];
    let out = run(SIMULATE, &args, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.contains("collisions/s, ETA")).collect();
    assert!(!lines.is_empty(), "stderr is a pipe here, so progress lines: {err}");
    assert!(lines.iter().all(|l| l.contains("/11 trajectories") && l.contains(" %)")), "{lines:?}");
    let mut q = args.to_vec();
    q[5] = "quiet";
    q.push("--quiet");
    let quiet = run(SIMULATE, &q, &d.0);
    let err = String::from_utf8_lossy(&quiet.stderr);
    assert!(quiet.status.success() && err.contains("11 trajectories written") && !err.contains("ETA"), "--quiet: none: {err}");
}

#[test]
fn plan_json_lists_the_jobs_and_run_selects_one_job_and_shard() {
    let d = Scratch::new("plan");
    tiny_figures(&d);
    let common = ["--figures-dir", "figs", "--profile", "quick", "--data", "data"];
    let mut a = common.to_vec();
    a.push("--plan-json");
    let out = run(SIMULATE, &a, &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let plan: serde_json::Value = serde_json::from_slice(&out.stdout).expect("the plan is JSON");
    assert_eq!(plan["profile"], "quick");
    let jobs = plan["jobs"].as_array().unwrap();
    // runs `scan` (alpha 0.7, 0.9; 4 trajectories) and `tt` (alpha 0.9; 3 trajectories), N = 200
    assert_eq!(jobs.len(), 3);
    let traj: Vec<u64> = jobs.iter().map(|j| j["trajectories"].as_u64().unwrap()).collect();
    assert_eq!(traj.iter().sum::<u64>(), 11);
    for j in jobs {
        assert_eq!(j["engine"], "dsmc");
        assert_eq!(j["n_particles"], 200);
        // N/2 collisions per collision per particle, transient and window (40 cpp)
        let c = j["collisions_per_trajectory"].as_f64().unwrap();
        assert!(c > 200.0 / 2.0 * 40.0, "{c}");
    }
    let figures = plan["figures"].as_array().unwrap();
    let jobs_of = |name: &str| figures.iter().find(|f| f["name"] == name).unwrap()["jobs"].as_array().unwrap().len();
    assert_eq!((jobs_of("fig1"), jobs_of("fig5")), (2, 1));
    assert!(!d.path("data").exists(), "--plan-json writes nothing");

    // one job's second shard of two: trajectories 1 and 3 of that key only
    let key = jobs.iter().find(|j| j["trajectories"] == 4).unwrap()["key"].as_str().unwrap().to_string();
    let mut s = common.to_vec();
    s.extend(["--run", &key, "--shard", "2/2", "--threads", "1"]);
    let out = run(SIMULATE, &s, &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let written: Vec<String> = files_under(&d.path("data/runs"))
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "parquet"))
        .map(|p| p.strip_prefix(d.path("data/runs")).unwrap().display().to_string())
        .collect();
    assert_eq!(written, [format!("{key}/traj-00001.parquet"), format!("{key}/traj-00003.parquet")]);

    // a key that is not in the plan is refused, naming it
    let mut s = common.to_vec();
    s.extend(["--run", "dsmc-n200-alpha0.5000-0000000000000000"]);
    let out = run(SIMULATE, &s, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("--run dsmc-n200-alpha0.5000-0000000000000000: no job of the plan"), "{err}");
}

/// A measured start through the binaries: the plan lists the pre-run before the job that waits
/// for it; a shard of the job runs the whole pre-run first; `reduce` refuses a run whose pre-run
/// is gone, naming it, and reads the run once it is back.
#[test]
fn a_measured_start_runs_its_pre_run_first_whatever_the_shard() {
    let d = Scratch::new("measured-start");
    tiny_figures(&d);
    let runs = TINY_RUNS.replacen(
        "sample_every_s = 0.5\n",
        "sample_every_s = 0.5\nstart = \"measured\"\nprerun_trajectories = 2\nprerun_transient_relaxation_times = 4\n\
         prerun_collisions_per_particle = 20\n",
        1,
    );
    std::fs::write(d.path("figs/runs.toml"), runs).unwrap();
    let common = ["--figures-dir", "figs", "--profile", "quick", "--data", "data"];
    let mut a = common.to_vec();
    a.extend(["--plan-json", "--figures", "fig1"]);
    let out = run(SIMULATE, &a, &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let plan: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let jobs = plan["jobs"].as_array().unwrap();
    assert_eq!(jobs.len(), 4, "two pre-runs, two jobs");
    let key = |j: &serde_json::Value| j["key"].as_str().unwrap().to_string();
    let (pre, main) = (key(&jobs[0]), key(&jobs[2]));
    assert_eq!(jobs[0]["run"], "scan (pre-run)");
    assert_eq!(jobs[2]["after"], serde_json::json!([pre]));
    let fig1: Vec<String> = plan["figures"][0]["jobs"].as_array().unwrap().iter().map(|k| k.as_str().unwrap().into()).collect();
    assert_eq!(fig1, [main.clone(), key(&jobs[3])], "a figure reads the runs, not their pre-runs");

    let mut s = common.to_vec();
    s.extend(["--figures", "fig1", "--run", &main, "--shard", "2/2", "--threads", "1"]);
    let out = run(SIMULATE, &s, &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let names = |k: &str| -> Vec<String> {
        let dir = d.path("data/runs").join(k);
        let mut v: Vec<String> = std::fs::read_dir(dir).map_or(Vec::new(), |r| {
            r.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).filter(|n| n.ends_with(".parquet")).collect()
        });
        v.sort();
        v
    };
    assert_eq!(names(&pre), ["traj-00000.parquet", "traj-00001.parquet"], "the whole pre-run");
    assert_eq!(names(&main), ["traj-00001.parquet", "traj-00003.parquet"], "the job's shard only");
    let manifest = std::fs::read_to_string(d.path("data/runs").join(&main).join("manifest.toml")).unwrap();
    assert!(
        manifest.contains(&format!("start_measured_by = \"{pre}\"")) && manifest.contains("[spec.system.initial_stress]"),
        "{manifest}"
    );

    // the rest, then reduce; without the pre-run, reduce names it
    let mut s = common.to_vec();
    s.extend(["--figures", "fig1", "--threads", "2"]);
    assert!(run(SIMULATE, &s, &d.0).status.success());
    std::fs::rename(d.path("data/runs").join(&pre), d.path("aside")).unwrap();
    let r = ["--figures-dir", "figs", "--profile", "quick", "--data", "data", "--figures", "fig1", "--out", "reduced"];
    let out = run(REDUCE, &r, &d.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains(&format!("the pre-run {pre}")) && err.contains("not simulated yet"), "{err}");
    std::fs::rename(d.path("aside"), d.path("data/runs").join(&pre)).unwrap();
    let out = run(REDUCE, &r, &d.0);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}
