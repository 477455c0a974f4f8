//! Ctrl-C and SIGTERM during a recorded run: every open recording is closed (its buffered
//! series sent, the file's footer written) and given its name, so what was recorded up to
//! the interrupt opens in Rerun; then the process exits with status 130. Other output
//! files of the run are left unwritten, as on any failure.

use std::path::PathBuf;
use std::sync::Mutex;

use super::output::Recorder;

/// An open recording: an id, the recorder, and its file (partial name, final name).
type Open = (u64, Recorder, Option<(PathBuf, PathBuf)>);

static OPEN: Mutex<Vec<Open>> = Mutex::new(Vec::new());
static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Installs the handler (once, at start).
pub fn install() {
    if let Err(e) = ctrlc::set_handler(on_interrupt) {
        eprintln!("gaitlab: warning: no interrupt handler ({e}); an interrupted recording will lack its footer");
    }
}

/// Registers an open recording; its id for [`unwatch`].
pub fn watch(recorder: &Recorder, file: Option<(PathBuf, PathBuf)>) -> u64 {
    let id = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    OPEN.lock().unwrap_or_else(|p| p.into_inner()).push((id, recorder.clone(), file));
    id
}

/// The recording closed (or dropped) on the normal path.
pub fn unwatch(id: u64) {
    OPEN.lock().unwrap_or_else(|p| p.into_inner()).retain(|(i, _, _)| *i != id);
}

fn on_interrupt() {
    let open = std::mem::take(&mut *OPEN.lock().unwrap_or_else(|p| p.into_inner()));
    for (_, recorder, file) in open {
        let closed = recorder.close_now();
        if let Some((partial, target)) = file {
            match closed.map_err(|e| e.to_string()).and_then(|()| std::fs::rename(&partial, &target).map_err(|e| e.to_string())) {
                Ok(()) => eprintln!("gaitlab: interrupted; {} holds the run so far", target.display()),
                Err(e) => eprintln!("gaitlab: interrupted; {} could not be closed: {e}", target.display()),
            }
        }
    }
    std::process::exit(130);
}
