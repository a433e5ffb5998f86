//! The Slurm job array on a real one-node cluster (`deploy/slurm/local-cluster.sh`): the paper
//! suite submitted through `deploy/slurm/submit.sh` as shards, the summary job waited for by
//! polling its state, its table against the unsharded `nfnav bench`; then a run with one shard
//! made to fail, which must end with the summary job cancelled and the shard named, not hang;
//! then a shard requeued mid-run, which must resume its file and still merge exactly.
//!
//! It needs root and Slurm's and munge's Debian packages, which `.ci/run` installs
//! (`deploy/slurm/local-cluster.sh install`). Elsewhere it says why it is skipped, and under CI
//! (`CI` set) a missing cluster is a failure, so CI cannot skip it unnoticed.

mod support;

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Instant;

use support::{nfnav, repo};

/// Why this machine cannot run the cluster, if it cannot.
fn missing() -> Option<String> {
    // SAFETY: geteuid has no preconditions and cannot fail.
    if unsafe { libc::geteuid() } != 0 {
        return Some("Slurm's daemons need root".into());
    }
    let absent: Vec<&str> =
        ["/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/sbin/munged", "/usr/bin/sbatch"]
            .into_iter()
            .filter(|p| !Path::new(p).exists())
            .collect();
    (!absent.is_empty()).then(|| {
        format!("{} not installed (deploy/slurm/local-cluster.sh install installs them)", absent.join(", "))
    })
}

/// The cluster, brought down however the test ends.
struct Cluster {
    dir: tempfile::TempDir,
}

impl Cluster {
    fn up() -> Cluster {
        let dir = tempfile::tempdir().unwrap();
        let out = Command::new("bash")
            .arg(repo("deploy/slurm/local-cluster.sh"))
            .arg("up")
            .env("NFNAV_SLURM_DIR", dir.path())
            .output()
            .unwrap();
        let cluster = Cluster { dir };
        assert!(out.status.success(), "up: {}{}", text(&out.stdout), text(&out.stderr));
        cluster
    }

    fn conf(&self) -> PathBuf {
        self.dir.path().join("slurm.conf")
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new("bash")
            .arg(repo("deploy/slurm/local-cluster.sh"))
            .arg("down")
            .env("NFNAV_SLURM_DIR", self.dir.path())
            .status();
    }
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// `submit.sh` in `work` with WAIT=1, bounded by `timeout`, started.
fn submit_started(cluster: &Cluster, work: &Path, nfnav: &Path, shards: u32, results: &str) -> Child {
    Command::new("timeout")
        .args(["300", "bash"])
        .arg(repo("deploy/slurm/submit.sh"))
        .arg(repo("worlds/suites/paper.ron"))
        .current_dir(work)
        .env("SLURM_CONF", cluster.conf())
        .env("NFNAV", nfnav)
        .env("SHARDS", shards.to_string())
        .env("PARALLEL", "4")
        .env("CPUS_PER_TASK", "1")
        .env("RESULTS", results)
        .env("WAIT", "1")
        .env("WAIT_TIMEOUT", "240")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// How a submission ended: (success, stdout + stderr).
fn finished(child: Child) -> (bool, String) {
    let out = child.wait_with_output().unwrap();
    assert_ne!(out.status.code(), Some(124), "submit.sh hung: {}", text(&out.stdout));
    (out.status.success(), text(&out.stdout) + &text(&out.stderr))
}

fn submit(cluster: &Cluster, work: &Path, nfnav: &Path, shards: u32, results: &str) -> (bool, String) {
    finished(submit_started(cluster, work, nfnav, shards, results))
}

fn slurm(cluster: &Cluster, args: &[&str]) -> String {
    let out = Command::new(args[0]).args(&args[1..]).env("SLURM_CONF", cluster.conf()).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    text(&out.stdout)
}

/// A job's state as the controller tells it.
fn job_state(cluster: &Cluster, id: &str) -> String {
    slurm(cluster, &["scontrol", "show", "job", id, "-o"])
        .split_whitespace()
        .find_map(|f| f.strip_prefix("JobState="))
        .unwrap_or("")
        .to_string()
}

#[test]
fn a_slurm_array_merges_to_the_unsharded_run_and_reports_a_failed_shard() {
    if let Some(why) = missing() {
        assert!(std::env::var_os("CI").is_none(), "CI must run the Slurm test, but {why}");
        eprintln!("skipped: {why}");
        return;
    }
    let started = Instant::now();
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_nfnav"));
    let (ok, whole, err) = nfnav(&["bench", repo("worlds/suites/paper.ron").to_str().unwrap()], "");
    assert!(ok, "{err}");
    let unsharded = started.elapsed();

    let cluster = Cluster::up();
    let up = started.elapsed() - unsharded;
    let work = tempfile::tempdir().unwrap();

    // More shards asked for than the suite's six episodes: the array is capped at six.
    let (ok, said) = submit(&cluster, work.path(), &bin, 8, "results");
    assert!(ok, "{said}");
    assert!(said.contains("6 episodes: 6 shards instead of 8") && said.contains("COMPLETED"), "{said}");
    let summary = std::fs::read_to_string(work.path().join("results/summary.txt")).unwrap();
    assert_eq!(summary, whole, "the merged shards against the unsharded run");
    let shard_files = std::fs::read_dir(work.path().join("results"))
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().starts_with("shard_"))
        .count();
    assert_eq!(shard_files, 6);
    let merged = started.elapsed() - unsharded - up;

    // Shard 1 of 3 fails: the summary job is cancelled and the shard named, with its log.
    let failing = work.path().join("failing-nfnav");
    std::fs::write(
        &failing,
        format!(
            "#!/bin/sh\nif [ \"${{SLURM_ARRAY_TASK_ID:-}}\" = 1 ]; then echo 'shard made to fail' >&2; exit 3; fi\nexec '{}' \"$@\"\n",
            bin.display()
        ),
    )
    .unwrap();
    std::fs::set_permissions(&failing, std::fs::Permissions::from_mode(0o755)).unwrap();
    let (ok, said) = submit(&cluster, work.path(), &failing, 3, "results-failing");
    assert!(!ok, "a failed shard must fail the submission: {said}");
    let summary_id = said
        .split("summary job ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .expect("the summary job's id")
        .to_string();
    assert!(said.contains(&format!("summary job {summary_id} CANCELLED")), "{said}");
    assert!(
        said.contains("shard 1/3 FAILED (exit code 3:0)") && said.contains("shard made to fail"),
        "{said}"
    );
    assert!(!said.contains("shard 0/3") && !said.contains("shard 2/3"), "only the failed shard: {said}");
    assert_eq!(job_state(&cluster, &summary_id), "CANCELLED");
    assert!(!work.path().join("results-failing/summary.txt").exists());
    let failed = started.elapsed() - unsharded - up - merged;

    // Shard 0 of 2 requeued mid-run (as after a preemption): its second run resumes the file
    // and the summary is still the unsharded run's. Its first run is killed once it has written
    // a record and then held, so that the requeue always finds it running.
    let holding = work.path().join("holding-nfnav");
    std::fs::write(
        &holding,
        format!(
            "#!/bin/sh\nif [ \"${{SLURM_ARRAY_TASK_ID:-}}\" = 0 ] && [ \"${{SLURM_RESTART_COUNT:-0}}\" = 0 ]; then\n  '{bin}' \"$@\" &\n  while ! grep -q . results-requeued/shard_0.jsonl 2>/dev/null; do sleep 0.05; done\n  kill $!\n  exec sleep 600\nfi\nexec '{bin}' \"$@\"\n",
            bin = bin.display()
        ),
    )
    .unwrap();
    std::fs::set_permissions(&holding, std::fs::Permissions::from_mode(0o755)).unwrap();
    let child = submit_started(&cluster, work.path(), &holding, 2, "results-requeued");
    let file = work.path().join("results-requeued/shard_0.jsonl");
    let deadline = Instant::now() + std::time::Duration::from_secs(120);
    while std::fs::read_to_string(&file).map_or(0, |t| t.lines().count()) < 1 {
        assert!(Instant::now() < deadline, "shard 0 wrote nothing in 120 s");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let running = slurm(&cluster, &["squeue", "-h", "-t", "RUNNING", "-n", "nfnav-bench", "-o", "%i"]);
    let task =
        running.lines().find(|l| l.ends_with("_0")).expect("shard 0 is still running").trim().to_string();
    slurm(&cluster, &["scontrol", "requeue", &task]);
    // Slurm makes a requeued batch job eligible two minutes later; the test does not wait.
    while job_state(&cluster, &task) != "PENDING" {
        assert!(Instant::now() < deadline, "shard 0 was not requeued: {}", job_state(&cluster, &task));
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    slurm(&cluster, &["scontrol", "update", &format!("JobId={task}"), "StartTime=now"]);
    let (ok, said) = finished(child);
    assert!(ok, "{said}");
    let summary = std::fs::read_to_string(work.path().join("results-requeued/summary.txt")).unwrap();
    assert_eq!(summary, whole, "the requeued shard finished, not started over or doubled");
    let array = task.split('_').next().unwrap();
    let log = std::fs::read_to_string(work.path().join(format!("logs/nfnav-bench_{array}_0.out"))).unwrap();
    assert!(log.contains("recorded already, running the rest"), "the second run resumed: {log}");
    let requeued = started.elapsed() - unsharded - up - merged - failed;
    eprintln!(
        "slurm: unsharded bench {:.1} s, cluster up {:.1} s, 6 shards and summary {:.1} s, failing run {:.1} s, requeued run {:.1} s",
        unsharded.as_secs_f64(),
        up.as_secs_f64(),
        merged.as_secs_f64(),
        failed.as_secs_f64(),
        requeued.as_secs_f64()
    );
}
