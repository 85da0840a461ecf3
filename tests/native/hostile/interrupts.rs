//! Interrupts: SIGINT (Ctrl-C), SIGTERM and SIGHUP during `run` remove the hidden temporary
//! outputs, leave the targets as they were and exit with 128 + the signal's number.

use std::process::{Command, Stdio};
use std::time::Instant;

use super::*;

/// The hidden temporary files of `dir` (`.NAME.XXXX.tmp`).
fn temporaries(dir: &Path) -> Vec<String> {
    names(dir).into_iter().filter(|n| n.starts_with('.') && n.ends_with(".tmp")).collect()
}

/// Starts a long run writing into `dir`, waits until its temporary CSV exists (the state: the
/// handlers are in place and the outputs are being written), sends `signal` and returns the exit
/// status and stderr.
fn interrupted(dir: &Path, signal: &str) -> (Option<i32>, String) {
    let csv = sentinel(dir, "out.csv");
    let summary = sentinel(dir, "out.json");
    let mut child =
        dp_sim_command(&["run", "--set", "t_end=100000", "--csv", &p(&csv), "--summary", &p(&summary)])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("dp-sim starts");
    let started = Instant::now();
    while temporaries(dir).len() < 2 {
        assert!(child.try_wait().expect("wait").is_none(), "the run ended before it was interrupted");
        assert!(started.elapsed() < HANG_GUARD, "no temporary file after {HANG_GUARD:?}");
        std::thread::sleep(Duration::from_millis(10));
    }
    let pid = child.id().to_string();
    let sent = Command::new("kill").args([&format!("-{signal}"), &pid]).status().expect("kill runs");
    assert!(sent.success(), "kill -{signal}");
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        assert!(started.elapsed() < HANG_GUARD, "still running after {signal}");
        std::thread::sleep(Duration::from_millis(10));
    };
    let mut stderr = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_string(&mut stderr);
    }
    assert_intact(&csv);
    assert_intact(&summary);
    assert_eq!(temporaries(dir), Vec::<String>::new(), "{signal}: temporary files left behind");
    (status.code(), stderr)
}

#[cfg(unix)]
#[test]
fn a_signal_removes_the_temporary_outputs_and_exits_with_128_plus_its_number() {
    for (signal, code) in [("TERM", 143), ("INT", 130), ("HUP", 129)] {
        let dir = tempfile::tempdir().expect("tmp");
        let (status, stderr) = interrupted(dir.path(), signal);
        assert_eq!(status, Some(code), "SIG{signal}: {stderr}");
        assert!(stderr.contains(&format!("interrupted by SIG{signal}")), "{stderr}");
        assert!(stderr.contains("temporary outputs were removed"), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}
