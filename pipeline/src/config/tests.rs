//! Validation tests: every error names the file, the key and what is allowed.

use super::*;
use std::path::{Path, PathBuf};

const RUNS: &str = r#"
[runs.scan]
engine = "edmd"
density = 0.02
shear_rate = 6.32e-3
alpha = [0.7, 0.9]
base_seed = 1
transient_relaxation_times = 5.0
measure_collisions_per_particle = 150
sample_every_s = 0.5

[runs.scan.paper]
n_particles = 2000
trajectories = 300

[runs.scan.quick]
n_particles = 500
trajectories = 8

[runs.tt]
engine = "dsmc"
collision_rate_factor = 1.025
n_particles = 1000
density = 0.02
shear_rate = 6.32e-3
alpha = [0.9]
base_seed = 2
trajectories = 4
transient_relaxation_times = 3
measure_collisions_per_particle = 150
sample_every_s = 0.1
max_lag_s = 20
"#;

const FIG: &str = r#"
runs = ["scan"]

[reduced]
quantities = ["B22_0", "c4"]

[theory]
routes = ["paper", "exact"]
quantities = ["B22_0"]
alpha = { from = 0.5, to = 1.0, steps = 11 }

[plot]
anything = { the = "plot stage's" }
"#;

struct Dir(PathBuf);

impl Dir {
    fn new(name: &str) -> Dir {
        let d = std::env::temp_dir().join(format!("usf-config-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Dir(d)
    }
    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Loads a runs file and one figure config from a fresh directory.
fn load_with(runs: &str, fig: &str) -> (Dir, Result<Figures, ConfigError>) {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let d = Dir::new(&format!("case{}", N.fetch_add(1, std::sync::atomic::Ordering::Relaxed)));
    d.write("runs.toml", runs);
    d.write("fig1.toml", fig);
    let r = Figures::load(&d.0);
    (d, r)
}

fn assert_err(r: Result<Figures, ConfigError>, file: &str, key: &str, allowed_contains: &str) {
    let e = r.expect_err("config must be rejected");
    let msg = e.to_string();
    assert_eq!(e.file().file_name().unwrap().to_str().unwrap(), file, "{msg}");
    assert_eq!(e.key(), Some(key), "{msg}");
    assert!(msg.contains(allowed_contains), "`{allowed_contains}` not in: {msg}");
    assert!(msg.contains(file), "file not named in: {msg}");
}

#[test]
fn valid_config_loads_and_profiles_override() {
    let (_d, r) = load_with(RUNS, FIG);
    let f = r.unwrap();
    let paper = f.runs.resolve("scan", Profile::Paper).unwrap();
    let quick = f.runs.resolve("scan", Profile::Quick).unwrap();
    assert_eq!((paper.n_particles, paper.trajectories), (2000, 300));
    assert_eq!((quick.n_particles, quick.trajectories), (500, 8));
    assert_eq!(paper.alpha, vec![0.7, 0.9]);
    assert_eq!(paper.source, "md");
    assert!(!paper.is_two_time());
    let tt = f.runs.resolve("tt", Profile::Quick).unwrap();
    assert_eq!(tt.source, "dsmc");
    assert_eq!(tt.max_lag_s, Some(20.0));
    let fig = &f.figures[0];
    assert_eq!(fig.name, "fig1");
    let th = fig.theory.as_ref().unwrap();
    assert_eq!(th.name, "fig1");
    assert_eq!(th.alpha.len(), 11);
    assert!(th.s.is_empty());
    // The [plot] table is passed through untouched.
    assert_eq!(fig.plot["anything"]["the"].as_str(), Some("plot stage's"));
    // Union of runs: each once.
    let figs: Vec<_> = f.figures.iter().collect();
    assert_eq!(f.runs_for(&figs, Profile::Quick).unwrap().len(), 1);
}

#[test]
fn unknown_key_in_runs_is_named() {
    let runs = RUNS.replace("base_seed = 1", "base_seed = 1\nalpah = [0.5]");
    let (_d, r) = load_with(&runs, FIG);
    assert_err(r, "runs.toml", "runs.scan.alpah", "unknown field `alpah`");
}

#[test]
fn unknown_key_in_profile_table_is_named() {
    let runs = RUNS.replace("trajectories = 8", "trajectories = 8\ntrajectorys = 9");
    let (_d, r) = load_with(&runs, FIG);
    assert_err(r, "runs.toml", "runs.scan.quick.trajectorys", "expected one of");
}

#[test]
fn wrong_type_is_named() {
    let runs = RUNS.replace("n_particles = 500", "n_particles = \"many\"");
    let (_d, r) = load_with(&runs, FIG);
    assert_err(r, "runs.toml", "runs.scan.quick.n_particles", "invalid type");
}

#[test]
fn unknown_engine_lists_engines() {
    let runs = RUNS.replace("engine = \"edmd\"", "engine = \"md\"");
    let (_d, r) = load_with(&runs, FIG);
    assert_err(r, "runs.toml", "runs.scan.engine", "edmd");
}

#[test]
fn alpha_out_of_range_in_a_run() {
    let runs = RUNS.replace("alpha = [0.7, 0.9]", "alpha = [0.7, 1.0]");
    let (_d, r) = load_with(&runs, FIG);
    assert_err(r, "runs.toml", "runs.scan.alpha[1]", "(0, 1)");
}

#[test]
fn repeated_alpha_in_a_run() {
    let runs = RUNS.replace("alpha = [0.7, 0.9]", "alpha = [0.7, 0.7]");
    let (_d, r) = load_with(&runs, FIG);
    assert_err(r, "runs.toml", "runs.scan.alpha", "at most once");
}

#[test]
fn missing_key_after_merge() {
    let runs = RUNS.replace("n_particles = 500\n", "");
    let (_d, r) = load_with(&runs, FIG);
    let e = r.unwrap_err();
    assert!(matches!(e, ConfigError::Missing { .. }), "{e}");
    assert!(e.key().unwrap().contains("runs.scan.n_particles"), "{e}");
    assert!(e.to_string().contains("runs.toml"));
}

#[test]
fn ranges_are_checked() {
    for (from, to, key, allowed) in [
        ("trajectories = 8", "trajectories = 1", "runs.scan.quick.trajectories", "[2, 100000]"),
        (
            "density = 0.02\nshear_rate = 6.32e-3\nalpha = [0.7",
            "density = 0.9\nshear_rate = 6.32e-3\nalpha = [0.7",
            "runs.scan.density",
            "(0, 0.5]",
        ),
        ("sample_every_s = 0.5", "sample_every_s = 30", "runs.scan.sample_every_s", "at least 10 samples"),
        ("max_lag_s = 20", "max_lag_s = 40", "runs.tt.max_lag_s", "half the measurement window"),
        (
            "transient_relaxation_times = 5.0",
            "transient_relaxation_times = -1",
            "runs.scan.transient_relaxation_times",
            "[0, 100]",
        ),
    ] {
        let runs = RUNS.replacen(from, to, 1);
        assert_ne!(runs, RUNS, "{from}");
        let (_d, r) = load_with(&runs, FIG);
        assert_err(r, "runs.toml", key, allowed);
    }
}

/// An EDMD box too small for the cell grid is refused on load, naming the key and the fewest
/// disks the density allows ((4 sqrt(5)/2)^2 n = 20 x 0.21 = 4.2, rounded up: 5).
#[test]
fn an_edmd_box_too_small_for_its_cells_is_refused_on_load() {
    let small = RUNS.replacen("n_particles = 500", "n_particles = 4", 1).replacen("density = 0.02", "density = 0.21", 1);
    assert_err(load_with(&small, FIG).1, "runs.toml", "runs.scan.quick.n_particles", "at least 5 at density 0.21");
    let fits = RUNS.replacen("n_particles = 500", "n_particles = 5", 1).replacen("density = 0.02", "density = 0.21", 1);
    load_with(&fits, FIG).1.expect("the smallest box loads");
}

#[test]
fn rate_factor_is_dsmc_only() {
    let runs = RUNS.replace("engine = \"edmd\"", "engine = \"edmd\"\ncollision_rate_factor = 1.1");
    let (_d, r) = load_with(&runs, FIG);
    assert_err(r, "runs.toml", "runs.scan.collision_rate_factor", "edmd");
}

#[test]
fn final_velocities_are_dsmc_one_time_runs_of_the_measured_source() {
    let runs = RUNS.replace("engine = \"edmd\"", "engine = \"edmd\"\nfinal_velocities = true");
    assert_err(load_with(&runs, FIG).1, "runs.toml", "runs.scan.final_velocities", "dsmc only");
    let runs = RUNS.replace("collision_rate_factor = 1.025", "collision_rate_factor = 1.025\nfinal_velocities = true");
    assert_err(load_with(&runs, FIG).1, "runs.toml", "runs.tt.max_lag_s", "final_velocities");
    let one_time = RUNS.replace("max_lag_s = 20\n", "final_velocities = true\nsource = \"dsmc\"\n");
    assert_err(load_with(&one_time, FIG).1, "runs.toml", "runs.tt.source", "\"measured\"");
    let ok = RUNS.replace("max_lag_s = 20\n", "final_velocities = true\n");
    let (d, r) = load_with(&ok, FIG);
    r.expect("a one-time dsmc run with final velocities loads");
    let file = RunsFile::load(&d.0.join("runs.toml")).unwrap();
    let tt = file.resolve("tt", Profile::Quick).unwrap();
    assert!(tt.final_velocities);
    assert_eq!(tt.source, crate::quantity::MEASURED_SOURCE);
}

#[test]
fn a_measured_start_needs_its_pre_run_and_only_then() {
    let measured = "start = \"measured\"\nprerun_trajectories = 8\nprerun_transient_relaxation_times = 6\nprerun_collisions_per_particle = 50\n";
    let with = |extra: &str| RUNS.replacen("sample_every_s = 0.5\n", &format!("sample_every_s = 0.5\n{extra}"), 1);
    let (d, r) = load_with(&with(measured), FIG);
    r.expect("a measured start with its pre-run loads");
    let scan = RunsFile::load(&d.0.join("runs.toml")).unwrap().resolve("scan", Profile::Paper).unwrap();
    assert_eq!(
        scan.start,
        StartDef::Measured(PreRunDef { trajectories: 8, transient_relaxation_times: 6.0, measure_collisions_per_particle: 50.0 })
    );
    let (d, _) = load_with(RUNS, FIG);
    let plain = RunsFile::load(&d.0.join("runs.toml")).unwrap().resolve("scan", Profile::Paper).unwrap();
    assert_eq!(plain.start, StartDef::Maxwellian, "the default");
    // a profile table may override a pre-run key
    let quick = with(measured).replace("trajectories = 8\n\n[runs.tt]", "trajectories = 8\nprerun_trajectories = 2\n\n[runs.tt]");
    let (d, r) = load_with(&quick, FIG);
    r.unwrap();
    let q = RunsFile::load(&d.0.join("runs.toml")).unwrap().resolve("scan", Profile::Quick).unwrap();
    assert!(matches!(q.start, StartDef::Measured(PreRunDef { trajectories: 2, .. })), "{:?}", q.start);
    for (runs, key, allowed) in [
        (with("start = \"steady\"\n"), "runs.scan.start", "\"measured\""),
        (with("start = \"measured\"\n"), "runs.scan.prerun_trajectories", "[1, 1000]"),
        (with("prerun_trajectories = 4\n"), "runs.scan.prerun_trajectories", "unless start = \"measured\""),
        (with(&measured.replace("= 8", "= 0")), "runs.scan.prerun_trajectories", "[1, 1000]"),
        (with(&measured.replace("= 6", "= -1")), "runs.scan.prerun_transient_relaxation_times", "[0, 100]"),
        (with(&measured.replace("= 50", "= 0")), "runs.scan.prerun_collisions_per_particle", "(0, 100000]"),
        (with(&measured.replace("= 50", "= 5")), "runs.scan.prerun_collisions_per_particle", "10 samples"),
    ] {
        assert_err(load_with(&runs, FIG).1, "runs.toml", key, allowed);
    }
}

#[test]
fn figure_names_a_missing_run() {
    let fig = FIG.replace("runs = [\"scan\"]", "runs = [\"scan\", \"nope\"]");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "runs[1]", "scan, tt");
}

#[test]
fn figure_unknown_key_in_theory() {
    let fig = FIG.replace("routes = [\"paper\", \"exact\"]", "routes = [\"paper\", \"exact\"]\nroute = \"paper\"");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.route", "unknown field");
}

#[test]
fn figure_unknown_route_and_quantity() {
    let fig = FIG.replace("[\"paper\", \"exact\"]", "[\"paper\", \"exakt\"]");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.routes[1]", "paper, exact, printed");
    let fig = FIG.replace("quantities = [\"B22_0\"]\nalpha", "quantities = [\"B22\"]\nalpha");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.quantities[0]", "B22_0");
    let fig = FIG.replace("[\"B22_0\", \"c4\"]", "[\"B22_0\", \"c5\"]");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "reduced.quantities[1]", "cxcy3");
}

#[test]
fn theory_alpha_grid_is_checked() {
    let fig = FIG.replace("{ from = 0.5, to = 1.0, steps = 11 }", "{ from = 0.0, to = 1.0, steps = 11 }");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.alpha[0]", "(0, 1]");
    let fig = FIG.replace("{ from = 0.5, to = 1.0, steps = 11 }", "[]");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.alpha", "non-empty");
    let fig = FIG.replace("{ from = 0.5, to = 1.0, steps = 11 }", "{ from = 0.5, to = 1.0, step = 11 }");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.alpha", "from, to, steps");
    let fig = FIG.replace("{ from = 0.5, to = 1.0, steps = 11 }", "[1.2]");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.alpha[0]", "(0, 1]");
}

#[test]
fn s_grid_iff_two_time_quantity() {
    let fig = FIG.replace("quantities = [\"B22_0\"]\nalpha", "quantities = [\"B22_s\"]\nalpha");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.s", "s grid");
    let fig = FIG.replace("steps = 11 }", "steps = 11 }\ns = [0, 1]");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.s", "two-time quantity");
    let fig = FIG
        .replace("quantities = [\"B22_0\"]\nalpha", "quantities = [\"B22_s\"]\nalpha")
        .replace("steps = 11 }", "steps = 11 }\ns = [0, -1]");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "theory.s[1]", "[0, 1000000]");
}

#[test]
fn two_time_reduced_quantity_needs_a_two_time_run() {
    let fig = FIG.replace("[\"B22_0\", \"c4\"]", "[\"B22_s\"]");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "reduced.quantities", "max_lag_s");
    let fig = FIG.replace("runs = [\"scan\"]", "runs = [\"tt\"]").replace("[\"B22_0\", \"c4\"]", "[\"B22_s\"]");
    let (_d, r) = load_with(RUNS, &fig);
    r.unwrap();
}

#[test]
fn reduced_alpha_must_be_simulated() {
    let fig = FIG.replace("[\"B22_0\", \"c4\"]", "[\"B22_0\"]\nalpha = [0.8]");
    let (_d, r) = load_with(RUNS, &fig);
    assert_err(r, "fig1.toml", "reduced.alpha[0]", "simulated");
}

#[test]
fn standalone_theory_config() {
    let d = Dir::new("standalone");
    let p = d.write(
        "mine.toml",
        "routes = [\"exact\"]\nquantities = [\"B22_s_norm\", \"c4\"]\nalpha = [0.5, 0.8]\ns = { from = 0, to = 2, steps = 3 }\n",
    );
    let t = TheorySpec::load(&p).unwrap();
    assert_eq!(t.name, "mine");
    assert_eq!(t.s, vec![0.0, 1.0, 2.0]);
    let p = d.write("bad.toml", "routes = [\"exact\"]\nquantities = [\"c4\"]\nalpha = [0.5]\nsigma = 1\n");
    let e = TheorySpec::load(&p).unwrap_err();
    assert_eq!(e.key(), Some("sigma"), "{e}");
}

#[test]
fn the_repository_configs_are_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../figures");
    let f = Figures::load(&dir).unwrap();
    let names: Vec<_> = f.figures.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "fig7"]);
    for p in Profile::ALL {
        let all: Vec<_> = f.figures.iter().collect();
        let runs = f.runs_for(&all, p).unwrap();
        assert_eq!(runs.len(), 4, "alpha_scan, alpha_scan_dsmc, measured_dsmc and two_time, each once");
    }
    let paper = f.runs.resolve("alpha_scan", Profile::Paper).unwrap();
    assert_eq!((paper.n_particles, paper.trajectories, paper.density, paper.shear_rate), (2000, 300, 0.02, 6.32e-3));
    assert_eq!(paper.measure_collisions_per_particle, 150.0);
    assert!(paper.alpha.first() == Some(&0.60) && paper.alpha.last() == Some(&0.98));
    let two_time = f.runs.resolve("two_time", Profile::Paper).unwrap();
    assert_eq!(two_time.alpha, vec![0.80, 0.90]);
    // Figs. 1-4 take alpha = 0.80, 0.90 from the two-time run: same physics, same statistics
    assert_eq!((two_time.n_particles, two_time.trajectories), (paper.n_particles, paper.trajectories));
    assert_eq!(two_time.measure_collisions_per_particle, paper.measure_collisions_per_particle);
    assert_eq!(two_time.transient_relaxation_times, paper.transient_relaxation_times);
    let mut md: Vec<f64> = paper.alpha.iter().chain(&two_time.alpha).copied().collect();
    md.sort_by(f64::total_cmp);
    assert!(md.windows(2).all(|w| w[0] < w[1]), "each alpha simulated once: {md:?}");
    let dsmc = f.runs.resolve("alpha_scan_dsmc", Profile::Paper).unwrap();
    assert_eq!(dsmc.alpha, md, "the DSMC series of Figs. 1-4 covers the MD alphas");
    for fig in &f.figures[..4] {
        let measured = fig.name != "fig3";
        let want: &[&str] = if measured {
            &["alpha_scan", "two_time", "alpha_scan_dsmc", "measured_dsmc"]
        } else {
            &["alpha_scan", "two_time", "alpha_scan_dsmc"]
        };
        assert_eq!(fig.runs, want, "{}", fig.name);
    }
    let measured = f.runs.resolve("measured_dsmc", Profile::Paper).unwrap();
    assert!(measured.final_velocities && measured.engine == sim::Engine::Dsmc);
    assert_eq!(measured.alpha, md, "the measured route at every MD alpha");
}
