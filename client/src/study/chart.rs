//! The study's two charts: error against wall time with the Pareto front, and error against
//! resolution with the fitted convergence order.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::analysis::{fit_order, magnitude_label};
use super::row::StudyRow;

fn log_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    // Whole decades, so a log axis always has labelled ticks.
    (lo <= hi).then(|| {
        (
            10f64.powf((lo / 1.2).log10().floor()),
            10f64.powf((hi * 1.2).log10().ceil()),
        )
    })
}

/// Draws `pareto.svg` and, when resolution was varied, `convergence.svg`.
pub fn draw(
    dir: &Path,
    case_name: &str,
    primary: &str,
    rows: &[StudyRow],
    groups: &[(String, Vec<(f64, f64)>)],
) -> anyhow::Result<Vec<PathBuf>> {
    crate::plot::register_font()?;
    let primary = &magnitude_label(primary, rows);
    let mut out = vec![];
    let pts: Vec<(f64, f64, bool)> = rows
        .iter()
        .filter_map(|r| Some((r.wall_seconds?, r.primary_magnitude()?, r.pareto)))
        .collect();
    let (Some(tr), Some(er)) = (
        log_range(pts.iter().map(|p| p.0)),
        log_range(pts.iter().map(|p| p.1)),
    ) else {
        return Ok(out);
    };
    let path = dir.join("pareto.svg");
    {
        let root = SVGBackend::new(&path, (900, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{case_name}: {primary} against wall time"),
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d((tr.0..tr.1).log_scale(), (er.0..er.1).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("wall time (s)")
            .y_desc(primary)
            .draw()?;
        chart
            .draw_series(
                pts.iter()
                    .map(|&(t, e, _)| Circle::new((t, e), 4, BLUE.mix(0.6).filled())),
            )?
            .label("variant")
            .legend(|(x, y)| Circle::new((x, y), 4, BLUE.filled()));
        let mut front: Vec<(f64, f64)> = pts.iter().filter(|p| p.2).map(|p| (p.0, p.1)).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(front.clone(), RED.stroke_width(2)))?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
        chart.draw_series(
            front
                .iter()
                .map(|&p| Circle::new(p, 6, RED.stroke_width(2))),
        )?;
        chart
            .configure_series_labels()
            // The front runs from the upper left to the lower right: the upper right is clear.
            .position(SeriesLabelPosition::UpperRight)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()?;
        root.present()?;
    }
    out.push(path);
    if groups.is_empty() {
        return Ok(out);
    }
    let (Some(rr), Some(er)) = (
        log_range(groups.iter().flat_map(|g| g.1.iter().map(|p| p.0))),
        log_range(groups.iter().flat_map(|g| g.1.iter().map(|p| p.1))),
    ) else {
        return Ok(out);
    };
    let path = dir.join("convergence.svg");
    {
        let root = SVGBackend::new(&path, (900, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{case_name}: {primary} against resolution"),
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d((rr.0..rr.1).log_scale(), (er.0..er.1).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("resolution (spacing refinement factor)")
            .y_desc(primary)
            .draw()?;
        for (i, (name, pts)) in groups.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            let mut pts = pts.clone();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let order = fit_order(&pts)
                .map(|p| format!("order {p:.2}"))
                .unwrap_or_default();
            let label = if name.is_empty() {
                order
            } else {
                format!("{name}: {order}")
            };
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
        }
        chart
            .configure_series_labels()
            // Errors fall towards the lower right: the lower left stays clear of data.
            .position(SeriesLabelPosition::LowerLeft)
            .label_font(("sans-serif", 12))
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()?;
        root.present()?;
    }
    out.push(path);
    Ok(out)
}
