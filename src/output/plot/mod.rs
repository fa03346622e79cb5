//! Small self-contained PNG plotting helpers built on `plotters`.
//!
//! * Text is rendered with DejaVu Sans embedded in the binary
//!   (`assets/DejaVuSans.ttf`, licence in `assets/DejaVu-LICENSE.txt`), so no
//!   system fonts or system libraries are needed at build or run time.
//! * Every PNG is rendered into an in-memory RGB buffer, encoded with the
//!   `png` crate to `NAME.png.tmp` and then renamed to `NAME.png`, so a reader
//!   never sees a half-written file.
//! * Axis ranges are computed from the data (NaN/inf ignored; non-positive
//!   values ignored on log axes). Empty data gives an empty frame with the
//!   title, never a panic.
//! * All plotters errors are mapped to `std::io::Error`.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle, FontTransform};

mod chart;
mod scatter;

use chart::draw_plot;
use scatter::draw_scatter;

/// Font family name under which the embedded font is registered.
const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/DejaVuSans.ttf"
));
static FONT_REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();

/// Register the embedded font once (thread-safe); later calls are free.
fn ensure_font() -> io::Result<()> {
    FONT_REGISTERED
        .get_or_init(|| {
            register_font(FONT, FontStyle::Normal, FONT_BYTES)
                .map_err(|_| "embedded DejaVuSans.ttf could not be parsed".to_string())
        })
        .clone()
        .map_err(io::Error::other)
}

/// Axis scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Scale {
    #[default]
    Linear,
    Log,
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    #[default]
    Line,
    Markers,
    LineMarkers,
    Dashed,
}

/// One data series. An empty `label` keeps the series out of the legend.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: SeriesStyle,
}

impl Series {
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: SeriesStyle) -> Self {
        Self {
            label: label.into(),
            points,
            style,
        }
    }
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(label, points, SeriesStyle::Line)
    }
    pub fn markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(label, points, SeriesStyle::Markers)
    }
    pub fn line_markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(label, points, SeriesStyle::LineMarkers)
    }
    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(label, points, SeriesStyle::Dashed)
    }
}

/// An x–y line/marker plot.
#[derive(Clone, Debug)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_scale: Scale,
    pub y_scale: Scale,
    pub series: Vec<Series>,
    pub width: u32,
    pub height: u32,
}

impl Plot {
    /// New 1000×700 plot with linear axes and no series.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: Vec::new(),
            width: 1000,
            height: 700,
        }
    }
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    pub fn log_x(mut self) -> Self {
        self.x_scale = Scale::Log;
        self
    }
    pub fn log_y(mut self) -> Self {
        self.y_scale = Scale::Log;
        self
    }
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Render to a PNG of `width`×`height` pixels (written atomically).
    pub fn write_png(&self, path: &Path) -> io::Result<()> {
        render_png(path, self.width, self.height, |root| {
            draw_plot(root, self, self.width, self.height)
        })
    }
}

/// A grid of independent panels (e.g. 4 snapshots) in one PNG of
/// `cols*panel_w` × `rows*panel_h` pixels, `rows = ceil(panels.len()/cols)`.
/// Each panel's own `width`/`height` are ignored.
pub fn write_panels(
    path: &Path,
    panels: &[Plot],
    cols: usize,
    panel_w: u32,
    panel_h: u32,
) -> io::Result<()> {
    if panels.is_empty() {
        return Err(invalid("write_panels: no panels"));
    }
    if cols == 0 {
        return Err(invalid("write_panels: cols must be > 0"));
    }
    let cols = cols.min(panels.len());
    let rows = panels.len().div_ceil(cols);
    let w = u32::try_from(cols)
        .ok()
        .and_then(|c| c.checked_mul(panel_w))
        .ok_or_else(|| invalid("write_panels: image too wide"))?;
    let h = u32::try_from(rows)
        .ok()
        .and_then(|r| r.checked_mul(panel_h))
        .ok_or_else(|| invalid("write_panels: image too tall"))?;
    render_png(path, w, h, |root| {
        let areas = root.split_evenly((rows, cols));
        for (area, plot) in areas.iter().zip(panels) {
            draw_plot(area, plot, panel_w, panel_h)?;
        }
        Ok(())
    })
}

/// Scatter plot of particles at (`x`, `y`) coloured by `value` (viridis),
/// with equal aspect ratio and a colour bar labelled with min/max.
/// Points with non-finite coordinates are skipped; points whose value is not
/// finite (or not positive with `log_color`) are drawn in light grey.
/// Points are drawn in order of increasing value so peaks stay visible.
pub fn write_scatter(
    path: &Path,
    title: &str,
    x: &[f64],
    y: &[f64],
    value: &[f64],
    bar_label: &str,
    log_color: bool,
) -> io::Result<()> {
    if x.len() != y.len() || x.len() != value.len() {
        return Err(invalid(format!(
            "write_scatter: lengths differ (x {}, y {}, value {})",
            x.len(),
            y.len(),
            value.len()
        )));
    }
    const W: u32 = 1000;
    const H: u32 = 860;
    render_png(path, W, H, |root| {
        draw_scatter(root, W, H, title, x, y, value, bar_label, log_color)
    })
}

// ---------------------------------------------------------------------------
// internals
// ---------------------------------------------------------------------------

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

fn invalid(msg: impl Into<String>) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, msg.into())
}

fn perr<E: std::fmt::Display>(e: E) -> io::Error {
    io::Error::other(format!("plot: {e}"))
}

/// Render into an RGB buffer, encode PNG to `path.tmp`, rename to `path`.
fn render_png<F>(path: &Path, w: u32, h: u32, draw: F) -> io::Result<()>
where
    F: FnOnce(&Area<'_>) -> io::Result<()>,
{
    if w == 0 || h == 0 {
        return Err(invalid(format!(
            "plot: image size {w}x{h} must be non-zero"
        )));
    }
    const MAX_PIXELS: u64 = 1 << 28;
    if u64::from(w) * u64::from(h) > MAX_PIXELS {
        return Err(invalid(format!("plot: image size {w}x{h} too large")));
    }
    ensure_font()?;
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        draw(&root)?;
        root.present().map_err(perr)?;
    }
    let tmp = tmp_path(path);
    let res = write_png_file(&tmp, w, h, &buf).and_then(|()| fs::rename(&tmp, path));
    if res.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    res
}

fn tmp_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".tmp");
    PathBuf::from(s)
}

fn write_png_file(path: &Path, w: u32, h: u32, rgb: &[u8]) -> io::Result<()> {
    let file = fs::File::create(path)?;
    let mut out = BufWriter::new(file);
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(io::Error::other)?;
        writer.write_image_data(rgb).map_err(io::Error::other)?;
        writer.finish().map_err(io::Error::other)?;
    }
    out.flush()?;
    out.into_inner().map_err(|e| e.into_error())?.sync_all()
}

/// Distinct series colours (matplotlib "tab10").
const PALETTE: [RGBColor; 10] = [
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

fn series_color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Font sizes / line widths scaled to the drawing size.
struct Sizes {
    title: f64,
    label: f64,
    tick: f64,
    legend: f64,
    line: u32,
    marker: u32,
    margin: u32,
}

impl Sizes {
    fn for_dims(w: u32, h: u32) -> Self {
        // sqrt: small panels shrink text less than they shrink area
        let s = (f64::from(w) / 1000.0)
            .min(f64::from(h) / 700.0)
            .clamp(0.1, 16.0)
            .sqrt();
        let px = |v: f64, min: f64| (v * s).max(min);
        Self {
            title: px(30.0, 12.0),
            label: px(22.0, 10.0),
            tick: px(17.0, 9.0),
            legend: px(18.0, 9.0),
            line: px(2.0, 1.0).round() as u32,
            marker: px(4.0, 2.0).round() as u32,
            margin: px(18.0, 6.0).round() as u32,
        }
    }
}

fn font(size: f64) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

fn finite(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// Axis range (lo < hi) of the usable values, with a margin; `None` if no value.
fn data_range(vals: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| finite(*v, log)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then(|| pad_range(lo, hi, log))
}

fn pad_range(lo: f64, hi: f64, log: bool) -> (f64, f64) {
    if log {
        // snap to whole decades so there is always at least one labelled tick
        let mut a = 10f64.powf(lo.log10().floor());
        let mut b = 10f64.powf(hi.log10().ceil());
        if !(a.is_finite() && a > 0.0) {
            a = f64::MIN_POSITIVE;
        }
        if !b.is_finite() {
            b = f64::MAX;
        }
        if b <= a {
            b = a * 10.0;
        }
        (a, b)
    } else {
        let span = hi - lo;
        let (a, b) = if span > 0.0 && span.is_finite() {
            (lo - 0.05 * span, hi + 0.05 * span)
        } else {
            let d = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
            (lo - d, hi + d)
        };
        if a.is_finite() && b.is_finite() && b > a {
            (a, b)
        } else {
            (lo.max(-f64::MAX / 4.0), hi.min(f64::MAX / 4.0) + 1.0)
        }
    }
}

fn default_range(log: bool) -> (f64, f64) {
    if log {
        (1.0, 10.0)
    } else {
        (0.0, 1.0)
    }
}

/// Format a tick value; `step` is the approximate tick spacing (linear axes)
/// or `None` for log axes; `sci` selects 1.5e-6 style for the whole axis.
fn fmt_tick(v: f64, step: Option<f64>, sci: bool) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            format!("{v}")
        };
    }
    match step {
        None => {
            // log axis: 1-2 significant digits
            if !sci {
                trim(format!("{:.*}", decimals_for(v.abs() / 10.0), v))
            } else {
                trim_sci(format!("{v:.1e}"))
            }
        }
        Some(step) => {
            if step > 0.0 && (v.abs() / step) < 1e-9 {
                return "0".into();
            }
            if sci {
                // mantissa digits enough to separate ticks
                let exp = v.abs().log10().floor();
                let rel = (step / 10f64.powf(exp)).max(1e-12);
                let digits = decimals_for(rel).min(8);
                trim_sci(format!("{v:.digits$e}"))
            } else {
                trim(format!("{:.*}", decimals_for(step).min(10), v))
            }
        }
    }
}

/// Decimal places needed to show a quantity of size `step`.
fn decimals_for(step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) {
        return 3;
    }
    let d = -(step.log10().floor());
    if d > 0.0 {
        d as usize
    } else {
        0
    }
}

fn trim(s: String) -> String {
    if s.contains('.') {
        let t = s.trim_end_matches('0').trim_end_matches('.');
        if t == "-0" {
            "0".into()
        } else {
            t.to_string()
        }
    } else {
        s
    }
}

fn trim_sci(s: String) -> String {
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{}", trim(m.to_string()), e),
        None => s,
    }
}

fn tick_formatter(range: (f64, f64), log: bool) -> impl Fn(&f64) -> String {
    let sci = if log {
        range.0 < 1e-3 || range.1 > 1e5
    } else {
        !(1e-3..1e5).contains(&range.0.abs().max(range.1.abs()))
    };
    let step = (!log).then(|| (range.1 - range.0) / 10.0);
    move |v: &f64| fmt_tick(*v, step, sci)
}

#[cfg(test)]
mod tests {
    use super::scatter::fmt_value;
    use super::*;

    const PNG_SIG: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

    /// Check signature + IHDR dimensions; also fully decode the image.
    fn check_png(path: &Path, w: u32, h: u32) {
        assert!(path.exists(), "{} missing", path.display());
        assert!(!tmp_path(path).exists(), "temp file left behind");
        let bytes = fs::read(path).unwrap();
        assert!(bytes.len() > 33);
        assert_eq!(bytes[..8], PNG_SIG);
        assert_eq!(&bytes[12..16], b"IHDR");
        let pw = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let ph = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((pw, ph), (w, h));
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (w, h));
    }

    fn sample_plot() -> Plot {
        let xs: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.1).collect();
        Plot::new("test", "x [m]", "y [kg/m^3]")
            .series(Series::line(
                "sin",
                xs.iter().map(|&x| (x, x.sin())).collect(),
            ))
            .series(Series::markers(
                "cos",
                xs.iter().map(|&x| (x, x.cos())).collect(),
            ))
            .series(Series::line_markers(
                "lm",
                xs.iter().map(|&x| (x, 0.5 * x)).collect(),
            ))
            .series(Series::dashed(
                "d",
                xs.iter().map(|&x| (x, -0.2 * x)).collect(),
            ))
    }

    #[test]
    fn write_png_basic() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.png");
        sample_plot().write_png(&p).unwrap();
        check_png(&p, 1000, 700);
        // overwrite works
        sample_plot().size(640, 480).write_png(&p).unwrap();
        check_png(&p, 640, 480);
    }

    #[test]
    fn log_axes_with_zeros_and_nan() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("log.png");
        let pts = vec![
            (0.0, 1.0),
            (1.0, 0.0),
            (2.0, 4.0),
            (-3.0, 9.0),
            (f64::NAN, 1.0),
            (4.0, f64::INFINITY),
            (5.0, 25.0),
            (1e-3, 1e5),
        ];
        Plot::new("log", "x", "y")
            .log_x()
            .log_y()
            .series(Series::line_markers("s", pts.clone()))
            .series(Series::dashed("t", pts.clone()))
            .write_png(&p)
            .unwrap();
        check_png(&p, 1000, 700);
        // only non-positive values on a log axis -> empty frame
        Plot::new("log nothing", "x", "y")
            .log_y()
            .series(Series::line("z", vec![(1.0, 0.0), (2.0, -1.0)]))
            .write_png(&p)
            .unwrap();
        check_png(&p, 1000, 700);
        // narrow range within one decade
        Plot::new("narrow", "x", "y")
            .log_x()
            .series(Series::line("n", vec![(2.0, 1.0), (3.0, 2.0)]))
            .write_png(&p)
            .unwrap();
        check_png(&p, 1000, 700);
    }

    #[test]
    fn empty_and_degenerate() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("e.png");
        Plot::new("empty", "x", "y").write_png(&p).unwrap();
        check_png(&p, 1000, 700);
        Plot::new("empty series", "x", "y")
            .series(Series::line("none", vec![]))
            .series(Series::markers("", vec![]))
            .write_png(&p)
            .unwrap();
        check_png(&p, 1000, 700);
        Plot::new("one point", "x", "y")
            .series(Series::line_markers("p", vec![(1.0, 1.0)]))
            .series(Series::dashed("q", vec![(1.0, 1.0)]))
            .write_png(&p)
            .unwrap();
        check_png(&p, 1000, 700);
        Plot::new("huge", "x", "y")
            .series(Series::line(
                "h",
                vec![(-f64::MAX, f64::MAX), (f64::MAX, -f64::MAX)],
            ))
            .write_png(&p)
            .unwrap();
        check_png(&p, 1000, 700);
        assert!(Plot::new("zero", "x", "y")
            .size(0, 10)
            .write_png(&p)
            .is_err());
    }

    #[test]
    fn panels() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("panels.png");
        let panels: Vec<Plot> = (0..3)
            .map(|i| {
                let mut pl = sample_plot();
                pl.title = format!("t = {i}");
                pl
            })
            .chain([Plot::new("empty", "x", "y").log_y()])
            .collect();
        write_panels(&p, &panels, 2, 500, 350).unwrap();
        check_png(&p, 1000, 700);
        write_panels(&p, &panels[..3], 2, 300, 200).unwrap();
        check_png(&p, 600, 400);
        assert!(write_panels(&p, &[], 2, 300, 200).is_err());
        assert!(write_panels(&p, &panels, 0, 300, 200).is_err());
    }

    #[test]
    fn scatter() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sc.png");
        let n = 500;
        let x: Vec<f64> = (0..n).map(|i| (f64::from(i) * 0.37).sin() * 2.0).collect();
        let y: Vec<f64> = (0..n).map(|i| (f64::from(i) * 0.23).cos()).collect();
        let v: Vec<f64> = (0..n).map(|i| f64::from(i) - 10.0).collect();
        write_scatter(&p, "scatter", &x, &y, &v, "rho [kg/m^3]", false).unwrap();
        check_png(&p, 1000, 860);
        // log colour with non-positive values and NaN coordinates
        let mut x2 = x.clone();
        x2[3] = f64::NAN;
        write_scatter(&p, "scatter log", &x2, &y, &v, "rho", true).unwrap();
        check_png(&p, 1000, 860);
        write_scatter(&p, "empty", &[], &[], &[], "v", true).unwrap();
        check_png(&p, 1000, 860);
        write_scatter(&p, "one", &[1.0], &[1.0], &[0.0], "v", true).unwrap();
        check_png(&p, 1000, 860);
        assert!(write_scatter(&p, "bad", &[1.0], &[], &[], "v", false).is_err());
    }

    #[test]
    fn tick_format() {
        assert_eq!(fmt_tick(0.30000000000000004, Some(0.1), false), "0.3");
        assert_eq!(fmt_tick(2.0e-6, Some(1e-6), true), "2e-6");
        assert_eq!(fmt_tick(1.5e6, Some(5e5), true), "1.5e6");
        assert_eq!(fmt_tick(1e-16, Some(0.1), false), "0");
        assert_eq!(fmt_tick(100.0, None, false), "100");
        assert_eq!(fmt_tick(0.02, None, false), "0.02");
        assert_eq!(fmt_tick(1e-5, None, true), "1e-5");
        assert_eq!(fmt_tick(0.1, None, true), "1e-1");
        assert_eq!(fmt_value(9.999_000_1, 3), "10");
        assert_eq!(fmt_value(999.8, 4), "999.8");
        assert_eq!(fmt_value(1.234_56e7, 4), "1.235e7");
        assert_eq!(fmt_value(-0.000_123_4, 3), "-1.23e-4");
    }
}
