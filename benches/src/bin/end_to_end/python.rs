//! The protocol of `benches/python/e2e.py`: one-shot helper commands (`build-mocks`,
//! `build-pythonfmu`, `python-info`) that print one JSON line last, and the row servers
//! (`e2e.py ROW --serve`) that print a JSON line when ready, then one per `run` they are told,
//! until `quit`. A reply `{"skip": "reason"}` means the row or helper is not available.

use std::io::{BufRead, BufReader, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use fmu_benches::repo_root;

use crate::rows::Outcome;

/// `e2e.py` run by the project's Python (`.venv/bin/python`).
pub struct E2e {
    python: PathBuf,
}

/// A row server's first reply.
pub struct Ready {
    /// Communication steps it runs (when it says).
    pub steps: Option<usize>,
    /// What the row is, for the table.
    pub note: String,
}

/// One JSON reply, `Err` with the reason when it says to skip.
fn parse_reply(line: &str) -> Result<serde_json::Value, String> {
    let reply: serde_json::Value =
        serde_json::from_str(line.trim()).map_err(|e| format!("e2e.py output: {e}"))?;
    if let Some(skip) = reply.get("skip").and_then(|s| s.as_str()) {
        return Err(skip.to_owned());
    }
    Ok(reply)
}

impl E2e {
    pub fn new(python: PathBuf) -> E2e {
        E2e { python }
    }

    fn command(&self) -> Result<Command, String> {
        if !self.python.exists() {
            return Err(format!(
                "{} missing: run `bash scripts/setup.sh`",
                self.python.display()
            ));
        }
        let mut command = Command::new(&self.python);
        command
            .arg(repo_root().join("benches/python/e2e.py"))
            .current_dir(repo_root());
        Ok(command)
    }

    /// Runs a helper command and returns its last JSON line.
    pub fn helper(&self, args: &[&str]) -> Result<serde_json::Value, String> {
        let output = self
            .command()?
            .args(args)
            .output()
            .map_err(|e| format!("{}: {e}", self.python.display()))?;
        let stdout = String::from_utf8_lossy(&output.stdout);
        let Some(line) = stdout.lines().rev().find(|l| l.starts_with('{')) else {
            let stderr = String::from_utf8_lossy(&output.stderr);
            let tail: Vec<&str> = stderr.lines().rev().take(5).collect();
            return Err(format!(
                "e2e.py {} printed no result; stderr: {}",
                args.join(" "),
                tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
            ));
        };
        parse_reply(line)
    }

    /// Starts the server of `row` over `stop_time` simulated seconds (`extra`: more arguments)
    /// and waits until it is ready.
    pub fn serve(
        &self,
        row: &str,
        stop_time: f64,
        extra: &[String],
    ) -> Result<(PyServer, Ready), String> {
        let mut child = self
            .command()?
            .arg(row)
            .args(["--serve", "--stop-time", &stop_time.to_string()])
            .args(extra)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| format!("{}: {e}", self.python.display()))?;
        let stdin = child.stdin.take().ok_or("no stdin")?;
        let stdout = BufReader::new(child.stdout.take().ok_or("no stdout")?);
        let mut server = PyServer {
            child,
            stdin,
            stdout,
        };
        let ready = server.read()?;
        let ready = Ready {
            steps: ready["steps"].as_u64().map(|steps| steps as usize),
            note: ready["note"].as_str().unwrap_or_default().to_owned(),
        };
        Ok((server, ready))
    }
}

/// A Python row served by `e2e.py ROW --serve`, kept alive between rounds.
pub struct PyServer {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl PyServer {
    /// The next JSON line (other lines, e.g. a library's chatter, are skipped).
    fn read(&mut self) -> Result<serde_json::Value, String> {
        let mut line = String::new();
        loop {
            line.clear();
            let n = self
                .stdout
                .read_line(&mut line)
                .map_err(|e| format!("reading e2e.py: {e}"))?;
            if n == 0 {
                return Err("e2e.py exited (its stderr above says why)".to_owned());
            }
            if line.trim_start().starts_with('{') {
                break;
            }
        }
        parse_reply(&line)
    }

    /// One run: its timed seconds and q at the stop time.
    pub fn run_once(&mut self) -> Outcome {
        writeln!(self.stdin, "run").map_err(|e| format!("e2e.py: {e}"))?;
        self.stdin.flush().map_err(|e| format!("e2e.py: {e}"))?;
        let reply = self.read()?;
        let wall = reply["time"].as_f64().ok_or("e2e.py: no time")?;
        Ok((wall, joint_positions(&reply["q_end"])))
    }
}

impl Drop for PyServer {
    fn drop(&mut self) {
        let _ = writeln!(self.stdin, "quit");
        let _ = self.child.wait();
    }
}

/// A JSON array of three numbers as joint positions (`None` if it is not one).
fn joint_positions(value: &serde_json::Value) -> Option<[f64; 3]> {
    let q: Vec<f64> = value
        .as_array()?
        .iter()
        .filter_map(|x| x.as_f64())
        .collect();
    (q.len() == 3).then(|| [q[0], q[1], q[2]])
}
