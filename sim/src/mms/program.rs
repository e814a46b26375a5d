//! The mouse program: a child process that writes commands on its standard
//! output and reads replies on its standard input; its standard error is
//! its log. Whatever the program does (exits, crashes, closes a pipe,
//! floods, stays silent), the host learns it as a [`Next`] and never
//! blocks on it for longer than the timeout.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read, Write};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The longest command line accepted, bytes: a longer one is a flood.
pub const MAX_LINE: usize = 64 * 1024;

/// Log lines kept (the last ones), and the longest kept, characters.
const LOG_LINES: usize = 50;
const LOG_LINE_CHARS: usize = 500;

/// Lines read ahead of the host: a mouse that writes faster waits on its
/// pipe, as it would on mms.
const READ_AHEAD: usize = 1024;

/// What the mouse did next.
#[derive(Debug, PartialEq, Eq)]
pub enum Next {
    /// A line (without its newline).
    Line(String),
    /// Nothing within the timeout.
    Silent,
    /// Its standard output closed (it exited, or closed the pipe).
    Closed,
    /// A line longer than [`MAX_LINE`].
    TooLong,
}

enum FromOut {
    Line(String),
    Closed,
    TooLong,
}

/// A mouse program running.
pub struct Program {
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<FromOut>,
    log: Arc<Mutex<Log>>,
    readers: Vec<JoinHandle<()>>,
}

/// The mouse's standard error: its last lines and how much it wrote.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Log {
    /// The last lines (each cut at 500 characters).
    pub tail: VecDeque<String>,
    /// Lines written in all.
    pub lines: u64,
}

impl Program {
    /// Starts `command` (the program and its arguments) in a process group
    /// of its own, so that it and anything it starts can be ended together.
    pub fn spawn(command: &[String]) -> std::io::Result<Program> {
        let (program, args) = command.split_first().ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::InvalidInput, "no mouse command")
        })?;
        let mut child = Command::new(program)
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .process_group(0)
            .spawn()?;
        let stdin = child.stdin.take();
        let stdout = child.stdout.take().expect("piped");
        let stderr = child.stderr.take().expect("piped");
        let (tx, lines) = sync_channel(READ_AHEAD);
        let log = Arc::new(Mutex::new(Log::default()));
        let sink = Arc::clone(&log);
        let readers = vec![
            std::thread::spawn(move || read_commands(stdout, tx)),
            std::thread::spawn(move || read_log(stderr, sink)),
        ];
        Ok(Program {
            child,
            stdin,
            lines,
            log,
            readers,
        })
    }

    /// The mouse's next line, waiting at most `timeout`.
    pub fn next(&mut self, timeout: Duration) -> Next {
        match self.lines.recv_timeout(timeout) {
            Ok(FromOut::Line(l)) => Next::Line(l),
            Ok(FromOut::TooLong) => Next::TooLong,
            Ok(FromOut::Closed) | Err(RecvTimeoutError::Disconnected) => Next::Closed,
            Err(RecvTimeoutError::Timeout) => Next::Silent,
        }
    }

    /// Writes a reply line. An error means the mouse no longer reads.
    pub fn reply(&mut self, text: &str) -> std::io::Result<()> {
        let stdin = self
            .stdin
            .as_mut()
            .ok_or_else(|| std::io::Error::from(std::io::ErrorKind::BrokenPipe))?;
        stdin.write_all(text.as_bytes())?;
        stdin.write_all(b"\n")?;
        stdin.flush()
    }

    /// Ends the program (its whole process group) if it still runs, and
    /// says how it ended: waits up to `grace` for it to exit by itself.
    pub fn finish(self, grace: Duration) -> (String, Log) {
        let Program {
            mut child,
            stdin,
            lines,
            log,
            readers,
        } = self;
        // No more replies, and a reader waiting to hand over a line stops.
        drop(stdin);
        drop(lines);
        let deadline = Instant::now() + grace;
        let mut status = None;
        while status.is_none() && Instant::now() < deadline {
            status = child.try_wait().ok().flatten();
            if status.is_none() {
                std::thread::sleep(Duration::from_millis(2));
            }
        }
        // Whatever it started goes too.
        kill_group(child.id());
        let how = match status {
            Some(s) => describe(s),
            None => {
                let _ = child.wait();
                "still running: killed".to_string()
            }
        };
        // The readers end as the pipes close; the log's last lines are
        // waited for a moment (a process that escaped the group and holds
        // the pipe is not).
        let until = Instant::now() + Duration::from_millis(200);
        while readers.iter().any(|r| !r.is_finished()) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(2));
        }
        let log = log.lock().map(|l| l.clone()).unwrap_or_default();
        (how, log)
    }
}

fn kill_group(pid: u32) {
    // SAFETY: sending a signal to the process group the child leads
    // (spawned with process_group(0)); no memory is touched.
    unsafe {
        libc::kill(-(pid as i32), libc::SIGKILL);
    }
}

fn describe(status: std::process::ExitStatus) -> String {
    match (status.code(), status.signal()) {
        (Some(c), _) => format!("exited with status {c}"),
        (None, Some(s)) => format!("killed by signal {s}"),
        _ => "ended".into(),
    }
}

/// Reads the mouse's commands, a line at a time, until its output closes
/// or a line is too long.
fn read_commands(stdout: impl Read, tx: SyncSender<FromOut>) {
    let mut reader = BufReader::new(stdout);
    loop {
        let mut buf = Vec::new();
        let read = (&mut reader)
            .take(MAX_LINE as u64 + 1)
            .read_until(b'\n', &mut buf);
        let msg = match read {
            Ok(0) | Err(_) => FromOut::Closed,
            Ok(_) if buf.last() == Some(&b'\n') => {
                buf.pop();
                FromOut::Line(String::from_utf8_lossy(&buf).into_owned())
            }
            Ok(n) if n > MAX_LINE => FromOut::TooLong,
            // The last line, without a newline: mms waits for one.
            Ok(_) => FromOut::Closed,
        };
        let last = !matches!(msg, FromOut::Line(_));
        if tx.send(msg).is_err() || last {
            return;
        }
    }
}

/// Keeps the last lines of the mouse's log.
fn read_log(stderr: impl Read, log: Arc<Mutex<Log>>) {
    let reader = BufReader::new(stderr);
    for line in reader.split(b'\n') {
        let Ok(line) = line else { return };
        let text: String = String::from_utf8_lossy(&line)
            .chars()
            .take(LOG_LINE_CHARS)
            .collect();
        let Ok(mut log) = log.lock() else { return };
        log.lines += 1;
        if log.tail.len() == LOG_LINES {
            log.tail.pop_front();
        }
        log.tail.push_back(text);
    }
}
