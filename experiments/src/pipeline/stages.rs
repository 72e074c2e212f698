//! The pipeline's stages: which binary runs with which arguments, and which files decide whether
//! a stage must rerun.

use std::path::PathBuf;

use crate::layout::Layout;

/// One stage: a sibling binary, its arguments, and what decides whether it must rerun.
#[derive(Debug, Clone)]
pub struct Stage {
    /// The stage's name (`--only` takes it).
    pub name: &'static str,
    /// The binary (a sibling of `reproduce`).
    pub binary: &'static str,
    /// Its arguments.
    pub args: Vec<String>,
    /// Files whose content decides whether the stage must rerun (besides its config & binary).
    pub inputs: Vec<PathBuf>,
    /// Cheap stages that read everything (the results page) always run.
    pub always: bool,
    /// A harness experiment (takes `--shard i/n`).
    pub harness: bool,
}

fn config_arg(name: &str) -> Vec<String> {
    vec!["--config".into(), format!("experiments/config/{name}.toml")]
}

/// The stages of the full (or, with `quick`, the CI-sized) pipeline, in order.
pub fn stages(quick: bool) -> Vec<Stage> {
    let q = |mut v: Vec<String>| {
        if quick {
            v.push("--quick".into());
        }
        v
    };
    let mut s = vec![Stage {
        name: "gp_fit",
        binary: "fif",
        args: vec![
            "fit-gp".into(),
            "--samples".into(),
            "70".into(),
            "--landmarks".into(),
            if quick { "200" } else { "1000" }.into(),
            "--seed".into(),
            "0".into(),
            "--out".into(),
            if quick {
                Layout::quick()
            } else {
                Layout::repository()
            }
            .results("gp")
            .join("gp_70.json")
            .display()
            .to_string(),
        ],
        inputs: vec![],
        always: false,
        harness: false,
    }];
    for exp in [
        "accuracy",
        "timing",
        "scaling",
        "optimal_views",
        "smoothness",
        "visibility_models",
        "incremental",
    ] {
        // `incremental`'s binary is `incremental_replay` (cargo owns `target/release/incremental/`).
        let binary = if exp == "incremental" {
            "incremental_replay"
        } else {
            exp
        };
        // Harness experiments: with --quick they lay `<exp>.quick.toml` over the config and
        // write under out/quick/.
        s.push(Stage {
            name: exp,
            binary,
            args: q(config_arg(exp)),
            inputs: vec![PathBuf::from(format!(
                "experiments/config/{exp}.quick.toml"
            ))],
            always: false,
            harness: true,
        });
    }
    s.extend(planning_stages(quick));
    s.push(Stage {
        name: "results_page",
        binary: "results_page",
        // A quick run's page goes with its results (out/quick/results/README.md).
        args: if quick {
            vec![
                "--results".into(),
                Layout::quick().results_root().display().to_string(),
            ]
        } else {
            vec![]
        },
        inputs: vec![],
        always: true,
        harness: false,
    });
    s
}

/// The Section VI-B stages: map, plan, localize (harness experiments too). Their inputs are the
/// files the previous stage wrote under this run's output root.
fn planning_stages(quick: bool) -> Vec<Stage> {
    let q = |mut v: Vec<String>| {
        if quick {
            v.push("--quick".into());
        }
        v
    };
    let mut s = Vec::new();
    let layout = if quick {
        Layout::quick()
    } else {
        Layout::repository()
    };
    s.push(Stage {
        name: "map_warehouse",
        binary: "map_warehouse",
        args: q(config_arg("map_warehouse")),
        inputs: vec![PathBuf::from("experiments/config/map_warehouse.quick.toml")],
        always: false,
        harness: true,
    });
    let mut landmark_sets = Vec::new();
    for condition in ["paper-like", "dense"] {
        for set in ["r2-a20", "r1-a30"] {
            landmark_sets.push(layout.landmark_set(condition, set));
        }
    }
    for planner in ["rrt", "trajopt"] {
        let mut inputs = landmark_sets.clone();
        inputs.push(PathBuf::from(format!(
            "experiments/config/{planner}.quick.toml"
        )));
        s.push(Stage {
            name: planner,
            binary: planner,
            args: q(config_arg(planner)),
            inputs,
            always: false,
            harness: true,
        });
    }
    // The f32 path against f64: the paper's setting, then the planners' maps in f32 (reads the
    // paper-like landmark set and the planners' configs; timed, so not beside another stage).
    s.push(Stage {
        name: "precision",
        binary: "precision",
        args: q(config_arg("precision")),
        inputs: vec![
            layout.landmark_set("paper-like", "r2-a20"),
            PathBuf::from("experiments/config/precision.quick.toml"),
            PathBuf::from("experiments/config/rrt.toml"),
            PathBuf::from("experiments/config/trajopt.toml"),
        ],
        always: false,
        harness: true,
    });
    s.push(Stage {
        name: "plan_eval",
        binary: "plan_eval",
        // Two registration processes: each COLMAP bridge holds one Python interpreter.
        args: q([
            config_arg("plan_eval"),
            vec!["--workers".into(), "2".into()],
        ]
        .concat()),
        inputs: vec![
            layout.model_pointer("paper-like"),
            layout.model_pointer("dense"),
            layout.results("rrt").join("summary.csv"),
            layout.results("trajopt").join("summary.csv"),
            PathBuf::from("experiments/config/plan_eval.quick.toml"),
        ],
        always: false,
        harness: true,
    });
    // The statistics step under the analysis plan, over the localized runs.
    s.push(Stage {
        name: "planning_analysis",
        binary: "planning_analysis",
        args: q(config_arg("planning_analysis")),
        inputs: vec![
            layout.results("plan_eval").join("localization.csv"),
            layout.results("rrt").join("summary.csv"),
            PathBuf::from("experiments/config/planning_analysis.quick.toml"),
        ],
        always: false,
        harness: true,
    });
    // Whether the information predicts registration: the localized views and a free-space
    // sample (rendered and registered: two COLMAP processes), with every map's metric.
    s.push(Stage {
        name: "predictive",
        binary: "predictive",
        args: q([
            config_arg("predictive"),
            vec!["--workers".into(), "2".into()],
        ]
        .concat()),
        inputs: vec![
            layout.model_pointer("paper-like"),
            layout.model_pointer("dense"),
            layout
                .artifact(&crate::plan_eval::VIEWS)
                .with_extension("parquet"),
            PathBuf::from("experiments/config/predictive.quick.toml"),
        ],
        always: false,
        harness: true,
    });
    s
}
