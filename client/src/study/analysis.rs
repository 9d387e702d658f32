//! What a study computes from its rows: the Pareto front of (wall time, error), the
//! convergence groups and their fitted orders, and how the charts name a signed error.

use std::collections::BTreeMap;

use super::row::{compact, StudyRow};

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

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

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
