//! The node side of the protocol, shared by `dem-node` and `gas-node`: the
//! binaries implement [`NodeBehaviour`] (their physics) and [`serve`] runs the
//! handshake, the step loop of the schedule in [`crate::protocol`], liveness
//! checks and failure reports. Only this file knows the node's call order.

mod cli;
pub use cli::{node_main, NodeCli, NodeCmd};

use crate::protocol::{Command, Failure, Handshake, Report, Role};
use crate::signals;
use crate::transport::{Endpoint, RunConfig, TransportError};
use std::time::{Duration, Instant};

/// What a node binary provides. Coarse hooks, called once per coupling step.
pub trait NodeBehaviour {
    /// Check the handshake against this node's reading of the case.
    fn accept(&mut self, hs: &Handshake) -> Result<(), String>;
    /// Names of the scalars returned by [`NodeBehaviour::advance`].
    fn monitor_names(&self) -> Vec<String>;
    /// Read the peer's fields of the step that this step consumes.
    fn read_fields(&mut self, data: &[f64]) -> Result<(), String>;
    /// Advance one coupling step, ending at `time`; returns the monitors.
    fn advance(&mut self, step: u64, time: f64) -> Result<Vec<f64>, String>;
    /// Write this node's outbound fields into the loaned buffer.
    fn write_fields(&mut self, out: &mut [f64]);
    /// Write a snapshot of the state (VTK) for coupling step `step`.
    fn snapshot(&mut self, step: u64, time: f64) -> Result<(), String>;
    /// Called after `Finish`: flush and close output.
    fn finish(&mut self) -> Result<(), String>;
}

/// Why a node stopped early; the binary maps it to an exit code.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    #[error("{0}")]
    Transport(#[from] TransportError),
    #[error("{role} failed at step {step}: {reason}")]
    Failed { role: Role, step: u64, reason: String },
    #[error("terminated by signal {0}")]
    Signal(i32),
}

/// Run a node until `Finish` or a failure. Failures of the node itself are
/// reported to the coupler before returning.
pub fn serve(role: Role, run: &RunConfig, n_cells: Option<usize>, coupled: bool, node: &mut dyn NodeBehaviour) -> Result<(), NodeError> {
    signals::install();
    let parent = signals::parent_pid();
    let mut alive = move |r: Role| -> bool {
        if signals::received().is_some() {
            return false;
        }
        // Only the coupler is watched here; the coupler watches the peer.
        r != Role::Coupler || signals::parent_pid() == parent
    };
    let ep = Endpoint::open(run, role, n_cells, coupled)?;
    ep.wait_connected(Duration::from_secs(30), &mut alive)?;
    let forever = Duration::from_secs(24 * 3600);

    let hs = match ep.recv_command(Duration::from_secs(60), &mut alive)? {
        Command::Handshake(hs) => hs,
        other => return Err(protocol(role, 0, format!("expected a handshake, got {other:?}"))),
    };
    if let Err(reason) = node.accept(&hs) {
        return Err(fail(&ep, role, 0, reason));
    }
    ep.send_report(&Report::Ready { role, monitors: node.monitor_names() })?;
    if coupled && role == Role::Dem {
        // The gas node's first step consumes the initial particle fields.
        ep.send_fields(0, 0.0, &mut |out| node.write_fields(out))?;
    }
    if hs.snapshot_every > 0 {
        node.snapshot(0, 0.0).map_err(|r| fail(&ep, role, 0, r))?;
    }
    loop {
        let cmd = match ep.recv_command(forever, &mut alive) {
            Ok(c) => c,
            Err(e) => return Err(signals::received().map(NodeError::Signal).unwrap_or(NodeError::Transport(e))),
        };
        match cmd {
            Command::Advance { step, time } => {
                let t0 = Instant::now();
                let mut exchange = Duration::ZERO;
                if coupled {
                    // The gas node consumes the DEM fields of the previous step,
                    // the DEM node the gas fields of this step.
                    let expect = if role == Role::Gas { step - 1 } else { step };
                    let mut read_err = None;
                    let tr = Instant::now();
                    ep.recv_fields(expect, Duration::from_secs_f64(60.0), &mut alive, &mut |_, _, data| {
                        read_err = node.read_fields(data).err();
                    })?;
                    exchange += tr.elapsed();
                    if let Some(reason) = read_err {
                        return Err(fail(&ep, role, step, reason));
                    }
                }
                let monitors = match node.advance(step, time) {
                    Ok(m) => m,
                    Err(reason) => return Err(fail(&ep, role, step, reason)),
                };
                if coupled {
                    let ts = Instant::now();
                    ep.send_fields(step, time, &mut |out| node.write_fields(out))?;
                    exchange += ts.elapsed();
                }
                let last = step == hs.steps;
                if (hs.snapshot_every > 0 && step % hs.snapshot_every == 0) || last {
                    node.snapshot(step, time).map_err(|r| fail(&ep, role, step, r))?;
                }
                let compute_s = (t0.elapsed() - exchange).as_secs_f64();
                ep.send_report(&Report::StepDone { step, time, compute_s, exchange_s: exchange.as_secs_f64(), monitors })?;
            }
            Command::Finish => {
                node.finish().map_err(|r| fail(&ep, role, hs.steps, r))?;
                ep.send_report(&Report::Finished)?;
                return Ok(());
            }
            Command::Handshake(_) => return Err(protocol(role, 0, "a second handshake".into())),
        }
    }
}

fn fail(ep: &Endpoint, role: Role, step: u64, reason: String) -> NodeError {
    // Best effort: the coupler may already be gone.
    let _ = ep.send_report(&Report::Failed(Failure { role, step, reason: reason.clone() }));
    NodeError::Failed { role, step, reason }
}

fn protocol(role: Role, step: u64, reason: String) -> NodeError {
    NodeError::Failed { role, step, reason: format!("protocol error: {reason}") }
}

/// Exit code for a node that stopped with `e`.
pub fn exit_code(e: &NodeError) -> i32 {
    match e {
        NodeError::Transport(_) => crate::exit::PEER_DIED,
        NodeError::Failed { .. } => crate::exit::DIVERGED_OR_VERIFICATION,
        NodeError::Signal(_) => crate::exit::PEER_DIED,
    }
}
