//! The pipeline's stages: which binary runs with which arguments, and which files decide whether
//! a stage must rerun.

use std::path::PathBuf;

/// One stage: a sibling binary, its arguments, and what decides whether it must rerun.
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
            "results/gp/gp_70.json".into(),
        ],
        inputs: vec![],
        always: false,
    }];
    for exp in [
        "accuracy",
        "timing",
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
        });
    }
    s.push(Stage {
        name: "map_warehouse",
        binary: "map_warehouse",
        args: q(config_arg("map_warehouse")),
        inputs: vec![],
        always: false,
    });
    let landmark_sets = vec![
        PathBuf::from("results/warehouse/r2-a20.csv"),
        PathBuf::from("results/warehouse/r1-a30.csv"),
    ];
    for planner in ["rrt", "trajopt"] {
        s.push(Stage {
            name: planner,
            binary: planner,
            args: q(config_arg(planner)),
            inputs: landmark_sets.clone(),
            always: false,
        });
    }
    s.push(Stage {
        name: "plan_eval",
        binary: "plan_eval",
        args: q(config_arg("plan_eval")),
        inputs: vec![
            PathBuf::from("results/warehouse/model.json"),
            PathBuf::from("results/planning/rrt/summary.csv"),
            PathBuf::from("results/planning/trajopt/summary.csv"),
        ],
        always: false,
    });
    s.push(Stage {
        name: "results_page",
        binary: "results_page",
        // A quick run's page goes with its results (out/quick/results/README.md).
        args: if quick {
            vec!["--results".into(), "out/quick/results".into()]
        } else {
            vec![]
        },
        inputs: vec![],
        always: true,
    });
    s
}
