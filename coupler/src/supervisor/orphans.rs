//! Shared memory of runs whose coupler died (SIGKILL, power cut) is cleaned
//! at the next start. Each run's iceoryx2 prefix is `augur_<run id>_` and its
//! run id starts with the coupler's pid (see [`super::new_run_id`]), so a
//! prefix whose coupler pid no longer exists belongs to nobody.

use crate::transport::{cleanup_run, RunConfig};
use std::collections::BTreeSet;

const SHM_DIR: &str = "/dev/shm";

/// Run ids found in /dev/shm whose coupler process is gone.
pub fn orphaned_runs() -> Vec<String> {
    let Ok(dir) = std::fs::read_dir(SHM_DIR) else { return Vec::new() };
    let mut ids = BTreeSet::new();
    for entry in dir.flatten() {
        let Ok(name) = entry.file_name().into_string() else { continue };
        let Some(rest) = name.strip_prefix("augur_") else { continue };
        let Some((id, _)) = rest.split_once('_') else { continue };
        let Some((pid, _)) = id.split_once('x') else { continue };
        let Ok(pid) = pid.parse::<u32>() else { continue };
        if !std::path::Path::new(&format!("/proc/{pid}")).exists() {
            ids.insert(id.to_string());
        }
    }
    ids.into_iter().collect()
}

/// Clean every orphaned run; returns how many runs were cleaned.
pub fn cleanup_orphans() -> usize {
    let ids = orphaned_runs();
    for id in &ids {
        tracing::info!(run = %id, "cleaning shared memory of a run whose coupler died");
        cleanup_run(&RunConfig::new(id.clone()));
    }
    ids.len()
}
