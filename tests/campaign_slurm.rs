//! The campaign's Slurm job-array script, for real (issue 13): the test
//! starts a single-node Slurm cluster of its own (munged on its own socket,
//! slurmctld and slurmd on free ports, state and spool in a temporary
//! directory — DESIGN.md's recipe), submits a small campaign as a 2-task
//! array with `configs/cluster/slurm-campaign.sbatch`, polls `squeue`,
//! reads the task states from `scontrol show job`; then resubmits task 1
//! alone (`--array=1`, as after a failed task: it must run shard 1/2, not
//! 1/1), submits `configs/cluster/slurm-merge.sbatch` with
//! `--dependency=afterok:` on it, and compares the merged outputs with the
//! unsharded run: `summary.json` identical apart from `throughput`,
//! `trials.jsonl` line for line. Teardown
//! cancels the job, waits for `squeue` to empty, then stops every daemon by
//! its own pid. Where Slurm or munge is not installed (or the test is not
//! root) it prints a loud SKIPPED line and passes; `.ci/run` installs them.
//!
//! Seen failing: with the script's old shard count (SLURM_ARRAY_TASK_COUNT)
//! the resubmitted task ran `--shard 1/1` and failed ("expected i/n with
//! 0 ≤ i < n").

mod campaign_common;
use campaign_common::{lines, repo, summary_without_throughput};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const TOOLS: [&str; 8] = ["munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "sinfo", "scancel"];

fn which(tool: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/sbin", "/usr/bin", "/sbin"].map(PathBuf::from))
        .map(|d| d.join(tool))
        .find(|p| p.is_file())
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}

fn output(cmd: &mut Command) -> Output {
    cmd.output().unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"))
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

/// The cluster: every daemon is stopped by its own pid when this drops.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    slurmctld: Option<Child>,
    slurmd: Option<Child>,
    munged_pid_file: PathBuf,
    job: Option<String>,
}

impl Cluster {
    fn tool(&self, name: &str) -> Command {
        let mut c = Command::new(which(name).unwrap());
        c.env("SLURM_CONF", &self.conf);
        c
    }

    fn start(dir: &Path) -> Cluster {
        let munge = dir.join("munge");
        std::fs::create_dir_all(&munge).unwrap();
        for d in [dir, &munge] {
            // munged insists on a socket path that everybody may traverse.
            output(Command::new("chmod").arg("755").arg(d));
        }
        output(Command::new("chown").args(["munge:munge"]).arg(&munge));
        let pid_file = munge.join("munged.pid");
        let socket = munge.join("munge.socket");
        // munged writes its pid only into a file that exists and is munge's.
        std::fs::write(&pid_file, "").unwrap();
        output(Command::new("chown").args(["munge:munge"]).arg(&pid_file));
        let o = output(
            Command::new(which("runuser").unwrap_or_else(|| PathBuf::from("/usr/sbin/runuser")))
                .args(["-u", "munge", "--"])
                .arg(which("munged").unwrap())
                .arg(format!("--socket={}", socket.display()))
                .arg(format!("--pid-file={}", pid_file.display()))
                .arg(format!("--log-file={}", munge.join("munged.log").display()))
                .arg(format!("--seed-file={}", munge.join("munged.seed").display())),
        );
        assert!(o.status.success(), "munged did not start: {}", String::from_utf8_lossy(&o.stderr));
        let host = stdout(&output(Command::new("hostname").arg("-s")));
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        let (ctld_port, d_port) = (free_port(), free_port());
        let conf = dir.join("slurm.conf");
        let d = dir.display();
        std::fs::create_dir_all(dir.join("state")).unwrap();
        std::fs::create_dir_all(dir.join("spool")).unwrap();
        std::fs::write(
            &conf,
            format!(
                "ClusterName=finepoint-test\nSlurmctldHost={host}\nSlurmUser=root\nSlurmdUser=root\n\
                 AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket={socket}\n\
                 SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n\
                 ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nMpiDefault=none\n\
                 AccountingStorageType=accounting_storage/none\nJobAcctGatherType=jobacct_gather/none\n\
                 JobCompType=jobcomp/none\nMailProg=/bin/true\nReturnToService=2\n\
                 StateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
                 SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
                 SlurmctldLogFile={d}/slurmctld.log\nSlurmdLogFile={d}/slurmd.log\n\
                 SlurmctldPort={ctld_port}\nSlurmdPort={d_port}\n\
                 NodeName={host} CPUs={cpus} RealMemory=1000 State=UNKNOWN\n\
                 PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
                socket = socket.display()
            ),
        )
        .unwrap();
        let mut cluster =
            Cluster { dir: dir.to_path_buf(), conf, slurmctld: None, slurmd: None, munged_pid_file: pid_file, job: None };
        let log = |name: &str| std::fs::File::create(dir.join(name)).unwrap();
        let daemon = |c: &Cluster, name: &str| {
            c.tool(name)
                .arg("-D")
                .stdout(Stdio::from(log(&format!("{name}.out"))))
                .stderr(Stdio::from(log(&format!("{name}.err"))))
                .spawn()
                .unwrap()
        };
        cluster.slurmctld = Some(daemon(&cluster, "slurmctld"));
        cluster.slurmd = Some(daemon(&cluster, "slurmd"));
        let t0 = Instant::now();
        loop {
            let state = stdout(&output(cluster.tool("sinfo").args(["-h", "-o", "%T"])));
            if state == "idle" {
                break;
            }
            assert!(t0.elapsed() < Duration::from_secs(60), "the node never became idle (sinfo: {state:?}); see {d}");
            std::thread::sleep(Duration::from_millis(250));
        }
        cluster
    }

    fn queue_empty(&self, job: &str) -> bool {
        stdout(&output(self.tool("squeue").args(["-h", "-j", job]))).is_empty()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        if let Some(job) = self.job.take() {
            output(self.tool("scancel").arg(&job));
            let t0 = Instant::now();
            while !self.queue_empty(&job) && t0.elapsed() < Duration::from_secs(60) {
                std::thread::sleep(Duration::from_millis(250));
            }
        }
        for child in [self.slurmd.take(), self.slurmctld.take()].into_iter().flatten() {
            let mut child = child;
            unsafe_free_kill(child.id());
            let _ = child.wait();
        }
        if let Some(pid) = std::fs::read_to_string(&self.munged_pid_file).ok().and_then(|s| s.trim().parse::<u32>().ok()) {
            unsafe_free_kill(pid);
        }
        eprintln!("slurm cluster in {} stopped", self.dir.display());
    }
}

/// SIGTERM to one pid, through kill(1): no unsafe code in the test.
fn unsafe_free_kill(pid: u32) {
    let _ = Command::new("kill").arg("-TERM").arg(pid.to_string()).status();
}

#[test]
fn a_two_task_slurm_array_merges_into_the_unsharded_run() {
    let missing: Vec<&str> = TOOLS.iter().copied().filter(|t| which(t).is_none()).collect();
    let root = stdout(&output(Command::new("id").arg("-u"))) == "0";
    if !missing.is_empty() || !root {
        eprintln!(
            "\n*** SKIPPED campaign_slurm: {} — install Debian's `slurm-wlm munge` and run as root (.ci/run does) ***\n",
            if root { format!("missing {missing:?}") } else { "not root".to_string() }
        );
        return;
    }
    let started = Instant::now();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let campaign = dir.join("slurm.toml");
    std::fs::write(
        &campaign,
        format!(
            "name = \"slurm\"\nscenario = \"{}\"\nseed = 11\ntrials_per_level = 2\nwarmup_s = 5.0\nmeasure_s = 20.0\n\
             [orbit]\n[spacecraft]\n[[sweep]]\nkey = \"telescope.noise.sigma_arcsec\"\nvalues = [0.2, 0.02]\n",
            repo("configs/lqr-baseline.toml").display()
        ),
    )
    .unwrap();
    let exe = env!("CARGO_BIN_EXE_finepoint");
    let whole = dir.join("whole");
    let o = output(Command::new(exe).args(["campaign"]).arg(&campaign).arg("--out").arg(&whole));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let mut cluster = Cluster::start(&dir.join("slurm"));
    let out = dir.join("array");
    let sbatch = |cluster: &Cluster, args: &[&str], script: &str, script_args: &[&Path]| {
        let o = output(
            cluster
                .tool("sbatch")
                .arg("--parsable")
                .args(args)
                .arg(format!("--chdir={}", dir.display()))
                .env("FINEPOINT", exe)
                .arg(repo(script))
                .args(script_args),
        );
        assert!(o.status.success(), "sbatch {script} failed: {}", String::from_utf8_lossy(&o.stderr));
        stdout(&o).split(';').next().unwrap().to_string()
    };
    // Wait for `job` to leave the queue; its tasks' states from scontrol.
    let finish = |cluster: &mut Cluster, job: String| -> Vec<String> {
        cluster.job = Some(job.clone());
        let t0 = Instant::now();
        while !cluster.queue_empty(&job) {
            assert!(t0.elapsed() < Duration::from_secs(600), "job {job} still queued after 600 s");
            std::thread::sleep(Duration::from_millis(500));
        }
        let show = stdout(&output(cluster.tool("scontrol").args(["show", "job", &job])));
        cluster.job = None;
        show.split_whitespace().filter_map(|w| w.strip_prefix("JobState=")).map(str::to_string).collect()
    };
    let array_log = format!("--output={}/slurm-%A_%a.out", dir.display());
    let script = "configs/cluster/slurm-campaign.sbatch";
    let job = sbatch(&cluster, &["--array=0-1", &array_log], script, &[&campaign, &out]);
    let logs = |job: &str, tasks: &[u32]| -> String {
        tasks.iter().map(|i| std::fs::read_to_string(dir.join(format!("slurm-{job}_{i}.out"))).unwrap_or_default()).collect()
    };
    let states = finish(&mut cluster, job.clone());
    assert_eq!(states, ["COMPLETED", "COMPLETED"], "array tasks:\n{}", logs(&job, &[0, 1]));

    // Task 1 "failed": its outputs are gone, and it is resubmitted alone
    // (`--array=1`, a 1-task array). It must run shard 1/2 again, not 1/1.
    let first_shard_1 = lines(&out.join("shard-1"));
    std::fs::remove_dir_all(out.join("shard-1")).unwrap();
    let again = sbatch(&cluster, &["--array=1", &array_log], script, &[&campaign, &out]);
    let states = finish(&mut cluster, again.clone());
    assert_eq!(states, ["COMPLETED"], "the resubmitted task 1:\n{}", logs(&again, &[1]));
    assert_eq!(lines(&out.join("shard-1")), first_shard_1, "the resubmitted task ran another shard");

    // The merge job, after the array (the resubmission) succeeded.
    let merge_log = format!("--output={}/slurm-merge-%j.out", dir.display());
    let dependency = format!("--dependency=afterok:{again}");
    let merge = sbatch(&cluster, &[&dependency, &merge_log], "configs/cluster/slurm-merge.sbatch", &[&out]);
    let states = finish(&mut cluster, merge.clone());
    let merge_out = std::fs::read_to_string(dir.join(format!("slurm-merge-{merge}.out"))).unwrap_or_default();
    assert_eq!(states, ["COMPLETED"], "the merge job:\n{merge_out}");
    assert!(merge_out.contains("merged from 2 shards"), "{merge_out}");

    let merged = out.join("merged");
    assert_eq!(lines(&merged), lines(&whole), "the Slurm array's merged trials differ from the unsharded run");
    assert_eq!(lines(&whole).len(), 4);
    assert_eq!(summary_without_throughput(&merged), summary_without_throughput(&whole));
    drop(cluster);
    eprintln!("campaign_slurm: cluster, 2-task array, merge and teardown in {:.1} s", started.elapsed().as_secs_f64());
}
