//! `dipc plot`: a figure like the paper's Fig. 5 — states, inputs and E2
//! against E2T — drawn with plotters into a PNG.

use plotters::prelude::*;

use dipc::sim::Sample;

use super::args::PlotArgs;
use super::simulate;

type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

/// One line of a panel.
pub struct Series {
    pub name: String,
    pub color: RGBColor,
    pub points: Vec<(f64, f64)>,
}

/// One chart of a figure.
pub struct Panel {
    pub title: &'static str,
    pub unit: &'static str,
    pub series: Vec<Series>,
    /// Clip the y range to this half-width (inputs: braking peaks dwarf the rest).
    pub clip: Option<f64>,
}

pub fn run(args: &PlotArgs) -> Result<(), String> {
    let mut sim_args = args.simulate.clone();
    if sim_args.csv_dt.is_none() {
        sim_args.csv_dt = Some(0.002);
    }
    sim_args.quiet = true;
    let (_, done) = simulate::execute(&sim_args, true)?;
    let method = done.sim.controller().inner.chosen();
    let (rows, e2t): (&[Sample], Option<f64>) = (&done.rows, method.e2_target());
    let (maneuvers, t_lqr) = (method.maneuvers().len(), done.metrics.t_lqr);
    let peak = |i: usize| rows.iter().map(|s| s.u[i].abs()).fold(0.0, f64::max);
    let panels = panels(
        rows,
        e2t,
        args.clip_u1.unwrap_or(1.2 * peak(0)),
        args.clip_u2.unwrap_or(1.2 * peak(1)),
    );
    let title = format!(
        "dipc {} — preset {}: {} manoeuvres, LQR from {}  (inputs sampled every {} s)",
        dipc::VERSION,
        sim_args.base.preset.name(),
        maneuvers,
        t_lqr
            .map(|t| format!("{t:.3} s"))
            .unwrap_or_else(|| "never".into()),
        sim_args.csv_dt.unwrap_or(0.002)
    );
    draw(&args.png, &title, &panels, (3, 2))
        .map_err(|e| format!("drawing {}: {e}", args.png.display()))?;
    println!("wrote {}", args.png.display());
    Ok(())
}

fn panels(rows: &[Sample], e2t: Option<f64>, clip_u1: f64, clip_u2: f64) -> Vec<Panel> {
    let col = |f: &dyn Fn(&Sample) -> f64| rows.iter().map(|s| (s.t, f(s))).collect::<Vec<_>>();
    let s = |name: &str, color: RGBColor, points| Series {
        name: name.into(),
        color,
        points,
    };
    let mut energy = vec![s("E2", RED, col(&|r| r.e2))];
    if let Some(e) = e2t {
        let t1 = rows.last().map_or(1.0, |r| r.t);
        energy.push(s("E2T", BLACK, vec![(0.0, e), (t1, e)]));
    }
    vec![
        Panel {
            title: "cart position x",
            unit: "m",
            series: vec![s("x", BLUE, col(&|r| r.state.x))],
            clip: None,
        },
        Panel {
            title: "velocities",
            unit: "m/s, rad/s",
            series: vec![
                s("dx/dt", BLUE, col(&|r| r.state.xd)),
                s("dθ1/dt", RGBColor(0xd0, 0x80, 0x10), col(&|r| r.state.th1d)),
                s("dθ2/dt", RED, col(&|r| r.state.th2d)),
            ],
            clip: None,
        },
        Panel {
            title: "link angles",
            unit: "rad",
            series: vec![
                s("θ1", RGBColor(0xd0, 0x80, 0x10), col(&|r| r.state.th1)),
                s("θ2", RED, col(&|r| r.state.th2)),
            ],
            clip: None,
        },
        Panel {
            title: "E2 and E2T",
            unit: "J",
            series: energy,
            clip: None,
        },
        Panel {
            title: "cart force u1",
            unit: "N",
            series: vec![s("u1", BLUE, col(&|r| r.u[0]))],
            clip: Some(clip_u1),
        },
        Panel {
            title: "joint torque u2",
            unit: "N·m",
            series: vec![s("u2", RED, col(&|r| r.u[1]))],
            clip: Some(clip_u2),
        },
    ]
}

/// Draws `panels` on a `grid` (rows, columns) under `title` into `png`.
pub fn draw(
    png: &std::path::Path,
    title: &str,
    panels: &[Panel],
    grid: (usize, usize),
) -> DrawResult<()> {
    // ab_glyph needs the font registered once; egui's font ships in a crate.
    let _ = plotters::style::register_font(
        "sans-serif",
        FontStyle::Normal,
        epaint_default_fonts::UBUNTU_LIGHT,
    );
    let root = BitMapBackend::new(png, (1400, 1000)).into_drawing_area();
    root.fill(&WHITE)?;
    let (header, body) = root.split_vertically(36);
    header.draw(&Text::new(
        title.to_owned(),
        (12, 10),
        ("sans-serif", 18).into_font(),
    ))?;
    let t_end = panels
        .iter()
        .flat_map(|p| p.series.iter().flat_map(|s| s.points.last().map(|p| p.0)))
        .fold(0.0f64, f64::max)
        .max(1e-3);
    for (area, panel) in body.split_evenly(grid).iter().zip(panels) {
        let (mut lo, mut hi) = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if let Some(c) = panel.clip {
            lo = lo.max(-c);
            hi = hi.min(c);
        }
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (-1.0, 1.0);
        }
        let pad = ((hi - lo) * 0.08).max(1e-6);
        let t0 = panel
            .series
            .iter()
            .flat_map(|s| s.points.first().map(|p| p.0))
            .fold(f64::INFINITY, f64::min)
            .min(t_end - 1e-3);
        let t0 = if t0 < 0.05 * t_end { 0.0 } else { t0 };
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{} ({})", panel.title, panel.unit),
                ("sans-serif", 18),
            )
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(56)
            .build_cartesian_2d(t0..t_end, (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .label_style(("sans-serif", 13))
            .draw()?;
        for s in &panel.series {
            let color = s.color;
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))?
                .label(s.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
    }
    root.present()?;
    Ok(())
}
