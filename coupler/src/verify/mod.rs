//! Verification: each case kind compares the run's time series with the
//! closed-form references of [`references`] and yields named metrics.

pub mod references;
mod settling;
mod beds;

use crate::case::{Case, VerificationKind};
use crate::output::Metric;

/// The monitors of a run, one row per coupling step. Columns are `time`,
/// then `gas.<name>` and `dem.<name>` as the nodes declared them.
#[derive(Debug, Clone, Default)]
pub struct Series {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    pub fn column(&self, name: &str) -> Result<Vec<f64>, String> {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| format!("the run has no monitor `{name}` (it has {})", self.names.join(", ")))?;
        Ok(self.rows.iter().map(|r| r[i]).collect())
    }

    /// Mean of column `name` over rows with time in [t0, t1].
    pub fn mean_between(&self, name: &str, t0: f64, t1: f64) -> Result<f64, String> {
        let t = self.column("time")?;
        let v = self.column(name)?;
        let sel: Vec<f64> = t.iter().zip(&v).filter(|(ti, _)| **ti >= t0 - 1e-12 && **ti <= t1 + 1e-12).map(|(_, x)| *x).collect();
        if sel.is_empty() {
            return Err(format!("no samples of `{name}` between t = {t0} and {t1} s"));
        }
        Ok(sel.iter().sum::<f64>() / sel.len() as f64)
    }

    /// Linear interpolation of column `name` at time `t`.
    pub fn at(&self, name: &str, t: f64) -> Result<f64, String> {
        let ts = self.column("time")?;
        let v = self.column(name)?;
        let k = ts.iter().position(|&x| x >= t).ok_or_else(|| format!("the run ends before t = {t} s"))?;
        if k == 0 {
            return Ok(v[0]);
        }
        let s = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
        Ok(v[k - 1] + s * (v[k] - v[k - 1]))
    }
}

/// Outcome of a verification.
#[derive(Debug, Clone, Default)]
pub struct Verdict {
    /// Metrics with a reference; each is checked against `tolerance`.
    pub metrics: Vec<(String, Metric)>,
    /// Figures reported beside the metrics without a pass/fail (e.g. onset estimates).
    pub info: Vec<(String, f64)>,
    pub tolerance: f64,
}

impl Verdict {
    pub fn passed(&self) -> bool {
        self.metrics.iter().all(|(_, m)| m.relative_error() <= self.tolerance)
    }
    pub fn failures(&self) -> Vec<String> {
        self.metrics
            .iter()
            .filter(|(_, m)| !(m.relative_error() <= self.tolerance))
            .map(|(n, m)| format!("{n}: {:.6e} vs reference {:.6e} ({:.2} % > {:.2} %)", m.value, m.reference, 100.0 * m.relative_error(), 100.0 * self.tolerance))
            .collect()
    }
}

/// Evaluate the case's verification over the run's series.
pub fn evaluate(case: &Case, series: &Series) -> Result<Option<Verdict>, String> {
    let Some(v) = &case.verification else { return Ok(None) };
    let mut verdict = match v.kind {
        VerificationKind::SettlingSphere => settling::evaluate(case, series)?,
        VerificationKind::ErgunBed => beds::ergun(case, series)?,
        VerificationKind::FluidizedBed => beds::fluidized(case, series)?,
    };
    verdict.tolerance = v.tolerance;
    Ok(Some(verdict))
}

/// Gravity magnitude of the case.
pub(crate) fn g_of(case: &Case) -> f64 {
    case.run.gravity.iter().map(|c| c * c).sum::<f64>().sqrt()
}
