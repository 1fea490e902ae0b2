//! A real single-node Slurm cluster for one test, on loopback only: `munged`, `slurmctld` and
//! `slurmd` from Debian's `munge` and `slurm-wlm`, each with its key, sockets, state, spool,
//! pid and log files in one temp folder, on two free 127.0.0.1 ports. [`Cluster::start`]
//! starts them and waits for the node to be idle; dropping the cluster stops them and removes
//! the folder. The client tools (`sbatch`, `sinfo`, `scontrol`) find the cluster through
//! `SLURM_CONF`, which [`Cluster::command`] sets.
//!
//! Nothing here listens on or sends to any address but 127.0.0.1: the controller and the node
//! are both named by that address, munge's origin is set to it, and the daemons are told not
//! to bind the wildcard address (`NoInAddrAny` for slurmd, `NoCtldInAddrAny` for slurmctld):
//! [`Cluster::listening_addresses`] shows what they listen on.
//!
//! Without Slurm, or when not run as root (the daemons run as root, `SlurmUser=root`), the
//! test fails and says what is missing.

#![allow(dead_code)] // each test file uses a different subset

use std::ffi::OsString;
use std::io::Read;
use std::net::TcpListener;
use std::os::unix::fs::OpenOptionsExt;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// How long a daemon may take to come up on a loaded machine before the test gives up.
const START_TIMEOUT: Duration = Duration::from_secs(90);

/// The programs the cluster needs, and the Debian package that has each.
const PROGRAMS: [(&str, &str); 7] = [
    ("munged", "munge"),
    ("slurmctld", "slurmctld (slurm-wlm)"),
    ("slurmd", "slurmd (slurm-wlm)"),
    ("sbatch", "slurm-client (slurm-wlm)"),
    ("sinfo", "slurm-client (slurm-wlm)"),
    ("scontrol", "slurm-client (slurm-wlm)"),
    ("scancel", "slurm-client (slurm-wlm)"),
];

/// `words` then `paths`, as arguments.
fn os_args(words: &[&str], paths: &[&Path]) -> Vec<OsString> {
    let mut v: Vec<OsString> = words.iter().map(OsString::from).collect();
    v.extend(paths.iter().map(|p| p.as_os_str().to_owned()));
    v
}

/// `name` on PATH, or in /usr/sbin and /usr/bin (a test's PATH may lack the sbin folders).
fn program(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/sbin", "/usr/bin", "/sbin", "/bin"].map(PathBuf::from))
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// Two distinct free TCP ports on 127.0.0.1 (the OS picks them, both held open together so
/// they differ; the listeners are closed again at once).
fn free_ports() -> [u16; 2] {
    let bind = || TcpListener::bind("127.0.0.1:0").expect("a free port on 127.0.0.1");
    let (a, b) = (bind(), bind());
    let port = |l: &TcpListener| l.local_addr().expect("a bound address").port();
    [port(&a), port(&b)]
}

/// The tail of a log file, for a failure message.
fn tail(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    let from = lines.len().saturating_sub(25);
    format!("--- {} ---\n{}", path.display(), lines[from..].join("\n"))
}

/// Stops a daemon: SIGTERM, then SIGKILL if it has not exited within a few seconds.
fn stop(child: &mut Child) {
    if let Ok(Some(_)) = child.try_wait() {
        return;
    }
    // SAFETY: kill(2) on the pid of a child this process started and has not reaped.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGTERM);
    }
    let deadline = Instant::now() + Duration::from_secs(10);
    while Instant::now() < deadline {
        if let Ok(Some(_)) = child.try_wait() {
            return;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let _ = child.kill();
    let _ = child.wait();
}

/// One array task's state, from `scontrol show job`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TaskState {
    pub task: u32,
    pub state: String,
    pub exit_code: String,
}

pub struct Cluster {
    dir: tempfile::TempDir,
    conf: PathBuf,
    munge_socket: PathBuf,
    /// slurmctld's and slurmd's ports.
    ports: [u16; 2],
    daemons: Vec<(String, Child)>,
}

impl Cluster {
    /// Starts munged, slurmctld and slurmd, and waits until the node is idle.
    pub fn start() -> Cluster {
        let missing: Vec<String> = PROGRAMS
            .iter()
            .filter(|(name, _)| program(name).is_none())
            .map(|(name, package)| format!("{name} (package {package})"))
            .collect();
        assert!(
            missing.is_empty(),
            "the Slurm test needs a single-node Slurm and munge, which are not installed \
             (missing: {}). Install them with `apt-get install -y slurm-wlm munge` (Debian, \
             Ubuntu); .ci/run does this when slurmctld is missing",
            missing.join(", ")
        );
        // SAFETY: geteuid(2) has no preconditions.
        let root = unsafe { libc::geteuid() } == 0;
        assert!(
            root,
            "the Slurm test runs slurmctld and slurmd as root (SlurmUser=root, as on CI): run \
             it as root"
        );
        let dir = tempfile::tempdir().expect("a temp folder");
        let d = dir.path().to_path_buf();
        let mut cluster = Cluster {
            conf: d.join("slurm.conf"),
            munge_socket: d.join("munge.socket"),
            ports: free_ports(),
            dir,
            daemons: Vec::new(),
        };
        cluster.start_munge();
        cluster.write_conf();
        let conf = cluster.conf.clone();
        cluster.spawn("slurmctld", os_args(&["-D", "-f"], &[&conf]));
        cluster.wait_for("slurmctld answering", |c| {
            c.command("scontrol")
                .arg("ping")
                .output()
                .is_ok_and(|o| o.status.success())
        });
        let mut slurmd = os_args(&["-D", "-f"], &[&conf]);
        slurmd.extend(["-N".into(), "localhost".into()]);
        cluster.spawn("slurmd", slurmd);
        cluster.wait_for("the node to be idle", |c| {
            c.command("sinfo")
                .args(["-h", "-N", "-o", "%T"])
                .output()
                .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
        });
        cluster
    }

    /// The folder holding the cluster's files (removed on drop).
    pub fn dir(&self) -> &Path {
        self.dir.path()
    }

    fn start_munge(&mut self) {
        let d = self.dir.path().to_path_buf();
        let key = d.join("munge.key");
        let mut bytes = [0u8; 1024];
        std::fs::File::open("/dev/urandom")
            .and_then(|mut f| f.read_exact(&mut bytes))
            .expect("random bytes for the munge key");
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .mode(0o600)
            .open(&key)
            .and_then(|mut f| std::io::Write::write_all(&mut f, &bytes))
            .expect("the munge key is written");
        let arg = |name: &str, p: &Path| format!("--{name}={}", p.display()).into();
        let args = vec![
            "--foreground".into(),
            "--force".into(),
            arg("socket", &self.munge_socket),
            arg("key-file", &key),
            arg("pid-file", &d.join("munged.pid")),
            arg("log-file", &d.join("munged.log")),
            arg("seed-file", &d.join("munged.seed")),
            // No look-up of this host's name: the credentials say 127.0.0.1.
            "--origin=127.0.0.1".into(),
        ];
        self.spawn("munged", args);
        self.wait_for("munged's socket", |c| c.munge_socket.exists());
    }

    fn write_conf(&self) {
        let d = self.dir.path();
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        let conf = format!(
            "ClusterName=seahelmtest\n\
             SlurmctldHost=localhost(127.0.0.1)\n\
             SlurmctldPort={ctld}\n\
             SlurmdPort={slurmd}\n\
             CommunicationParameters=NoInAddrAny,NoCtldInAddrAny\n\
             SlurmUser=root\n\
             SlurmdUser=root\n\
             AuthType=auth/munge\n\
             AuthInfo=socket={socket}\n\
             CredType=cred/munge\n\
             MpiDefault=none\n\
             ProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\n\
             SelectType=select/cons_tres\n\
             SelectTypeParameters=CR_CPU\n\
             SchedulerType=sched/backfill\n\
             ReturnToService=2\n\
             JobCompType=jobcomp/none\n\
             JobAcctGatherType=jobacct_gather/none\n\
             AccountingStorageType=accounting_storage/none\n\
             StateSaveLocation={d}/state\n\
             SlurmdSpoolDir={d}/spool\n\
             SlurmctldPidFile={d}/slurmctld.pid\n\
             SlurmdPidFile={d}/slurmd.pid\n\
             SlurmctldLogFile={d}/slurmctld.log\n\
             SlurmdLogFile={d}/slurmd.log\n\
             NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost CPUs={cpus} State=UNKNOWN\n\
             PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n",
            ctld = self.ports[0],
            slurmd = self.ports[1],
            socket = self.munge_socket.display(),
            d = d.display(),
        );
        std::fs::create_dir(d.join("state")).expect("state folder");
        std::fs::create_dir(d.join("spool")).expect("spool folder");
        std::fs::write(&self.conf, conf).expect("slurm.conf is written");
    }

    fn spawn(&mut self, name: &str, args: Vec<OsString>) {
        let exe = program(name).expect("checked in start");
        let log = |suffix: &str| {
            std::fs::File::create(self.dir.path().join(format!("{name}.{suffix}")))
                .map(Stdio::from)
                .expect("a log file")
        };
        let mut cmd = Command::new(exe);
        // A test process killed outright (no unwinding, no drop) takes its daemons with it.
        // SAFETY: prctl(2) is async-signal-safe and touches no memory of the parent.
        unsafe {
            cmd.pre_exec(|| {
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) == 0 {
                    Ok(())
                } else {
                    Err(std::io::Error::last_os_error())
                }
            });
        }
        let child = cmd
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .stdin(Stdio::null())
            .stdout(log("stdout"))
            .stderr(log("stderr"))
            .spawn()
            .unwrap_or_else(|e| panic!("{name} does not start: {e}"));
        self.daemons.push((name.to_string(), child));
    }

    /// Every daemon's log, for a failure message.
    pub fn logs(&self) -> String {
        let d = self.dir.path();
        let mut out = Vec::new();
        for (name, _) in &self.daemons {
            for suffix in ["log", "stdout", "stderr"] {
                let p = d.join(format!("{name}.{suffix}"));
                if p.is_file() {
                    out.push(tail(&p));
                }
            }
        }
        out.join("\n")
    }

    fn wait_for(&mut self, what: &str, ready: impl Fn(&Cluster) -> bool) {
        let deadline = Instant::now() + START_TIMEOUT;
        loop {
            if ready(self) {
                return;
            }
            let exited = self
                .daemons
                .iter_mut()
                .find_map(|(name, child)| Some((name.clone(), child.try_wait().ok()??)));
            if let Some((name, status)) = exited {
                panic!(
                    "{name} exited ({status}) while waiting for {what}\n{}",
                    self.logs()
                );
            }
            assert!(
                Instant::now() < deadline,
                "gave up waiting for {what} after {START_TIMEOUT:?}\n{}",
                self.logs()
            );
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    /// The local addresses of the TCP sockets listening on slurmctld's and slurmd's ports
    /// (from /proc/net/tcp and tcp6), e.g. `["127.0.0.1:40001", "127.0.0.1:40002"]`.
    pub fn listening_addresses(&self) -> Vec<String> {
        const LISTEN: &str = "0A";
        let mut found = Vec::new();
        for (table, v6) in [("/proc/net/tcp", false), ("/proc/net/tcp6", true)] {
            let text = std::fs::read_to_string(table).unwrap_or_default();
            for line in text.lines().skip(1) {
                let cols: Vec<&str> = line.split_whitespace().collect();
                let (Some(local), Some(state)) = (cols.get(1), cols.get(3)) else {
                    continue;
                };
                let Some((addr, port)) = local.split_once(':') else {
                    continue;
                };
                let Ok(port) = u16::from_str_radix(port, 16) else {
                    continue;
                };
                if *state != LISTEN || !self.ports.contains(&port) {
                    continue;
                }
                // The kernel prints each 32-bit word of the address in host (little-endian)
                // byte order.
                let bytes: Vec<u8> = (0..addr.len() / 8)
                    .flat_map(|w| {
                        let word = u32::from_str_radix(&addr[w * 8..w * 8 + 8], 16).unwrap_or(0);
                        word.to_le_bytes()
                    })
                    .collect();
                let ip = if v6 {
                    let a: [u8; 16] = bytes.try_into().unwrap_or([0; 16]);
                    std::net::IpAddr::from(a)
                } else {
                    let a: [u8; 4] = bytes.try_into().unwrap_or([0; 4]);
                    std::net::IpAddr::from(a)
                };
                found.push(std::net::SocketAddr::new(ip, port).to_string());
            }
        }
        found.sort();
        found
    }

    /// slurmctld's and slurmd's ports.
    pub fn ports(&self) -> [u16; 2] {
        self.ports
    }

    /// A Slurm client tool (`sbatch`, `scontrol`, …) pointed at this cluster.
    pub fn command(&self, name: &str) -> Command {
        let mut c = Command::new(program(name).unwrap_or_else(|| PathBuf::from(name)));
        c.env("SLURM_CONF", &self.conf);
        c
    }

    /// `sbatch --parsable --wait ARGS`: submits and returns once the job (every task of an
    /// array) has ended; the job id and sbatch's output. sbatch exits non-zero when a task
    /// failed.
    pub fn sbatch_wait(&self, args: &[&std::ffi::OsStr]) -> (u32, Output) {
        let out = self
            .command("sbatch")
            .args(["--parsable", "--wait"])
            .args(args)
            .output()
            .expect("sbatch runs");
        let stdout = String::from_utf8_lossy(&out.stdout);
        let id = stdout
            .lines()
            .next()
            .and_then(|l| l.split(';').next())
            .and_then(|id| id.trim().parse().ok())
            .unwrap_or_else(|| {
                panic!(
                    "sbatch printed no job id: {stdout}\n{}\n{}",
                    String::from_utf8_lossy(&out.stderr),
                    self.logs()
                )
            });
        (id, out)
    }

    /// The state and exit code of each task of array job `id`, by task index.
    pub fn array_tasks(&self, id: u32) -> Vec<TaskState> {
        let out = self
            .command("scontrol")
            .args(["-o", "show", "job", &id.to_string()])
            .output()
            .expect("scontrol runs");
        let text = String::from_utf8_lossy(&out.stdout);
        let field = |line: &str, key: &str| {
            line.split_whitespace()
                .find_map(|w| w.strip_prefix(key))
                .map(str::to_string)
        };
        let mut tasks: Vec<TaskState> = text
            .lines()
            .filter_map(|l| {
                Some(TaskState {
                    task: field(l, "ArrayTaskId=")?.parse().ok()?,
                    state: field(l, "JobState=")?,
                    exit_code: field(l, "ExitCode=")?,
                })
            })
            .collect();
        tasks.sort_by_key(|t| t.task);
        tasks
    }
}

impl Drop for Cluster {
    /// Stops the daemons, the node first and munge last (Slurm needs it to the end).
    fn drop(&mut self) {
        // Nothing of a failed test may keep running on the node.
        let _ = self
            .command("scancel")
            .arg("--partition=test")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
        while let Some((_, mut child)) = self.daemons.pop() {
            stop(&mut child);
        }
    }
}

/// `path`'s contents, or a panic naming it with the cluster's logs.
pub fn read(cluster: &Cluster, path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{} cannot be read: {e}\n{}", path.display(), cluster.logs()))
}
