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

/// One cell of the paper's Table `tb:rrt_fail_rate`: the failure rate (%) over the runs that
/// found a path, and whether some run found none (the paper's "X", e.g. "16%X").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtCell {
    /// Failure rate (%).
    pub rate: f64,
    /// RRT* reported no valid path in some run of this cell.
    pub no_path: bool,
}

/// A cell whose runs all found a path.
const fn cell(rate: f64) -> RrtCell {
    RrtCell {
        rate,
        no_path: false,
    }
}

/// A cell with an X: some run found no path.
const fn cell_x(rate: f64) -> RrtCell {
    RrtCell {
        rate,
        no_path: true,
    }
}

/// The paper's Table `tb:rrt_fail_rate`, by landmark set, configuration and map (in the order of
/// `MapVariant::PAPER`), with its X cells' rates.
pub const RRT_FAIL_RATE: [(&str, &str, [RrtCell; 9]); 6] = [
    (
        "r2-a20",
        "bottom",
        [
            cell(73.0),
            cell_x(0.0),
            cell(31.0),
            cell(0.0),
            cell(17.0),
            cell(0.0),
            cell(0.0),
            cell(38.0),
            cell(31.0),
        ],
    ),
    (
        "r2-a20",
        "diagonal",
        [
            cell(0.0),
            cell_x(0.0),
            cell(0.0),
            cell(0.0),
            cell(0.0),
            cell(0.0),
            cell(11.0),
            cell(0.0),
            cell(0.0),
        ],
    ),
    (
        "r2-a20",
        "top",
        [
            cell(44.0),
            cell(0.0),
            cell(29.0),
            cell(0.0),
            cell(57.0),
            cell(13.0),
            cell(15.0),
            cell(20.0),
            cell(55.0),
        ],
    ),
    (
        "r1-a30",
        "bottom",
        [
            cell(79.0),
            cell_x(0.0),
            cell(25.0),
            cell_x(0.0),
            cell(15.0),
            cell_x(0.0),
            cell(38.0),
            cell(7.0),
            cell(36.0),
        ],
    ),
    (
        "r1-a30",
        "diagonal",
        [
            cell(20.0),
            cell_x(0.0),
            cell(75.0),
            cell_x(0.0),
            cell(27.0),
            cell_x(16.0),
            cell(52.0),
            cell(16.0),
            cell(18.0),
        ],
    ),
    (
        "r1-a30",
        "top",
        [
            cell(89.0),
            cell_x(0.0),
            cell(33.0),
            cell(0.0),
            cell(53.0),
            cell(15.0),
            cell(29.0),
            cell(33.0),
            cell(69.0),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 24, item 7: the paper's X cells carry rates ("0%X", "16%X"); they were stored as
    /// empty. Nine cells have an X, all but one at 0 %: r1-a30 diagonal Quad-det-0.5 is "16%X".
    #[test]
    fn the_x_cells_of_the_rrt_table_keep_their_rates() {
        let x: Vec<(&str, &str, usize, f64)> = RRT_FAIL_RATE
            .iter()
            .flat_map(|(lm, cfg, cells)| {
                cells
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| c.no_path)
                    .map(move |(k, c)| (*lm, *cfg, k, c.rate))
            })
            .collect();
        assert_eq!(x.len(), 9, "{x:?}");
        assert!(x.contains(&("r1-a30", "diagonal", 5, 16.0)), "{x:?}");
        assert_eq!(x.iter().filter(|c| c.3 == 0.0).count(), 8);
        // PC-det (column 1) has an X in five of the six cells: the most no-path runs.
        assert_eq!(x.iter().filter(|c| c.2 == 1).count(), 5);
    }
}
