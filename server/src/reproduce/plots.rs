//! Figures of the paper-reproduction report, drawn with `plotters`.
//!
//! Every figure is drawn by one backend-generic function (the private `Figure` trait)
//! and written twice: `STEM.png` (bitmap) and `STEM.svg`. Inputs are plain data; non-finite numbers
//! are skipped, empty data draws an empty axis with a "no data" note, and inconsistent
//! inputs (mismatched lengths, too small a panel grid) are a [`PlotError`].
//!
//! Text in the PNG is rasterised by `ab_glyph` from a system TrueType font, registered
//! once per process as the `sans-serif` family (see [`FONT_PATHS`]); the SVG names the
//! same family and leaves rendering to the viewer.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One line (or point set) of a figure; `label` empty means no legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// One axis of a [`line_panels`] grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// horizontal reference lines (e.g. joint limits), drawn dashed or thin red
    pub hlines: Vec<f64>,
}

/// Why a figure could not be drawn or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("plot: {0}")]
pub struct PlotError(pub String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError(e.to_string())
    }
}

/// TrueType fonts tried in order for PNG text (Debian/Ubuntu, then Arch, then Fedora).
pub const FONT_PATHS: [&str; 4] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
];

/// Series colours, in order (the Tableau 10 palette); series `i` gets `PALETTE[i % 10]`.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Reference lines ([`Panel::hlines`]): dashed dark red, distinct from `PALETTE[3]`.
const HLINE_COLOUR: RGBColor = RGBColor(170, 0, 0);
const FONT: &str = "sans-serif";
const FIGURE_PX: (u32, u32) = (900, 600);
const PANEL_PX: (u32, u32) = (450, 320);
const GRID_TITLE_PX: u32 = 40;
const MAX_GRID_SIDE: usize = 16;
/// Bar-chart x units per category group (the axis is integer so that its ticks can sit
/// at the group centres and carry the category names).
const GROUP: i64 = 1000;

/// Grouped bar chart: one group per category (x axis), one bar per series in each group;
/// `values[s][c]` is series s at category c; y from 0 to max(y_max, largest value). Value
/// labels above bars.
///
/// 900 x 600 pixels; series `s` in `PALETTE[s % 10]`, legend on the right. Non-finite
/// values draw no bar; a non-finite or non-positive `y_max` is ignored.
pub fn bar_chart(
    stem: &Path,
    title: &str,
    y_label: &str,
    categories: &[String],
    series_names: &[String],
    values: &[Vec<f64>],
    y_max: f64,
) -> Result<Vec<PathBuf>, PlotError> {
    bar_chart_with_intervals(
        stem,
        title,
        y_label,
        categories,
        series_names,
        values,
        &[],
        y_max,
    )
}

/// [`bar_chart`] with an error bar on each bar: `intervals[s][c]` is the (low, high)
/// interval of `values[s][c]` (e.g. a 95 % confidence interval), drawn as a black
/// whisker with caps; `None` (or an empty `intervals`, or a non-finite end) draws none.
/// When given, `intervals` must have the shape of `values`. The value label sits above
/// the whisker.
pub fn bar_chart_with_intervals(
    stem: &Path,
    title: &str,
    y_label: &str,
    categories: &[String],
    series_names: &[String],
    values: &[Vec<f64>],
    intervals: &[Vec<Option<[f64; 2]>>],
    y_max: f64,
) -> Result<Vec<PathBuf>, PlotError> {
    if !intervals.is_empty()
        && (intervals.len() != values.len()
            || intervals
                .iter()
                .zip(values)
                .any(|(i, v)| i.len() != v.len()))
    {
        return Err(PlotError(format!(
            "bar chart {title:?}: the intervals do not have the shape of the values"
        )));
    }
    if values.len() != series_names.len() {
        return Err(PlotError(format!(
            "bar chart {title:?}: {} series names but {} value rows",
            series_names.len(),
            values.len()
        )));
    }
    if let Some((s, row)) = values
        .iter()
        .enumerate()
        .find(|(_, row)| row.len() != categories.len())
    {
        return Err(PlotError(format!(
            "bar chart {title:?}: series {s} has {} values for {} categories",
            row.len(),
            categories.len()
        )));
    }
    let figure = BarFigure {
        title,
        y_label,
        categories,
        series_names,
        values,
        intervals,
        y_max,
    };
    render(stem, FIGURE_PX, &figure)
}

/// Landing scatter (like the DA-MMP paper's Fig. 5): groups of floor points (x, y in m),
/// each its own colour and legend entry, with the target drawn as a cross and a circle of
/// `radius` m around it; equal axis scales; axes in m.
///
/// 900 x 600 pixels; group `g` in `PALETTE[g % 10]`; points with a non-finite coordinate
/// are skipped. `target` must be finite and `radius` finite and `>= 0`.
pub fn scatter(
    stem: &Path,
    title: &str,
    groups: &[(String, Vec<[f64; 2]>)],
    target: [f64; 2],
    radius: f64,
) -> Result<Vec<PathBuf>, PlotError> {
    if !(target.iter().all(|v| v.is_finite()) && radius.is_finite() && radius >= 0.0) {
        return Err(PlotError(format!(
            "scatter {title:?}: target {target:?} and radius {radius} must be finite, radius >= 0"
        )));
    }
    let figure = ScatterFigure {
        title,
        groups,
        target,
        radius,
    };
    render(stem, FIGURE_PX, &figure)
}

/// A grid of line panels (rows x cols, row-major, panels.len() <= rows*cols), each with
/// its own axes, legend optional when a series label is empty. Many series per panel (e.g.
/// 10 sampled trajectories) drawn thin, distinct colours from a fixed palette.
///
/// Series `i` of a panel is 1 px in `PALETTE[i % 10]`; only series with a non-empty label
/// get a legend entry (upper right). Non-finite points are skipped (the line joins their
/// neighbours). The image is `450 * cols` by `320 * rows + 40` pixels (the 40 hold the title);
/// `rows` and `cols` must be in `1..=16`.
pub fn line_panels(
    stem: &Path,
    title: &str,
    rows: usize,
    cols: usize,
    panels: &[Panel],
) -> Result<Vec<PathBuf>, PlotError> {
    let side_ok = |n: usize| (1..=MAX_GRID_SIDE).contains(&n);
    if !side_ok(rows) || !side_ok(cols) || panels.len() > rows * cols {
        return Err(PlotError(format!(
            "line panels {title:?}: {} panels do not fit a {rows} x {cols} grid \
             (rows and cols must be 1..={MAX_GRID_SIDE})",
            panels.len()
        )));
    }
    let size = (
        PANEL_PX.0 * cols as u32,
        PANEL_PX.1 * rows as u32 + GRID_TITLE_PX,
    );
    let figure = PanelsFigure {
        title,
        rows,
        cols,
        panels,
    };
    render(stem, size, &figure)
}

/// A figure drawn by the same code on every backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// Writes `STEM.png` and `STEM.svg` (the suffix is appended, so dots in the stem stay).
fn render(stem: &Path, size: (u32, u32), figure: &impl Figure) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| PlotError(format!("creating {}: {e}", dir.display())))?;
    }
    let with_suffix = |suffix: &str| {
        let mut name = stem.as_os_str().to_owned();
        name.push(suffix);
        PathBuf::from(name)
    };
    let (png, svg) = (with_suffix(".png"), with_suffix(".svg"));
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        figure.draw(&root)?;
        root.present()?;
    }
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        figure.draw(&root)?;
        root.present()?;
    }
    Ok(vec![png, svg])
}

/// Registers the first existing [`FONT_PATHS`] entry as `sans-serif`, once per process.
fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(register_system_font)
        .clone()
        .map_err(PlotError)
}

fn register_system_font() -> Result<(), String> {
    let path = FONT_PATHS
        .iter()
        .map(Path::new)
        .find(|p| p.is_file())
        .ok_or_else(|| {
            format!(
                "no TrueType font for PNG text at any of {FONT_PATHS:?}; \
                 install the Debian package fonts-dejavu-core"
            )
        })?;
    let bytes = std::fs::read(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    // plotters keeps registered fonts for the whole process; this runs once (OnceLock).
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    plotters::style::register_font(FONT, FontStyle::Normal, bytes)
        .map_err(|_| format!("{} is not a usable TrueType font", path.display()))
}

struct BarFigure<'a> {
    title: &'a str,
    y_label: &'a str,
    categories: &'a [String],
    series_names: &'a [String],
    values: &'a [Vec<f64>],
    intervals: &'a [Vec<Option<[f64; 2]>>],
    y_max: f64,
}

impl BarFigure<'_> {
    /// The finite interval of bar (s, c), if any.
    fn interval(&self, s: usize, c: usize) -> Option<[f64; 2]> {
        self.intervals
            .get(s)
            .and_then(|row| row.get(c).copied().flatten())
            .filter(|i| i.iter().all(|v| v.is_finite()))
    }
}

impl Figure for BarFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE)?;
        let entries: Vec<_> = self
            .series_names
            .iter()
            .enumerate()
            .map(|(s, name)| (name.as_str(), Mark::Bar(PALETTE[s % PALETTE.len()])))
            .collect();
        let area = with_legend(root, self.title, &entries)?;
        let largest = self
            .values
            .iter()
            .flatten()
            .copied()
            .chain(self.intervals.iter().flatten().flatten().map(|i| i[1]))
            .filter(|v| v.is_finite());
        let top = largest.fold(self.y_max, f64::max);
        let top = if top.is_finite() && top > 0.0 {
            top
        } else {
            1.0
        };
        let n_groups = self.categories.len().max(1) as i64;
        let centres = (0..self.categories.len() as i64).map(|c| c * GROUP + GROUP / 2);
        let mut chart = ChartBuilder::on(&area)
            .margin(15)
            .margin_top(25)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(
                (0..n_groups * GROUP).with_key_points(centres.collect()),
                0.0..top,
            )?;
        let category_at = |x: &i64| {
            let index = usize::try_from(x / GROUP).unwrap_or(usize::MAX);
            self.categories.get(index).cloned().unwrap_or_default()
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .light_line_style(TRANSPARENT)
            .x_label_formatter(&category_at)
            .y_desc(self.y_label)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .draw()?;
        let n_series = self.values.len();
        if n_series == 0 || self.categories.is_empty() {
            return no_data(&chart);
        }
        let bar_width = GROUP * 8 / 10 / n_series as i64;
        let label_style = TextStyle::from((FONT, 12)).pos(Pos::new(HPos::Center, VPos::Bottom));
        for (s, row) in self.values.iter().enumerate() {
            let colour = PALETTE[s % PALETTE.len()];
            let bars = row.iter().enumerate().filter(|(_, v)| v.is_finite());
            let x0_of = |c: usize| c as i64 * GROUP + GROUP / 10 + s as i64 * bar_width;
            chart.draw_series(bars.clone().map(|(c, &v)| {
                Rectangle::new(
                    [(x0_of(c), 0.0), (x0_of(c) + bar_width, v)],
                    colour.filled(),
                )
            }))?;
            for (c, _) in bars.clone() {
                let Some([lo, hi]) = self.interval(s, c) else {
                    continue;
                };
                let mid = x0_of(c) + bar_width / 2;
                let cap = bar_width / 4;
                let style = BLACK.stroke_width(1);
                chart.draw_series([
                    PathElement::new(vec![(mid, lo), (mid, hi)], style),
                    PathElement::new(vec![(mid - cap, lo), (mid + cap, lo)], style),
                    PathElement::new(vec![(mid - cap, hi), (mid + cap, hi)], style),
                ])?;
            }
            chart.draw_series(bars.map(|(c, &v)| {
                let top = self.interval(s, c).map_or(v, |i| i[1].max(v));
                let at = (x0_of(c) + bar_width / 2, top);
                Text::new(format_value(v), at, label_style.clone())
            }))?;
        }
        Ok(())
    }
}

struct ScatterFigure<'a> {
    title: &'a str,
    groups: &'a [(String, Vec<[f64; 2]>)],
    target: [f64; 2],
    radius: f64,
}

impl Figure for ScatterFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE)?;
        let circle_label = format!("target, {:.2} m circle", self.radius);
        let groups = self.groups.iter().enumerate();
        let entries: Vec<_> = std::iter::once((circle_label.as_str(), Mark::Target))
            .chain(
                groups.map(|(g, (name, _))| (name.as_str(), Mark::Dot(PALETTE[g % PALETTE.len()]))),
            )
            .collect();
        let area = with_legend(root, self.title, &entries)?;
        let mut builder = ChartBuilder::on(&area);
        builder
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65);
        // Measure the plotting area first so both axes get the same metres per pixel.
        let plot_px = builder
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)?
            .plotting_area()
            .dim_in_pixel();
        let points = self
            .groups
            .iter()
            .flat_map(|(_, p)| p)
            .filter(|p| finite2(p));
        let (x_range, y_range) = equal_scale_ranges(points, self.target, self.radius, plot_px);
        let mut chart = builder.build_cartesian_2d(x_range, y_range)?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .draw()?;
        let [tx, ty] = self.target;
        let ring = (0..=128).map(|i| {
            let angle = i as f64 / 128.0 * std::f64::consts::TAU;
            (
                tx + self.radius * angle.cos(),
                ty + self.radius * angle.sin(),
            )
        });
        chart.draw_series(LineSeries::new(ring, BLACK.stroke_width(1)))?;
        for (g, (_, points)) in self.groups.iter().enumerate() {
            let colour = PALETTE[g % PALETTE.len()];
            let dots = points.iter().filter(|p| finite2(p));
            chart.draw_series(dots.map(|&[x, y]| Circle::new((x, y), 3, colour.filled())))?;
        }
        chart.draw_series([Cross::new((tx, ty), 8, BLACK.stroke_width(2))])?;
        if self.groups.iter().all(|(_, p)| !p.iter().any(finite2)) {
            no_data(&chart)?;
        }
        Ok(())
    }
}

struct PanelsFigure<'a> {
    title: &'a str,
    rows: usize,
    cols: usize,
    panels: &'a [Panel],
}

impl Figure for PanelsFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE)?;
        let (top, grid) = root.split_vertically(GRID_TITLE_PX);
        top.titled(self.title, (FONT, 24))?;
        for (panel, area) in self
            .panels
            .iter()
            .zip(grid.split_evenly((self.rows, self.cols)))
        {
            draw_panel(&area, panel)?;
        }
        Ok(())
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), PlotError> {
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let points = || panel.series.iter().flat_map(|s| &s.points).filter(finite);
    let hlines = panel.hlines.iter().copied().filter(|h| h.is_finite());
    let x_range = padded_range(points().map(|p| p.0));
    let y_range = padded_range(points().map(|p| p.1).chain(hlines.clone()));
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 16))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(x_range.clone(), y_range)?;
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_labels(6)
        .y_labels(6)
        .label_style((FONT, 11))
        .axis_desc_style((FONT, 12))
        .draw()?;
    for h in hlines {
        let ends = [(x_range.start, h), (x_range.end, h)];
        chart.draw_series(DashedLineSeries::new(
            ends,
            6,
            4,
            HLINE_COLOUR.stroke_width(1),
        ))?;
    }
    for (i, series) in panel.series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let line = LineSeries::new(series.points.iter().filter(finite).copied(), colour);
        let drawn = chart.draw_series(line)?;
        if !series.label.is_empty() {
            drawn
                .label(series.label.as_str())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour));
        }
    }
    if points().next().is_none() {
        no_data(&chart)?;
    }
    if panel.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT, 11))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK.mix(0.5))
            .draw()?;
    }
    Ok(())
}

/// Writes "no data" in the middle of a chart's plotting area.
fn no_data<DB: DrawingBackend, X: Ranged, Y: Ranged>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
) -> Result<(), PlotError> {
    let area = chart.plotting_area().strip_coord_spec();
    let (w, h) = area.dim_in_pixel();
    let style = TextStyle::from((FONT, 18)).pos(Pos::new(HPos::Center, VPos::Center));
    area.draw(&Text::new("no data", (w as i32 / 2, h as i32 / 2), style))?;
    Ok(())
}

/// How a legend entry of [`with_legend`] is marked.
#[derive(Clone, Copy)]
enum Mark {
    Bar(RGBColor),
    Dot(RGBColor),
    /// The scatter's target: a cross inside a ring.
    Target,
}

/// Draws the title, and the legend `entries` in a strip on the right (none if empty);
/// returns the area left for the chart.
fn with_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    entries: &[(&str, Mark)],
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    let area = root.titled(title, (FONT, 24))?;
    if entries.is_empty() {
        return Ok(area);
    }
    let style = TextStyle::from((FONT, 14)).pos(Pos::new(HPos::Left, VPos::Center));
    let mut widest = 0;
    for (label, _) in entries {
        widest = widest.max(area.estimate_text_size(label, &style)?.0);
    }
    let (w, _) = area.dim_in_pixel();
    let (chart, legend) = area.split_horizontally(w - (widest + 50).min(w / 3));
    for (row, (label, mark)) in entries.iter().enumerate() {
        let (x, y) = (15, 40 + 22 * row as i32);
        draw_mark(&legend, *mark, (x, y))?;
        legend.draw(&Text::new(label.to_string(), (x + 15, y), style.clone()))?;
    }
    Ok(chart)
}

/// Draws a legend mark centred at pixel `(x, y)` of `area`.
fn draw_mark<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    mark: Mark,
    (x, y): (i32, i32),
) -> Result<(), PlotError> {
    match mark {
        Mark::Bar(c) => area.draw(&Rectangle::new(
            [(x - 7, y - 6), (x + 7, y + 6)],
            c.filled(),
        )),
        Mark::Dot(c) => area.draw(&Circle::new((x, y), 4, c.filled())),
        Mark::Target => {
            area.draw(&Circle::new((x, y), 7, BLACK.stroke_width(1)))?;
            area.draw(&Cross::new((x, y), 4, BLACK.stroke_width(2)))
        }
    }?;
    Ok(())
}

fn finite2(p: &[f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// The span of `values` plus 5 % each side; a unit range around a single value or none.
fn padded_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo > hi {
        return 0.0..1.0;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5f64.max(0.05 * lo.abs())
    };
    lo - pad..hi + pad
}

/// Axis ranges covering the points and the target circle, with equal metres per pixel
/// on both axes of a plotting area of `plot_px` pixels.
fn equal_scale_ranges<'p>(
    points: impl Iterator<Item = &'p [f64; 2]>,
    target: [f64; 2],
    radius: f64,
    plot_px: (u32, u32),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let r = radius.max(0.05);
    let corners = [
        [target[0] - r, target[1] - r],
        [target[0] + r, target[1] + r],
    ];
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points.copied().chain(corners) {
        for axis in 0..2 {
            lo[axis] = lo[axis].min(p[axis]);
            hi[axis] = hi[axis].max(p[axis]);
        }
    }
    let (w_px, h_px) = (plot_px.0.max(1) as f64, plot_px.1.max(1) as f64);
    let m_per_px = ((hi[0] - lo[0]) / w_px).max((hi[1] - lo[1]) / h_px) * 1.1;
    let centred = |axis: usize, px: f64| {
        let mid = 0.5 * (lo[axis] + hi[axis]);
        mid - 0.5 * m_per_px * px..mid + 0.5 * m_per_px * px
    };
    (centred(0, w_px), centred(1, h_px))
}

/// Bar value label: three significant figures for the usual magnitudes.
fn format_value(v: f64) -> String {
    match v.abs() {
        a if a >= 100.0 => format!("{v:.0}"),
        a if a >= 10.0 => format!("{v:.1}"),
        _ => format!("{v:.2}"),
    }
}

/// A figure that could not be written, as the application's I/O error.
pub(super) fn plot_err(e: PlotError) -> dammp_app::AppError {
    dammp_app::AppError::from_source(dammp_app::ErrorKind::Io, e)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    /// Decodes a PNG, returning its size and RGB(A) bytes.
    fn decode_png(path: &Path) -> ((u32, u32), Vec<u8>) {
        let bytes = std::fs::read(path).unwrap();
        assert_eq!(
            &bytes[..8],
            b"\x89PNG\r\n\x1a\n",
            "{} lacks the PNG signature",
            path.display()
        );
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut pixels).unwrap();
        pixels.truncate(info.buffer_size());
        ((info.width, info.height), pixels)
    }

    /// Both files written, the PNG of `size` and not one flat colour, the SVG with the
    /// title and drawing elements.
    fn assert_figure(paths: &[PathBuf], stem: &Path, size: (u32, u32), title: &str) {
        let png = PathBuf::from(format!("{}.png", stem.display()));
        let svg = PathBuf::from(format!("{}.svg", stem.display()));
        assert_eq!(paths, [png.clone(), svg.clone()]);
        let (png_size, pixels) = decode_png(&png);
        assert_eq!(png_size, size);
        let first = &pixels[..3];
        assert!(
            pixels.chunks(3).any(|p| p != first),
            "PNG is one flat colour"
        );
        let svg = std::fs::read_to_string(&svg).unwrap();
        assert!(svg.contains(title), "SVG lacks the title {title:?}");
        assert!(svg.contains("<text"));
        assert!(["<path", "<line", "<rect", "<polyline"]
            .iter()
            .any(|e| svg.contains(e)));
    }

    fn bars(stem: &Path, title: &str) -> Result<Vec<PathBuf>, PlotError> {
        let values = vec![vec![0.92, 0.75, 0.4], vec![0.88, f64::NAN, 0.61]];
        let categories = names(&["box", "bin", "shelf"]);
        let series = names(&["DA-MMP", "baseline"]);
        bar_chart(
            stem,
            title,
            "success rate",
            &categories,
            &series,
            &values,
            1.0,
        )
    }

    #[test]
    fn bar_chart_writes_png_and_svg() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("nested/success");
        let paths = bars(&stem, "Success per scene").unwrap();
        assert_figure(&paths, &stem, FIGURE_PX, "Success per scene");
    }

    #[test]
    fn bar_chart_rejects_mismatched_lengths() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("bad");
        let (cats, series) = (names(&["a", "b"]), names(&["s"]));
        let short_row = bar_chart(&stem, "t", "y", &cats, &series, &[vec![1.0]], 1.0);
        assert!(short_row.is_err());
        let missing_row = bar_chart(&stem, "t", "y", &cats, &series, &[], 1.0);
        assert!(missing_row.is_err());
    }

    #[test]
    fn bar_chart_draws_intervals_and_checks_their_shape() {
        let dir = tempfile::tempdir().unwrap();
        let (cats, series) = (names(&["a", "b"]), names(&["s"]));
        let values = [vec![0.5, 0.2]];
        let plain = dir.path().join("plain");
        let whiskers = dir.path().join("whiskers");
        bar_chart(&plain, "t", "y", &cats, &series, &values, 1.0).unwrap();
        let intervals = [vec![Some([0.3, 0.7]), None]];
        let paths = bar_chart_with_intervals(
            &whiskers, "t", "y", &cats, &series, &values, &intervals, 1.0,
        )
        .unwrap();
        assert_figure(&paths, &whiskers, FIGURE_PX, "t");
        let png = |stem: &Path| std::fs::read(stem.with_extension("png")).unwrap();
        assert_ne!(
            png(&plain),
            png(&whiskers),
            "the whisker changes the picture"
        );
        let wrong = [vec![Some([0.3, 0.7])]];
        let stem = dir.path().join("bad");
        assert!(
            bar_chart_with_intervals(&stem, "t", "y", &cats, &series, &values, &wrong, 1.0)
                .is_err()
        );
    }

    #[test]
    fn bar_chart_without_data_draws_empty_axis() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("empty");
        let paths = bar_chart(&stem, "Empty", "y", &[], &[], &[], f64::NAN).unwrap();
        assert_figure(&paths, &stem, FIGURE_PX, "Empty");
    }

    #[test]
    fn png_text_is_rendered() {
        // Only the title differs, so equal PNGs would mean no glyphs reached the bitmap.
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        let png_a = std::fs::read(&bars(&a, "Title one").unwrap()[0]).unwrap();
        let png_b = std::fs::read(&bars(&b, "Title two").unwrap()[0]).unwrap();
        assert_ne!(png_a, png_b);
    }

    #[test]
    fn scatter_writes_png_and_svg_and_skips_nan() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("landing");
        let groups = vec![
            (
                "box".to_string(),
                vec![[1.02, 0.48], [0.95, 0.55], [f64::NAN, 0.5]],
            ),
            (
                "bin".to_string(),
                vec![[1.1, 0.41], [f64::INFINITY, f64::NAN]],
            ),
            ("none".to_string(), vec![]),
        ];
        let paths = scatter(&stem, "Landing points", &groups, [1.0, 0.5], 0.1).unwrap();
        assert_figure(&paths, &stem, FIGURE_PX, "Landing points");
    }

    #[test]
    fn scatter_without_points_and_bad_target() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("landing_empty");
        let paths = scatter(&stem, "No throws", &[], [0.0, 0.0], 0.1).unwrap();
        assert_figure(&paths, &stem, FIGURE_PX, "No throws");
        assert!(scatter(&stem, "t", &[], [f64::NAN, 0.0], 0.1).is_err());
        assert!(scatter(&stem, "t", &[], [0.0, 0.0], -1.0).is_err());
    }

    #[test]
    fn equal_scale_ranges_have_equal_metres_per_pixel() {
        let points = [[0.0, 0.0], [2.0, 0.5]];
        let (x, y) = equal_scale_ranges(points.iter(), [1.0, 0.2], 0.1, (800, 400));
        let (x_per_px, y_per_px) = ((x.end - x.start) / 800.0, (y.end - y.start) / 400.0);
        assert!((x_per_px - y_per_px).abs() < 1e-12);
        assert!(x.start <= 0.0 && x.end >= 2.0 && y.start <= 0.0 && y.end >= 0.5);
    }

    fn trajectories(n: usize) -> Vec<Series> {
        (0..n)
            .map(|k| Series {
                label: if k == 0 {
                    "sample 0".into()
                } else {
                    String::new()
                },
                points: (0..50)
                    .map(|i| {
                        let t = i as f64 * 0.02;
                        (t, (t * 3.0 + k as f64 * 0.3).sin())
                    })
                    .collect(),
            })
            .collect()
    }

    #[test]
    fn line_panels_writes_png_and_svg() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("joints");
        let mut nan_series = trajectories(1);
        nan_series[0]
            .points
            .extend([(f64::NAN, 1.0), (1.5, f64::INFINITY)]);
        let panel = |title: &str, series| Panel {
            title: title.into(),
            x_label: "t [s]".into(),
            y_label: "q [rad]".into(),
            series,
            hlines: vec![-1.2, 1.2, f64::NAN],
        };
        let panels = [
            panel("joint 1", trajectories(10)),
            panel("joint 2", nan_series),
            panel("joint 3", vec![]),
        ];
        let paths = line_panels(&stem, "Sampled trajectories", 2, 2, &panels).unwrap();
        assert_figure(&paths, &stem, (900, 680), "Sampled trajectories");
    }

    #[test]
    fn line_panels_rejects_too_small_grid() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("bad");
        let panel = Panel {
            title: "p".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![],
            hlines: vec![],
        };
        let panels = vec![panel; 3];
        assert!(line_panels(&stem, "t", 1, 2, &panels).is_err());
        assert!(line_panels(&stem, "t", 0, 4, &[]).is_err());
    }
}
