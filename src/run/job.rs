//! What an iterating job shows and listens to: its progress bar and Ctrl-C.

use indicatif::{ProgressBar, ProgressStyle};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A flag that the first Ctrl-C sets, so the job finishes its iteration and checkpoints; a
/// second Ctrl-C exits at once. A second handler cannot be installed (tests run several jobs
/// in one process): the first one's flag then stays the only one, and that is ignored.
pub fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    stop
}

/// A bar over `total` iterations starting at `first`, hidden when `show` is false.
pub fn iteration_bar(total: usize, first: usize, show: bool) -> ProgressBar {
    let bar = if show {
        ProgressBar::new(total as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{pos:>5}/{len} [{bar:25}] {msg} {elapsed} elapsed, ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar.set_position(first as u64);
    bar
}
