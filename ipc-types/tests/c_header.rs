//! The C header `include/replan.h` against the Rust layout: `tests/c/layout.c` prints the
//! layout table (`ipc_types::layout`) from the header's definitions; it is compiled with the
//! system C compiler (`$CC`, else `cc`), run, and compared with the Rust table line by line.
//!
//! The same program is also compiled as C++11 when a C++ compiler (`$CXX`, else `c++`) is
//! there. Without a C compiler the tests say so and pass, unless `CI` is set (CI has gcc):
//! then they fail.

use std::path::{Path, PathBuf};
use std::process::Command;

const C_FLAGS: [&str; 6] = [
    "-std=c11",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-O0",
];
const CXX_FLAGS: [&str; 7] = [
    "-x",
    "c++",
    "-std=c++11",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
];

fn include_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("include")
}

fn checker_source() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/layout.c")
}

/// The C compiler, or `None` (after saying why) when there is none and this is not CI.
fn compiler() -> Option<String> {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    if Command::new(&cc).arg("--version").output().is_ok() {
        return Some(cc);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "no C compiler `{cc}` (set CC): CI must run the C header check"
    );
    eprintln!("SKIP: no C compiler `{cc}` found (set CC to check include/replan.h)");
    None
}

/// A scratch directory for one test, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("replan_c_{tag}_{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("create a scratch dir");
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Compiles the checker against the headers in `include` and runs it: its table, or the
/// compiler's (or the run's) error text.
fn c_table(cc: &str, include: &Path, out_dir: &Path) -> Result<String, String> {
    compile_and_run(cc, &C_FLAGS, include, out_dir)
}

fn compile_and_run(
    cc: &str,
    flags: &[&str],
    include: &Path,
    out_dir: &Path,
) -> Result<String, String> {
    let exe = out_dir.join("layout");
    let compiled = Command::new(cc)
        .args(flags)
        .arg("-I")
        .arg(include)
        .arg(checker_source())
        .arg("-o")
        .arg(&exe)
        .output()
        .map_err(|e| format!("cannot run {cc}: {e}"))?;
    if !compiled.status.success() {
        return Err(String::from_utf8_lossy(&compiled.stderr).into_owned());
    }
    let run = Command::new(&exe).output().map_err(|e| e.to_string())?;
    if !run.status.success() {
        return Err(format!("checker exited {:?}", run.status));
    }
    Ok(String::from_utf8_lossy(&run.stdout).into_owned())
}

/// The lines that differ, `-` Rust and `+` C, or `None` when the tables are equal.
fn differences(rust: &str, c: &str) -> Option<String> {
    if rust == c {
        return None;
    }
    let (r, c): (Vec<&str>, Vec<&str>) = (rust.lines().collect(), c.lines().collect());
    let mut out = String::new();
    for l in r.iter().filter(|l| !c.contains(l)) {
        out += &format!("- {l}\n");
    }
    for l in c.iter().filter(|l| !r.contains(l)) {
        out += &format!("+ {l}\n");
    }
    if out.is_empty() {
        out = "same lines in another order\n".into();
    }
    Some(out)
}

#[test]
fn the_c_header_has_the_rust_layout_constants_and_type_names() {
    let Some(cc) = compiler() else { return };
    let scratch = Scratch::new("same");
    let c = c_table(&cc, &include_dir(), &scratch.0).unwrap_or_else(|e| panic!("{e}"));
    let rust = ipc_types::layout::table();
    if let Some(diff) = differences(&rust, &c) {
        panic!("include/replan.h differs from the Rust layout (- Rust, + C):\n{diff}");
    }
    assert!(c.lines().count() > 100, "{c}");
}

#[test]
fn the_header_compiles_as_cpp_with_the_same_layout() {
    let cxx = std::env::var("CXX").unwrap_or_else(|_| "c++".into());
    if Command::new(&cxx).arg("--version").output().is_err() {
        eprintln!("SKIP: no C++ compiler `{cxx}` found (set CXX)");
        return;
    }
    let scratch = Scratch::new("cxx");
    let cpp = compile_and_run(&cxx, &CXX_FLAGS, &include_dir(), &scratch.0)
        .unwrap_or_else(|e| panic!("{e}"));
    if let Some(diff) = differences(&ipc_types::layout::table(), &cpp) {
        panic!("include/replan.h as C++ differs from the Rust layout (- Rust, + C++):\n{diff}");
    }
}

#[test]
fn a_moved_field_fails_the_check() {
    let Some(cc) = compiler() else { return };
    let header = std::fs::read_to_string(include_dir().join("replan.h")).expect("read header");
    let rust = ipc_types::layout::table();
    // Two fields swapped where no static assert looks, and two where one does.
    let swaps: [(&str, &[(&str, &str)]); 2] = [
        (
            "goal",
            &[("double x, y;         /* 16 m */", "double y, x;")],
        ),
        (
            "obstacles",
            &[
                ("uint32_t count; ", "uint32_t flags_; "),
                ("uint32_t flags; ", "uint32_t count; "),
                ("uint32_t flags_; ", "uint32_t flags; "),
            ],
        ),
    ];
    for (tag, edits) in swaps {
        let mut mutated = header.clone();
        for (from, to) in edits {
            assert!(mutated.contains(from), "the header no longer has `{from}`");
            mutated = mutated.replacen(from, to, 1);
        }
        let scratch = Scratch::new(tag);
        std::fs::write(scratch.0.join("replan.h"), mutated).expect("write the mutated header");
        match c_table(&cc, &scratch.0, &scratch.0) {
            Err(compile_error) => assert!(compile_error.contains("error"), "{compile_error}"),
            Ok(c) => assert!(
                differences(&rust, &c).is_some(),
                "{tag}: the swap went unseen"
            ),
        }
    }
}
