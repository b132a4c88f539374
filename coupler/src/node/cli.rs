//! The command line shared by the node binaries, and their `main`: the
//! kernel's parent-death signal, argument parsing and exit codes, so that each
//! node binary only supplies its `serve` function.

use crate::{exit, signals};
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(version, about = "Augur node (started by `coupler run`)")]
pub struct NodeCli {
    #[command(subcommand)]
    pub cmd: NodeCmd,
}

#[derive(Subcommand)]
pub enum NodeCmd {
    /// Serve one coupled run as this node (the coupler passes these arguments).
    Run {
        #[arg(long)]
        case: PathBuf,
        #[arg(long)]
        run_id: String,
        #[arg(long)]
        out: PathBuf,
    },
}

/// Run a node binary: parse `run --case … --run-id … --out …`, call `serve`,
/// exit with the documented code. A case or usage error exits 2; a failure
/// reported through the protocol maps by [`super::exit_code`].
pub fn node_main(name: &'static str, serve: impl FnOnce(&Path, &str, PathBuf) -> anyhow::Result<()>) -> ! {
    signals::die_with_parent();
    let matches = match NodeCli::command().name(name).try_get_matches() {
        Ok(m) => m,
        Err(e) => {
            let _ = e.print();
            std::process::exit(if e.use_stderr() { exit::USAGE } else { exit::OK });
        }
    };
    let cli = match NodeCli::from_arg_matches(&matches) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            std::process::exit(exit::USAGE);
        }
    };
    let NodeCmd::Run { case, run_id, out } = cli.cmd;
    let code = match serve(&case, &run_id, out) {
        Ok(()) => exit::OK,
        Err(e) => {
            eprintln!("{name}: error: {e:#}");
            match e.downcast_ref::<super::NodeError>() {
                Some(ne) => super::exit_code(ne),
                None => exit::USAGE,
            }
        }
    };
    std::process::exit(code);
}
