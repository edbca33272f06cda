//! A heat map of values on a grid with a colour bar beside it: the output
//! surface of `flexnav surface --svg` (sequential colours over the output's
//! range) and the difference surface of `flexnav diff --svg` (diverging
//! colours, white at zero).

use super::{err, span, Area};
use plotters::prelude::*;

/// How values map to colours.
#[derive(Debug, Clone, Copy)]
pub enum Scale {
    /// Dark purple at `lo` through green to yellow at `hi` (viridis).
    Sequential {
        /// The value drawn darkest.
        lo: f64,
        /// The value drawn lightest.
        hi: f64,
    },
    /// Blue at `-limit`, white at 0, red at `+limit`.
    Diverging {
        /// The largest magnitude shown (values beyond it saturate).
        limit: f64,
    },
}

impl Scale {
    fn range(self) -> (f64, f64) {
        match self {
            Scale::Sequential { lo, hi } => (lo, hi),
            Scale::Diverging { limit } => (-limit, limit),
        }
    }

    /// The colour of `v`; NaN is grey.
    pub fn colour(self, v: f64) -> RGBColor {
        if v.is_nan() {
            return NAN_GREY;
        }
        let (lo, hi) = self.range();
        let t = if hi > lo {
            ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        match self {
            Scale::Sequential { .. } => ramp(&VIRIDIS, t),
            Scale::Diverging { .. } => ramp(&BLUE_WHITE_RED, t),
        }
    }
}

/// What cannot be evaluated (or differs by NaN on one side).
pub const NAN_GREY: RGBColor = RGBColor(150, 150, 150);

const VIRIDIS: [(u8, u8, u8); 5] = [
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (253, 231, 37),
];
const BLUE_WHITE_RED: [(u8, u8, u8); 3] = [(33, 102, 172), (247, 247, 247), (178, 24, 43)];

fn ramp(anchors: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let pos = t * (anchors.len() - 1) as f64;
    let i = (pos.floor() as usize).min(anchors.len() - 2);
    let f = pos - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * f).round() as u8;
    let (a, b) = (anchors[i], anchors[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// One heat map.
#[derive(Debug)]
pub struct Heat<'a> {
    /// Caption above the map.
    pub title: String,
    /// x axis label, with unit.
    pub x_label: String,
    /// y axis label, with unit.
    pub y_label: String,
    /// x grid (ascending, evenly spaced).
    pub xs: &'a [f64],
    /// y grid.
    pub ys: &'a [f64],
    /// `values[j * xs.len() + i]` at `(xs[i], ys[j])`.
    pub values: &'a [f64],
    /// The colour bar's label, with the values' unit.
    pub bar_label: String,
    /// Colours.
    pub scale: Scale,
}

/// Width of the colour bar beside a map, pixels.
const BAR_WIDTH: u32 = 120;

/// Draws the map on the left of `area` and its colour bar on the right.
pub fn draw(area: &Area, heat: &Heat) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    let (map, bar) = area.split_horizontally(w.saturating_sub(BAR_WIDTH));
    draw_map(&map, heat)?;
    draw_bar(&bar, heat.scale, &heat.bar_label)
}

fn draw_map(area: &Area, heat: &Heat) -> Result<(), String> {
    let (xs, ys) = (heat.xs, heat.ys);
    let mut chart = ChartBuilder::on(area)
        .caption(&heat.title, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(span(xs[0], xs[xs.len() - 1]), span(ys[0], ys[ys.len() - 1]))
        .map_err(err)?;
    let cells = (0..ys.len()).flat_map(|j| row_runs(heat, j));
    chart.draw_series(cells).map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&heat.x_label)
        .y_desc(&heat.y_label)
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(err)
}

/// Row `j` as rectangles, one per run of cells of one colour: the same
/// picture in far fewer elements where the surface is flat.
fn row_runs(heat: &Heat, j: usize) -> Vec<Rectangle<(f64, f64)>> {
    let (xs, ys) = (heat.xs, heat.ys);
    let colour_at = |i: usize| heat.scale.colour(heat.values[j * xs.len() + i]);
    let (y0, y1) = cell_edges(ys, j, ys[j]);
    let mut runs = Vec::new();
    let mut start = 0;
    for i in 1..=xs.len() {
        if i == xs.len() || colour_at(i) != colour_at(start) {
            let (x0, _) = cell_edges(xs, start, xs[start]);
            let (_, x1) = cell_edges(xs, i - 1, xs[i - 1]);
            runs.push(Rectangle::new(
                [(x0, y0), (x1, y1)],
                colour_at(start).filled(),
            ));
            start = i;
        }
    }
    runs
}

/// The stretch of grid point `i` (half-way to its neighbours, clipped to
/// the grid's ends).
fn cell_edges(grid: &[f64], i: usize, v: f64) -> (f64, f64) {
    let lo = if i == 0 { v } else { (grid[i - 1] + v) / 2.0 };
    let hi = if i + 1 == grid.len() {
        v
    } else {
        (grid[i + 1] + v) / 2.0
    };
    (lo, hi)
}

fn draw_bar(area: &Area, scale: Scale, bar_label: &str) -> Result<(), String> {
    let (lo, hi) = scale.range();
    let range = span(lo, hi);
    let mut chart = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(48)
        .margin_right(8)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, range.clone())
        .map_err(err)?;
    const BANDS: usize = 64;
    let step = (range.end - range.start) / BANDS as f64;
    let bands = (0..BANDS).map(|k| {
        let v0 = range.start + step * k as f64;
        Rectangle::new(
            [(0.0, v0), (1.0, v0 + step)],
            scale.colour(v0 + step / 2.0).filled(),
        )
    });
    chart.draw_series(bands).map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(bar_label)
        .y_labels(7)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(err)
}
