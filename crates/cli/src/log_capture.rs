//! usvg's warnings, caught per parse.
//!
//! usvg (and fontdb, which it loads fonts with) report what they skip
//! through the `log` crate: "No match for 'sans-serif' font-family.",
//! "'cat.png' is not a path to an image.", and so on. A library must not
//! print, and a batch parses many files at once, so each warning has to come
//! back with the file that caused it. `log` has one logger per process, so:
//!
//! * the first parse installs [`Collector`] as the process's logger (once;
//!   `log::set_logger` refuses a second logger) at level `Warn`;
//! * [`capture`] runs a closure with a collector switched on *for the
//!   calling thread* and returns what was logged on that thread meanwhile.
//!   usvg parses on the thread that calls it (strokex parses each file on a
//!   thread of its own, see [`crate::parse`]), so records of concurrent
//!   parses never mix;
//! * records logged on a thread with no capture running are dropped, as
//!   they would be with no logger at all.
//!
//! An application that installed a logger of its own before its first
//! strokex parse keeps it: `set_logger` fails, strokex then collects
//! nothing, usvg's warnings go to that logger as before, and
//! [`crate::Image::warnings`] holds only strokex's own (features not drawn,
//! unknown elements). [`installed`] tells which case holds.

use std::cell::RefCell;
use std::sync::OnceLock;

/// One record: level and message (`target` is the module that logged it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Record {
    pub level: log::Level,
    pub target: String,
    pub message: String,
}

thread_local! {
    /// The records of the capture running on this thread, if one is.
    static ACTIVE: RefCell<Option<Vec<Record>>> = const { RefCell::new(None) };
}

/// The process-wide logger strokex installs (see the module docs).
#[derive(Debug)]
struct Collector;

impl log::Log for Collector {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        if !self.enabled(record.metadata()) {
            return;
        }
        // `try_with`: a record logged while this thread's locals are being
        // destroyed is dropped rather than panicking.
        let _ = ACTIVE.try_with(|a| {
            if let Ok(mut a) = a.try_borrow_mut() {
                if let Some(records) = a.as_mut() {
                    records.push(Record {
                        level: record.level(),
                        target: record.target().to_string(),
                        message: record.args().to_string(),
                    });
                }
            }
        });
    }

    fn flush(&self) {}
}

static COLLECTOR: Collector = Collector;

/// Whether strokex's collector is the process's logger: installs it on the
/// first call. `false` when the application had installed its own.
pub fn installed() -> bool {
    static INSTALLED: OnceLock<bool> = OnceLock::new();
    *INSTALLED.get_or_init(|| {
        let ok = log::set_logger(&COLLECTOR).is_ok();
        if ok {
            log::set_max_level(log::LevelFilter::Warn);
        }
        ok
    })
}

/// Restores the thread's previous capture when a capture ends, also when
/// the closure panics.
struct Restore(Option<Option<Vec<Record>>>);

impl Drop for Restore {
    fn drop(&mut self) {
        if let Some(previous) = self.0.take() {
            let _ = ACTIVE.try_with(|a| *a.borrow_mut() = previous);
        }
    }
}

/// Runs `f` and returns its result with the warnings and errors logged on
/// this thread while it ran (in order). Captures nest: an inner capture's
/// records are its own.
pub(crate) fn capture<T>(f: impl FnOnce() -> T) -> (T, Vec<Record>) {
    installed();
    let previous = ACTIVE.with(|a| a.borrow_mut().replace(Vec::new()));
    let mut restore = Restore(Some(previous));
    let out = f();
    let records = ACTIVE.with(|a| a.borrow_mut().take()).unwrap_or_default();
    if let Some(previous) = restore.0.take() {
        ACTIVE.with(|a| *a.borrow_mut() = previous);
    }
    (out, records)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_come_back_per_thread_and_nest() {
        assert!(
            installed(),
            "another logger was installed in the test binary"
        );
        let ((), outer) = capture(|| {
            log::warn!("outer one");
            let ((), inner) = capture(|| log::warn!("inner"));
            assert_eq!(inner.len(), 1);
            assert_eq!(inner[0].message, "inner");
            // Another thread's records are not this capture's.
            std::thread::spawn(|| log::warn!("elsewhere"))
                .join()
                .unwrap();
            log::info!("below the level");
            log::error!("outer two");
        });
        let got: Vec<&str> = outer.iter().map(|r| r.message.as_str()).collect();
        assert_eq!(got, ["outer one", "outer two"]);
        assert_eq!(outer[1].level, log::Level::Error);
        // Nothing is collected outside a capture.
        log::warn!("dropped");
        let ((), none) = capture(|| ());
        assert!(none.is_empty());
    }

    #[test]
    fn a_panicking_closure_leaves_no_capture_running() {
        let r = std::panic::catch_unwind(|| capture(|| panic!("boom")));
        assert!(r.is_err());
        ACTIVE.with(|a| assert!(a.borrow().is_none()));
    }
}
