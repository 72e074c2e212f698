//! The landmarks of an SfM model and the paper's two filtered sets (Sec. VI-B): `r2-a20`
//! (reprojection error below 2 px, triangulation angle at least 20 deg) and `r1-a30`.

use std::fmt::Write as _;
use std::path::Path;

use fif_core::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Result, io_err};

/// One triangulated point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColmapLandmark {
    /// Position in the world frame (m).
    pub position: Point3,
    /// Unit average view direction, from the point towards the cameras of its track.
    pub view_dir: Vector3,
    /// Number of observations.
    pub track_length: usize,
    /// COLMAP's mean reprojection error (px).
    pub reprojection_error_px: f64,
    /// Largest angle between two viewing rays of the track (deg).
    pub max_angle_deg: f64,
    /// The mapping views of its track (indices into the survey's poses, ascending): where it
    /// was matched ([`crate::matchability`]). Empty in a model mapped before they were kept.
    #[serde(default)]
    pub images: Vec<u32>,
}

/// A landmark filter `r<px>-a<deg>`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LandmarkFilter {
    /// Largest admitted reprojection error (px, strict).
    pub max_reprojection_px: f64,
    /// Smallest admitted triangulation angle (deg).
    pub min_angle_deg: f64,
}

impl LandmarkFilter {
    /// `r2-a20`: error < 2 px, angle >= 20 deg.
    pub const R2_A20: Self = Self {
        max_reprojection_px: 2.0,
        min_angle_deg: 20.0,
    };
    /// `r1-a30`: error < 1 px, angle >= 30 deg.
    pub const R1_A30: Self = Self {
        max_reprojection_px: 1.0,
        min_angle_deg: 30.0,
    };

    /// The set's name, `r2-a20`.
    pub fn name(&self) -> String {
        format!("r{}-a{}", self.max_reprojection_px, self.min_angle_deg)
    }

    /// Parses `r<px>-a<deg>`.
    pub fn parse(s: &str) -> Option<Self> {
        let (r, a) = s.strip_prefix('r')?.split_once("-a")?;
        let f = Self {
            max_reprojection_px: r.parse().ok()?,
            min_angle_deg: a.parse().ok()?,
        };
        (f.max_reprojection_px.is_finite() && f.min_angle_deg.is_finite()).then_some(f)
    }

    /// Whether `l` passes.
    pub fn admits(&self, l: &ColmapLandmark) -> bool {
        l.reprojection_error_px < self.max_reprojection_px && l.max_angle_deg >= self.min_angle_deg
    }

    /// The landmarks that pass.
    pub fn apply(&self, all: &[ColmapLandmark]) -> Vec<ColmapLandmark> {
        all.iter().filter(|l| self.admits(l)).cloned().collect()
    }
}

/// Writes landmarks as CSV (atomically): `x,y,z,view_x,view_y,view_z,track_length,
/// reprojection_error_px,max_angle_deg`, readable by `fif_sim::files::read_landmarks` (positions)
/// and `read_landmarks_with_views`.
pub fn write_landmarks_csv(path: &Path, landmarks: &[ColmapLandmark]) -> Result<()> {
    let mut s = String::from(
        "x,y,z,view_x,view_y,view_z,track_length,reprojection_error_px,max_angle_deg\n",
    );
    for l in landmarks {
        let (p, v) = (l.position, l.view_dir);
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            p.x, p.y, p.z, v.x, v.y, v.z, l.track_length, l.reprojection_error_px, l.max_angle_deg
        );
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    }
    fif_core::io::write_atomic_own(path, s.as_bytes()).map_err(|e| io_err(path, e))
}

/// Writes the tracks of `landmarks` as CSV (atomically), one row per observation:
/// `landmark,image` (the landmark's row in the set written by [`write_landmarks_csv`], the
/// mapping view's index in the survey).
pub fn write_tracks_csv(path: &Path, landmarks: &[ColmapLandmark]) -> Result<()> {
    let mut s = String::from("landmark,image\n");
    for (l, lm) in landmarks.iter().enumerate() {
        for i in &lm.images {
            let _ = writeln!(s, "{l},{i}");
        }
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    }
    fif_core::io::write_atomic_own(path, s.as_bytes()).map_err(|e| io_err(path, e))
}

/// Reads a tracks CSV of [`write_tracks_csv`] for a set of `landmarks` landmarks: one track per
/// landmark (its images, in file order). A wrong header, a row that is not two whole numbers, or
/// a landmark index beyond the set is an error naming the file, line and value.
pub fn read_tracks_csv(path: &Path, landmarks: usize) -> Result<Vec<Vec<u32>>> {
    let text = std::fs::read_to_string(path).map_err(|e| io_err(path, e))?;
    let mut lines = text.lines().enumerate();
    let bad = |line: usize, what: &str, value: &str| {
        io_err(path, format!("line {}: {what} '{value}'", line + 1))
    };
    match lines.next() {
        Some((_, h)) if h.trim() == "landmark,image" => {}
        Some((n, h)) => return Err(bad(n, "header is not 'landmark,image' but", h)),
        None => return Err(io_err(path, "empty file (no header 'landmark,image')")),
    }
    let mut tracks = vec![Vec::new(); landmarks];
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let (l, i) = line
            .split_once(',')
            .ok_or_else(|| bad(n, "row is not 'landmark,image':", line))?;
        let l: usize = l
            .trim()
            .parse()
            .map_err(|_| bad(n, "landmark is not a whole number:", l))?;
        let i: u32 = i
            .trim()
            .parse()
            .map_err(|_| bad(n, "image is not a whole number:", i))?;
        let track = tracks.get_mut(l).ok_or_else(|| {
            bad(
                n,
                &format!("landmark index beyond the set's {landmarks} landmarks:"),
                &l.to_string(),
            )
        })?;
        track.push(i);
    }
    Ok(tracks)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lm(err: f64, angle: f64) -> ColmapLandmark {
        ColmapLandmark {
            position: Point3::origin(),
            view_dir: Vector3::x(),
            track_length: 3,
            reprojection_error_px: err,
            max_angle_deg: angle,
            images: vec![0, 1, 2],
        }
    }

    #[test]
    fn the_paper_filters_keep_exactly_their_ranges() {
        let all = [
            lm(1.9, 20.0),
            lm(2.0, 25.0),
            lm(0.5, 19.9),
            lm(0.9, 30.0),
            lm(1.0, 45.0),
        ];
        let r2 = LandmarkFilter::R2_A20.apply(&all);
        assert_eq!(r2.len(), 3, "1.9/20, 0.9/30, 1.0/45");
        let r1 = LandmarkFilter::R1_A30.apply(&all);
        assert_eq!(r1, vec![lm(0.9, 30.0)]);
        assert_eq!(LandmarkFilter::R2_A20.name(), "r2-a20");
        assert_eq!(
            LandmarkFilter::parse("r1-a30"),
            Some(LandmarkFilter::R1_A30)
        );
        assert_eq!(LandmarkFilter::parse("r1a30"), None);
    }

    #[test]
    fn tracks_round_trip_and_bad_rows_name_the_line() {
        let dir = std::env::temp_dir().join(format!("fif-tracks-{}", std::process::id()));
        let path = dir.join("r2-a20-tracks.csv");
        let mut a = lm(0.5, 30.0);
        a.images = vec![4, 7];
        let mut b = lm(0.5, 30.0);
        b.images = vec![];
        let mut c = lm(0.5, 30.0);
        c.images = vec![0, 1, 9];
        write_tracks_csv(&path, &[a, b, c]).expect("writes");
        let t = read_tracks_csv(&path, 3).expect("reads");
        assert_eq!(t, vec![vec![4, 7], vec![], vec![0, 1, 9]]);
        let e = read_tracks_csv(&path, 2).unwrap_err().to_string();
        assert!(
            e.contains("line 4") && e.contains("beyond") && e.contains("r2-a20-tracks.csv"),
            "{e}"
        );
        std::fs::write(&path, "landmark,image\n0,x\n").expect("writes");
        let e = read_tracks_csv(&path, 1).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("'x'"), "{e}");
        std::fs::write(&path, "a,b\n").expect("writes");
        assert!(
            read_tracks_csv(&path, 1)
                .unwrap_err()
                .to_string()
                .contains("header")
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
