//! What the registration examples share: the camera poses of the committed RRT* runs.

use std::path::Path;

use fif_core::Pose;

/// The camera poses of every RRT* run on r2-a20 under `dir` (its `path_poses.csv` files, found
/// recursively, not entering a folder named `skip`), in sorted file order; a run without a path
/// has an empty poses file and adds none.
pub fn planned_poses(dir: &Path, skip: &str) -> Vec<Pose> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                if p.file_name().is_none_or(|n| n != skip) {
                    stack.push(p);
                }
            } else if p.file_name().is_some_and(|n| n == "path_poses.csv")
                && p.components().any(|c| c.as_os_str() == "r2-a20")
            {
                files.push(p);
            }
        }
    }
    files.sort();
    files
        .iter()
        .flat_map(|f| match fif_sim::read_poses(f) {
            Err(fif_sim::FileError::Empty { .. }) => Vec::new(),
            r => r.unwrap(),
        })
        .collect()
}
