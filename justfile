# fif: Fisher Information Field. `just --list` shows the recipes.

set shell := ["bash", "-euo", "pipefail", "-c"]

# The small default job: simulated paper landmarks -> field -> queries vs the point cloud.
default: demo

# Build the `fif` binary (target/release/fif).
build:
    cargo build --release --bin fif

# Run the default job end to end (writes out/demo/).
demo:
    cargo run --release --bin fif -- demo

# The Python venv of the COLMAP bridge (.venv with pycolmap==4.2.1, numpy; see requirements.txt).
setup:
    bash tools/setup-venv.sh

# The test suite (the command CI runs). The COLMAP tests run when .venv exists (`just setup`).
test:
    cargo test --release --locked --workspace

# The Python package (crates/fif-py): build it into .venv with maturin and run its tests.
py: setup
    cargo build --release --bin fif
    bash tools/py-test.sh

# Build and query timings of the core in the paper's setting (divan).
bench-core:
    cargo bench -p fif-core
    cargo run --release --locked -p fif-core --example build_profile

# Formatting and lints.
check:
    cargo fmt --all --check
    cargo clippy --release --workspace --all-targets -- -D warnings

# --- Simulation experiments (Section VI-A); each writes results/<name>/ and figures/ ---
# (harness binaries: `--quick` lays experiments/config/<name>.quick.toml over the config and writes
# under out/quick/; `--out ROOT`, `--only CASE`, `--shard i/n`; see experiments/README.md)

# Table tb:sim_fim_acc.
accuracy *ARGS:
    cargo run --release -p fif-experiments --bin accuracy -- --config experiments/config/accuracy.toml {{ARGS}}

# Table tb:sim_complexity.
timing *ARGS:
    cargo run --release -p fif-experiments --bin timing -- --config experiments/config/timing.toml {{ARGS}}

# How the cost grows with the landmark count and the lattice (figures scaling_query, scaling_build).
scaling *ARGS:
    cargo run --release -p fif-experiments --bin scaling -- --config experiments/config/scaling.toml {{ARGS}}

# The f32 path against f64: speed, memory, error, and the planning decisions of f32 maps.
precision *ARGS:
    cargo run --release -p fif-experiments --bin precision -- --config experiments/config/precision.toml {{ARGS}}

# Figs. sim_orient_boxplot and sim_viz.
optimal-views *ARGS:
    cargo run --release -p fif-experiments --bin optimal_views -- --config experiments/config/optimal_views.toml {{ARGS}}

# Fig. cont_motion_info and the smoothness numbers.
smoothness *ARGS:
    cargo run --release -p fif-experiments --bin smoothness -- --config experiments/config/smoothness.toml {{ARGS}}

# Figs. sigmoid_vis, quad_approx_eg, sim_quad_vis, 1st_order_poly, visibility_fits.
visibility-models *ARGS:
    cargo run --release -p fif-experiments --bin visibility_models -- --config experiments/config/visibility_models.toml {{ARGS}}

# Sec. VI-C: the block field grown along a replayed exploration (figures incremental_*).
incremental *ARGS:
    cargo run --release -p fif-experiments --bin incremental_replay -- --config experiments/config/incremental.toml {{ARGS}}

# Regenerate results/README.md from the summaries.
results-page:
    cargo run --release -p fif-experiments --bin results_page

# Every simulation experiment, then the results page. `--quick` gives the CI-sized run, written under
# out/quick/ (the committed results/ and figures/ are not touched; the page here reads results/).
sim-experiments *ARGS: (accuracy ARGS) (timing ARGS) (scaling ARGS) (optimal-views ARGS) (smoothness ARGS) (visibility-models ARGS) (incremental ARGS) results-page

# Fit the GP hyperparameters for every shipped N_s and overwrite crates/fif-core/data/gp/ (the command that made them).
fit-gp:
    for n in 30 50 70 100 120 150; do cargo run --release --bin fif -- fit-gp --samples $n --landmarks 1000 --seed 0 --out crates/fif-core/data/gp/gp_$n.json; done

# --- Planning experiments (Section VI-B); need `just setup` (COLMAP) ---

# The COLMAP bridge on the small room: map, register new views, print the table.
localize-demo *ARGS: setup
    cargo run --release -p fif-experiments --bin localize_demo -- {{ARGS}}

# Map the warehouse with COLMAP from known poses; writes results/warehouse/{r2-a20,r1-a30}.csv.
map-warehouse *ARGS: setup
    cargo run --release -p fif-experiments --bin map_warehouse -- --config experiments/config/map_warehouse.toml {{ARGS}}

# RRT* with every map variant (Table tb:rrt_fail_rate, Figs. rrt_vert_edges, rrt_vert_top, rrt_r2_a20_top).
rrt *ARGS:
    cargo run --release -p fif-experiments --bin rrt -- --config experiments/config/rrt.toml {{ARGS}}

# Trajectory optimisation with every map variant (Tables tb:traj_aver_iter_times, Fig. traj_opt_viz).
trajopt *ARGS:
    cargo run --release -p fif-experiments --bin trajopt -- --config experiments/config/trajopt.toml {{ARGS}}

# Render and localize the planned motions with COLMAP (failure rates, Fig. traj_opt_acc).
plan-eval *ARGS: setup
    cargo run --release -p fif-experiments --bin plan_eval -- --config experiments/config/plan_eval.toml --workers 2 {{ARGS}}

# Section VI-B's claims and RRT* table under the analysis plan (experiments/config/planning_analysis.toml):
# paired, stratified intervals, Holm, every sensitivity; from the committed per-run rows (seconds).
planning-analysis *ARGS:
    cargo run --release -p fif-experiments --bin planning_analysis -- {{ARGS}}

# Does the information predict localization? (issue 28): every localized view and a free-space
# sample (rendered and registered) with each map's metric and two landmark counts; ROC AUCs, the
# threshold's confusion and the claims of experiments/config/predictive.toml.
predictive *ARGS: setup
    cargo run --release -p fif-experiments --bin predictive -- --config experiments/config/predictive.toml --workers 2 {{ARGS}}

# Issue 16's calibration, run before any information-aware planner: RRT* with No Info only in the
# paper-like warehouse (5 seeds x 3 settings x 2 landmark sets), localized; the frozen rule: No Info
# fails at least 40 % of its views in at least two of the three settings. Writes results/calibration/.
calibrate: setup
    cargo build --release -p fif-experiments --bins
    mkdir -p out/calibration/results/warehouse results/calibration
    cp -r results/warehouse/paper-like out/calibration/results/warehouse/
    cargo run --release -p fif-experiments --bin rrt -- --out out/calibration --set 'maps=["No Info"]' --set 'worlds.conditions=["paper-like"]'
    cargo run --release -p fif-experiments --bin plan_eval -- --out out/calibration --set 'planners=["rrt"]' --workers 2
    cp out/calibration/results/planning/failure_rates.csv out/calibration/results/planning/failure_rates.md results/calibration/
    cp out/calibration/results/planning/run.json results/calibration/plan_eval.run.json
    cp out/calibration/results/planning/rrt/summary.csv results/calibration/rrt_summary.csv
    cp out/calibration/results/planning/rrt/run.json results/calibration/rrt.run.json

# Issue 16 item 6: our RRT* against OMPL's RRT* (pip `ompl`, requirements-dev.txt) on the No Info
# problem of the paper-like warehouse, same state space, validity, range and budget, 5 seeds each.
# Writes results/ompl_comparison/ (then `just results-page`). PYTHON: an interpreter with ompl and numpy.
ompl-compare PYTHON="python3" *ARGS:
    cargo build --release -p fif-experiments --bin rrt
    cargo build --release -p fif-scene --example boxes
    {{PYTHON}} tools/ompl_compare.py {{ARGS}}

# The whole pipeline, resumable (stages already up to date are skipped, and inside a stage every finished
# case; `--force` reruns, `--only a,b` picks, `--shard i/n` runs one share of every harness stage).
reproduce *ARGS: setup
    cargo build --release --workspace --bins
    cargo run --release -p fif-experiments --bin reproduce -- {{ARGS}}

# The CI-sized pipeline (under 15 minutes on 2 cores), written under out/quick/ (results/ and figures/ are not touched).
reproduce-quick *ARGS: setup
    cargo build --release --workspace --bins
    cargo run --release -p fif-experiments --bin reproduce -- --quick {{ARGS}}
