//! Child processes under a guard: spawned with captured output, waited for with bounds,
//! always reaped (SIGTERM, then SIGKILL) when dropped.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::{Arc, Condvar, Mutex, Once};
use std::thread;
use std::time::{Duration, Instant};

/// The three daemons and the package each lives in.
pub const DAEMONS: [(&str, &str); 3] = [
    ("obstacle-feed", "obstacle-feed"),
    ("planner-daemon", "planner-daemon"),
    ("robot-sim", "robot-sim"),
];

/// The folder of the running executable's profile (`target/<profile>`).
pub fn profile_dir() -> PathBuf {
    let (mut dir, in_deps) = exe_dir();
    if in_deps {
        dir.pop();
    }
    dir
}

/// The running executable's folder, and whether it is `deps/` (where cargo puts test
/// harnesses).
fn exe_dir() -> (PathBuf, bool) {
    let exe = std::env::current_exe().unwrap_or_default();
    let dir = exe.parent().map(Path::to_path_buf).unwrap_or_default();
    let in_deps = dir.ends_with("deps");
    (dir, in_deps)
}

/// Every binary of the workspace a tool or a test may start, and its package.
pub const BINARIES: [(&str, &str); 11] = [
    DAEMONS[0],
    DAEMONS[1],
    DAEMONS[2],
    ("plan", "planner-daemon"),
    ("launch", "tools"),
    ("soak", "tools"),
    ("hop", "tools"),
    ("record", "tools"),
    ("replay", "tools"),
    ("montecarlo", "study"),
    ("bridge", "bridge"),
];

static BUILD: Once = Once::new();
static REFRESH: Once = Once::new();

/// Path of the workspace binary `name` in the running profile. When one of [`BINARIES`] is
/// missing (`cargo test` builds only the binaries of packages with integration tests), they
/// are all built once with cargo, in the running profile.
pub fn bin(name: &str) -> PathBuf {
    let dir = profile_dir();
    BUILD.call_once(|| {
        if BINARIES.iter().any(|(b, _)| !dir.join(b).exists()) {
            build(&dir, &BINARIES);
        }
    });
    dir.join(name)
}

/// Rebuilds the daemons with the running profile when running under cargo (`cargo run`
/// sets `CARGO`), so `launch` never starts stale binaries. A no-op when they are fresh.
pub fn refresh_daemons() {
    REFRESH.call_once(|| build(&profile_dir(), &DAEMONS));
}

/// Like [`refresh_daemons`], and the bridge too (`launch --split`, `soak --split`).
pub fn refresh_daemons_and_bridge() {
    REFRESH.call_once(|| {
        let mut bins = DAEMONS.to_vec();
        bins.push(("bridge", "bridge"));
        build(&profile_dir(), &bins);
    });
}

/// `cargo build --bins` of the packages of `bins`, in the profile of `dir`; nothing outside
/// cargo (`CARGO` unset).
///
/// A test harness (its executable lives in `deps/`) builds the workspace's binaries and tests
/// instead (`--workspace --bins --tests`): that resolves every dependency's features as
/// `cargo test --workspace` did, so only the missing binaries compile. With `-p` and no
/// tests the dev-dependencies' features drop out, and a clean clone recompiled 48 crates
/// (2 min 17 s on the 2-core machine) inside the end-to-end run.
fn build(dir: &Path, bins: &[(&str, &str)]) {
    let Some(cargo) = std::env::var_os("CARGO") else {
        return;
    };
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--quiet", "--bins"]);
    if dir.ends_with("release") {
        cmd.arg("--release");
    }
    let (_, test_harness) = exe_dir();
    if test_harness {
        cmd.args(["--workspace", "--tests"]);
    } else {
        let mut packages: Vec<&str> = bins.iter().map(|(_, p)| *p).collect();
        packages.dedup();
        for pkg in packages {
            cmd.args(["-p", pkg]);
        }
    }
    let _ = cmd.status();
}

/// Captured output lines of a child, shared with the reader threads.
#[derive(Default)]
struct Lines {
    lines: Mutex<Vec<String>>,
    changed: Condvar,
}

/// A child process that is terminated and reaped when dropped.
pub struct Proc {
    name: String,
    child: Child,
    lines: Arc<Lines>,
    status: Option<ExitStatus>,
}

impl Proc {
    /// Spawns `cmd` with stdout and stderr captured (and echoed to our stderr when `echo`).
    /// The child gets SIGTERM when the thread that spawned it dies, even by SIGKILL, so a
    /// killed `launch` leaves no daemons behind.
    pub fn spawn(name: &str, mut cmd: Command, echo: bool) -> std::io::Result<Proc> {
        cmd.stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        terminate_with_parent(&mut cmd);
        let mut child = cmd.spawn()?;
        let lines = Arc::new(Lines::default());
        let out = child
            .stdout
            .take()
            .map(|s| Box::new(s) as Box<dyn Read + Send>);
        let err = child
            .stderr
            .take()
            .map(|s| Box::new(s) as Box<dyn Read + Send>);
        for stream in [out, err].into_iter().flatten() {
            let lines = Arc::clone(&lines);
            let tag = name.to_string();
            thread::spawn(move || {
                for line in BufReader::new(stream).lines().map_while(Result::ok) {
                    if echo {
                        eprintln!("[{tag}] {line}");
                    }
                    let mut v = lines.lines.lock().unwrap_or_else(|e| e.into_inner());
                    v.push(line);
                    lines.changed.notify_all();
                }
            });
        }
        Ok(Proc {
            name: name.to_string(),
            child,
            lines,
            status: None,
        })
    }

    /// The name given at spawn.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Everything the child printed so far.
    pub fn output(&self) -> Vec<String> {
        self.lines
            .lines
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// Waits until a line containing `needle` appears, at most `timeout`.
    pub fn wait_for_line(&self, needle: &str, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        let mut guard = self.lines.lines.lock().unwrap_or_else(|e| e.into_inner());
        loop {
            if guard.iter().any(|l| l.contains(needle)) {
                return true;
            }
            let now = Instant::now();
            if now >= deadline {
                return false;
            }
            guard = match self.lines.changed.wait_timeout(guard, deadline - now) {
                Ok((g, _)) => g,
                Err(e) => e.into_inner().0,
            };
        }
    }

    /// Waits until at least `n` lines satisfy `pred`, at most `timeout`; returns how many do.
    pub fn wait_for_lines(
        &self,
        pred: impl Fn(&str) -> bool,
        n: usize,
        timeout: Duration,
    ) -> usize {
        let deadline = Instant::now() + timeout;
        let mut guard = self.lines.lines.lock().unwrap_or_else(|e| e.into_inner());
        loop {
            let count = guard.iter().filter(|l| pred(l)).count();
            let now = Instant::now();
            if count >= n || now >= deadline {
                return count;
            }
            guard = match self.lines.changed.wait_timeout(guard, deadline - now) {
                Ok((g, _)) => g,
                Err(e) => e.into_inner().0,
            };
        }
    }

    /// The exit status if the child has exited (reaping it).
    pub fn try_status(&mut self) -> Option<ExitStatus> {
        if self.status.is_none() {
            self.status = self.child.try_wait().ok().flatten();
        }
        self.status
    }

    /// Sends `signal` (e.g. `libc::SIGTERM`) to the child.
    pub fn signal(&self, signal: i32) {
        if self.status.is_none() {
            signal_pid(self.child.id(), signal);
        }
    }

    /// Waits for the child to exit, at most `timeout`.
    pub fn wait_timeout(&mut self, timeout: Duration) -> Option<ExitStatus> {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(s) = self.try_status() {
                return Some(s);
            }
            if Instant::now() >= deadline {
                return None;
            }
            thread::sleep(Duration::from_millis(5));
        }
    }

    /// SIGTERM, wait up to `timeout`, then SIGKILL; returns how it exited.
    pub fn terminate(&mut self, timeout: Duration) -> ExitStatus {
        if let Some(s) = self.try_status() {
            return s;
        }
        self.signal(libc::SIGTERM);
        if let Some(s) = self.wait_timeout(timeout) {
            return s;
        }
        let _ = self.child.kill();
        let s = self.child.wait().unwrap_or_else(|_| killed_status());
        self.status = Some(s);
        s
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        self.terminate(Duration::from_secs(3));
    }
}

/// A clap value parser of `hop --pin CPU_A,CPU_B`: two CPUs, each in the documented range
/// (`node_runtime::ranges::tools::PIN`) and below this machine's CPU count.
pub fn cpu_pair(s: &str) -> Result<[usize; 2], String> {
    let range = &node_runtime::ranges::tools::PIN.range;
    let cpus = std::thread::available_parallelism().map_or(1, usize::from);
    let bad = || {
        format!(
            "{} (this machine has CPUs 0..={})",
            range.outside(&format!("'{s}'")),
            cpus - 1
        )
    };
    let cpu = |p: &str| {
        p.trim()
            .parse::<usize>()
            .ok()
            .filter(|&c| range.contains(c as f64) && c < cpus)
    };
    match s.split_once(',').map(|(a, b)| (cpu(a), cpu(b))) {
        Some((Some(a), Some(b))) => Ok([a, b]),
        _ => Err(bad()),
    }
}

/// Pins the calling thread to `cpu` (`sched_setaffinity`, like `taskset -c`). Threads and
/// processes it starts afterwards inherit the affinity. Async-signal-safe (two raw syscalls,
/// no allocation), so [`pin_child`] runs it between fork and exec.
pub fn pin_to_cpu(cpu: usize) -> std::io::Result<()> {
    if cpu >= libc::CPU_SETSIZE as usize {
        return Err(std::io::Error::from_raw_os_error(libc::EINVAL));
    }
    #[allow(unsafe_code)]
    // SAFETY: `set` is a plain bit set on our stack, zero-initialised (a valid empty set),
    // `cpu` is below CPU_SETSIZE so CPU_SET stays inside it, and sched_setaffinity only
    // reads `size_of::<cpu_set_t>()` bytes of it.
    let rc = unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(cpu, &mut set);
        libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set)
    };
    if rc != 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}

/// Has `cmd`'s child pin itself to `cpu` before exec.
pub fn pin_child(cmd: &mut Command, cpu: usize) {
    use std::os::unix::process::CommandExt;
    #[allow(unsafe_code)]
    // SAFETY: the closure runs in the forked child before exec and only calls
    // `pin_to_cpu`, which is async-signal-safe and allocates nothing.
    unsafe {
        cmd.pre_exec(move || pin_to_cpu(cpu));
    }
}

/// Asks the kernel to send SIGTERM to the child when its parent thread dies.
fn terminate_with_parent(cmd: &mut Command) {
    use std::os::unix::process::CommandExt;
    let parent = std::process::id();
    #[allow(unsafe_code)]
    // SAFETY: the closure runs in the forked child before exec and calls only prctl(2) and
    // getppid(2), which are async-signal-safe; it allocates nothing.
    unsafe {
        cmd.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            // The parent died before prctl: no signal will come, so do not start at all.
            if u32::try_from(libc::getppid()).ok() != Some(parent) {
                return Err(std::io::Error::from_raw_os_error(libc::ESRCH));
            }
            Ok(())
        });
    }
}

/// A TCP port on 127.0.0.1 that was free a moment ago (bound to port 0, then released), for a
/// test's or a tool's own loopback link: parallel runs do not collide.
pub fn free_port() -> std::io::Result<u16> {
    let listener = std::net::TcpListener::bind(("127.0.0.1", 0))?;
    Ok(listener.local_addr()?.port())
}

/// Sends `signal` to `pid`.
pub fn signal_pid(pid: u32, signal: i32) {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return;
    };
    #[allow(unsafe_code)]
    // SAFETY: kill(2) has no memory-safety preconditions; a stale pid at worst signals nothing.
    unsafe {
        libc::kill(pid, signal);
    }
}

fn killed_status() -> ExitStatus {
    use std::os::unix::process::ExitStatusExt;
    ExitStatus::from_raw(libc::SIGKILL)
}

/// A describable exit: "exit 0", "exit 3", "killed by signal 9".
pub fn describe(status: ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.code(), status.signal()) {
        (Some(c), _) => format!("exit {c}"),
        (None, Some(s)) => format!("killed by signal {s}"),
        _ => "unknown exit".into(),
    }
}

pub use node_runtime::unique_name;

/// CPU time (user + system, seconds) process `pid` has used so far, from `/proc/<pid>/stat`;
/// `None` when the process is gone or the file cannot be parsed.
pub fn cpu_seconds(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Fields after the parenthesised command name: state is field 3, utime 14, stime 15.
    let rest = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / clock_ticks_per_second())
}

fn clock_ticks_per_second() -> f64 {
    #[allow(unsafe_code)]
    // SAFETY: sysconf(3) only reads a configuration value.
    let ticks = unsafe { libc::sysconf(libc::_SC_CLK_TCK) };
    if ticks > 0 { ticks as f64 } else { 100.0 }
}

#[cfg(test)]
mod cpu_pair_tests {
    use super::cpu_pair;

    #[test]
    fn a_cpu_pair_is_two_cpus_of_this_machine_in_range() {
        assert_eq!(cpu_pair("0,0"), Ok([0, 0]));
        assert_eq!(cpu_pair(" 0 , 0 "), Ok([0, 0]));
        for bad in ["0", "0,1,2", "a,0", "-1,0", "0,5000", ""] {
            let e = cpu_pair(bad).unwrap_err();
            assert!(
                e.contains(&format!("'{bad}'")) && e.contains("[0, 1023]"),
                "{e}"
            );
        }
    }
}
