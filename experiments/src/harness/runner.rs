//! The runner: config -> cases -> (resume or run) -> rows -> tables, figures, provenance.

use std::time::Instant;

use clap::Parser;

use super::cli::Args;
use super::error::io_error;
use super::lock::RunLock;
use super::provenance::RunRecord;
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
    let mut record = RunRecord::start(E::NAME, &loaded.config, args.quick);
    let layout = match (&args.out, args.quick) {
        (Some(root), _) => Layout::under(root),
        (None, true) => Layout::quick(),
        (None, false) => Layout::repository(),
    };
    let ctx = Ctx::<E>::new(&loaded.config, &layout, args.quick);
    let cases = E::cases_at(&loaded.config, &layout)?;
    let ids: Vec<String> = cases.iter().map(E::case_id).collect();
    refuse_duplicates(&ids)?;
    let shard = args.shard.unwrap_or(Shard::ALL);
    let chosen = chosen_cases(args, shard, &ids)?;
    let whole = shard.is_all() && args.only.is_empty() && args.run_id.is_none();
    let _lock = prepare_outputs::<E>(&layout, whole)?;
    let runner = CaseRunner {
        cases: &cases,
        ids: &ids,
        ctx: &ctx,
        keep_stale: args.keep_stale,
        state: layout.state(E::NAME),
        merged: args
            .merge
            .iter()
            .map(|root| Layout::under(root).state(E::NAME))
            .collect(),
        shared: resume::shared_config(&loaded.toml, E::CASE_LISTS)?,
        run_id: args.run_id.clone().unwrap_or_else(new_run_id),
        commit: record.git_revision.clone(),
        code: Default::default(),
        bar: crate::progress(chosen.len(), E::NAME),
    };
    if args.workers > 1 {
        let workers = usize::from(args.workers);
        super::workers::run_workers(E::NAME, shard, workers, &runner.run_id)?;
    }
    let results: Vec<Outcome<E::Row>> = if E::PARALLEL {
        run_parallel(&chosen, &|k| runner.outcome(k))?
    } else {
        chosen
            .iter()
            .map(|&k| runner.outcome(k))
            .collect::<Result<_>>()?
    };
    runner.bar.finish_and_clear();
    let count = |s: Source| results.iter().filter(|r| r.source == s).count();
    if !shard.is_all() || !args.only.is_empty() {
        println!(
            "{}: {} of {} cases done ({} computed, {} from markers, {} stale, in {}); run without --shard/--only for the tables",
            E::NAME,
            chosen.len(),
            cases.len(),
            count(Source::Computed),
            count(Source::Resumed),
            count(Source::Stale),
            runner.state.display()
        );
        return Ok(());
    }
    let all_rows: Vec<E::Row> = results.iter().flat_map(|r| r.rows.clone()).collect();
    let mut written = write_outputs::<E>(&all_rows, &ctx)?;
    written.extend(write_case_records::<E>(&ids, &results, &layout)?);
    record.files = super::provenance::manifest(&layout.results(E::NAME), &written)?;
    record.config_file = config_path.display().to_string();
    record.quick_overlay = loaded.overlay.map(|p| p.display().to_string());
    record.revision = Some(E::REVISION);
    record.cases = cases.len();
    record.cases_computed = count(Source::Computed);
    record.cases_resumed = count(Source::Resumed);
    record.cases_stale = count(Source::Stale);
    record.commits = commits(&results);
    record.merged_from = args.merge.iter().map(|p| p.display().to_string()).collect();
    record.compute_s = Some(results.iter().map(|r| r.stamp.seconds).sum());
    record.duration_s = started.elapsed().as_secs_f64();
    record.write(&layout.run_json(E::NAME))?;
    println!(
        "{}: {} cases ({} computed, {} from markers, {} stale); tables in {}",
        E::NAME,
        record.cases,
        record.cases_computed,
        record.cases_resumed,
        record.cases_stale,
        layout.results(E::NAME).display()
    );
    Ok(())
}

/// Makes the output folders of `E` under `layout` before any case runs (a root that cannot hold
/// them fails at once), and takes the root's lock for a `whole` run, the one that writes the
/// tables, until it has written them all.
fn prepare_outputs<E: Experiment>(layout: &Layout, whole: bool) -> Result<Option<RunLock>> {
    for dir in [layout.state(E::NAME), layout.results(E::NAME)] {
        std::fs::create_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
    }
    whole
        .then(|| RunLock::take(&layout.state(E::NAME), E::NAME))
        .transpose()
}

/// The positions of the cases `args` picks (`--only`, an unknown entry refused) in `shard`.
fn chosen_cases(args: &Args, shard: Shard, ids: &[String]) -> Result<Vec<usize>> {
    for o in &args.only {
        if !ids.iter().any(|id| picks(o, id)) {
            return Err(HarnessError::Usage(format!(
                "--only: no case '{o}' (cases: {})",
                ids.join(", ")
            )));
        }
    }
    Ok((0..ids.len())
        .filter(|&k| {
            shard.takes(k) && (args.only.is_empty() || args.only.iter().any(|o| picks(o, &ids[k])))
        })
        .collect())
}

/// What finding or computing one case needs.
struct CaseRunner<'a, E: Experiment> {
    cases: &'a [E::Case],
    ids: &'a [String],
    ctx: &'a Ctx<'a, E>,
    keep_stale: bool,
    /// This run's markers.
    state: std::path::PathBuf,
    /// The state folders of the shards being merged (`--merge`); empty otherwise.
    merged: Vec<std::path::PathBuf>,
    /// The config every case reads (without the case lists).
    shared: String,
    run_id: String,
    commit: String,
    /// Per computing commit of a resumed marker: whether its code differs from the working
    /// tree's (asked of git once per commit).
    code: std::sync::Mutex<std::collections::HashMap<String, bool>>,
    bar: indicatif::ProgressBar,
}

impl<E: Experiment> CaseRunner<'_, E> {
    /// The key of case `k`: what it reads. The inputs are named by their paths under the run's
    /// output root.
    fn key(&self, k: usize) -> Result<String> {
        let inputs = E::case_inputs(&self.cases[k], self.ctx.layout);
        resume::case_key(
            &resume::with_inputs(&self.shared, &inputs, self.ctx.layout),
            &self.cases[k],
        )
    }

    /// Case `k`'s rows: merged from the shards, read from its marker, or computed.
    fn outcome(&self, k: usize) -> Result<Outcome<E::Row>> {
        let key = self.key(k)?;
        let out = if !self.merged.is_empty() {
            let (rows, stamp) = merged_case(&self.merged, &self.ids[k], &key, E::REVISION)?;
            if self.other_code(&stamp.commit) {
                return Err(HarnessError::Case {
                    case: self.ids[k].clone(),
                    why: format!(
                        "--merge: computed by {}, whose code ({}) differs from this tree's or \
                         cannot be told apart (a merge takes rows of today's code only)",
                        stamp.commit,
                        super::code::described()
                    ),
                });
            }
            Outcome {
                key,
                rows,
                stamp,
                source: Source::Resumed,
            }
        } else {
            match self.stored(k, &key) {
                Some((s, source)) => Outcome {
                    key,
                    rows: s.rows,
                    stamp: s.stamp,
                    source,
                },
                None => self.compute(k, key)?,
            }
        };
        self.bar.inc(1);
        Ok(out)
    }

    /// The rows of case `k`'s marker when they are its result, and where they came from; None
    /// (the case must run) otherwise, saying why a marker that was there is not used.
    fn stored(&self, k: usize, key: &str) -> Option<(resume::Stored<E::Row>, Source)> {
        let id = &self.ids[k];
        match resume::load::<E::Row>(&self.state, id, key, E::REVISION) {
            resume::Lookup::Current(s) if s.stamp.run == self.run_id => Some((s, Source::Computed)),
            resume::Lookup::Current(s) if !self.other_code(&s.stamp.commit) => {
                Some((s, Source::Resumed))
            }
            resume::Lookup::Current(s) if self.keep_stale => Some((s, Source::Stale)),
            resume::Lookup::Current(s) => {
                self.bar.println(format!(
                    "{}: case {id}: computed by {}, whose code ({}) differs from this tree's or \
                     cannot be told apart: rerun",
                    E::NAME,
                    s.stamp.commit,
                    super::code::described()
                ));
                None
            }
            resume::Lookup::Stale(s) if self.keep_stale => Some((s, Source::Stale)),
            resume::Lookup::Stale(s) => {
                self.bar.println(format!(
                    "{}: case {id}: its marker is of revision {} (computed by {}), the code's is {}: rerun",
                    E::NAME,
                    s.stamp.revision,
                    s.stamp.commit,
                    E::REVISION
                ));
                None
            }
            resume::Lookup::Rejected(why) => {
                self.bar.println(format!(
                    "{}: case {id}: not a result: {why}: rerun",
                    E::NAME
                ));
                None
            }
            resume::Lookup::Missing => None,
        }
    }

    /// Whether a marker computed by `commit` came from other code than this tree's: its commit
    /// differs and git says the code does, or cannot tell.
    fn other_code(&self, commit: &str) -> bool {
        if commit == self.commit {
            return false;
        }
        let mut memo = self.code.lock().unwrap_or_else(|e| e.into_inner());
        *memo
            .entry(commit.to_string())
            .or_insert_with(|| super::code::differs(commit).unwrap_or(true))
    }

    /// Runs case `k` and stores its marker under `key`.
    fn compute(&self, k: usize, key: String) -> Result<Outcome<E::Row>> {
        let t = Instant::now();
        let rows = E::run(&self.cases[k], self.ctx).map_err(|e| HarnessError::Case {
            case: self.ids[k].clone(),
            why: e.to_string(),
        })?;
        let stamp = resume::Stamp {
            revision: E::REVISION,
            commit: self.commit.clone(),
            run: self.run_id.clone(),
            seconds: t.elapsed().as_secs_f64(),
        };
        resume::store(&self.state, &self.ids[k], &key, &stamp, &rows)?;
        Ok(Outcome {
            key,
            rows,
            stamp,
            source: Source::Computed,
        })
    }
}

/// The rows of `case_id` from the one marker among the state folders `dirs` (the shards being
/// merged) that holds it under `key` at `revision`; an error when none does, when two do, or
/// when one holds it stale or damaged.
fn merged_case<R: serde::de::DeserializeOwned>(
    dirs: &[std::path::PathBuf],
    case_id: &str,
    key: &str,
    revision: u32,
) -> Result<(Vec<R>, resume::Stamp)> {
    let mut found: Option<(&std::path::Path, resume::Stored<R>)> = None;
    for dir in dirs {
        let refuse = |why: String| {
            Err(HarnessError::Case {
                case: case_id.to_string(),
                why: format!("--merge {}: {why}", dir.display()),
            })
        };
        match resume::load::<R>(dir, case_id, key, revision) {
            resume::Lookup::Current(s) => {
                if let Some((first, _)) = &found {
                    return refuse(format!(
                        "also in {} (a case must be in one shard)",
                        first.display()
                    ));
                }
                found = Some((dir, s));
            }
            resume::Lookup::Stale(s) => {
                return refuse(format!(
                    "computed at revision {} by {}, the code is at {}",
                    s.stamp.revision, s.stamp.commit, revision
                ));
            }
            resume::Lookup::Rejected(why) => return refuse(why),
            resume::Lookup::Missing => {}
        }
    }
    match found {
        Some((_, s)) => Ok((s.rows, s.stamp)),
        None => Err(HarnessError::Case {
            case: case_id.to_string(),
            why: format!(
                "--merge: in none of the {} roots under its current key (not run, or run with another config)",
                dirs.len()
            ),
        }),
    }
}

/// A fresh run id: the time now (to the nanosecond) and this process's id.
fn new_run_id() -> String {
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default();
    format!(
        "{}.{:09}-{}",
        now.as_secs(),
        now.subsec_nanos(),
        std::process::id()
    )
}

/// Two cases with one id would share a marker (and `--only` could not tell them apart).
fn refuse_duplicates(ids: &[String]) -> Result<()> {
    let mut seen = std::collections::HashSet::new();
    match ids.iter().find(|id| !seen.insert(id.as_str())) {
        Some(id) => Err(HarnessError::Experiment(format!(
            "two cases have the id '{id}' (they would share one resume marker)"
        ))),
        None => Ok(()),
    }
}

/// Where a case's rows came from in this run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
enum Source {
    /// Computed by this run (in this process or one of its `--workers`).
    Computed,
    /// Read from the marker of an earlier run at the current revision.
    Resumed,
    /// Read from the marker of an earlier run at another revision (`--keep-stale`).
    Stale,
}

/// What one case gave: its key, its rows, who computed them and where they came from.
struct Outcome<R> {
    key: String,
    rows: Vec<R>,
    stamp: resume::Stamp,
    source: Source,
}

/// One line of `cases.csv`: a case, its key and who computed its rows.
#[derive(serde::Serialize)]
struct CaseRecord<'a> {
    case_id: &'a str,
    key: &'a str,
    revision: u32,
    commit: &'a str,
    seconds: f64,
    rows: u64,
    source: Source,
}

/// Writes `cases.{csv,parquet}` (one record per case) and `case_rows.parquet` (every row tagged
/// with its case) into the experiment's results folder.
fn write_case_records<E: Experiment>(
    ids: &[String],
    results: &[Outcome<E::Row>],
    layout: &Layout,
) -> Result<Vec<String>> {
    let dir = layout.results(E::NAME);
    let records: Vec<CaseRecord<'_>> = ids
        .iter()
        .zip(results)
        .map(|(id, r)| CaseRecord {
            case_id: id,
            key: &r.key,
            revision: r.stamp.revision,
            commit: &r.stamp.commit,
            seconds: r.stamp.seconds,
            rows: r.rows.len() as u64,
            source: r.source,
        })
        .collect();
    if records.is_empty() {
        return Ok(Vec::new());
    }
    super::table::table(&records)?.write(&dir, crate::layout::CASES)?;
    let mut written = ["csv", "parquet"]
        .map(|ext| format!("{}.{ext}", crate::layout::CASES))
        .to_vec();
    if results.iter().any(|r| !r.rows.is_empty()) {
        let tagged = ids
            .iter()
            .zip(results)
            .map(|(id, r)| (id.as_str(), &r.rows[..]));
        super::table::tagged_table(tagged)?.write_parquet(&dir, crate::layout::CASE_ROWS)?;
        written.push(format!("{}.parquet", crate::layout::CASE_ROWS));
    }
    Ok(written)
}

/// Every commit that computed a row of `results`, with its number of cases.
fn commits<R>(results: &[Outcome<R>]) -> std::collections::BTreeMap<String, usize> {
    let mut out = std::collections::BTreeMap::new();
    for r in results {
        *out.entry(r.stamp.commit.clone()).or_insert(0) += 1;
    }
    out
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

/// Writes the tables, documents and figures; the names of the files written into the results
/// folder.
fn write_outputs<E: Experiment>(rows: &[E::Row], ctx: &Ctx<'_, E>) -> Result<Vec<String>> {
    let dir = ctx.results();
    let mut written = Vec::new();
    for mut t in E::tables(rows, ctx)? {
        t.table.write(&dir, t.stem)?;
        written.extend(["csv", "parquet"].map(|ext| format!("{}.{ext}", t.stem)));
        if let Some((file, digits)) = t.markdown {
            let md = t.table.to_markdown(digits);
            let path = dir.join(format!("{file}.md"));
            fif_core::io::write_atomic_own(&path, md.as_bytes()).map_err(|e| io_error(&path, e))?;
            written.push(format!("{file}.md"));
            println!("{md}");
        }
    }
    for (file, text) in E::documents(rows, ctx)? {
        let path = dir.join(&file);
        fif_core::io::write_atomic_own(&path, text.as_bytes()).map_err(|e| io_error(&path, e))?;
        written.push(file);
        println!("{text}");
    }
    std::fs::create_dir_all(ctx.figures()).map_err(|e| io_error(ctx.figures(), e))?;
    E::figures(rows, ctx)?;
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::TableOut;
    use crate::testdir::TestDir;
    use serde::{Deserialize, Serialize};

    /// A toy experiment at revision `R`: one case per entry of `cases`, its value the entry
    /// times `scale` (case 1 gives a NaN); it counts the cases it computes.
    struct Toy<const R: u32>;

    static COMPUTED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

    #[derive(Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct ToyConfig {
        cases: Vec<u64>,
        scale: f64,
    }

    #[derive(Clone, Serialize, Deserialize)]
    struct ToyRow {
        case: u64,
        value: f64,
    }

    impl<const R: u32> Experiment for Toy<R> {
        const NAME: &'static str = "toy";
        const REVISION: u32 = R;
        const CASE_LISTS: &'static [&'static str] = &["cases"];
        type Config = ToyConfig;
        type Case = u64;
        type Row = ToyRow;
        type Setup = ();
        fn cases(c: &ToyConfig) -> Result<Vec<u64>> {
            Ok(c.cases.clone())
        }
        fn case_id(c: &u64) -> String {
            format!("c{c}")
        }
        fn setup(_: &ToyConfig) -> Result<()> {
            Ok(())
        }
        fn run(c: &u64, ctx: &Ctx<'_, Self>) -> Result<Vec<ToyRow>> {
            COMPUTED.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            let value = if *c == 1 {
                f64::NAN
            } else {
                *c as f64 * ctx.config.scale + f64::from(R - 1) * 1000.0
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

    fn args(dir: &TestDir, config: &str, shard: Option<Shard>, keep_stale: bool) -> Args {
        let path = dir.path().join("toy.toml");
        std::fs::write(&path, config).unwrap();
        Args {
            config: Some(path),
            quick: false,
            out: Some(dir.path().join("out")),
            only: vec![],
            set: vec![],
            shard,
            workers: 1,
            keep_stale,
            merge: vec![],
            run_id: None,
        }
    }

    fn run_json(dir: &TestDir) -> serde_json::Value {
        let info = dir.path().join("out/results/toy/run.json");
        serde_json::from_str(&std::fs::read_to_string(info).unwrap_or_default())
            .unwrap_or(serde_json::Value::Null)
    }

    fn run_toy(dir: &TestDir, config: &str, shard: Option<Shard>) -> serde_json::Value {
        run::<Toy<1>>(&args(dir, config, shard, false)).unwrap();
        run_json(dir)
    }

    fn counts(v: &serde_json::Value) -> [u64; 4] {
        ["cases", "cases_computed", "cases_resumed", "cases_stale"].map(|k| v[k].as_u64().unwrap())
    }

    fn summary(dir: &TestDir) -> String {
        std::fs::read_to_string(dir.path().join("out/results/toy/summary.csv")).unwrap()
    }

    /// A commit no repository has: git cannot tell its code apart from this tree's.
    const OTHER_COMMIT: &str = "0000000000000000000000000000000000000000";

    /// The key of case `id` in the last whole run under `dir` (its `cases.csv`).
    fn case_key(dir: &TestDir, id: &str) -> String {
        std::fs::read_to_string(dir.path().join("out/results/toy/cases.csv"))
            .unwrap()
            .lines()
            .find(|l| l.starts_with(&format!("{id},")))
            .and_then(|l| l.split(',').nth(1))
            .unwrap()
            .to_string()
    }

    /// Rewrites case `id`'s marker in `state` (a valid, checksummed one) as computed by
    /// `commit` in another run.
    fn restamp(state: &std::path::Path, id: &str, key: &str, commit: &str) {
        let resume::Lookup::Current(s) = resume::load::<ToyRow>(state, id, key, 1) else {
            panic!("{id}'s marker is current");
        };
        let stamp = resume::Stamp {
            commit: commit.into(),
            run: "an-old-run".into(),
            ..s.stamp
        };
        resume::store(state, id, key, &stamp, &s.rows).unwrap();
    }

    /// The toy's tests share its case counter: one at a time.
    static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

    fn computed_by(f: impl FnOnce()) -> usize {
        let before = COMPUTED.load(std::sync::atomic::Ordering::SeqCst);
        f();
        COMPUTED.load(std::sync::atomic::Ordering::SeqCst) - before
    }

    #[test]
    fn the_resume_marker_skips_unchanged_cases_and_reruns_changed_ones() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let dir = TestDir::new("runner-resume");
        let first = run_toy(&dir, "cases = [0, 1]\nscale = 1.0\n", None);
        assert_eq!(counts(&first), [2, 2, 0, 0]);
        // A case list's new entry runs only its case (each case carries its own entry).
        let n = computed_by(|| {
            let more = run_toy(&dir, "cases = [0, 1, 2]\nscale = 1.0\n", None);
            assert_eq!(counts(&more), [3, 1, 2, 0]);
        });
        assert_eq!(n, 1);
        // Unchanged: every case (case 1's row is a NaN) comes from its marker.
        let n = computed_by(|| {
            let again = run_toy(&dir, "cases = [0, 1, 2]\nscale = 1.0\n", None);
            assert_eq!(counts(&again), [3, 0, 3, 0]);
        });
        assert_eq!(n, 0);
        // A key every case reads reruns every case.
        let changed = run_toy(&dir, "cases = [0, 1, 2]\nscale = 2.0\n", None);
        assert_eq!(counts(&changed), [3, 3, 0, 0]);
        let csv = summary(&dir);
        assert_eq!(csv.lines().next(), Some("case,value"));
        assert!(csv.contains("2,4.0"), "{csv}");
        // The provenance names the revision and the commit of every row.
        assert_eq!(changed["revision"].as_u64(), Some(1));
        let commits = changed["commits"].as_object().unwrap();
        assert_eq!(
            commits.values().map(|n| n.as_u64().unwrap()).sum::<u64>(),
            3
        );
    }

    /// Bumping the revision reruns every case (a fix changes the numbers at once); with
    /// `--keep-stale` the old rows are read, and counted as stale, never as current.
    #[test]
    fn a_new_revision_reruns_its_cases_and_a_stale_marker_is_never_read_silently() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let dir = TestDir::new("runner-revision");
        let cfg = "cases = [0, 2]\nscale = 1.0\n";
        run_toy(&dir, cfg, None);
        assert!(summary(&dir).contains("2,2.0"));
        run::<Toy<2>>(&args(&dir, cfg, None, true)).unwrap();
        assert_eq!(counts(&run_json(&dir)), [2, 0, 0, 2]);
        assert!(
            summary(&dir).contains("2,2.0"),
            "the stale rows were kept, and counted"
        );
        let n = computed_by(|| run::<Toy<2>>(&args(&dir, cfg, None, false)).unwrap());
        assert_eq!(n, 2);
        assert_eq!(counts(&run_json(&dir)), [2, 2, 0, 0]);
        assert!(summary(&dir).contains("2,1002.0"), "{}", summary(&dir));
        // The per-case record says who computed each case.
        let cases = std::fs::read_to_string(dir.path().join("out/results/toy/cases.csv")).unwrap();
        assert!(
            cases.starts_with("case_id,key,revision,commit,seconds,rows,source"),
            "{cases}"
        );
        assert_eq!(
            cases
                .lines()
                .filter(|l| l.contains(",2,") && l.ends_with(",computed"))
                .count(),
            2
        );
        let rows =
            fif_report::Table::read_parquet(&dir.path().join("out/results/toy/case_rows.parquet"))
                .unwrap();
        assert_eq!(rows.str_column("case_id").unwrap(), ["c0", "c2"]);
    }

    /// A marker of the current revision computed by other code (another commit whose code git
    /// cannot match to this tree's) is rerun, or with `--keep-stale` read and counted stale.
    #[test]
    fn a_marker_computed_by_other_code_is_rerun_or_counted_stale() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let dir = TestDir::new("runner-other-code");
        let cfg = "cases = [0, 2]\nscale = 1.0\n";
        run_toy(&dir, cfg, None);
        let state = dir.path().join("out/state/toy");
        let key = case_key(&dir, "c2");
        let restamp = || restamp(&state, "c2", &key, OTHER_COMMIT);
        restamp();
        let n = computed_by(|| {
            assert_eq!(counts(&run_toy(&dir, cfg, None)), [2, 1, 1, 0]);
        });
        assert_eq!(n, 1, "only the case of the other code");
        restamp();
        let n = computed_by(|| run::<Toy<1>>(&args(&dir, cfg, None, true)).unwrap());
        assert_eq!(n, 0);
        assert_eq!(
            counts(&run_json(&dir)),
            [2, 0, 1, 1],
            "read, and counted stale"
        );
    }

    #[test]
    fn a_truncated_marker_is_rerun_not_read() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let dir = TestDir::new("runner-truncated");
        let cfg = "cases = [0, 2]\nscale = 1.0\n";
        run_toy(&dir, cfg, None);
        let marker = resume::marker_path(&dir.path().join("out/state/toy"), "c2");
        let text = std::fs::read_to_string(&marker).unwrap();
        std::fs::write(&marker, &text[..text.len() - 8]).unwrap();
        let n = computed_by(|| {
            assert_eq!(counts(&run_toy(&dir, cfg, None)), [2, 1, 1, 0]);
        });
        assert_eq!(n, 1);
    }

    /// Three shards, each under its own output root, merged: the same summary as one whole run;
    /// a case missing from the shards, or in two of them, is an error and writes nothing.
    #[test]
    fn shards_under_their_own_roots_merge_into_the_tables_of_one_run() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let dir = TestDir::new("runner-merge");
        let cfg = "cases = [0, 1, 2, 3, 4, 5, 6]\nscale = 1.5\n";
        let whole = TestDir::new("runner-merge-whole");
        run_toy(&whole, cfg, None);
        let roots: Vec<std::path::PathBuf> = (1..=3)
            .map(|index| {
                let mut a = args(&dir, cfg, Some(Shard { index, count: 3 }), false);
                let root = dir.path().join(format!("shard-{index}"));
                a.out = Some(root.clone());
                run::<Toy<1>>(&a).unwrap();
                root
            })
            .collect();
        let merge = |roots: &[std::path::PathBuf]| {
            let mut a = args(&dir, cfg, None, false);
            a.merge = roots.to_vec();
            run::<Toy<1>>(&a)
        };
        let n = computed_by(|| merge(&roots).unwrap());
        assert_eq!(n, 0, "a merge computes nothing");
        assert_eq!(summary(&dir), summary(&whole));
        assert_eq!(counts(&run_json(&dir)), [7, 0, 7, 0]);
        assert_eq!(
            run_json(&dir)["merged_from"].as_array().map(Vec::len),
            Some(3)
        );
        let e = merge(&roots[..2]).unwrap_err().to_string();
        assert!(e.contains("in none of the 2 roots"), "{e}");
        let twice = [roots.clone(), vec![roots[0].clone()]].concat();
        let e = merge(&twice).unwrap_err().to_string();
        assert!(e.contains("a case must be in one shard"), "{e}");
        let e = {
            let mut a = args(&dir, cfg, None, false);
            a.merge = roots.clone();
            run::<Toy<2>>(&a).unwrap_err().to_string()
        };
        assert!(e.contains("revision 1"), "{e}");
        // A shard's case computed by other code is refused, naming it and the commit.
        // (The keys are the whole run's: same config; the case is one the second shard holds.)
        let state = roots[1].join("state/toy");
        let id = (0..7)
            .map(|c| format!("c{c}"))
            .find(|id| resume::marker_path(&state, id).exists())
            .unwrap();
        restamp(&state, &id, &case_key(&whole, &id), OTHER_COMMIT);
        let e = merge(&roots).unwrap_err().to_string();
        assert!(
            e.contains(&id) && e.contains("computed by 0000000") && e.contains("today's code"),
            "{e}"
        );
    }

    /// Issue 29, cause 8: an `--out` root that cannot hold the outputs failed only when the
    /// first case stored its marker, after its computation.
    #[test]
    fn an_out_root_that_cannot_hold_the_outputs_fails_before_any_case_runs() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let dir = TestDir::new("runner-bad-out");
        let file = dir.path().join("not-a-folder");
        std::fs::write(&file, "x").unwrap();
        let mut a = args(&dir, "cases = [0, 2]\nscale = 1.0\n", None, false);
        a.out = Some(file);
        let n = computed_by(|| {
            let e = run::<Toy<1>>(&a).unwrap_err().to_string();
            assert!(e.contains("not-a-folder"), "{e}");
        });
        assert_eq!(
            n, 0,
            "no case may run before the outputs are known to be writable"
        );
    }

    /// Issue 29, cause 9: two whole runs into one output root interleaved their tables; the
    /// second is now refused while the first holds the lock.
    #[test]
    fn a_whole_run_is_refused_while_another_holds_the_roots_lock() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let dir = TestDir::new("runner-lock");
        let cfg = "cases = [0, 2]\nscale = 1.0\n";
        let held = RunLock::take(&dir.path().join("out/state/toy"), "toy").unwrap();
        let n = computed_by(|| {
            let e = run::<Toy<1>>(&args(&dir, cfg, None, false))
                .unwrap_err()
                .to_string();
            assert!(e.contains("another run of toy"), "{e}");
        });
        assert_eq!(n, 0);
        // A shard stores markers only: it takes no lock.
        run_toy(&dir, cfg, Some(Shard { index: 1, count: 2 }));
        drop(held);
        assert_eq!(counts(&run_toy(&dir, cfg, None))[0], 2);
    }

    #[test]
    fn duplicate_case_ids_are_refused() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let dir = TestDir::new("runner-duplicates");
        let e = run::<Toy<1>>(&args(&dir, "cases = [3, 3]\nscale = 1.0\n", None, false))
            .unwrap_err()
            .to_string();
        assert!(e.contains("'c3'"), "{e}");
    }

    #[test]
    fn shards_store_rows_and_the_whole_run_picks_them_up() {
        let dir = TestDir::new("runner-shards");
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let cfg = "cases = [0, 1, 2, 3, 4]\nscale = 1.0\n";
        for index in 1..=2 {
            run_toy(&dir, cfg, Some(Shard { index, count: 2 }));
        }
        assert!(!dir.path().join("out/results/toy/summary.csv").exists());
        let whole = run_toy(&dir, cfg, None);
        assert_eq!(counts(&whole), [5, 0, 5, 0]);
    }
}
