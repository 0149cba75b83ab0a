//! Conformance: every vector of `tests/data/vectors.json` (a copy of
//! `/work/shared/reference/vectors.json`, computed with numpy/scipy) to 1e-9 relative.

use ipc_types::{Disc, Point2};
use planner::optim::Objective;
use planner::path::{PathParams, PathProblem};
use serde_json::Value;

const TOL: f64 = 1e-9;

fn close(what: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= TOL * want.abs() + 1e-15,
        "{what}: got {got:e}, want {want:e}"
    );
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("vectors.json: a number")
}

fn point(v: &Value) -> Point2 {
    Point2::new(f(&v[0]), f(&v[1]))
}

#[test]
fn every_reference_vector_matches() {
    let doc: Value = serde_json::from_str(include_str!("data/vectors.json")).unwrap();
    let obstacles: Vec<Disc> = doc["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| Disc::new(f(&o[0]), f(&o[1]), f(&o[2])))
        .collect();
    let params = PathParams {
        mu: f(&doc["mu"]),
        samples: doc["samples"].as_u64().unwrap() as usize,
        ..PathParams::default()
    };
    let sut = PathProblem::new(
        point(&doc["start"]),
        point(&doc["goal"]),
        &obstacles,
        [-10.0, 10.0],
        params,
    )
    .unwrap();
    let vectors = doc["vectors"].as_array().unwrap();
    assert_eq!(vectors.len(), 6);
    let mut samples = Vec::new();
    for v in vectors {
        let z: Vec<f64> = v["z"].as_array().unwrap().iter().map(f).collect();
        let e = sut.evaluate(&z);
        close("length", e.length, f(&v["length"]));
        close("violation", e.violation, f(&v["violation"]));
        close("cost", e.cost, f(&v["cost"]));
        close("fast cost", sut.cost(&z), f(&v["cost"]));
        close("duration", e.duration, f(&v["duration"]));
        assert_eq!(e.feasible, f(&v["violation"]) == 0.0);
        sut.samples_into(&z, &mut samples);
        for (k, want) in v["samples_first3"].as_array().unwrap().iter().enumerate() {
            close("sample x", samples[k].x, f(&want[0]));
            close("sample y", samples[k].y, f(&want[1]));
        }
        close("sample_50 x", samples[50].x, f(&v["sample_50"][0]));
        close("sample_50 y", samples[50].y, f(&v["sample_50"][1]));
    }
}
