//! Ctrl-C while the GIL is released: the core's long loops ask a stop check between pieces of
//! work (`simulate_interruptible` and the like), and [`Signals`] answers it by running
//! Python's signal handlers every few milliseconds of work, from the main thread (the only
//! one whose handlers run); a `KeyboardInterrupt` they raise stops the run, which hands back
//! what it completed.

use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use pyo3::prelude::*;

/// How much work goes between two looks at the clock (link steps): a clock read costs as much
/// as a free link step or two.
const WORK_BETWEEN_CLOCK_READS: usize = 64;

/// How long the work goes on between two looks at the signals: Ctrl-C then stops a run within
/// a few milliseconds (plus at most one link step).
pub const SIGNAL_INTERVAL: Duration = Duration::from_millis(5);

thread_local! {
    static MAIN_THREAD: Cell<Option<bool>> = const { Cell::new(None) };
}

/// Whether this is the main Python thread (asked once per thread).
fn is_main_thread(py: Python<'_>) -> bool {
    MAIN_THREAD.with(|cached| {
        if let Some(main) = cached.get() {
            return main;
        }
        let main = (|| -> PyResult<bool> {
            let threading = py.import("threading")?;
            let current = threading.call_method0("current_thread")?;
            Ok(current.is(&threading.call_method0("main_thread")?))
        })()
        .unwrap_or(false);
        cached.set(Some(main));
        main
    })
}

/// The stop check of one run: made with the GIL held, asked without it.
pub struct Signals {
    main: bool,
    work: usize,
    last: Instant,
    /// What the signal handlers raised, if they did: the run stops.
    pub raised: Option<PyErr>,
}

impl Signals {
    pub fn new(py: Python<'_>) -> Self {
        Self {
            main: is_main_thread(py),
            work: 0,
            last: Instant::now(),
            raised: None,
        }
    }

    /// The stop check: `done` link steps since the last call. Runs the signal handlers (taking
    /// the GIL for a moment) once `SIGNAL_INTERVAL` has passed; true once one has raised.
    pub fn stop(&mut self, done: usize) -> bool {
        if self.raised.is_some() {
            return true;
        }
        if !self.main {
            return false;
        }
        self.work += done;
        if self.work < WORK_BETWEEN_CLOCK_READS {
            return false;
        }
        self.work = 0;
        if self.last.elapsed() < SIGNAL_INTERVAL {
            return false;
        }
        self.poll()
    }

    /// Runs the signal handlers now (main thread only); true if one raised.
    pub fn poll(&mut self) -> bool {
        if self.raised.is_some() {
            return true;
        }
        if !self.main {
            return false;
        }
        self.last = Instant::now();
        self.raised = Python::attach(|py| py.check_signals().err());
        self.raised.is_some()
    }

    /// Whether the caller is the main thread (whose signals can be seen).
    pub fn watches(&self) -> bool {
        self.main
    }
}

/// A stop flag shared by many workers (a batch's jobs), raised by the thread that watches the
/// signals.
pub fn flag_stop(flag: &AtomicBool) -> impl FnMut(usize) -> bool + '_ {
    move |_| flag.load(Ordering::Relaxed)
}
