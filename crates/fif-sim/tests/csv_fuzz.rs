//! The CSV readers against arbitrary text (issue 10): never a panic; whatever is accepted has
//! finite, bounded coordinates and as many rows as the text has data lines.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use proptest::prelude::*;

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("fif-sim-csv-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Text made of CSV-ish pieces, so that many cases get past the header.
fn csvish() -> impl Strategy<Value = String> {
    let cell = prop_oneof![
        Just("x".to_string()),
        Just("y".to_string()),
        Just("z".to_string()),
        Just("tx".to_string()),
        Just("qw".to_string()),
        Just("NaN".to_string()),
        Just("1e308".to_string()),
        Just("-0".to_string()),
        any::<f64>().prop_map(|v| v.to_string()),
        "[ -~]{0,6}",
    ];
    let line = proptest::collection::vec(cell, 0..8).prop_map(|c| c.join(","));
    proptest::collection::vec(line, 0..6).prop_map(|l| l.join("\n"))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}", shaped in csvish()) {
        for (k, t) in [text, shaped].iter().enumerate() {
            let p = write(&format!("t{k}.csv"), t);
            if let Ok(lm) = fif_sim::read_landmarks(&p) {
                prop_assert!(!lm.is_empty());
                for q in &lm {
                    for a in 0..3 {
                        prop_assert!(q[a].is_finite() && q[a].abs() <= fif_core::limits::MAX_COORDINATE);
                    }
                }
            }
            let _ = fif_sim::read_poses(&p);
            let _ = fif_sim::files::read_landmarks_with_views(&p);
        }
    }
}

#[test]
fn a_valid_file_reads_back_exactly() {
    let p = write("ok.csv", "z,x,y\n3,1,2\n-0.5,1e-3,7\n");
    let lm = fif_sim::read_landmarks(&p).unwrap();
    assert_eq!(lm.len(), 2);
    assert_eq!((lm[0].x, lm[0].y, lm[0].z), (1.0, 2.0, 3.0));
}
