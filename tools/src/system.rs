//! The three daemons as child processes of one namespace and iceoryx2 domain, or, split
//! ([`Split`]), as two domains joined by two bridges over Zenoh on loopback: the feed and
//! the planner in the planner's domain, the simulator in the robot's (the two-host set-up on
//! one machine).

use std::path::PathBuf;
use std::process::{Command, ExitStatus};
use std::time::{Duration, Instant};

use anyhow::{Result, bail};
use ipc_types::Profile;

use crate::proc::{Proc, bin, describe, pin_child};

/// How to start the system.
#[derive(Debug, Clone)]
pub struct SystemConfig {
    /// Scenario file given to every daemon.
    pub scenario: PathBuf,
    /// Service namespace.
    pub namespace: String,
    /// iceoryx2 prefix (domain); `None` = environment or iceoryx2's default.
    pub prefix: Option<String>,
    /// Seed of the feed's obstacle motion and the planner's optimizer.
    pub seed: u64,
    /// Planner time budget (ms).
    pub budget_ms: f64,
    /// The dynamic safety profile, passed to the planner and the simulator alike
    /// (`--profile`; not passed when it is the default, cautious).
    pub profile: Profile,
    /// `planner-daemon --closing-s` (s; 0: not passed, the daemon's default, off).
    pub closing_s: f64,
    /// Extra arguments per daemon: feed, planner, sim.
    pub extra: [Vec<String>; 3],
    /// Echo the children's output to our stderr.
    pub echo: bool,
    /// How long each daemon may take to say "ready".
    pub ready_timeout: Duration,
    /// Pin daemon `i` (feed, planner, sim) to one CPU (`sched_setaffinity` before exec).
    pub pin_cpu: [Option<usize>; 3],
    /// Start the daemons in a process group of their own, so a terminal's Ctrl-C reaches
    /// only the supervisor (which then stops them). (Every child of [`Proc::spawn`] also
    /// gets SIGTERM when the supervisor's spawning thread dies, so none outlives it.)
    pub detach: bool,
    /// Run split: the feed and the planner in [`Split::planner_prefix`], the simulator in
    /// `prefix` (the robot's domain, where observers look), a bridge in each.
    pub split: Option<Split>,
}

/// The two-domain set-up of [`SystemConfig::split`].
#[derive(Debug, Clone)]
pub struct Split {
    /// The iceoryx2 prefix of the feed, the planner and the planner-side bridge.
    pub planner_prefix: String,
    /// The loopback TCP port the planner-side bridge listens on.
    pub port: u16,
    /// Extra flags of each bridge: planner side, robot side.
    pub extra: [Vec<String>; 2],
}

/// Index of the planner-side bridge in [`System::procs`] (split only).
pub const PLANNER_BRIDGE: usize = 3;
/// Index of the robot-side bridge in [`System::procs`] (split only).
pub const ROBOT_BRIDGE: usize = 4;
/// What the planner side sends to the robot side.
pub const PLANNER_EXPORTS: &str = "obstacles,path";
/// What the robot side sends to the planner side.
pub const ROBOT_EXPORTS: &str = "robot_state,goal";

/// The name of process `index` of a system (0 feed, 1 planner, 2 sim, 3 and 4 bridges).
pub fn proc_name(index: usize) -> &'static str {
    match index {
        PLANNER_BRIDGE => "bridge-planner",
        ROBOT_BRIDGE => "bridge-robot",
        i => crate::proc::DAEMONS[i].0,
    }
}

impl SystemConfig {
    /// Defaults for `scenario` in `namespace`.
    pub fn new(scenario: PathBuf, namespace: &str) -> Self {
        Self {
            scenario,
            namespace: namespace.to_string(),
            prefix: None,
            seed: 0,
            budget_ms: 50.0,
            profile: Profile::Cautious,
            closing_s: 0.0,
            extra: Default::default(),
            echo: false,
            ready_timeout: Duration::from_secs(20),
            pin_cpu: [None; 3],
            detach: false,
            split: None,
        }
    }

    /// How many processes the system has: 3, or 5 split.
    pub fn procs(&self) -> usize {
        if self.split.is_some() { 5 } else { 3 }
    }

    /// The iceoryx2 prefix of process `index` (split: the planner's for the feed, the
    /// planner and the planner-side bridge).
    pub fn prefix_of(&self, index: usize) -> Option<&str> {
        match (&self.split, index) {
            (Some(s), 0 | 1 | PLANNER_BRIDGE) => Some(&s.planner_prefix),
            _ => self.prefix.as_deref(),
        }
    }

    /// The command line of a bridge (split only): `PLANNER_BRIDGE` or `ROBOT_BRIDGE`.
    fn bridge_command(&self, split: &Split, index: usize) -> Command {
        let mut cmd = Command::new(bin("bridge"));
        cmd.args(["--namespace", &self.namespace]);
        if let Some(p) = self.prefix_of(index) {
            cmd.args(["--iox-prefix", p]);
        }
        let endpoint = format!("tcp/127.0.0.1:{}", split.port);
        let (link, export, import) = if index == PLANNER_BRIDGE {
            ("--listen", PLANNER_EXPORTS, ROBOT_EXPORTS)
        } else {
            ("--connect", ROBOT_EXPORTS, PLANNER_EXPORTS)
        };
        cmd.args([link, &endpoint, "--export", export, "--import", import]);
        cmd.args(&split.extra[index - PLANNER_BRIDGE]);
        if self.detach {
            std::os::unix::process::CommandExt::process_group(&mut cmd, 0);
        }
        cmd
    }

    /// `--profile NAME` unless the profile is the default.
    fn profile_args(&self, cmd: &mut Command) {
        if self.profile != Profile::default() {
            cmd.args(["--profile", self.profile.name()]);
        }
    }

    /// The command line of process `index` (0 feed, 1 planner, 2 sim; split: 3 the
    /// planner-side bridge, 4 the robot-side bridge).
    pub fn command(&self, index: usize) -> Command {
        if let Some(split) = &self.split
            && index >= PLANNER_BRIDGE
        {
            return self.bridge_command(split, index);
        }
        let name = crate::proc::DAEMONS[index].0;
        let mut cmd = Command::new(bin(name));
        cmd.arg("--scenario")
            .arg(&self.scenario)
            .args(["--namespace", &self.namespace]);
        if let Some(p) = self.prefix_of(index) {
            cmd.args(["--iox-prefix", p]);
        }
        match index {
            0 => {
                cmd.args(["--seed", &self.seed.to_string()]);
            }
            1 => {
                cmd.args(["--seed", &self.seed.to_string()]);
                cmd.args(["--budget-ms", &self.budget_ms.to_string()]);
                self.profile_args(&mut cmd);
                if self.closing_s > 0.0 {
                    cmd.args(["--closing-s", &self.closing_s.to_string()]);
                }
            }
            _ => self.profile_args(&mut cmd),
        }
        cmd.args(&self.extra[index]);
        if self.detach {
            std::os::unix::process::CommandExt::process_group(&mut cmd, 0);
        }
        if let Some(cpu) = self.pin_cpu[index] {
            pin_child(&mut cmd, cpu);
        }
        cmd
    }
}

/// The running daemons; dropping it terminates and reaps them.
pub struct System {
    /// feed, planner, sim (split: then the planner-side and the robot-side bridge).
    pub procs: Vec<Proc>,
    cfg: SystemConfig,
}

impl System {
    /// Starts the feed, the planner and the simulator (split: and the two bridges), and waits
    /// until each said "ready".
    pub fn start(cfg: &SystemConfig) -> Result<System> {
        let mut sys = System {
            procs: Vec::with_capacity(cfg.procs()),
            cfg: cfg.clone(),
        };
        for i in 0..cfg.procs() {
            sys.spawn(i)?;
        }
        Ok(sys)
    }

    /// (Re)starts process `index` and waits for its "ready" line.
    pub fn spawn(&mut self, index: usize) -> Result<()> {
        let name = proc_name(index);
        let proc = Proc::spawn(name, self.cfg.command(index), self.cfg.echo)?;
        let deadline = Instant::now() + self.cfg.ready_timeout;
        let proc = if index < self.procs.len() {
            self.procs[index] = proc;
            &mut self.procs[index]
        } else {
            self.procs.push(proc);
            self.procs.last_mut().expect("just pushed")
        };
        while Instant::now() < deadline {
            if proc.wait_for_line("ready", Duration::from_millis(50)) {
                return Ok(());
            }
            if let Some(s) = proc.try_status() {
                let out = proc.output();
                let last = out.last().cloned().unwrap_or_default();
                bail!("{name} exited at start-up ({}): {last}", describe(s));
            }
        }
        bail!(
            "{name} did not say ready within {:?}",
            self.cfg.ready_timeout
        )
    }

    /// The first daemon that has exited, with how.
    pub fn exited(&mut self) -> Option<(String, ExitStatus)> {
        self.procs
            .iter_mut()
            .find_map(|p| p.try_status().map(|s| (p.name().to_string(), s)))
    }

    /// SIGTERM to all, reap each within `timeout`: (name, exit status).
    pub fn stop(&mut self, timeout: Duration) -> Vec<(String, ExitStatus)> {
        for p in &self.procs {
            p.signal(libc::SIGTERM);
        }
        self.procs
            .iter_mut()
            .map(|p| (p.name().to_string(), p.terminate(timeout)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pinned_detached_child_runs_on_one_cpu_in_its_own_group() {
        let mut cmd = Command::new("sh");
        cmd.args([
            "-c",
            "grep Cpus_allowed_list /proc/$$/status; echo $$ $(cut -d' ' -f5 /proc/$$/stat)",
        ]);
        std::os::unix::process::CommandExt::process_group(&mut cmd, 0);
        pin_child(&mut cmd, 0);
        let out = cmd.output().expect("run sh");
        let text = String::from_utf8_lossy(&out.stdout);
        let mut lines = text.lines();
        assert_eq!(
            lines.next().map(|l| l.split_whitespace().last()),
            Some(Some("0")),
            "{text}"
        );
        let ids: Vec<&str> = lines.next().unwrap_or("").split(' ').collect();
        assert_eq!(ids.len(), 2, "{text}");
        assert_eq!(
            ids[0], ids[1],
            "pid should lead its own process group: {text}"
        );
    }

    #[test]
    fn split_puts_feed_and_planner_beside_one_bridge_and_the_sim_beside_the_other() {
        let mut cfg = SystemConfig::new(PathBuf::from("s.toml"), "ns");
        cfg.prefix = Some("robot_".into());
        cfg.split = Some(Split {
            planner_prefix: "planner_".into(),
            port: 7000,
            extra: Default::default(),
        });
        assert_eq!(cfg.procs(), 5);
        let args = |i: usize| -> Vec<String> {
            cfg.command(i)
                .get_args()
                .map(|a| a.to_string_lossy().into_owned())
                .collect()
        };
        let has = |i: usize, pair: [&str; 2]| args(i).windows(2).any(|w| w == pair);
        for i in [0, 1, PLANNER_BRIDGE] {
            assert!(has(i, ["--iox-prefix", "planner_"]), "{:?}", args(i));
        }
        for i in [2, ROBOT_BRIDGE] {
            assert!(has(i, ["--iox-prefix", "robot_"]), "{:?}", args(i));
        }
        assert!(has(PLANNER_BRIDGE, ["--listen", "tcp/127.0.0.1:7000"]));
        assert!(has(PLANNER_BRIDGE, ["--export", PLANNER_EXPORTS]));
        assert!(has(PLANNER_BRIDGE, ["--import", ROBOT_EXPORTS]));
        assert!(has(ROBOT_BRIDGE, ["--connect", "tcp/127.0.0.1:7000"]));
        assert!(has(ROBOT_BRIDGE, ["--export", ROBOT_EXPORTS]));
        assert!(has(ROBOT_BRIDGE, ["--import", PLANNER_EXPORTS]));
        assert_eq!(proc_name(ROBOT_BRIDGE), "bridge-robot");
    }

    #[test]
    fn commands_carry_the_common_flags() {
        let mut cfg = SystemConfig::new(PathBuf::from("s.toml"), "ns");
        cfg.prefix = Some("pfx_".into());
        cfg.budget_ms = 20.0;
        cfg.extra[0] = vec!["--period-ms".into(), "50".into()];
        let args_of = |cfg: &SystemConfig, i: usize| -> Vec<String> {
            cfg.command(i)
                .get_args()
                .map(|a| a.to_string_lossy().into_owned())
                .collect()
        };
        let args = |i: usize| args_of(&cfg, i);
        let feed = args(0);
        assert!(
            feed.windows(2).any(|w| w == ["--period-ms", "50"]),
            "{feed:?}"
        );
        assert!(feed.windows(2).any(|w| w == ["--iox-prefix", "pfx_"]));
        let planner = args(1);
        assert!(
            planner.windows(2).any(|w| w == ["--budget-ms", "20"]),
            "{planner:?}"
        );
        assert!(!args(2).iter().any(|a| a == "--budget-ms"));
        for i in 0..3 {
            let a = args(i);
            assert!(
                !a.iter().any(|a| a == "--profile" || a == "--closing-s"),
                "the default profile passes none of its flags: {a:?}"
            );
        }
        cfg.profile = Profile::Lean;
        cfg.closing_s = 0.3;
        let args = |i: usize| args_of(&cfg, i);
        for both in [1, 2] {
            assert!(
                args(both).windows(2).any(|w| w == ["--profile", "lean"]),
                "both halves of the profile: {:?}",
                args(both)
            );
        }
        assert!(args(1).windows(2).any(|w| w == ["--closing-s", "0.3"]));
        assert!(!args(0).iter().any(|a| a == "--profile"));
        assert!(!args(2).iter().any(|a| a == "--closing-s"));
    }
}
