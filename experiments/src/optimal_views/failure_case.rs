//! The paper's failure case (f) of Fig. `sim_viz`: with the quadratic model and the
//! determinant, optimal views "vertical to the xy plane". Counted from `views.csv` (the top
//! views' grid) and from the summary (the box plot's random positions): the share of optimal
//! views steeper than [`fif_report::quiver::STEEP_DEG`].

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;

use super::claims::Summary;
use super::run::steep_pct;

/// Steep-view shares per (layout, map, metric) of `views.csv`, in first-seen order.
fn steep_shares(t: &Table) -> Result<Vec<(String, String, String, f64)>, String> {
    let s = |c: &str| t.str_column(c).map_err(|e| e.to_string());
    let (layouts, maps, metrics) = (s("layout")?, s("map")?, s("metric")?);
    let elev = t.f64_column("elevation_deg").map_err(|e| e.to_string())?;
    let mut keys: Vec<(String, String, String)> = Vec::new();
    for i in 0..layouts.len() {
        let k = (layouts[i].clone(), maps[i].clone(), metrics[i].clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    Ok(keys
        .into_iter()
        .map(|(l, m, k)| {
            let e: Vec<f64> = (0..layouts.len())
                .filter(|&i| layouts[i] == l && maps[i] == m && metrics[i] == k)
                .map(|i| elev[i])
                .collect();
            let pct = steep_pct(&e);
            (l, m, k, pct)
        })
        .collect())
}

/// Appends the failure-case paragraph and its table to `s`.
pub fn section(dir: &Path, d: &Summary, s: &mut String) -> Result<(), String> {
    let Ok(t) = Table::read_csv(&dir.join("optimal_views").join("views.csv")) else {
        return Ok(());
    };
    let shares = steep_shares(&t)?;
    let _ = writeln!(
        s,
        "Fig. `sim_viz` (positions on a 1 m grid at z = 0; a ring marks a view more than {:.0} deg from horizontal, whose top-view segment is short): share of steep optimal views (%).\n\n| layout | map | det | trace |\n|---|---|---|---|",
        fif_report::quiver::STEEP_DEG
    );
    let mut rows: Vec<(&str, &str)> = Vec::new();
    for (l, m, _, _) in &shares {
        if !rows.contains(&(l.as_str(), m.as_str())) {
            rows.push((l, m));
        }
    }
    let get = |l: &str, m: &str, k: &str| {
        shares
            .iter()
            .find(|x| x.0 == l && x.1 == m && x.2 == k)
            .map(|x| x.3)
    };
    let pct = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.0}"));
    for (l, m) in &rows {
        let _ = writeln!(
            s,
            "| {l} | {m} | {} | {} |",
            pct(get(l, m, "det")),
            pct(get(l, m, "trace"))
        );
    }
    let quad_det: Vec<(&str, f64)> = shares
        .iter()
        .filter(|x| x.1.starts_with("Q-") && x.2 == "det")
        .map(|x| (x.0.as_str(), x.3))
        .collect();
    let worst = quad_det
        .iter()
        .copied()
        .fold(None, |a: Option<(&str, f64)>, b| match a {
            Some(a) if a.1 >= b.1 => Some(a),
            _ => Some(b),
        });
    let random = |m: &str| d.row_steep(m, "det");
    let _ = write!(
        s,
        "\nThe paper's failure case (f), quadratic det views vertical to the xy plane: "
    );
    match worst {
        Some((layout, share)) if share >= 50.0 => {
            let _ = write!(
                s,
                "**reproduced** in layout `{layout}`, where {share:.0} % of the quadratic det views are steep."
            );
        }
        Some((layout, share)) => {
            let _ = write!(
                s,
                "**not reproduced** in these layouts at z = 0: at most {share:.0} % of the quadratic det views are steep (`{layout}`)."
            );
        }
        None => s.push_str("no quadratic map in the top views."),
    }
    if let Some((field, pc)) = random("Q-I-0.5") {
        let _ = write!(
            s,
            " At the box plot's random positions among 1000 uniform landmarks, {field:.0} % of the Q-I-0.5 det views are steep (point cloud: {pc:.0} %)."
        );
    }
    s.push_str("\n\n");
    Ok(())
}
