//! SIGKILL of either node mid-run: the coupler exits non-zero within 2 s
//! naming the node, no process and no shared-memory file of the run remains,
//! and the next run starts cleanly.

use augur_tests::*;
use std::process::Stdio;
use std::time::{Duration, Instant};

fn kill_mid_run(victim: &str, delay: Duration) {
    let dir = tempfile::tempdir().unwrap();
    let case = case_variant("fluidized-bed", dir.path(), &[("end_time = 1.2", "end_time = 0.5"), ("snapshot_every = 100", "snapshot_every = 0")]);
    let out = dir.path().join("out");
    let child = coupler()
        .args(["run", case.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let coupler_pid = child.id() as i64;
    assert!(wait_for_file(&out.join("run.json"), Duration::from_secs(20), |s| s.contains(victim)), "run.json never appeared");
    let run = read_json(&out.join("run.json"));
    let run_id = run["run_id"].as_str().unwrap().to_string();
    let pids: Vec<i64> = run["nodes"].as_object().unwrap().values().map(|v| v.as_i64().unwrap()).collect();
    let pid = run["nodes"][victim].as_i64().unwrap();
    // Let the run reach the stepping loop before the kill.
    assert!(wait_for_file(&out.join(format!("{victim}.log")), Duration::from_secs(20), |s| !s.is_empty()));
    std::thread::sleep(delay);
    assert!(process_alive(pid), "{victim} ended before the kill");
    unsafe { libc::kill(pid as i32, libc::SIGKILL) };
    let t_kill = Instant::now();
    let r = wait_with_watchdog(child, Duration::from_secs(20));
    let took = t_kill.elapsed();
    println!("SIGKILL of {victim}: coupler exited with {} after {took:?}; message: {}", r.code(), r.stderr.lines().find(|l| l.contains("died")).unwrap_or(""));
    assert_eq!(r.code(), 4, "exit code for a dead peer; stderr:\n{}", r.stderr);
    assert!(took < Duration::from_secs(2), "coupler took {took:?} to notice");
    assert!(r.stderr.contains(&format!("{victim} died")), "message must name the node:\n{}", r.stderr);
    assert!(r.stderr.contains("signal 9"), "{}", r.stderr);
    std::thread::sleep(Duration::from_millis(200));
    assert!(!process_alive(coupler_pid));
    for p in pids {
        assert!(!process_alive(p), "process {p} of the run survived");
    }
    assert_eq!(shm_of_run(&run_id), Vec::<String>::new(), "shared memory of the run remains");

    // The next run starts cleanly.
    let case2 = case_variant(
        "settling-sphere",
        dir.path(),
        &[("end_time = 0.12", "end_time = 0.01"), ("[verification]\nkind = \"settling-sphere\"\ntolerance = 0.02\ncheck_times = [0.005, 0.01, 0.02]", "")],
    );
    let out2 = dir.path().join("out2");
    let r2 = run_with_watchdog(&["run", case2.to_str().unwrap(), "--out", out2.to_str().unwrap(), "--quiet"], Duration::from_secs(60));
    assert_eq!(r2.code(), 0, "{}", r2.stderr);
}

#[test]
fn sigkill_of_the_dem_node() {
    kill_mid_run("dem-node", Duration::from_millis(700));
}

#[test]
fn sigkill_of_the_gas_node() {
    kill_mid_run("gas-node", Duration::from_millis(900));
}
