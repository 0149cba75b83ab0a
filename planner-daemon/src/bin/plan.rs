//! `plan`: plan one path on a scenario.
fn main() {}
