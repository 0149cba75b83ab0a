use std::collections::BTreeSet;

use super::*;

/// The sources whose public constants the table must list.
const SOURCES: [&str; 6] = [
    include_str!("../header.rs"),
    include_str!("../obstacles.rs"),
    include_str!("../robot_state.rs"),
    include_str!("../goal.rs"),
    include_str!("../path.rs"),
    include_str!("../service.rs"),
];

#[test]
fn every_struct_is_8_aligned_with_its_fields_back_to_back() {
    for s in structs() {
        assert_eq!(s.align, 8, "{}", s.name);
        let mut end = 0;
        for f in &s.fields {
            assert_eq!(
                f.offset, end,
                "{}.{} leaves a gap or overlaps",
                s.name, f.name
            );
            end = f.offset + f.size;
        }
        assert_eq!(end, s.size, "{}: padding after the last field", s.name);
    }
}

#[test]
fn the_table_carries_the_documented_offsets() {
    let table = table();
    for line in [
        "struct ObstacleSnapshot size 2600 align 8 type replan::ObstacleSnapshot.v2",
        "field ObstacleSnapshot obstacles 40 2560",
        "struct PlannedPath size 2192 align 8 type replan::PlannedPath.v2",
        "field PlannedPath status 120 4",
        "field PlannedPath waypoints 144 2048",
        "struct RobotState size 136 align 8 type replan::RobotState.v2",
        "field RobotState min_clearance_m 128 8",
        "const NO_SEQ 18446744073709551615",
        "const ENABLE_SAFE_OVERFLOW 1",
        "float MAX_SPEED_BOUND_MPS 0x4049000000000000",
        "string TOPIC_ROBOT_STATE robot_state",
    ] {
        assert!(
            table.lines().any(|l| l == line),
            "missing `{line}` in\n{table}"
        );
    }
}

/// `pub const NAME: TYPE` of a scalar or string type, at the start of a line.
fn declared_constants(source: &str) -> Vec<&str> {
    source
        .split("#[cfg(test)]")
        .next()
        .unwrap_or_default()
        .lines()
        .filter_map(|l| l.strip_prefix("pub const "))
        .filter_map(|l| l.split_once(':'))
        .filter(|(_, ty)| {
            let ty = ty.trim_start();
            ["u32", "u64", "usize", "f64", "bool", "&str"]
                .iter()
                .any(|t| ty.starts_with(&format!("{t} ")))
        })
        .map(|(name, _)| name.trim())
        .collect()
}

#[test]
fn every_public_constant_of_the_wire_modules_is_in_the_table() {
    let declared: BTreeSet<&str> = SOURCES.iter().flat_map(|s| declared_constants(s)).collect();
    let listed: Vec<&str> = constants().iter().map(|(n, _)| *n).collect();
    let listed_set: BTreeSet<&str> = listed.iter().copied().collect();
    assert_eq!(listed.len(), listed_set.len(), "a constant is listed twice");
    assert_eq!(declared, listed_set);
    assert!(declared.contains("PATH_EVADE") && declared.contains("TOPIC_GOAL"));
}

#[cfg(feature = "iceoryx2")]
#[test]
fn type_names_are_the_derived_ones() {
    use iceoryx2::prelude::ZeroCopySend;
    fn name<T: ZeroCopySend>() -> &'static str {
        // SAFETY: `type_name` only returns the `#[type_name]` string of the derive.
        unsafe { <T as ZeroCopySend>::type_name() }
    }
    let derived = [
        name::<Header>(),
        name::<ObstacleWire>(),
        name::<ObstacleSnapshot>(),
        name::<PoseWire>(),
        name::<RobotState>(),
        name::<Goal>(),
        name::<PlannedPath>(),
    ];
    let listed: Vec<&str> = structs().iter().map(|s| s.type_name).collect();
    assert_eq!(listed, derived);
}
