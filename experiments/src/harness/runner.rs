//! The runner: config -> cases -> (resume or run) -> rows -> tables, figures, provenance.

use std::time::Instant;

use clap::Parser;

use super::cli::Args;
use super::error::io_error;
use super::shard::Shard;
use super::{Ctx, Experiment, HarnessError, Result, config, resume};
use crate::layout::Layout;

/// The whole binary of an experiment: parses the command line, runs, prints one error line and
/// exits 2 on failure.
pub fn main<E: Experiment>() -> std::process::ExitCode {
    match run::<E>(&Args::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}: {e}", E::NAME);
            std::process::ExitCode::from(2)
        }
    }
}

/// Runs `E` with `args`.
pub fn run<E: Experiment>(args: &Args) -> Result<()> {
    let started = Instant::now();
    let config_path = args.config_path(E::NAME);
    let loaded = config::load::<E::Config>(&config_path, args.quick, &args.set)?;
    // The commit is read now: a commit made while the cases run must not be recorded as the
    // code that ran them.
    let info = fif_report::RunInfo::start(E::NAME, &loaded.config, 0, args.quick);
    let layout = match (&args.out, args.quick) {
        (Some(root), _) => Layout::under(root),
        (None, true) => Layout::quick(),
        (None, false) => Layout::repository(),
    };
    let ctx = Ctx::<E>::new(&loaded.config, &layout, args.quick);
    let cases = E::cases_at(&loaded.config, &layout)?;
    let ids: Vec<String> = cases.iter().map(E::case_id).collect();
    for o in &args.only {
        if !ids.iter().any(|id| picks(o, id)) {
            return Err(HarnessError::Usage(format!(
                "--only: no case '{o}' (cases: {})",
                ids.join(", ")
            )));
        }
    }
    let shard = args.shard.unwrap_or(Shard::ALL);
    let chosen: Vec<usize> = (0..cases.len())
        .filter(|&k| {
            shard.takes(k) && (args.only.is_empty() || args.only.iter().any(|o| picks(o, &ids[k])))
        })
        .collect();
    let state = layout.state(E::NAME);
    // The key names the inputs by their paths under the run's output root.
    let key_in = |toml: &str, k: usize, layout: &Layout| {
        resume::case_key(
            &resume::with_inputs(toml, &E::case_inputs(&cases[k], layout)),
            &cases[k],
        )
    };
    let key_of = |toml: &str, k: usize| key_in(toml, k, &layout);
    if let Some(old) = &args.adopt_config {
        let before = config::load::<toml::Table>(old, args.quick, &args.adopt_set)?;
        let old_layout = args
            .adopt_out
            .as_deref()
            .map_or(layout.clone(), Layout::under);
        let note = std::iter::once(old.display().to_string())
            .chain(args.adopt_set.iter().map(|s| format!("--set {s}")))
            .chain(
                args.adopt_out
                    .iter()
                    .map(|o| format!("--out {}", o.display())),
            )
            .collect::<Vec<_>>()
            .join(" ");
        let mut counts = [0usize; 3];
        for &k in &chosen {
            let a = resume::adopt(
                &state,
                &ids[k],
                &key_in(&before.toml, k, &old_layout)?,
                &key_of(&loaded.toml, k)?,
                &note,
            )?;
            counts[a as usize] += 1;
        }
        println!(
            "{}: of {} chosen cases, {} adopted from {note}, {} already current, {} without a marker of either config",
            E::NAME,
            chosen.len(),
            counts[resume::Adoption::Adopted as usize],
            counts[resume::Adoption::Current as usize],
            counts[resume::Adoption::Missing as usize]
        );
        return Ok(());
    }
    if args.workers > 1 {
        super::workers::run_workers(E::NAME, shard, usize::from(args.workers))?;
    }
    let bar = crate::progress(chosen.len(), E::NAME);
    let one = |k: usize| -> Result<Outcome<E::Row>> {
        let key = key_of(&loaded.toml, k)?;
        let out = match resume::load::<E::Row>(&state, &ids[k], &key) {
            Some(stored) => Outcome {
                rows: stored.rows,
                seconds: stored.seconds,
                resumed: true,
                adopted: stored.adopted.is_some(),
            },
            None => {
                let t = Instant::now();
                let rows = E::run(&cases[k], &ctx).map_err(|e| HarnessError::Case {
                    case: ids[k].clone(),
                    why: e.to_string(),
                })?;
                let seconds = t.elapsed().as_secs_f64();
                resume::store(&state, &ids[k], &key, seconds, &rows)?;
                Outcome {
                    rows,
                    seconds,
                    resumed: false,
                    adopted: false,
                }
            }
        };
        bar.inc(1);
        Ok(out)
    };
    let results: Vec<Outcome<E::Row>> = if E::PARALLEL {
        run_parallel(&chosen, &one)?
    } else {
        chosen.iter().map(|&k| one(k)).collect::<Result<_>>()?
    };
    bar.finish_and_clear();
    let resumed = results.iter().filter(|r| r.resumed).count();
    let adopted = results.iter().filter(|r| r.adopted).count();
    let compute_s: f64 = results.iter().map(|r| r.seconds).sum();
    if !shard.is_all() || !args.only.is_empty() {
        println!(
            "{}: {} of {} cases done ({resumed} from markers in {}); run without --shard/--only for the tables",
            E::NAME,
            chosen.len(),
            cases.len(),
            state.display()
        );
        return Ok(());
    }
    let rows: Vec<E::Row> = results.into_iter().flat_map(|r| r.rows).collect();
    write_outputs::<E>(&rows, &ctx)?;
    let provenance = Provenance {
        config_file: config_path.display().to_string(),
        overlay: loaded.overlay.map(|p| p.display().to_string()),
        cases: cases.len(),
        resumed,
        adopted,
        compute_s,
    };
    provenance.write(info, E::NAME, &layout, started)
}

/// What one case gave: its rows, the seconds they took, and whether they came from a marker
/// (adopted from another config, or this config's).
struct Outcome<R> {
    rows: Vec<R>,
    seconds: f64,
    resumed: bool,
    adopted: bool,
}

/// Runs `f` on every item on [`rayon::current_num_threads`] plain threads (not rayon
/// workers), in order of the items; the first error stops the taking of new items and is
/// returned.
///
/// Not a rayon `par_iter`: a case that calls into another thread pool (polars writing a
/// table installs its own) from a rayon worker makes that worker run other cases while it
/// waits, so every case's table write waited for all later cases (a full RRT* run had 77 of 97
/// finished plans unwritten and no resume marker), their recorded seconds included the nested
/// cases, and the nesting deepened the stack by one case per plan.
fn run_parallel<T: Send>(
    items: &[usize],
    f: &(dyn Fn(usize) -> Result<T> + Sync),
) -> Result<Vec<T>> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    let threads = rayon::current_num_threads().clamp(1, items.len().max(1));
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let slots: Vec<Mutex<Option<Result<T>>>> = items.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| -> Result<()> {
        let mut handles = Vec::new();
        for t in 0..threads {
            let worker = || {
                while !failed.load(Ordering::Relaxed) {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&item) = items.get(i) else { break };
                    let r = f(item);
                    if r.is_err() {
                        failed.store(true, Ordering::Relaxed);
                    }
                    if let Ok(mut slot) = slots[i].lock() {
                        *slot = Some(r);
                    }
                }
            };
            let h = std::thread::Builder::new()
                .name(format!("case-{t}"))
                .stack_size(16 << 20)
                .spawn_scoped(scope, worker)
                .map_err(|e| {
                    HarnessError::Experiment(format!("cannot start a case thread: {e}"))
                })?;
            handles.push(h);
        }
        for h in handles {
            h.join()
                .map_err(|_| HarnessError::Experiment("a case thread panicked".into()))?;
        }
        Ok(())
    })?;
    let mut out = Vec::with_capacity(items.len());
    let mut first_err = None;
    for slot in slots {
        match slot.into_inner().ok().flatten() {
            Some(Ok(v)) => out.push(v),
            Some(Err(e)) => {
                first_err.get_or_insert(e);
            }
            None => {}
        }
    }
    match first_err {
        Some(e) => Err(e),
        None if out.len() == items.len() => Ok(out),
        None => Err(HarnessError::Experiment("a case did not run".into())),
    }
}

/// Whether the `--only` entry `pattern` picks the case `id`: equal, or a prefix of it when the
/// entry ends with `*` (`paper-like/*`).
fn picks(pattern: &str, id: &str) -> bool {
    match pattern.strip_suffix('*') {
        Some(prefix) => id.starts_with(prefix),
        None => pattern == id,
    }
}

fn write_outputs<E: Experiment>(rows: &[E::Row], ctx: &Ctx<'_, E>) -> Result<()> {
    let dir = ctx.results();
    for mut t in E::tables(rows, ctx)? {
        t.table.write(&dir, t.stem)?;
        if let Some((file, digits)) = t.markdown {
            let md = t.table.to_markdown(digits);
            let path = dir.join(format!("{file}.md"));
            fif_core::io::write_atomic(&path, md.as_bytes()).map_err(|e| io_error(&path, e))?;
            println!("{md}");
        }
    }
    for (file, text) in E::documents(rows, ctx)? {
        let path = dir.join(file);
        fif_core::io::write_atomic(&path, text.as_bytes()).map_err(|e| io_error(&path, e))?;
        println!("{text}");
    }
    std::fs::create_dir_all(ctx.figures()).map_err(|e| io_error(ctx.figures(), e))?;
    E::figures(rows, ctx)
}

/// What `run.json` records besides fif-report's [`fif_report::RunInfo`] fields.
struct Provenance {
    config_file: String,
    overlay: Option<String>,
    cases: usize,
    resumed: usize,
    /// Of the resumed cases, those whose markers were adopted from another config.
    adopted: usize,
    compute_s: f64,
}

impl Provenance {
    fn write(
        self,
        mut info: fif_report::RunInfo,
        name: &str,
        layout: &Layout,
        started: Instant,
    ) -> Result<()> {
        info.duration_s = started.elapsed().as_secs_f64();
        let mut v = serde_json::to_value(&info).map_err(|e| HarnessError::Table(e.to_string()))?;
        if let Some(o) = v.as_object_mut() {
            o.remove("seed");
            o.insert("config_file".into(), self.config_file.into());
            o.insert("quick_overlay".into(), self.overlay.into());
            o.insert("cases".into(), self.cases.into());
            o.insert("cases_resumed".into(), self.resumed.into());
            o.insert("cases_adopted".into(), self.adopted.into());
            o.insert("compute_s".into(), self.compute_s.into());
        }
        let path = layout.results(name).join("run.json");
        let text =
            serde_json::to_string_pretty(&v).map_err(|e| HarnessError::Table(e.to_string()))?;
        fif_core::io::write_atomic(&path, text.as_bytes()).map_err(|e| io_error(&path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::TableOut;
    use crate::testdir::TestDir;
    use serde::{Deserialize, Serialize};

    struct Toy;

    #[derive(Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct ToyConfig {
        cases: u64,
        scale: f64,
    }

    #[derive(Clone, Serialize, Deserialize)]
    struct ToyRow {
        case: u64,
        value: f64,
    }

    impl Experiment for Toy {
        const NAME: &'static str = "toy";
        type Config = ToyConfig;
        type Case = u64;
        type Row = ToyRow;
        type Setup = ();
        fn cases(c: &ToyConfig) -> Result<Vec<u64>> {
            Ok((0..c.cases).collect())
        }
        fn case_id(c: &u64) -> String {
            format!("c{c}")
        }
        fn setup(_: &ToyConfig) -> Result<()> {
            Ok(())
        }
        fn run(c: &u64, ctx: &Ctx<'_, Self>) -> Result<Vec<ToyRow>> {
            let value = if *c == 1 {
                f64::NAN
            } else {
                *c as f64 * ctx.config.scale
            };
            Ok(vec![ToyRow { case: *c, value }])
        }
        fn tables(rows: &[ToyRow], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
            Ok(vec![TableOut::of("summary", rows)?])
        }
    }

    /// Cases run on plain threads: a case that waits on another rayon pool (as polars does when
    /// it writes a table) does not start other cases meanwhile, every item runs once, the
    /// results keep the items' order, and an error is returned.
    #[test]
    fn parallel_cases_run_once_in_order_and_never_nest() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let other = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let running = AtomicUsize::new(0);
        let most = AtomicUsize::new(0);
        let items: Vec<usize> = (0..40).collect();
        let f = |k: usize| -> Result<usize> {
            let now = running.fetch_add(1, Ordering::SeqCst) + 1;
            most.fetch_max(now, Ordering::SeqCst);
            other.install(|| std::thread::sleep(std::time::Duration::from_millis(2)));
            running.fetch_sub(1, Ordering::SeqCst);
            Ok(k * 10)
        };
        let out = run_parallel(&items, &f).unwrap();
        assert_eq!(out, items.iter().map(|k| k * 10).collect::<Vec<_>>());
        assert!(
            most.load(Ordering::SeqCst) <= rayon::current_num_threads(),
            "{} cases at once on {} threads",
            most.load(Ordering::SeqCst),
            rayon::current_num_threads()
        );
        let bad = |k: usize| -> Result<usize> {
            if k == 7 {
                Err(HarnessError::Experiment("case 7".into()))
            } else {
                Ok(k)
            }
        };
        let e = run_parallel(&items, &bad).unwrap_err();
        assert!(e.to_string().contains("case 7"), "{e}");
    }

    #[test]
    fn only_takes_exact_ids_and_prefixes_ending_in_a_star() {
        assert!(picks(
            "paper-like/top/r2-a20/gp-det/seed-0",
            "paper-like/top/r2-a20/gp-det/seed-0"
        ));
        assert!(!picks(
            "paper-like/top",
            "paper-like/top/r2-a20/gp-det/seed-0"
        ));
        assert!(picks("paper-like/*", "paper-like/top/r2-a20/gp-det/seed-0"));
        assert!(picks(
            "rrt/paper-like/*",
            "rrt/paper-like/top/r1-a30/no-info/seed-4"
        ));
        assert!(!picks(
            "rrt/paper-like/*",
            "trajopt/paper-like/top/r1-a30/no-info"
        ));
        assert!(!picks("dense/*", "paper-like/top/r2-a20/gp-det/seed-0"));
    }

    fn run_toy(dir: &TestDir, config: &str, shard: Option<Shard>) -> serde_json::Value {
        let path = dir.path().join("toy.toml");
        std::fs::write(&path, config).unwrap();
        let args = Args {
            config: Some(path),
            quick: false,
            out: Some(dir.path().join("out")),
            only: vec![],
            set: vec![],
            shard,
            workers: 1,
            adopt_config: None,
            adopt_set: vec![],
            adopt_out: None,
        };
        run::<Toy>(&args).unwrap();
        let info = dir.path().join("out/results/toy/run.json");
        serde_json::from_str(&std::fs::read_to_string(info).unwrap_or_default())
            .unwrap_or(serde_json::Value::Null)
    }

    #[test]
    fn adopted_markers_resume_under_the_new_config_and_run_json_counts_them() {
        let dir = TestDir::new("runner-adopt");
        let old = dir.path().join("old.toml");
        std::fs::write(&old, "cases = 3\nscale = 1.0\n").unwrap();
        run_toy(&dir, "cases = 3\nscale = 1.0\n", None);
        let path = dir.path().join("toy.toml");
        std::fs::write(&path, "cases = 3\nscale = 2.0\n").unwrap();
        let adopt = |only: Vec<String>| {
            let args = Args {
                config: Some(path.clone()),
                quick: false,
                out: Some(dir.path().join("out")),
                only,
                set: vec![],
                shard: None,
                workers: 1,
                adopt_config: Some(old.clone()),
                adopt_set: vec!["cases=3".into()],
                adopt_out: None,
            };
            run::<Toy>(&args).unwrap();
        };
        // Only c0 and c2 are declared untouched by the change; c1 runs again.
        adopt(vec!["c0".into(), "c2".into()]);
        let info = run_toy(&dir, "cases = 3\nscale = 2.0\n", None);
        assert_eq!(
            (
                info["cases_resumed"].as_u64(),
                info["cases_adopted"].as_u64()
            ),
            (Some(2), Some(2))
        );
        let csv = std::fs::read_to_string(dir.path().join("out/results/toy/summary.csv")).unwrap();
        // c2 keeps the old config's row (2 x 1.0); c1 (NaN either way) was recomputed.
        assert!(csv.contains("2,2.0") && !csv.contains("2,4.0"), "{csv}");
        // A second adoption finds the markers current and changes nothing.
        adopt(vec![]);
        let again = run_toy(&dir, "cases = 3\nscale = 2.0\n", None);
        assert_eq!(again["cases_adopted"].as_u64(), Some(2));
    }

    #[test]
    fn the_resume_marker_skips_unchanged_cases_and_reruns_changed_ones() {
        let dir = TestDir::new("runner-resume");
        let first = run_toy(&dir, "cases = 2\nscale = 1.0\n", None);
        assert_eq!(
            (first["cases"].as_u64(), first["cases_resumed"].as_u64()),
            (Some(2), Some(0))
        );
        // The key hashes the whole config: any change reruns every case.
        let more = run_toy(&dir, "cases = 3\nscale = 1.0\n", None);
        assert_eq!(more["cases_resumed"].as_u64(), Some(0));
        // Unchanged: every case (case 1's row is a NaN) comes from its marker.
        let again = run_toy(&dir, "cases = 3\nscale = 1.0\n", None);
        assert_eq!(again["cases_resumed"].as_u64(), Some(3));
        let changed = run_toy(&dir, "cases = 3\nscale = 2.0\n", None);
        assert_eq!(changed["cases_resumed"].as_u64(), Some(0));
        let csv = std::fs::read_to_string(dir.path().join("out/results/toy/summary.csv")).unwrap();
        assert_eq!(csv.lines().next(), Some("case,value"));
        assert!(csv.contains("2,4.0"), "{csv}");
    }

    #[test]
    fn shards_store_rows_and_the_whole_run_picks_them_up() {
        let dir = TestDir::new("runner-shards");
        let cfg = "cases = 5\nscale = 1.0\n";
        for index in 1..=2 {
            run_toy(&dir, cfg, Some(Shard { index, count: 2 }));
        }
        assert!(!dir.path().join("out/results/toy/summary.csv").exists());
        let whole = run_toy(&dir, cfg, None);
        assert_eq!(whole["cases_resumed"].as_u64(), Some(5));
    }
}
