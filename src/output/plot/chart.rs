//! Line charts: one panel of series with axes, ticks and a legend.

use super::*;

/// Split a series into drawable runs: invalid points (NaN/inf, non-positive
/// on log axes) break the line.
pub(super) fn segments(points: &[(f64, f64)], xlog: bool, ylog: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for &(x, y) in points {
        if finite(x, xlog) && finite(y, ylog) {
            cur.push((x, y));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

pub(super) fn draw_plot(area: &Area<'_>, plot: &Plot, w: u32, h: u32) -> io::Result<()> {
    let xlog = plot.x_scale == Scale::Log;
    let ylog = plot.y_scale == Scale::Log;
    let xr = data_range(
        plot.series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| finite(p.1, ylog))
            .map(|p| p.0),
        xlog,
    )
    .unwrap_or_else(|| default_range(xlog));
    let yr = data_range(
        plot.series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| finite(p.0, xlog))
            .map(|p| p.1),
        ylog,
    )
    .unwrap_or_else(|| default_range(ylog));
    let sz = Sizes::for_dims(w, h);
    let xf = tick_formatter(xr, xlog);
    let yf = tick_formatter(yr, ylog);
    match (xlog, ylog) {
        (false, false) => draw_chart(area, plot, &sz, xr.0..xr.1, yr.0..yr.1, yr, &xf, &yf),
        (true, false) => draw_chart(
            area,
            plot,
            &sz,
            (xr.0..xr.1).log_scale(),
            yr.0..yr.1,
            yr,
            &xf,
            &yf,
        ),
        (false, true) => draw_chart(
            area,
            plot,
            &sz,
            xr.0..xr.1,
            (yr.0..yr.1).log_scale(),
            yr,
            &xf,
            &yf,
        ),
        (true, true) => draw_chart(
            area,
            plot,
            &sz,
            (xr.0..xr.1).log_scale(),
            (yr.0..yr.1).log_scale(),
            yr,
            &xf,
            &yf,
        ),
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn draw_chart<X, Y>(
    area: &Area<'_>,
    plot: &Plot,
    sz: &Sizes,
    xspec: X,
    yspec: Y,
    yrange: (f64, f64),
    xfmt: &dyn Fn(&f64) -> String,
    yfmt: &dyn Fn(&f64) -> String,
) -> io::Result<()>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let xlog = plot.x_scale == Scale::Log;
    let ylog = plot.y_scale == Scale::Log;
    // y label area: widest tick label (estimated from a few values) + the
    // rotated axis description.
    let yr = yrange;
    let tick_w = [yr.0, yr.1, 0.5 * (yr.0 + yr.1), -yr.0.abs().max(yr.1.abs())]
        .iter()
        .filter(|v| !ylog || **v > 0.0)
        .filter_map(|v| area.estimate_text_size(&yfmt(v), &font(sz.tick)).ok())
        .map(|(w, _)| w)
        .max()
        .unwrap_or(0)
        .max((sz.tick * 2.0) as u32);
    let y_area = tick_w + (sz.tick * 0.8 + sz.label * 1.6) as u32;
    let mut chart = ChartBuilder::on(area)
        .caption(&plot.title, font(sz.title))
        .margin(sz.margin)
        .x_label_area_size((sz.tick * 1.3 + sz.label * 1.8) as u32)
        .y_label_area_size(y_area)
        .build_cartesian_2d(xspec, yspec)
        .map_err(perr)?;
    chart
        .configure_mesh()
        .x_desc(&plot.x_label)
        .y_desc(&plot.y_label)
        .axis_desc_style(font(sz.label))
        .label_style(font(sz.tick))
        .x_label_formatter(xfmt)
        .y_label_formatter(yfmt)
        .x_labels(8)
        .y_labels(8)
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04))
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(perr)?;

    let lw = sz.line;
    let ms = sz.marker;
    let mut any_label = false;
    for (i, s) in plot.series.iter().enumerate() {
        let color = series_color(i);
        let line = matches!(s.style, SeriesStyle::Line | SeriesStyle::LineMarkers);
        let marks = matches!(s.style, SeriesStyle::Markers | SeriesStyle::LineMarkers);
        let dashed = s.style == SeriesStyle::Dashed;
        let want_label = !s.label.is_empty();
        for (k, seg) in segments(&s.points, xlog, ylog).iter().enumerate() {
            let pts = seg.iter().copied();
            // The legend entry is attached to the first drawn element only.
            let anno = if line {
                Some(
                    chart
                        .draw_series(LineSeries::new(pts, color.stroke_width(lw)))
                        .map_err(perr)?,
                )
            } else if dashed {
                Some(
                    chart
                        .draw_series(DashedLineSeries::new(
                            pts,
                            (4 * lw + 6) as i32,
                            (2 * lw + 4) as i32,
                            color.stroke_width(lw),
                        ))
                        .map_err(perr)?,
                )
            } else {
                None
            };
            let anno = match (anno, marks) {
                (Some(a), _) => Some(a),
                (None, true) => Some(
                    chart
                        .draw_series(seg.iter().map(|&p| Circle::new(p, ms, color.filled())))
                        .map_err(perr)?,
                ),
                (None, false) => None,
            };
            match anno {
                Some(a) if want_label && k == 0 => {
                    any_label = true;
                    let style = s.style;
                    a.label(s.label.as_str())
                        .legend(move |(x, y)| legend_glyph(x, y, color, style, lw, ms));
                }
                _ => {}
            }
            if line && marks {
                chart
                    .draw_series(seg.iter().map(|&p| Circle::new(p, ms, color.filled())))
                    .map_err(perr)?;
            }
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(font(sz.legend))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.5))
            .margin((sz.legend * 0.6) as u32)
            .draw()
            .map_err(perr)?;
    }
    Ok(())
}

/// Legend sample: a short line (solid or dashed) and/or a marker. One fixed
/// element type for all styles; unused parts are transparent.
pub(super) fn legend_glyph<'b, DB: DrawingBackend + 'b>(
    x: i32,
    y: i32,
    color: RGBColor,
    style: SeriesStyle,
    lw: u32,
    ms: u32,
) -> impl IntoDynElement<'b, DB, (i32, i32)> {
    let line = style != SeriesStyle::Markers;
    let mark = matches!(style, SeriesStyle::Markers | SeriesStyle::LineMarkers);
    let (a1, b0) = if style == SeriesStyle::Dashed {
        (8, 14)
    } else {
        (11, 11)
    };
    let lstyle = if line {
        color.stroke_width(lw)
    } else {
        color.mix(0.0).stroke_width(0)
    };
    let mstyle = if mark {
        color.filled()
    } else {
        color.mix(0.0).filled()
    };
    EmptyElement::at((x, y))
        + PathElement::new(vec![(0, 0), (a1, 0)], lstyle)
        + PathElement::new(vec![(b0, 0), (22, 0)], lstyle)
        + Circle::new((11, 0), ms, mstyle)
}
