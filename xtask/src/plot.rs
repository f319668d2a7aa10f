//! Small plotting helpers over `plotters` for the report's line charts.

use anyhow::{Result, anyhow};
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Style {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// Markers only.
    Points,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone)]
pub(crate) struct Series {
    pub(crate) label: String,
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) style: Style,
    /// Index into the palette; series with equal indices share a colour.
    pub(crate) color: usize,
}

impl Series {
    /// A solid line series with the given palette colour.
    pub(crate) fn line(label: &str, points: Vec<(f64, f64)>, color: usize) -> Self {
        Self { label: label.into(), points, style: Style::Line, color }
    }

    /// A dashed series.
    pub(crate) fn dashed(label: &str, points: Vec<(f64, f64)>, color: usize) -> Self {
        Self { label: label.into(), points, style: Style::Dashed, color }
    }

    /// A marker series.
    pub(crate) fn points(label: &str, points: Vec<(f64, f64)>, color: usize) -> Self {
        Self { label: label.into(), points, style: Style::Points, color }
    }
}

/// A line chart: axes labelled with units, one legend entry per labelled series.
#[derive(Debug, Clone)]
pub(crate) struct LinePlot {
    pub(crate) title: String,
    pub(crate) x_label: String,
    pub(crate) y_label: String,
    pub(crate) series: Vec<Series>,
    /// Axis ranges; `None` fits the data with a 5% margin.
    pub(crate) x_range: Option<(f64, f64)>,
    pub(crate) y_range: Option<(f64, f64)>,
    /// Logarithmic x axis.
    pub(crate) log_x: bool,
    /// Where the legend goes.
    pub(crate) legend: SeriesLabelPosition,
}

impl LinePlot {
    /// A chart with the given title and axis labels and no series yet.
    pub(crate) fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_range: None,
            y_range: None,
            log_x: false,
            legend: SeriesLabelPosition::UpperRight,
        }
    }
}

/// The palette used by every figure, chosen to stay distinct in print.
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(80, 80, 80),
];

/// The palette colour with index `i` (wrapping).
pub(crate) fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The data range of the finite values, widened by 5% (or by 1 if flat).
pub(crate) fn fit_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * hi.abs().max(1.0) {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("plotting failed: {e:?}")
}

/// Draws `plot` as an 800 x 600 SVG and returns it.
///
/// # Errors
/// A drawing error from `plotters`.
pub(crate) fn lines(plot: &LinePlot) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let x_range =
            plot.x_range.unwrap_or_else(|| fit_range(plot.series.iter().flat_map(|s| s.points.iter().map(|p| p.0))));
        let y_range =
            plot.y_range.unwrap_or_else(|| fit_range(plot.series.iter().flat_map(|s| s.points.iter().map(|p| p.1))));
        let mut builder = ChartBuilder::on(&root);
        builder.caption(&plot.title, ("sans-serif", 20)).margin(15).x_label_area_size(45).y_label_area_size(70);
        if plot.log_x {
            let mut chart = builder
                .build_cartesian_2d((x_range.0.max(1e-300)..x_range.1).log_scale(), y_range.0..y_range.1)
                .map_err(err)?;
            chart.configure_mesh().x_desc(&plot.x_label).y_desc(&plot.y_label).draw().map_err(err)?;
            draw_series(&mut chart, &plot.series, plot.legend.clone())?;
        } else {
            let mut chart = builder.build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1).map_err(err)?;
            chart.configure_mesh().x_desc(&plot.x_label).y_desc(&plot.y_label).draw().map_err(err)?;
            draw_series(&mut chart, &plot.series, plot.legend.clone())?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// Draws each series of `series` onto `chart` and the legend for the labelled ones.
///
/// # Errors
/// A drawing error from `plotters`.
pub(crate) fn draw_series<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<()>
where
    DB: DrawingBackend + 'a,
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
{
    let mut any_label = false;
    for s in series {
        let c = color(s.color);
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        let annotation = match s.style {
            Style::Line => chart.draw_series(LineSeries::new(pts, c.stroke_width(2))).map_err(err)?,
            Style::Dashed => chart.draw_series(DashedLineSeries::new(pts, 8, 5, c.stroke_width(2))).map_err(err)?,
            Style::Points => chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, c.filled()))).map_err(err)?,
        };
        if !s.label.is_empty() {
            any_label = true;
            let style = s.style;
            annotation.label(s.label.clone()).legend(move |(x, y)| -> DynElement<'static, DB, (i32, i32)> {
                match style {
                    Style::Points => Circle::new((x + 10, y), 3, c.filled()).into_dyn(),
                    _ => PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)).into_dyn(),
                }
            });
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(legend)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}
