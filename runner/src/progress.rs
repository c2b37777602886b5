//! Progress of a run: an indicatif bar with ETA on a terminal, plain periodic log lines
//! otherwise (CI logs, `nohup`), nothing when quiet. Counted in samples, the unit of work.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

pub struct Progress {
    bar: Option<ProgressBar>,
    plain: bool,
    total_samples: u64,
    total_tasks: u64,
    samples: AtomicU64,
    tasks: AtomicU64,
    start: Instant,
    last_log: Mutex<Instant>,
    interval: Duration,
}

impl Progress {
    /// `tasks` realizations of `samples` samples in total.
    pub fn new(tasks: u64, samples: u64, quiet: bool) -> Self {
        let tty = std::io::stderr().is_terminal();
        let bar = (!quiet && tty).then(|| {
            let b = ProgressBar::new(samples.max(1));
            b.set_style(
                ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {percent:>3}% ETA {eta} {msg}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            b.set_message(format!("0/{tasks} realizations"));
            b
        });
        Self {
            bar,
            plain: !quiet && !tty,
            total_samples: samples.max(1),
            total_tasks: tasks,
            samples: AtomicU64::new(0),
            tasks: AtomicU64::new(0),
            start: Instant::now(),
            last_log: Mutex::new(Instant::now()),
            interval: Duration::from_secs(10),
        }
    }

    pub fn samples(&self, n: u64) {
        let done = self.samples.fetch_add(n, Ordering::Relaxed) + n;
        if let Some(b) = &self.bar {
            b.inc(n);
        } else if self.plain {
            let mut last = self.last_log.lock().unwrap_or_else(|e| e.into_inner());
            if last.elapsed() >= self.interval {
                *last = Instant::now();
                drop(last);
                self.log_line(done);
            }
        }
    }

    pub fn task_done(&self, message: &str) {
        let t = self.tasks.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(b) = &self.bar {
            b.set_message(format!("{t}/{} realizations", self.total_tasks));
            if !message.is_empty() {
                b.println(message);
            }
        } else if self.plain && !message.is_empty() {
            eprintln!("[runner] {t}/{} {message}", self.total_tasks);
        }
    }

    /// Prints a line without breaking the bar.
    pub fn println(&self, message: &str) {
        match &self.bar {
            Some(b) => b.println(message),
            None if self.plain => eprintln!("{message}"),
            None => {}
        }
    }

    fn log_line(&self, done: u64) {
        let frac = done as f64 / self.total_samples as f64;
        let elapsed = self.start.elapsed().as_secs_f64();
        let eta = if frac > 0.0 {
            elapsed * (1.0 - frac) / frac
        } else {
            f64::NAN
        };
        eprintln!(
            "[runner] {:.0}% of samples, {}/{} realizations, elapsed {}, ETA {}",
            100.0 * frac,
            self.tasks.load(Ordering::Relaxed),
            self.total_tasks,
            crate::format::format_seconds(elapsed),
            if eta.is_finite() {
                crate::format::format_seconds(eta)
            } else {
                "?".into()
            }
        );
    }

    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
