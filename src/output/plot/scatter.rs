//! Scatter plots of particles coloured by a value (viridis colour map, colour bar).

use super::*;

/// Viridis colour map, `t` in [0, 1].
fn viridis(t: f64) -> RGBColor {
    const C: [(u8, u8, u8); 10] = [
        (0x44, 0x01, 0x54),
        (0x48, 0x28, 0x78),
        (0x3e, 0x4a, 0x89),
        (0x31, 0x68, 0x8e),
        (0x26, 0x82, 0x8e),
        (0x1f, 0x9e, 0x89),
        (0x35, 0xb7, 0x79),
        (0x6d, 0xcd, 0x59),
        (0xb4, 0xde, 0x2c),
        (0xfd, 0xe7, 0x25),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = t * (C.len() - 1) as f64;
    let i = (f.floor() as usize).min(C.len() - 2);
    let u = f - i as f64;
    let lerp = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * u).round() as u8;
    let (a, b) = (C[i], C[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

const NO_VALUE: RGBColor = RGBColor(200, 200, 200);

/// Maps values to [0, 1] for the colour bar (linear or log10).
struct ColorNorm {
    lo: f64,
    hi: f64,
    log: bool,
}

impl ColorNorm {
    fn new(values: &[f64], log: bool) -> Option<Self> {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in values.iter().filter(|v| finite(**v, log)) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        (lo <= hi).then_some(Self { lo, hi, log })
    }
    fn t(&self, v: f64) -> Option<f64> {
        if !finite(v, self.log) {
            return None;
        }
        let (a, b, v) = if self.log {
            (self.lo.log10(), self.hi.log10(), v.log10())
        } else {
            (self.lo, self.hi, v)
        };
        Some(if b > a { (v - a) / (b - a) } else { 0.5 })
    }
    fn value_at(&self, t: f64) -> f64 {
        if self.log {
            let (a, b) = (self.lo.log10(), self.hi.log10());
            10f64.powf(a + t * (b - a))
        } else {
            self.lo + t * (self.hi - self.lo)
        }
    }
}

/// Format a colour-bar value with `sig` significant digits.
pub(super) fn fmt_value(v: f64, sig: usize) -> String {
    let sig = sig.max(1);
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            format!("{v}")
        };
    }
    // round to `sig` significant digits first (9.9990001 -> 10.0)
    let p = sig - 1;
    let r: f64 = format!("{v:.p$e}").parse().unwrap_or(v);
    if (1e-3..1e5).contains(&r.abs()) {
        let d = (p as i32 - r.abs().log10().floor() as i32).max(0) as usize;
        trim(format!("{r:.d$}"))
    } else {
        trim_sci(format!("{r:.p$e}"))
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn draw_scatter(
    root: &Area<'_>,
    w: u32,
    h: u32,
    title: &str,
    x: &[f64],
    y: &[f64],
    value: &[f64],
    bar_label: &str,
    log_color: bool,
) -> io::Result<()> {
    let sz = Sizes::for_dims(w, h);
    let body = root.titled(title, font(sz.title)).map_err(perr)?;
    let (bw, _) = body.dim_in_pixel();
    let bar_w = (sz.tick * 6.5 + sz.label * 2.5) as u32;
    let (main, bar) = body.split_horizontally(bw.saturating_sub(bar_w));

    let margin = sz.margin;
    let xl = (sz.tick * 2.0) as u32;
    let yl = (sz.tick * 5.0) as u32;
    type Chart<'c, 'b> =
        ChartContext<'c, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
    fn builder<'c, 'b>(
        area: &'c Area<'b>,
        (margin, xl, yl): (u32, u32, u32),
        xr: (f64, f64),
        yr: (f64, f64),
    ) -> io::Result<Chart<'c, 'b>> {
        ChartBuilder::on(area)
            .margin(margin)
            .x_label_area_size(xl)
            .y_label_area_size(yl)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(perr)
    }
    let lay = (margin, xl, yl);
    // Probe the plotting-area size (building draws nothing without a caption).
    let (pw, ph) = builder(&main, lay, (0.0, 1.0), (0.0, 1.0))?
        .plotting_area()
        .dim_in_pixel();
    let (pw, ph) = (f64::from(pw.max(1)), f64::from(ph.max(1)));

    let ok = |i: usize| x[i].is_finite() && y[i].is_finite();
    let n = x.len();
    let xr = data_range((0..n).filter(|&i| ok(i)).map(|i| x[i]), false)
        .unwrap_or_else(|| default_range(false));
    let yr = data_range((0..n).filter(|&i| ok(i)).map(|i| y[i]), false)
        .unwrap_or_else(|| default_range(false));
    // Equal aspect: same data units per pixel on both axes.
    let u = ((xr.1 - xr.0) / pw).max((yr.1 - yr.0) / ph);
    let widen = |r: (f64, f64), px: f64| {
        let c = 0.5 * (r.0 + r.1);
        let half = 0.5 * u * px;
        if half.is_finite() && half > 0.0 {
            (c - half, c + half)
        } else {
            r
        }
    };
    let (xr, yr) = (widen(xr, pw), widen(yr, ph));

    let mut chart = builder(&main, lay, xr, yr)?;
    let xf = tick_formatter(xr, false);
    let yf = tick_formatter(yr, false);
    chart
        .configure_mesh()
        .label_style(font(sz.tick))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .x_labels(8)
        .y_labels(8)
        .bold_line_style(BLACK.mix(0.10))
        .light_line_style(BLACK.mix(0.0))
        .draw()
        .map_err(perr)?;

    let norm = ColorNorm::new(value, log_color);
    let tval = |i: usize| norm.as_ref().and_then(|nm| nm.t(value[i]));
    let mut order: Vec<(usize, f64)> = (0..n)
        .filter(|&i| ok(i))
        .map(|i| (i, tval(i).unwrap_or(-1.0)))
        .collect();
    order.sort_by(|a, b| a.1.total_cmp(&b.1));
    let radius = match order.len() {
        0..=2_000 => 3,
        2_001..=20_000 => 2,
        _ => 1,
    };
    chart
        .draw_series(order.iter().map(|&(i, t)| {
            let c = if t < 0.0 { NO_VALUE } else { viridis(t) };
            Circle::new((x[i], y[i]), radius, c.filled())
        }))
        .map_err(perr)?;

    // Colour bar, vertically aligned with the plotting area.
    let (_, py) = chart.plotting_area().get_pixel_range();
    let (bx0, by0) = bar.get_base_pixel();
    let _ = bx0;
    let (top, bottom) = (py.start - by0, py.end - by0);
    let bar_x0 = (sz.tick * 0.8) as i32;
    let bar_x1 = bar_x0 + (sz.tick * 1.8) as i32;
    let hpx = (bottom - top).max(1);
    for k in 0..hpx {
        let t = 1.0 - f64::from(k) / f64::from((hpx - 1).max(1));
        let c = if norm.is_some() { viridis(t) } else { NO_VALUE };
        bar.draw(&Rectangle::new(
            [(bar_x0, top + k), (bar_x1, top + k + 1)],
            c.filled(),
        ))
        .map_err(perr)?;
    }
    bar.draw(&Rectangle::new(
        [(bar_x0, top), (bar_x1, bottom)],
        BLACK.stroke_width(1),
    ))
    .map_err(perr)?;
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let lab_x = bar_x1 + (sz.tick * 0.5) as i32;
    let mut text_right = lab_x;
    if let Some(nm) = &norm {
        let ticks = [1.0, 0.75, 0.5, 0.25, 0.0];
        for (j, t) in ticks.iter().enumerate() {
            let yy = top + ((1.0 - t) * f64::from(hpx)).round() as i32;
            let s = if j == 0 {
                fmt_value(nm.hi, 4)
            } else if j == ticks.len() - 1 {
                fmt_value(nm.lo, 4)
            } else {
                fmt_value(nm.value_at(*t), 3)
            };
            let st = font(sz.tick).pos(Pos::new(HPos::Left, VPos::Center));
            bar.draw(&PathElement::new(
                vec![(bar_x1 - 4, yy), (bar_x1 + 3, yy)],
                BLACK.stroke_width(1),
            ))
            .map_err(perr)?;
            bar.draw_text(&s, &st, (lab_x, yy)).map_err(perr)?;
            if let Ok((tw, _)) = bar.estimate_text_size(&s, &st) {
                text_right = text_right.max(lab_x + tw as i32);
            }
        }
    } else {
        let st = font(sz.tick).pos(Pos::new(HPos::Left, VPos::Center));
        bar.draw_text("no data", &st, (lab_x, (top + bottom) / 2))
            .map_err(perr)?;
        text_right = lab_x + (sz.tick * 4.0) as i32;
    }
    if !bar_label.is_empty() {
        let label = if log_color {
            format!("{bar_label} (log)")
        } else {
            bar_label.to_string()
        };
        let st = font(sz.label)
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Top));
        bar.draw_text(
            &label,
            &st,
            (text_right + (sz.label * 0.6) as i32, (top + bottom) / 2),
        )
        .map_err(perr)?;
    }
    Ok(())
}
