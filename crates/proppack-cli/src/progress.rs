//! Progress of a simulation on the terminal, and its interruption by Ctrl-C.
//!
//! The bar (indicatif: spheres placed, rate, ETA) goes to stderr and only when
//! stderr is a terminal, so pipes and logs stay clean. Ctrl-C during a
//! simulation sets a flag that the core's progress observer turns into a
//! `Break`: the simulation returns the spheres placed so far and the CLI
//! reports them. A second Ctrl-C, or one outside a simulation, exits at once
//! with status 130 as usual.

use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU8, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};

use crate::errors::EXIT_INTERRUPTED;

/// Not simulating: Ctrl-C exits at once.
const IDLE: u8 = 0;
/// Simulating: Ctrl-C asks the simulation to stop.
const RUNNING: u8 = 1;
/// A stop was asked for: another Ctrl-C exits at once.
const STOPPING: u8 = 2;

static STATE: AtomicU8 = AtomicU8::new(IDLE);

/// Installs the Ctrl-C handler (once per process).
pub fn install_interrupt_handler() {
    let installed = ctrlc::set_handler(|| {
        if STATE.compare_exchange(RUNNING, STOPPING, Ordering::SeqCst, Ordering::SeqCst).is_err() {
            std::process::exit(i32::from(EXIT_INTERRUPTED));
        }
    });
    if let Err(e) = installed {
        eprintln!("warning: Ctrl-C will end proppack without a summary ({e})");
    }
}

/// Whether Ctrl-C asked the running simulation to stop.
fn stop_requested() -> bool {
    STATE.load(Ordering::SeqCst) == STOPPING
}

/// Watches one simulation: draws the bar, and says when to stop.
pub struct Monitor {
    bar: ProgressBar,
    /// Behave as if Ctrl-C were pressed once this many spheres are placed
    /// (the hidden `--stop-after` flag, for tests).
    stop_after: Option<usize>,
}

impl Monitor {
    /// A monitor with a bar when `show_bar` and stderr is a terminal.
    pub fn new(show_bar: bool, stop_after: Option<usize>) -> Self {
        Self::with_template(
            show_bar,
            stop_after,
            "{spinner} {elapsed_precise} [{wide_bar}] {human_pos}/~{human_len} spheres, {rate}, ETA {eta}",
        )
    }

    /// A monitor of a flow run: steps against the step at which the
    /// residual's trend reaches the tolerance (the cap until there is a
    /// trend), and the residual.
    pub fn flow(show_bar: bool, stop_after: Option<usize>) -> Self {
        Self::with_template(
            show_bar,
            stop_after,
            "{spinner} {elapsed_precise} [{wide_bar}] step {human_pos}/~{human_len}, {msg}, {rate}, ETA {eta}",
        )
    }

    fn with_template(show_bar: bool, stop_after: Option<usize>, template: &str) -> Self {
        let bar = if show_bar && std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(template)
                .map_or_else(|_| ProgressStyle::default_bar(), |s| s.progress_chars("=> "))
                .with_key("rate", |state: &ProgressState, w: &mut dyn std::fmt::Write| {
                    // Writing to the bar's buffer cannot fail.
                    let _ = write!(w, "{:.0}/s", state.per_sec());
                });
            bar.set_style(style);
            bar.enable_steady_tick(Duration::from_millis(200));
            bar
        } else {
            ProgressBar::hidden()
        };
        STATE.store(RUNNING, Ordering::SeqCst);
        Self { bar, stop_after }
    }

    /// The core's progress observer.
    pub fn observe(&self, progress: proppack_core::Progress) -> ControlFlow<()> {
        self.bar.set_length(progress.estimated_total as u64);
        self.bar.set_position(progress.placed as u64);
        let test_stop = self.stop_after.is_some_and(|n| progress.placed >= n);
        if stop_requested() || test_stop { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    }

    /// The flow solver's observer (`stop_after` counts steps).
    pub fn observe_flow(&self, progress: proppack_flow::FlowProgress) -> ControlFlow<()> {
        let basis = if progress.expected_steps.is_some() { "" } else { ", the step cap until the residual falls" };
        self.bar.set_length(progress.expected_steps.unwrap_or(progress.max_steps) as u64);
        self.bar.set_position(progress.step as u64);
        self.bar
            .set_message(format!("residual {:.1e} (tolerance {:.0e}{basis})", progress.residual, progress.tolerance));
        let test_stop = self.stop_after.is_some_and(|n| progress.step >= n);
        if stop_requested() || test_stop { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    }

    /// Clears the bar; Ctrl-C exits at once from now on.
    pub fn finish(self) {
        self.bar.finish_and_clear();
        STATE.store(IDLE, Ordering::SeqCst);
    }
}
