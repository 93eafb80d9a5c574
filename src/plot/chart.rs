//! One line chart, drawn the same way as PNG and as SVG (plotters).

use crate::error::Error;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// Width and height of every figure, px.
pub const SIZE: (u32, u32) = (1200, 750);

/// The font of every label (DejaVu Sans, shipped in `viz/fonts`), so a figure looks the same
/// on every machine.
const FONT: &[u8] = include_bytes!("../../viz/fonts/DejaVuSans.ttf");

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A line through the points.
    Line,
    /// A dashed line through the points (a fit).
    Dashed,
    /// A dot at each point (measurements).
    Dots,
}

/// A named series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub mark: Mark,
    /// Index into the palette: series of one colour belong together.
    pub colour: usize,
}

/// A chart: title, axis labels with units, series.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title.
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
}

/// The finite points of `series`.
fn finite(s: &Series) -> Vec<(f64, f64)> {
    s.points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect()
}

impl Chart {
    /// The plotted range of the finite points, padded by 5 % (a unit range when empty).
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let mut r = (
            (f64::INFINITY, f64::NEG_INFINITY),
            (f64::INFINITY, f64::NEG_INFINITY),
        );
        for (x, y) in self.series.iter().flat_map(finite) {
            r.0 = (r.0 .0.min(x), r.0 .1.max(x));
            r.1 = (r.1 .0.min(y), r.1 .1.max(y));
        }
        let pad = |(lo, hi): (f64, f64)| {
            if lo > hi {
                (0.0, 1.0)
            } else if hi - lo < 1e-12 {
                (lo - 0.5, hi + 0.5)
            } else {
                (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
            }
        };
        (pad(r.0), pad(r.1))
    }

    /// Writes the chart as `stem.png` and `stem.svg`; returns both paths.
    pub fn write(&self, stem: &Path) -> Result<Vec<PathBuf>, Error> {
        static REGISTER: Once = Once::new();
        REGISTER.call_once(|| {
            plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
                .unwrap_or_else(|_| panic!("the shipped font is a valid TrueType font"));
        });
        let png = stem.with_extension("png");
        let svg = stem.with_extension("svg");
        let fail = |p: &Path, e: String| Error::Plot(format!("{}: {e}", p.display()));
        self.draw(BitMapBackend::new(&png, SIZE).into_drawing_area())
            .map_err(|e| fail(&png, e))?;
        self.draw(SVGBackend::new(&svg, SIZE).into_drawing_area())
            .map_err(|e| fail(&svg, e))?;
        Ok(vec![png, svg])
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String> {
        let text = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(text)?;
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 30))
            .margin(20)
            .x_label_area_size(60)
            .y_label_area_size(90)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(text)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .axis_desc_style(("sans-serif", 22))
            .label_style(("sans-serif", 18))
            .draw()
            .map_err(text)?;
        for s in &self.series {
            let colour = Palette99::pick(s.colour).to_rgba();
            let style = colour.stroke_width(3);
            let drawn = match s.mark {
                Mark::Line => chart
                    .draw_series(LineSeries::new(finite(s), style))
                    .map_err(text)?,
                Mark::Dashed => chart
                    .draw_series(DashedLineSeries::new(finite(s), 10, 6, style))
                    .map_err(text)?,
                Mark::Dots => chart
                    .draw_series(
                        finite(s)
                            .into_iter()
                            .map(|p| Circle::new(p, 6, colour.filled())),
                    )
                    .map_err(text)?,
            };
            drawn.label(&s.name).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3))
            });
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 18))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(text)?;
        root.present().map_err(text)
    }
}
