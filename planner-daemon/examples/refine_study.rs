//! Study: what the refined variant's pieces buy on a scenario (seeds, swarm, local search).
//! `cargo run --release -p planner-daemon --example refine_study -- scenarios/paper-static.toml`
use ipc_types::scenario::Scenario;
use planner_daemon::exact::ExactSolver;
use planner_daemon::optim::Objective;
use planner_daemon::optim::cma::{CmaScratch, polish};
use planner_daemon::optim::local::{LocalScratch, refine};
use planner_daemon::path::{PathParams, PathProblem};
use rand::SeedableRng;

struct Smooth<'a> {
    p: &'a PathProblem,
    rho: f64,
    margin: f64,
    buf: std::cell::RefCell<Vec<ipc_types::Point2>>,
}
impl Objective for Smooth<'_> {
    fn dim(&self) -> usize {
        self.p.dim()
    }
    fn lower(&self, j: usize) -> f64 {
        self.p.lower(j)
    }
    fn upper(&self, j: usize) -> f64 {
        self.p.upper(j)
    }
    fn cost(&self, z: &[f64]) -> f64 {
        let mut b = self.buf.borrow_mut();
        self.p.samples_into(z, &mut b);
        let mut len = 0.0;
        let mut pen = 0.0;
        for w in b.windows(2) {
            len += w[0].dist(w[1]);
        }
        for q in b.iter() {
            for d in self.p.obstacles() {
                let r = d.r + self.margin;
                let e = r - q.dist(d.centre());
                if e > 0.0 {
                    pen += e * e;
                }
            }
        }
        len + self.rho * pen
    }
}
fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or("scenarios/paper-static.toml".into());
    let sc = Scenario::load(&path).expect("scenario");
    let p = PathProblem::new(
        sc.start,
        sc.goal,
        &sc.obstacles,
        [sc.lb, sc.ub],
        PathParams::default(),
    )
    .unwrap();
    let mut m = PathParams::default();
    m.clearance = 0.005;
    let pm = PathProblem::new(sc.start, sc.goal, &sc.obstacles, [sc.lb, sc.ub], m).unwrap();
    let mut ex = ExactSolver::new();
    let exact = ex
        .solve(sc.start, sc.goal, &sc.obstacles)
        .unwrap()
        .unwrap()
        .length;
    println!("exact {exact:.4}");
    let t = std::time::Instant::now();
    let mut n = 0;
    for _ in 0..1000 {
        n += (p.cost(&p.straight_line()) > 0.0) as usize;
    }
    println!(
        "cost eval {:.0} ns",
        t.elapsed().as_nanos() as f64 / 1000.0 + n as f64 * 0.0
    );
    {
        let mut z = vec![0.9048, 2.6381, 3.5706, 4.0928, 5.2715, 5.8378];
        let mut fz = pm.cost(&z);
        let mut cs = CmaScratch::new(6);
        let mut rng = planner_daemon::optim::Rng::seed_from_u64(0);
        let u = polish(&pm, &mut z, &mut fz, 20000, &mut cs, &mut rng, &mut || true);
        let e = p.evaluate(&z);
        println!(
            "from SPEC vector: CMA({u}) gap {:+.3}% clr {:+.4} z {:?}",
            100.0 * (e.length / exact - 1.0),
            e.min_clearance,
            z
        );
        let mut z = vec![0.9048, 2.6381, 3.5706, 4.0928, 5.2715, 5.8378];
        let mut fz = pm.cost(&z);
        let mut hs = LocalScratch::new(6);
        let u = refine(&pm, &mut z, &mut fz, 20000, &mut hs);
        let e = p.evaluate(&z);
        println!(
            "from SPEC vector: HJ({u}) gap {:+.3}% clr {:+.4}",
            100.0 * (e.length / exact - 1.0),
            e.min_clearance
        );
    }
    for rho in [1e3, 1e4, 1e5] {
        for margin in [0.0, 0.05, 0.1] {
            let grown: Vec<_> = sc.obstacles.iter().map(|d| d.inflated(margin)).collect();
            let route = ex.solve(sc.start, sc.goal, &grown).unwrap().unwrap();
            let sm = Smooth {
                p: &p,
                rho,
                margin: 0.003,
                buf: Default::default(),
            };
            let mut z = p.fit(&route.resample(100));
            let mut fz = sm.cost(&z);
            let mut cs = CmaScratch::new(6);
            let mut rng = planner_daemon::optim::Rng::seed_from_u64(0);
            let u = polish(&sm, &mut z, &mut fz, 6000, &mut cs, &mut rng, &mut || true);
            let e = p.evaluate(&z);
            println!(
                "smooth rho {rho:e} margin {margin}: CMA({u}) gap {:+.3}% clr {:+.4} feas {}",
                100.0 * (e.length / exact - 1.0),
                e.min_clearance,
                e.feasible
            );
        }
    }
    for margin in [0.0, 0.05, 0.1] {
        let grown: Vec<_> = sc.obstacles.iter().map(|d| d.inflated(margin)).collect();
        let route = ex.solve(sc.start, sc.goal, &grown).unwrap().unwrap();
        let dense = route.resample(2001);
        for a in [-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6] {
            let targets: Vec<_> = (0..100)
                .map(|i| {
                    let t = i as f64 / 99.0;
                    let w = t + a * t * (1.0 - t);
                    dense[(w * 2000.0).round() as usize]
                })
                .collect();
            let mut z = p.fit_samples(&targets);
            let e0 = p.evaluate(&z);
            let mut fz = pm.cost(&z);
            let mut cs = CmaScratch::new(6);
            let mut rng = planner_daemon::optim::Rng::seed_from_u64(0);
            let u = polish(&pm, &mut z, &mut fz, 5000, &mut cs, &mut rng, &mut || true);
            let e = p.evaluate(&z);
            println!(
                "warp margin {margin} a {a:+.1}: fit gap {:+.3}% clr {:+.3} -> CMA({u}) gap {:+.3}% clr {:+.4}",
                100.0 * (e0.length / exact - 1.0),
                e0.min_clearance,
                100.0 * (e.length / exact - 1.0),
                e.min_clearance
            );
        }
    }
    for margin in [0.0, 0.02, 0.05, 0.1, 0.15, 0.3] {
        let grown: Vec<_> = sc.obstacles.iter().map(|d| d.inflated(margin)).collect();
        let routes = ex.alternatives(sc.start, sc.goal, &grown, 3).unwrap();
        for (i, r) in routes.iter().enumerate() {
            let z = p.fit(&r.resample(100));
            let e = p.evaluate(&z);
            let mut zz = z.clone();
            let mut fz = pm.cost(&zz);
            let mut sc2 = LocalScratch::new(6);
            let used = refine(&pm, &mut zz, &mut fz, 20000, &mut sc2);
            let e2 = p.evaluate(&zz);
            let mut zc = z.clone();
            let mut fc = pm.cost(&zc);
            let mut cs = CmaScratch::new(6);
            let mut rng = planner_daemon::optim::Rng::seed_from_u64(0);
            let mut usedc = 0;
            let mut trace = String::new();
            for _ in 0..15 {
                usedc += polish(&pm, &mut zc, &mut fc, 5000, &mut cs, &mut rng, &mut || true);
                trace += &format!(" {:.3}", 100.0 * (p.evaluate(&zc).length / exact - 1.0));
            }
            println!("   restarts:{trace}");
            let e3 = p.evaluate(&zc);
            println!(
                "   CMA({usedc}) gap {:+.3}% clr {:+.4}",
                100.0 * (e3.length / exact - 1.0),
                e3.min_clearance
            );
            println!(
                "margin {margin:.2} route {i} len {:.4} gap {:+.2}% feas {} clr {:+.4} | HJ({used}) gap {:+.3}% clr {:+.4}",
                e.length,
                100.0 * (e.length / exact - 1.0),
                e.feasible,
                e.min_clearance,
                100.0 * (e2.length / exact - 1.0),
                e2.min_clearance
            );
        }
    }
}
