//! The study's reports: `study.json`, `study.csv` and `study.md`, then the charts.

use std::path::Path;

use super::analysis::{convergence_groups, fit_order, magnitude_label};
use super::row::{compact, StudyRow};

/// Writes `study.json`, `study.csv`, `study.md` and the charts into `dir`.
pub fn write_reports(
    dir: &Path,
    case_name: &str,
    rows: &[StudyRow],
) -> anyhow::Result<Vec<std::path::PathBuf>> {
    use anyhow::Context;
    std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
    let mut written = vec![];
    let json = dir.join("study.json");
    std::fs::write(
        &json,
        serde_json::to_string_pretty(&serde_json::json!({"case": case_name, "variants": rows}))?,
    )?;
    written.push(json);

    let norms: Vec<String> = rows
        .iter()
        .flat_map(|r| r.errors.keys().cloned())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let keys: Vec<String> = rows
        .first()
        .map(|r| r.params.iter().map(|(k, _)| k.clone()).collect())
        .unwrap_or_default();
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.6e}")).unwrap_or_default();
    let mut csv = String::new();
    let mut header: Vec<String> = vec!["variant".into()];
    header.extend(keys.iter().cloned());
    header.extend(
        [
            "status",
            "particles",
            "steps",
            "wall_seconds",
            "peak_rss_bytes",
            "energy_drift",
            "momentum_change",
        ]
        .map(String::from),
    );
    header.extend(norms.iter().cloned());
    header.push("pareto".into());
    csv.push_str(&header.join(","));
    csv.push('\n');
    for r in rows {
        let mut cells: Vec<String> = vec![r.index.to_string()];
        cells.extend(
            r.params
                .iter()
                .map(|(_, v)| format!("\"{}\"", compact(v).replace('"', "\"\""))),
        );
        cells.push(format!("\"{}\"", r.status.replace('"', "\"\"")));
        cells.push(r.particles.map(|x| x.to_string()).unwrap_or_default());
        cells.push(r.steps.map(|x| x.to_string()).unwrap_or_default());
        cells.push(opt(r.wall_seconds));
        cells.push(r.peak_rss_bytes.map(|x| x.to_string()).unwrap_or_default());
        cells.push(opt(r.energy_drift));
        cells.push(opt(r.momentum_change));
        cells.extend(norms.iter().map(|n| opt(r.errors.get(n).copied())));
        cells.push(r.pareto.to_string());
        csv.push_str(&cells.join(","));
        csv.push('\n');
    }
    let csv_path = dir.join("study.csv");
    std::fs::write(&csv_path, csv)?;
    written.push(csv_path);

    let primary = rows
        .iter()
        .find_map(|r| r.primary_error.clone())
        .unwrap_or_else(|| "error".into());
    let mut md = format!("# Study of `{case_name}`\n\n| variant | {} | status | particles | steps | wall (s) | peak RSS (MiB) | energy drift | {primary} | Pareto |\n|---|{}---|---|---|---|---|---|---|---|\n",
        keys.join(" | "), "---|".repeat(keys.len()));
    for r in rows {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.index,
            r.params
                .iter()
                .map(|(_, v)| format!("`{}`", compact(v)))
                .collect::<Vec<_>>()
                .join(" | "),
            r.status,
            r.particles.map(|x| x.to_string()).unwrap_or_default(),
            r.steps.map(|x| x.to_string()).unwrap_or_default(),
            r.wall_seconds
                .map(|x| format!("{x:.3}"))
                .unwrap_or_default(),
            r.peak_rss_bytes
                .map(|x| format!("{:.1}", x as f64 / 1048576.0))
                .unwrap_or_default(),
            r.energy_drift
                .map(|x| format!("{x:+.2e}"))
                .unwrap_or_default(),
            r.primary().map(|x| format!("{x:.5}")).unwrap_or_default(),
            if r.pareto { "★" } else { "" },
        ));
    }
    let groups = convergence_groups(rows);
    if !groups.is_empty() {
        md.push_str(&format!(
            "\nConvergence order of {} (least squares, error ∝ resolution^−p):\n\n",
            magnitude_label(&primary, rows)
        ));
        for (g, pts) in &groups {
            let p = fit_order(pts)
                .map(|p| format!("{p:.2}"))
                .unwrap_or_else(|| "—".into());
            md.push_str(&format!(
                "- {}: p = {p}\n",
                if g.is_empty() { "all" } else { g }
            ));
        }
    }
    let md_path = dir.join("study.md");
    std::fs::write(&md_path, md)?;
    written.push(md_path);
    written.extend(super::chart::draw(dir, case_name, &primary, rows, &groups)?);
    Ok(written)
}
