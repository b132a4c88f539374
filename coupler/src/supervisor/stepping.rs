//! The coupled step loop on the supervisor's side (the schedule itself is
//! documented once, in `crate::protocol`): handshake, then per coupling step
//! gas first, DEM second, each acknowledged before the other moves.

use super::children::Children;
use super::progress::Progress;
use super::report;
use super::{handshake, node_args, RunError};
use crate::case::Case;
use crate::output::CsvSeries;
use crate::protocol::{Command, Report, Role};
use crate::signals;
use crate::transport::{Endpoint, RunConfig, TransportError};
use crate::verify::Series;
use std::path::Path;
use std::time::{Duration, Instant};

/// Per-node accounting of one run.
#[derive(Debug, Default, Clone)]
pub struct Timing {
    pub compute_s: f64,
    pub exchange_s: f64,
}

pub fn drive(case: &Case, case_path: &Path, out: &Path, run: &RunConfig, show: bool) -> Result<serde_json::Value, RunError> {
    signals::install();
    let t_start = Instant::now();
    let coupled = case.gas.is_some();
    let roles: Vec<Role> = if coupled { vec![Role::Gas, Role::Dem] } else { vec![Role::Dem] };
    let n_cells = case.coupling.as_ref().map(|c| c.grid.n_cells());

    let mut kids = Children::default();
    let ep = Endpoint::open(run, Role::Coupler, n_cells, coupled).map_err(|source| RunError::Transport { role: Role::Coupler, step: 0, source })?;
    let args = node_args(case_path, &run.run_id, out);
    for &r in &roles {
        kids.spawn(r, &args, out).map_err(|source| RunError::Spawn { role: r, source })?;
        tracing::info!(node = %r, pid = kids.pid(r), "started");
    }
    // Who is who, for a person debugging the run and for the fault tests.
    let pids: serde_json::Map<String, serde_json::Value> = roles.iter().map(|&r| (r.name().to_string(), serde_json::json!(kids.pid(r)))).collect();
    let info = serde_json::json!({ "run_id": run.run_id, "coupler_pid": std::process::id(), "nodes": pids });
    crate::output::write_summary_json(&out.join("run.json"), &info).map_err(|e| RunError::Other(e.to_string()))?;
    let failed = |kids: &mut Children, role: Role, step: u64, e: TransportError| -> RunError {
        if let Some(sig) = signals::received() {
            return RunError::Interrupted(sig);
        }
        // A transport error is nearly always a dead peer: say which and how.
        std::thread::sleep(Duration::from_millis(20));
        if let Some((r, how)) = kids.first_dead() {
            return RunError::PeerDied { role: r, step, how, log: log_of(kids, r) };
        }
        RunError::Transport { role, step, source: e }
    };

    let connect = Duration::from_secs(30);
    ep.wait_connected(connect, &mut |r| alive(&mut kids, r)).map_err(|e| failed(&mut kids, Role::Coupler, 0, e))?;
    let hs = handshake(case, &run.run_id);
    let mut names = vec!["time".to_string()];
    for &r in &roles {
        ep.send_command(r, &Command::Handshake(hs.clone())).map_err(|e| failed(&mut kids, r, 0, e))?;
        match ep.recv_report(r, connect, &mut |x| alive(&mut kids, x)).map_err(|e| failed(&mut kids, r, 0, e))? {
            Report::Ready { monitors, .. } => names.extend(monitors.iter().map(|m| format!("{}.{m}", prefix(r)))),
            other => return Err(unexpected(&mut kids, r, 0, other)),
        }
    }
    names.push("gas.compute_s".into());
    names.push("dem.compute_s".into());
    let mut csv = CsvSeries::create(&out.join("series.csv"), &names).map_err(|e| RunError::Other(e.to_string()))?;
    let mut series = Series { names: names.clone(), rows: Vec::with_capacity(case.run.steps as usize) };

    let step_timeout = Duration::from_secs_f64(case.run.step_timeout);
    let progress = Progress::new(case.run.steps, case.run.end_time, show);
    let mut timing = [Timing::default(), Timing::default()]; // gas, dem
    let t_loop = Instant::now();
    for step in 1..=case.run.steps {
        let time = step as f64 * case.run.coupling_interval;
        let mut row = vec![time];
        let mut compute = [0.0; 2];
        for &r in &roles {
            ep.send_command(r, &Command::Advance { step, time }).map_err(|e| failed(&mut kids, r, step, e))?;
            match ep.recv_report(r, step_timeout, &mut |x| alive(&mut kids, x)).map_err(|e| failed(&mut kids, r, step, e))? {
                Report::StepDone { step: s, compute_s, exchange_s, monitors, .. } if s == step => {
                    let k = if r == Role::Gas { 0 } else { 1 };
                    timing[k].compute_s += compute_s;
                    timing[k].exchange_s += exchange_s;
                    compute[k] = compute_s;
                    row.extend_from_slice(&monitors);
                }
                other => return Err(unexpected(&mut kids, r, step, other)),
            }
        }
        row.extend_from_slice(&compute);
        csv.push(&row).map_err(|e| RunError::Other(e.to_string()))?;
        series.rows.push(row);
        progress.step(step, time);
        if let Some(sig) = signals::received() {
            return Err(RunError::Interrupted(sig));
        }
    }
    let loop_s = t_loop.elapsed().as_secs_f64();
    progress.finish();
    for &r in &roles {
        ep.send_command(r, &Command::Finish).map_err(|e| failed(&mut kids, r, case.run.steps, e))?;
        match ep.recv_report(r, connect, &mut |x| alive(&mut kids, x)).map_err(|e| failed(&mut kids, r, case.run.steps, e))? {
            Report::Finished => {}
            other => return Err(unexpected(&mut kids, r, case.run.steps, other)),
        }
    }
    csv.finish().map_err(|e| RunError::Other(e.to_string()))?;
    kids.wait_all(Duration::from_secs(5));
    drop(kids);
    drop(ep);
    let total_s = t_start.elapsed().as_secs_f64();
    report::finish(case, out, &series, &timing, loop_s, total_s)
}

fn alive(kids: &mut Children, r: Role) -> bool {
    signals::received().is_none() && (r == Role::Coupler || kids.alive(r))
}

fn prefix(r: Role) -> &'static str {
    match r {
        Role::Gas => "gas",
        Role::Dem => "dem",
        Role::Coupler => "coupler",
    }
}

fn log_of(kids: &Children, r: Role) -> String {
    kids.log_of(r).map(|p| p.display().to_string()).unwrap_or_default()
}

fn unexpected(kids: &mut Children, r: Role, step: u64, rep: Report) -> RunError {
    match rep {
        Report::Failed(f) => RunError::NodeFailed { role: f.role, step: f.step, reason: f.reason, log: log_of(kids, r) },
        other => RunError::Other(format!("{r} sent {other:?} at step {step}, which the schedule does not allow")),
    }
}
