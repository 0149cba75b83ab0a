//! Tests of the figures: well-formed SVG naming every series, empty input, errors, layout helpers.

use super::canvas::{equal_aspect, log_ticks, map_builder};
use super::*;

const ALGS: [&str; 7] = ["hybrid", "refined", "hho", "avoa", "woa", "gwo", "sca"];

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);
impl TempDir {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("harness-plots-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}
impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Reads `path` and checks it is a complete SVG document naming every label.
fn assert_svg(path: &Path, labels: &[&str]) -> String {
    let svg = std::fs::read_to_string(path).unwrap();
    assert!(
        svg.starts_with("<svg"),
        "{}: starts {:?}",
        path.display(),
        &svg[..svg.len().min(40)]
    );
    assert!(
        svg.trim_end().ends_with("</svg>"),
        "{}: not closed",
        path.display()
    );
    assert_eq!(svg.matches("<svg").count(), 1);
    for l in labels {
        assert!(
            svg.contains(&format!("\n{l}\n</text>")),
            "{}: no label {l:?}",
            path.display()
        );
    }
    svg
}

fn scene() -> (Vec<Disc>, Point2, Point2) {
    let discs = vec![
        Disc::new(2.5, 0.0, 1.0),
        Disc::new(4.0, 4.4, 1.5),
        Disc::new(7.0, 2.0, 1.2),
        Disc::new(1.0, 3.0, 0.8),
    ];
    (discs, Point2::new(0.0, 2.0), Point2::new(6.0, 6.0))
}

fn path_of(k: usize) -> Vec<Point2> {
    let bend = 0.4 * k as f64 - 1.2;
    (0..=20)
        .map(|i| i as f64 / 20.0)
        .map(|t| {
            Point2::new(
                6.0 * t,
                2.0 + 4.0 * t + bend * (std::f64::consts::PI * t).sin(),
            )
        })
        .collect()
}

fn curve(k: usize) -> Vec<(f64, f64)> {
    (0..200)
        .map(|i| {
            (
                i as f64,
                10.0 + 5.0 * (-(i as f64) / (10.0 + 8.0 * k as f64)).exp() + 0.1 * k as f64,
            )
        })
        .collect()
}

fn lengths(k: usize) -> Vec<f64> {
    let mut v: Vec<f64> = (0..50)
        .map(|i| 10.0 + 0.05 * k as f64 + 0.3 * ((i * 37 + k * 11) % 17) as f64 / 17.0)
        .collect();
    v.push(11.5 + 0.1 * k as f64); // one outlier each
    v
}

fn draw_all(dir: &Path) -> Vec<(PathBuf, Vec<String>)> {
    let (discs, start, goal) = scene();
    let paths: Vec<Vec<Point2>> = (0..ALGS.len()).map(path_of).collect();
    let named: Vec<(&str, &[Point2])> = ALGS
        .iter()
        .zip(&paths)
        .map(|(n, p)| (*n, p.as_slice()))
        .collect();
    let exact = [start, Point2::new(2.0, 4.5), goal];
    let curves: Vec<Vec<(f64, f64)>> = (0..ALGS.len()).map(curve).collect();
    let series: Vec<(&str, &[(f64, f64)])> = ALGS
        .iter()
        .zip(&curves)
        .map(|(n, c)| (*n, c.as_slice()))
        .collect();
    let samples: Vec<Vec<f64>> = (0..ALGS.len()).map(lengths).collect();
    let groups: Vec<(&str, &[f64])> = ALGS
        .iter()
        .zip(&samples)
        .map(|(n, s)| (*n, s.as_slice()))
        .collect();
    let bars: Vec<(&str, f64, f64)> = ALGS
        .iter()
        .zip(&samples)
        .map(|(n, s)| {
            let m = crate::stats::Summary::of(s);
            (*n, m.mean, m.std)
        })
        .collect();
    let view = ViewBox::fit(&[start, goal], &discs, 1.0);
    plot_paths(
        &dir.join("paths.svg"),
        "Paths, static environment",
        view,
        &discs,
        start,
        goal,
        &named,
        Some(&exact),
    )
    .unwrap();
    plot_convergence(
        &dir.join("convergence.svg"),
        "Convergence",
        &series,
        "iteration",
        false,
    )
    .unwrap();
    plot_convergence(
        &dir.join("convergence-log.svg"),
        "Convergence (log)",
        &series,
        "time (s)",
        true,
    )
    .unwrap();
    plot_boxes(
        &dir.join("boxes.svg"),
        "Path length, 50 trials",
        "path length (m)",
        &groups,
    )
    .unwrap();
    plot_mean_std(
        &dir.join("mean-std.svg"),
        "Mean path length ± std",
        "path length (m)",
        &bars,
    )
    .unwrap();
    plot_series(
        &dir.join("series.svg"),
        "Replan latency",
        "time (s)",
        "latency (ms)",
        &series[..2],
    )
    .unwrap();
    let names = |extra: &[&str], n: usize| {
        ALGS[..n]
            .iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
    };
    vec![
        (
            dir.join("paths.svg"),
            names(&["exact", "obstacle", "start", "goal"], 7),
        ),
        (
            dir.join("convergence.svg"),
            names(&["best cost", "iteration"], 7),
        ),
        (
            dir.join("convergence-log.svg"),
            names(&["best cost", "time (s)"], 7),
        ),
        (dir.join("boxes.svg"), names(&["path length (m)"], 7)),
        (dir.join("mean-std.svg"), names(&[], 7)),
        (dir.join("series.svg"), names(&["latency (ms)"], 2)),
    ]
}

#[test]
fn every_figure_is_a_complete_svg_naming_each_series() {
    let dir = TempDir::new("all");
    for (path, labels) in draw_all(&dir.0) {
        let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
        let svg = assert_svg(&path, &labels);
        assert!(!svg.contains("no data"), "{}", path.display());
    }
}

#[test]
fn box_plot_draws_one_cross_per_outlier() {
    let dir = TempDir::new("cross");
    let out = dir.0.join("b.svg");
    // A cross is two 2-px lines in the group's colour (hho: #0072B2); nothing else is.
    let crosses = |svg: &str| {
        svg.matches(r##"<line opacity="1" stroke="#0072B2" stroke-width="2""##)
            .count()
            / 2
    };
    plot_boxes(&out, "t", "y", &[("hho", &[1.0, 2.0, 3.0, 4.0, 5.0])]).unwrap();
    assert_eq!(crosses(&assert_svg(&out, &["hho"])), 0);
    plot_boxes(
        &out,
        "t",
        "y",
        &[("hho", &[1.0, 2.0, 3.0, 4.0, 5.0, 40.0, -30.0])],
    )
    .unwrap();
    assert_eq!(crosses(&assert_svg(&out, &["hho"])), 2);
}

#[test]
fn empty_input_draws_a_note_instead_of_failing() {
    let dir = TempDir::new("empty");
    let d = &dir.0;
    let nan: &[f64] = &[f64::NAN];
    plot_convergence(&d.join("c.svg"), "c", &[], "it", true).unwrap();
    plot_convergence(
        &d.join("l.svg"),
        "l",
        &[("hho", &[(0.0, -1.0), (1.0, 0.0)])],
        "it",
        true,
    )
    .unwrap();
    plot_series(&d.join("s.svg"), "s", "x", "y", &[("gwo", &[])]).unwrap();
    plot_boxes(&d.join("b.svg"), "b", "y", &[("woa", nan)]).unwrap();
    plot_mean_std(&d.join("m.svg"), "m", "y", &[("sca", f64::NAN, 1.0)]).unwrap();
    for f in ["c", "l", "s", "b", "m"] {
        assert!(
            assert_svg(&d.join(format!("{f}.svg")), &[]).contains("no data"),
            "{f}"
        );
    }
    let (discs, start, goal) = scene();
    plot_paths(
        &d.join("p.svg"),
        "p",
        ViewBox::from([-10.0, 10.0]),
        &discs,
        start,
        goal,
        &[],
        None,
    )
    .unwrap();
    assert_svg(&d.join("p.svg"), &["obstacle", "start", "goal"]);
}

#[test]
fn bad_view_and_unwritable_path_are_errors() {
    let dir = TempDir::new("err");
    let view = ViewBox {
        x: [1.0, 1.0],
        y: [0.0, f64::NAN],
    };
    let (discs, start, goal) = scene();
    let r = plot_paths(
        &dir.0.join("p.svg"),
        "p",
        view,
        &discs,
        start,
        goal,
        &[],
        None,
    );
    assert!(matches!(r, Err(PlotError::InvalidView(_))), "{r:?}");
    std::fs::write(dir.0.join("file"), "x").unwrap();
    let r = plot_series(&dir.0.join("file/under/s.svg"), "s", "x", "y", &[]);
    assert!(matches!(r, Err(PlotError::Io { .. })), "{r:?}");
}

#[test]
fn parent_directories_are_created() {
    let dir = TempDir::new("nested");
    let out = dir.0.join("a/b/s.svg");
    plot_series(&out, "s", "x", "y", &[("hho", &[(0.0, 1.0), (1.0, 2.0)])]).unwrap();
    assert_svg(&out, &["hho"]);
}

#[test]
fn equal_aspect_keeps_the_view_and_matches_pixel_ratio() {
    let mut svg = String::new();
    let root = SVGBackend::with_string(&mut svg, (700, 500)).into_drawing_area();
    let view = ViewBox {
        x: [0.0, 10.0],
        y: [-1.0, 1.0],
    };
    let ((x0, x1), (y0, y1)) = equal_aspect(&root, view).unwrap();
    assert!(x0 <= 0.0 && x1 >= 10.0 && y0 <= -1.0 && y1 >= 1.0);
    let probe = map_builder(&root)
        .build_cartesian_2d(x0..x1, y0..y1)
        .unwrap();
    let (pw, ph) = probe.plotting_area().dim_in_pixel();
    let (sx, sy) = ((x1 - x0) / f64::from(pw), (y1 - y0) / f64::from(ph));
    assert!((sx - sy).abs() < 1e-12 * sx, "{sx} vs {sy} m/px");
    assert_eq!((x0, x1), (0.0, 10.0), "the wide axis is kept");
}

#[test]
fn log_ticks_cover_wide_and_narrow_ranges() {
    assert_eq!(
        log_ticks((0.5, 2000.0)),
        (vec![1.0, 10.0, 100.0, 1000.0], 0)
    );
    assert_eq!(log_ticks((3.0, 60.0)), (vec![5.0, 10.0, 20.0, 50.0], 0));
    let (t, d) = log_ticks((0.15, 0.95));
    assert_eq!((t.len(), d), (8, 1));
    assert!((t[0] - 0.2).abs() < 1e-12 && (t[7] - 0.9).abs() < 1e-12);
    assert_eq!(log_ticks((9.5, 15.6)), (vec![10.0, 12.0, 14.0], 0));
    let (t, d) = log_ticks((10.02, 10.09));
    let want = [10.02, 10.04, 10.06, 10.08];
    assert!(
        d == 2 && t.len() == 4 && t.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9),
        "{t:?}"
    );
}

#[test]
fn view_box_fit_frames_points_and_discs() {
    let v = ViewBox::fit(
        &[Point2::new(0.0, 2.0), Point2::new(f64::NAN, 0.0)],
        &[Disc::new(4.0, 4.0, 1.5)],
        0.5,
    );
    assert_eq!(
        v,
        ViewBox {
            x: [-0.5, 6.0],
            y: [1.5, 6.0]
        }
    );
    assert_eq!(ViewBox::fit(&[], &[], 1.0), ViewBox::from([-1.0, 1.0]));
}

#[test]
fn algorithm_colours_are_fixed_and_distinct() {
    let colours: Vec<RGBColor> = ALGS.iter().map(|n| algorithm_colour(n)).collect();
    for i in 0..colours.len() {
        for j in 0..i {
            assert_ne!(colours[i], colours[j], "{} and {}", ALGS[i], ALGS[j]);
        }
    }
    assert_eq!(algorithm_colour("HHO-AVOA"), algorithm_colour("hybrid"));
    assert_eq!(
        algorithm_colour("hho_avoa_refined"),
        algorithm_colour("refined")
    );
    assert_eq!(algorithm_colour("GWO"), algorithm_colour("gwo"));
    assert_eq!(algorithm_colour("pso"), algorithm_colour("PSO"));
}

/// Writes every kind of figure to `target/plots-gallery` for looking at:
/// `cargo test -p integration-tests --lib plots::tests::gallery -- --ignored`.
#[test]
#[ignore = "writes files for manual inspection"]
fn gallery() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/plots-gallery");
    for (path, _) in draw_all(&dir) {
        println!("{}", path.display());
    }
}
