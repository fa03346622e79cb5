//! How the jobs report to whoever runs them: the library never touches the terminal; the
//! command line implements [`RunObserver`] (a progress bar or a progress line, and the
//! messages on stderr), tests and other callers may pass [`NoObserver`].

/// One step of a run, for progress reports.
#[derive(Debug, Clone, Copy)]
pub struct ProgressEvent {
    pub step: u64,
    /// Time reached, s.
    pub t: f64,
    /// End time of the run, s.
    pub t_end: f64,
    /// The step just taken, s.
    pub dt: f64,
    /// The criterion that limited the step.
    pub limiter: &'static str,
    /// Id of the particle that limited it.
    pub limiting_particle: u32,
    /// Real particles.
    pub particles: usize,
}

/// Receives a job's reports. Shared by the runs of a sweep, which may run at the same time
/// on several threads. Every method does nothing by default.
pub trait RunObserver: Sync {
    /// A run of `case` to `t_end` (s) starts.
    fn started(&self, _case: &str, _t_end: f64) {}
    /// A step was taken.
    fn progress(&self, _event: &ProgressEvent) {}
    /// A line for the user (warnings, a sweep's runs starting and ending).
    fn message(&self, _text: &str) {}
    /// The run's time loop is over (before its outputs are written).
    fn finished(&self) {}
}

/// Reports nowhere.
pub struct NoObserver;

impl RunObserver for NoObserver {}
