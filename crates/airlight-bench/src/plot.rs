//! Error against time, log-log, one PNG per category (plotters, bitmap
//! backend into memory, PNG through `image`).
//!
//! Text needs a TrueType font: DejaVu Sans is loaded from the system fonts
//! when present ([`load_font`]); without it the plot is drawn without any
//! text (decade grid lines only) and the Markdown carries the labels: the
//! colours are listed there ([`COLOURS`]).

use plotters::prelude::*;

/// Series colours, by family (also written into the Markdown legend).
pub const COLOURS: [(&str, (u8, u8, u8), &str); 10] = [
    ("auto", (220, 20, 30), "red"),
    ("adaptive", (255, 150, 0), "orange"),
    ("first", (150, 90, 200), "purple"),
    ("dual", (200, 120, 220), "pink"),
    ("dual_fixed", (150, 150, 150), "grey"),
    ("gauss_legendre", (30, 90, 220), "blue"),
    ("ray_march", (20, 160, 60), "green"),
    ("equiangular", (140, 90, 40), "brown"),
    ("closed_form", (0, 0, 0), "black"),
    ("reference", (0, 180, 200), "cyan"),
];

const FONT_PATHS: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
];

/// Registers a system font for plot text; false when none is found.
pub fn load_font() -> bool {
    for p in FONT_PATHS {
        if let Ok(bytes) = std::fs::read(p) {
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                return true;
            }
        }
    }
    false
}

fn colour(family: &str) -> RGBColor {
    let c = COLOURS.iter().find(|c| c.0 == family).map(|c| c.1).unwrap_or((0, 0, 0));
    RGBColor(c.0, c.1, c.2)
}

/// One curve: a family and its (x, y) points in sweep order.
pub struct Series {
    pub family: String,
    pub points: Vec<(f64, f64)>,
}

/// Plots `series` (x: time per evaluation, y: error) to `path`. Errors are
/// clamped into [1e-17, 10] so that zeros and failures stay visible at the
/// edges. A dashed line marks `level` (1e-6).
pub fn plot(
    path: &std::path::Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
    level: f64,
    font: bool,
) -> Result<(), String> {
    let (w, h) = (960u32, 640u32);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    let clamp_y = |y: f64| if y.is_nan() { 10.0 } else { y.clamp(1e-17, 10.0) };
    let xs = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .filter(|x| x.is_finite() && *x > 0.0);
    let (mut xlo, mut xhi) = xs.fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    if xlo.is_nan() || xhi.is_nan() || xlo >= xhi {
        xlo = 1.0;
        xhi = 10.0;
    }
    let xlo = 10f64.powf(xlo.log10().floor());
    let xhi = 10f64.powf(xhi.log10().ceil());
    let (ylo, yhi) = (1e-17, 10.0);
    {
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let mut b = ChartBuilder::on(&root);
        b.margin(20);
        if font {
            b.caption(title, ("sans-serif", 24))
                .x_label_area_size(50)
                .y_label_area_size(80);
        }
        let mut chart = b
            .build_cartesian_2d((xlo..xhi).log_scale(), (ylo..yhi).log_scale())
            .map_err(e)?;
        // decade grid, drawn by hand so that it needs no font
        let grey = RGBColor(225, 225, 225);
        let mut x = xlo;
        while x <= xhi * 1.0001 {
            chart
                .draw_series(LineSeries::new([(x, ylo), (x, yhi)], grey))
                .map_err(e)?;
            x *= 10.0;
        }
        for k in -17..=1 {
            let y = 10f64.powi(k);
            chart
                .draw_series(LineSeries::new([(xlo, y), (xhi, y)], grey))
                .map_err(e)?;
        }
        let mut dash = Vec::new();
        let mut x = xlo;
        while x < xhi {
            dash.push((x, x * 1.25));
            x *= 1.6;
        }
        for (a, bb) in dash {
            chart
                .draw_series(LineSeries::new([(a, level), (bb.min(xhi), level)], BLACK.mix(0.6)))
                .map_err(e)?;
        }
        if font {
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(x_desc)
                .y_desc(y_desc)
                .x_label_formatter(&|v| format!("{v:.0e}"))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .label_style(("sans-serif", 15))
                .draw()
                .map_err(e)?;
        }
        for s in series {
            let c = colour(&s.family);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.0 > 0.0)
                .map(|p| (p.0, clamp_y(p.1)))
                .collect();
            let style = ShapeStyle {
                color: c.to_rgba(),
                filled: true,
                stroke_width: if s.family == "auto" { 3 } else { 2 },
            };
            let drawn = chart
                .draw_series(LineSeries::new(pts.iter().copied(), style))
                .map_err(e)?;
            if font {
                drawn
                    .label(s.family.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, style)))
                .map_err(e)?;
        }
        if font {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(e)?;
        }
        root.present().map_err(e)?;
    }
    image::save_buffer(path, &buf, w, h, image::ExtendedColorType::Rgb8).map_err(|e| format!("{}: {e}", path.display()))
}
