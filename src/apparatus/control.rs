//! What a host may limit a call of [`super::Run::advance`] with.

use crate::{Error, Result};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Limits a host puts on each call of [`super::Run::advance`]: a flag it may raise from
/// another thread, and budgets of wall time and steps. A call that hits one is refused with
/// [`Error::Cancelled`] and leaves the run as it was before the call, like any refused call;
/// advance in shorter calls to keep the progress of a long run.
#[derive(Debug, Clone, Default)]
pub struct RunControl {
    /// Raised by the host to cancel the call running now (or, if none is, the next one). It
    /// is lowered again when a call returns cancelled.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Most wall-clock time one call may take.
    pub max_wall_time: Option<Duration>,
    /// Most solver steps one call may take.
    pub max_steps: Option<u64>,
    /// Asked at every measurement (each sampling interval of simulated time) whether the
    /// host wants the call to return early (FMI 3's intermediate update); true stops it.
    pub poll: Option<EarlyReturnPoll>,
}

/// A host's early-return request, asked with the simulated time reached.
#[derive(Clone)]
pub struct EarlyReturnPoll(pub Arc<dyn Fn(f64) -> bool + Send + Sync>);

impl std::fmt::Debug for EarlyReturnPoll {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("EarlyReturnPoll")
    }
}

impl RunControl {
    /// Whether a call that started at `start` and has taken `steps` steps may take another;
    /// the reason it may not otherwise.
    pub(crate) fn check(&self, start: Instant, steps: u64) -> Result<()> {
        if let Some(flag) = &self.cancel
            && flag.swap(false, Ordering::AcqRel)
        {
            return Err(Error::Cancelled("cancelled by the host".into()));
        }
        if let Some(max) = self.max_steps
            && steps >= max
        {
            return Err(Error::Cancelled(format!("the step budget of {max} steps ran out")));
        }
        if let Some(max) = self.max_wall_time
            && start.elapsed() >= max
        {
            return Err(Error::Cancelled(format!(
                "the wall-time budget of {:.3} s ran out",
                max.as_secs_f64()
            )));
        }
        Ok(())
    }

    /// Whether the host asks the call to return early at `time`.
    pub(crate) fn wants_early_return(&self, time: f64) -> bool {
        self.poll.as_ref().is_some_and(|poll| (poll.0)(time))
    }
}
