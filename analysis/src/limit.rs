//! A study's time limit: the deadline its stages run under, and what the limit left
//! undone. A study past its limit skips the stages still to come and stops the one under
//! way within a parallel task ([`crate::interrupt`]); it is a partial record, whole in
//! what it holds: every critical point (found first, always), the runs that started (a run
//! under way stops with [`Outcome::TimeLimit`]), and the stages finished.
//!
//! [`Outcome::TimeLimit`]: crate::Outcome::TimeLimit

use std::time::{Duration, Instant};

use crate::AnalysisError;

/// What a study's time limit left undone ([`crate::StudyOptions::time_limit`]).
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Study, StudyOptions};
/// // a limit already reached when the critical points are found: nothing else is done
/// let opts = StudyOptions { time_limit: Some(1e-9), map_grid: 16, ..StudyOptions::paper(7.5) };
/// let study = Study::run(&DhArm::paper(), &opts).unwrap();
/// assert_eq!(study.points.len(), 12);
/// let partial = study.partial.unwrap();
/// assert!(study.runs.is_empty() && study.map.is_none());
/// assert_eq!(partial.not_done[0], "tracking from 12 of the 12 starts: #0, #1, #2, #3, #4, #5, #6, #7, #8, #9, #10, #11");
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Partial {
    /// The limit, in seconds.
    pub time_limit: f64,
    /// What was not done, in words, in the order the study would have done it.
    pub not_done: Vec<String>,
}

/// The deadline of one study and what it skipped.
pub(crate) struct Deadline {
    limit: Option<(f64, Instant)>,
    not_done: Vec<String>,
}

impl Deadline {
    /// A deadline `limit` seconds from now; none without a limit.
    pub(crate) fn new(limit: Option<f64>) -> Self {
        Self {
            limit: limit.map(|s| (s, Instant::now() + Duration::from_secs_f64(s))),
            not_done: Vec::new(),
        }
    }

    /// Whether the limit has been reached.
    pub(crate) fn passed(&self) -> bool {
        self.limit.is_some_and(|(_, at)| Instant::now() >= at)
    }

    /// The time left (zero once passed); `None` without a limit.
    pub(crate) fn remaining(&self) -> Option<Duration> {
        self.limit
            .map(|(_, at)| at.saturating_duration_since(Instant::now()))
    }

    /// `what` was not done.
    pub(crate) fn skip(&mut self, what: impl Into<String>) {
        self.not_done.push(what.into());
    }

    /// `work` under the deadline: `Ok(None)`, with `what` recorded as not done, when the
    /// limit was reached before it or stopped it; the caller's flag still interrupts.
    pub(crate) fn stage<T>(
        &mut self,
        what: &str,
        work: impl FnOnce() -> Result<T, AnalysisError>,
    ) -> Result<Option<T>, AnalysisError> {
        if self.passed() {
            self.skip(what);
            return Ok(None);
        }
        match crate::interrupt::until(self.limit.map(|(_, at)| at), work) {
            Err(AnalysisError::Interrupted) if self.passed() && !crate::interrupt::raised() => {
                self.skip(what);
                Ok(None)
            }
            r => r.map(Some),
        }
    }

    /// `Some` when anything was skipped.
    pub(crate) fn partial(self) -> Option<Partial> {
        let (time_limit, _) = self.limit?;
        (!self.not_done.is_empty()).then_some(Partial {
            time_limit,
            not_done: self.not_done,
        })
    }
}
