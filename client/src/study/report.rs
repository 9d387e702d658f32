//! The results of a study: one row per variant, written as `study.json`, `study.csv` and
//! `study.md`, with the Pareto front (error against wall time) and fitted convergence orders.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;
use serde_json::Value;

/// What one variant measured.
#[derive(Debug, Clone, Serialize)]
pub struct StudyRow {
    pub index: usize,
    /// The varied keys and their values.
    pub params: Vec<(String, Value)>,
    /// `succeeded`, or why not.
    pub status: String,
    pub particles: Option<u64>,
    pub steps: Option<u64>,
    pub wall_seconds: Option<f64>,
    pub peak_rss_bytes: Option<u64>,
    pub energy_drift: Option<f64>,
    pub momentum_change: Option<f64>,
    /// Error norms against the case's reference (L1 and L∞ of the relevant fields).
    pub errors: BTreeMap<String, f64>,
    /// The norm the Pareto front and the convergence order use.
    pub primary_error: Option<String>,
    /// On the Pareto front of (wall time, primary error).
    pub pareto: bool,
}

impl StudyRow {
    pub fn primary(&self) -> Option<f64> {
        self.primary_error
            .as_ref()
            .and_then(|k| self.errors.get(k))
            .copied()
    }

    /// `|primary|`: what the Pareto front, the convergence fit and the charts compare, since
    /// some primary errors are signed (a shock radius or a decay rate too small is as wrong as
    /// one too large).
    pub fn primary_magnitude(&self) -> Option<f64> {
        self.primary().map(f64::abs)
    }
}

fn compact(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        v => v.to_string(),
    }
}

/// How the charts and the convergence fit name what they compare: `|name|` when some primary
/// error is signed negative, the bare name otherwise.
pub fn magnitude_label(primary: &str, rows: &[StudyRow]) -> String {
    if rows.iter().any(|r| r.primary().is_some_and(|e| e < 0.0)) {
        format!("|{primary}|")
    } else {
        primary.to_string()
    }
}

/// Marks the rows not dominated in (wall time, error): no other row is both faster and more
/// accurate.
pub fn pareto_front(rows: &mut [StudyRow]) {
    let points: Vec<(usize, f64, f64)> = rows
        .iter()
        .enumerate()
        .filter_map(|(i, r)| Some((i, r.wall_seconds?, r.primary_magnitude()?)))
        .collect();
    for &(i, t, e) in &points {
        let dominated = points
            .iter()
            .any(|&(j, t2, e2)| j != i && t2 <= t && e2 <= e && (t2 < t || e2 < e));
        rows[i].pareto = !dominated;
    }
}

/// The least-squares order p of `error ∝ resolution^(−p)` over `(resolution, error)` pairs.
pub fn fit_order(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(r, e)| *r > 0.0 && *e > 0.0)
        .map(|(r, e)| (r.ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| -sxy / sxx)
}

/// Groups rows by every varied key but `resolution`, with `(resolution, |primary error|)` points.
pub fn convergence_groups(rows: &[StudyRow]) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut groups: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for r in rows {
        let Some(res) = r
            .params
            .iter()
            .find(|(k, _)| k == "resolution")
            .and_then(|(_, v)| v.as_f64())
        else {
            continue;
        };
        let Some(e) = r.primary_magnitude() else {
            continue;
        };
        let others: Vec<String> = r
            .params
            .iter()
            .filter(|(k, _)| k != "resolution")
            .map(|(k, v)| format!("{k}={}", compact(v)))
            .collect();
        groups.entry(others.join(" ")).or_default().push((res, e));
    }
    groups.into_iter().collect()
}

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

#[cfg(test)]
mod tests {
    use super::*;

    fn row(i: usize, t: f64, e: f64) -> StudyRow {
        StudyRow {
            index: i,
            params: vec![],
            status: "succeeded".into(),
            particles: None,
            steps: None,
            wall_seconds: Some(t),
            peak_rss_bytes: None,
            energy_drift: None,
            momentum_change: None,
            errors: [("e".to_string(), e)].into_iter().collect(),
            primary_error: Some("e".into()),
            pareto: false,
        }
    }

    #[test]
    fn pareto_keeps_only_undominated_rows() {
        let mut rows = vec![
            row(0, 1.0, 0.1),
            row(1, 2.0, 0.05),
            row(2, 3.0, 0.08),
            row(3, 0.5, 0.2),
        ];
        pareto_front(&mut rows);
        assert_eq!(
            rows.iter().map(|r| r.pareto).collect::<Vec<_>>(),
            vec![true, true, false, true]
        );
    }

    #[test]
    fn signed_errors_are_ranked_and_fitted_by_their_magnitude() {
        // −0.2 is a worse error than 0.1, not a better one.
        let mut rows = vec![row(0, 1.0, -0.2), row(1, 2.0, 0.1), row(2, 3.0, -0.05)];
        pareto_front(&mut rows);
        assert_eq!(
            rows.iter().map(|r| r.pareto).collect::<Vec<_>>(),
            vec![true, true, true]
        );
        rows[1].errors.insert("e".into(), -0.1);
        rows[2].errors.insert("e".into(), -0.3);
        pareto_front(&mut rows);
        assert_eq!(
            rows.iter().map(|r| r.pareto).collect::<Vec<_>>(),
            vec![true, true, false]
        );
        for (r, res) in rows.iter_mut().zip([1.0, 2.0, 4.0]) {
            r.params = vec![("resolution".into(), Value::from(res))];
            r.errors.insert("e".into(), -0.4 / res);
        }
        let groups = convergence_groups(&rows);
        assert!((fit_order(&groups[0].1).unwrap() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_order_of_an_exact_power_law_is_recovered() {
        let pts: Vec<(f64, f64)> = [1.0, 2.0, 4.0]
            .iter()
            .map(|&r: &f64| (r, 0.3 * r.powf(-1.5)))
            .collect();
        assert!((fit_order(&pts).unwrap() - 1.5).abs() < 1e-12);
        assert_eq!(fit_order(&pts[..1]), None);
    }
}
