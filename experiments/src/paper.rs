//! Every number of the paper that a table or a claim of ours is compared with, written once.
//! Each table cites the paper's label; `NaN` marks a cell the paper leaves empty.

/// The paper's Table `tb:sim_fim_acc`: median relative Frobenius difference (eq.
/// `fim_rel_diff`, percent) of each field's FIM to the point cloud's, by map.
pub const SIM_FIM_ACC: [(&str, f64); 7] = [
    ("Q-I-0.5", 64.26),
    ("Q-I-0.8", 164.92),
    ("G-I-30", 11.15),
    ("G-I-50", 9.88),
    ("G-I-70", 9.49),
    ("G-I-120", 9.28),
    ("G-I-150", 9.45),
];

/// The paper's median of Table `tb:sim_fim_acc` for `map` (None when the paper has no entry).
pub fn sim_fim_acc(map: &str) -> Option<f64> {
    SIM_FIM_ACC.iter().find(|p| p.0 == map).map(|p| p.1)
}

/// The paper's Table `tb:sim_complexity`: (map, build s, memory MB, FIM us, det us, mineig us, trace us).
pub const SIM_COMPLEXITY: [(&str, f64, f64, f64, f64, f64, f64); 9] = [
    ("PC", f64::NAN, 0.02, 97.3, 98.2, 102.9, 97.7),
    ("Q-I-0.5", 7.34, 58.50, 0.4, 3.0, 6.3, 1.6),
    ("Q-T-0.5", 2.96, 1.62, f64::NAN, f64::NAN, f64::NAN, 0.6),
    ("G-I-30", 17.84, 135.0, 0.9, 5.7, 8.6, 3.9),
    ("G-I-70", 41.10, 315.0, 2.7, 12.1, 14.7, 10.0),
    ("G-I-150", 124.74, 675.0, 4.7, 24.9, 27.6, 23.3),
    ("G-T-30", 10.93, 3.75, f64::NAN, f64::NAN, f64::NAN, 1.1),
    ("G-T-70", 26.48, 8.75, f64::NAN, f64::NAN, f64::NAN, 1.9),
    ("G-T-150", 82.72, 18.75, f64::NAN, f64::NAN, f64::NAN, 3.4),
];

/// The paper's Table `tb:rrt_fail_rate` (failure %, `None` where RRT* found no path), by
/// landmark set, configuration and map.
pub const RRT_FAIL_RATE: [(&str, &str, [Option<f64>; 9]); 6] = [
    (
        "r2-a20",
        "bottom",
        [
            Some(73.0),
            None,
            Some(31.0),
            Some(0.0),
            Some(17.0),
            Some(0.0),
            Some(0.0),
            Some(38.0),
            Some(31.0),
        ],
    ),
    (
        "r2-a20",
        "diagonal",
        [
            Some(0.0),
            None,
            Some(0.0),
            Some(0.0),
            Some(0.0),
            Some(0.0),
            Some(11.0),
            Some(0.0),
            Some(0.0),
        ],
    ),
    (
        "r2-a20",
        "top",
        [
            Some(44.0),
            Some(0.0),
            Some(29.0),
            Some(0.0),
            Some(57.0),
            Some(13.0),
            Some(15.0),
            Some(20.0),
            Some(55.0),
        ],
    ),
    (
        "r1-a30",
        "bottom",
        [
            Some(79.0),
            None,
            Some(25.0),
            None,
            Some(15.0),
            None,
            Some(38.0),
            Some(7.0),
            Some(36.0),
        ],
    ),
    (
        "r1-a30",
        "diagonal",
        [
            Some(20.0),
            None,
            Some(75.0),
            None,
            Some(27.0),
            None,
            Some(52.0),
            Some(16.0),
            Some(18.0),
        ],
    ),
    (
        "r1-a30",
        "top",
        [
            Some(89.0),
            None,
            Some(33.0),
            Some(0.0),
            Some(53.0),
            Some(15.0),
            Some(29.0),
            Some(33.0),
            Some(69.0),
        ],
    ),
];

/// The authors' GPy fits of the GP hyperparameters (Sec. IV-B): `(N_s, length scale, variance)`.
pub const GP_HYPERPARAMETERS: [(usize, f64, f64); 6] = [
    (30, 0.646, 0.1031),
    (50, 0.4813, 0.0776),
    (70, 0.4515, 0.0740),
    (100, 0.3892, 0.0587),
    (120, 0.3654, 0.0538),
    (150, 0.3480, 0.0508),
];

/// The paper's landmark counts of the warehouse map (Sec. VI-B, Fig. `exp_mapping`): r2-a20
/// (reprojection error <= 2 px, triangulation angle >= 20 deg) and r1-a30.
pub const WAREHOUSE_LANDMARKS: [(&str, f64); 2] = [("r2-a20", 3470.0), ("r1-a30", 1445.0)];

/// The paper's landmark count of the set `name` (None when it reports none).
pub fn warehouse_landmarks(name: &str) -> Option<f64> {
    WAREHOUSE_LANDMARKS
        .iter()
        .find(|p| p.0 == name)
        .map(|p| p.1)
}
