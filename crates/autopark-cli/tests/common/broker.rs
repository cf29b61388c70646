//! A Mosquitto broker for the live tests, on 127.0.0.1 at a free port, stopped when
//! dropped; and the `mosquitto_pub` / `mosquitto_sub` clients.
#![allow(dead_code)] // each test binary uses its own subset

use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::{Child, ChildStdout, Command, Stdio};
use std::time::{Duration, Instant};

/// A running broker.
pub struct Broker {
    child: Option<Child>,
    /// Its port on 127.0.0.1.
    pub port: u16,
    conf: PathBuf,
}

/// Whether Mosquitto and its clients are installed. Absent locally the live tests skip
/// with a message; under CI (`CI=true`) they fail instead, since `.ci/run` installs them.
pub fn available(test: &str) -> bool {
    let found = ["mosquitto", "mosquitto_pub", "mosquitto_sub"]
        .iter()
        .all(|b| {
            Command::new("sh")
                .args(["-c", &format!("command -v {b}")])
                .output()
                .is_ok_and(|o| o.status.success())
        });
    if !found {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "{test}: mosquitto, mosquitto_pub and mosquitto_sub are needed under CI (apt-get install mosquitto mosquitto-clients)"
        );
        eprintln!("{test}: SKIPPED, mosquitto is not installed (apt-get install -y mosquitto mosquitto-clients)");
    }
    found
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port on 127.0.0.1")
}

impl Broker {
    /// Starts a broker on a free port of 127.0.0.1 (anonymous, no persistence, `extra`
    /// lines added to its configuration).
    pub fn start(dir: &std::path::Path, extra: &str) -> Broker {
        std::fs::create_dir_all(dir).expect("broker dir");
        let port = free_port();
        let conf = dir.join(format!("mosquitto-{port}.conf"));
        let anonymous = if extra.contains("allow_anonymous") {
            ""
        } else {
            "allow_anonymous true\n"
        };
        std::fs::write(
            &conf,
            format!("listener {port} 127.0.0.1\n{anonymous}persistence false\n{extra}\n"),
        )
        .expect("broker config");
        let mut b = Broker {
            child: None,
            port,
            conf,
        };
        b.restart();
        b
    }

    /// Starts the broker again on the same port (after [`Broker::kill`]).
    pub fn restart(&mut self) {
        let child = Command::new("mosquitto")
            .arg("-c")
            .arg(&self.conf)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("mosquitto starts");
        self.child = Some(child);
        let t0 = Instant::now();
        while TcpStream::connect(("127.0.0.1", self.port)).is_err() {
            assert!(
                t0.elapsed() < Duration::from_secs(10),
                "mosquitto did not listen on {}",
                self.port
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Kills the broker (as a crash would: SIGKILL).
    pub fn kill(&mut self) {
        if let Some(mut c) = self.child.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }

    /// `mqtt://127.0.0.1:PORT`.
    pub fn url(&self) -> String {
        format!("mqtt://127.0.0.1:{}", self.port)
    }

    /// Publishes `payload` on `topic` (retained if asked) and waits for the client.
    pub fn publish(&self, topic: &str, payload: &str, retain: bool) {
        let mut cmd = Command::new("mosquitto_pub");
        cmd.args([
            "-h",
            "127.0.0.1",
            "-p",
            &self.port.to_string(),
            "-t",
            topic,
            "-m",
            payload,
        ]);
        if retain {
            cmd.arg("-r");
        }
        let s = cmd.status().expect("mosquitto_pub runs");
        assert!(s.success(), "mosquitto_pub {topic} {payload}");
    }

    /// A connected `mosquitto_pub -l` on `topic` (retained if asked): each line written
    /// to it goes out at once, without the start-up of a new client.
    pub fn publisher(&self, topic: &str, retain: bool) -> Publisher {
        let mut cmd = Command::new("mosquitto_pub");
        cmd.args([
            "-h",
            "127.0.0.1",
            "-p",
            &self.port.to_string(),
            "-t",
            topic,
            "-l",
        ]);
        if retain {
            cmd.arg("-r");
        }
        let child = cmd
            .stdin(Stdio::piped())
            .spawn()
            .expect("mosquitto_pub runs");
        std::thread::sleep(Duration::from_millis(300));
        Publisher { child }
    }

    /// Publishes every line of `lines` on `topic` as its own message, as fast as the
    /// client goes (`mosquitto_pub -l`).
    pub fn publish_lines(&self, topic: &str, lines: &str) {
        use std::io::Write;
        let mut c = Command::new("mosquitto_pub")
            .args([
                "-h",
                "127.0.0.1",
                "-p",
                &self.port.to_string(),
                "-t",
                topic,
                "-l",
            ])
            .stdin(Stdio::piped())
            .spawn()
            .expect("mosquitto_pub runs");
        c.stdin
            .take()
            .expect("stdin")
            .write_all(lines.as_bytes())
            .expect("lines written");
        assert!(c.wait().expect("mosquitto_pub ends").success());
    }

    /// Subscribes to `topics` and delivers `(topic, payload)` on a channel (a thread
    /// reads them); the client ends when the returned guard drops.
    pub fn messages(
        &self,
        topics: &[&str],
    ) -> (std::sync::mpsc::Receiver<(String, String)>, ChildGuard) {
        let mut sub = self.subscribe(topics);
        let guard = ChildGuard(sub.child.id());
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            while let Some(m) = sub.next() {
                if tx.send(m).is_err() {
                    break;
                }
            }
        });
        (rx, guard)
    }

    /// Subscribes to `topics` (`-v`: each line is `TOPIC PAYLOAD`).
    pub fn subscribe(&self, topics: &[&str]) -> Subscriber {
        let mut cmd = Command::new("mosquitto_sub");
        cmd.args(["-h", "127.0.0.1", "-p", &self.port.to_string(), "-v"]);
        for t in topics {
            cmd.args(["-t", t]);
        }
        let mut child = cmd
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("mosquitto_sub runs");
        let out = BufReader::new(child.stdout.take().expect("stdout"));
        // Give the subscription time to reach the broker.
        std::thread::sleep(Duration::from_millis(300));
        Subscriber { child, out }
    }
}

impl Drop for Broker {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Ends a process by its id when dropped (the `mosquitto_sub` a reader thread owns).
pub struct ChildGuard(u32);

impl Drop for ChildGuard {
    fn drop(&mut self) {
        let _ = Command::new("kill").arg(self.0.to_string()).status();
    }
}

/// A running `mosquitto_pub -l`.
pub struct Publisher {
    child: Child,
}

impl Publisher {
    /// Publishes `payload` (one line).
    pub fn send(&mut self, payload: &str) {
        use std::io::Write;
        let stdin = self.child.stdin.as_mut().expect("stdin");
        writeln!(stdin, "{payload}").expect("line written");
        stdin.flush().expect("flushed");
    }
}

impl Drop for Publisher {
    fn drop(&mut self) {
        drop(self.child.stdin.take());
        let _ = self.child.wait();
    }
}

/// A running `mosquitto_sub`.
pub struct Subscriber {
    child: Child,
    out: BufReader<ChildStdout>,
}

impl Subscriber {
    /// The next `(topic, payload)`, or `None` when the client ended.
    pub fn next(&mut self) -> Option<(String, String)> {
        let mut line = String::new();
        match self.out.read_line(&mut line) {
            Ok(0) | Err(_) => None,
            Ok(_) => {
                let line = line.trim_end();
                let (t, p) = line.split_once(' ').unwrap_or((line, ""));
                Some((t.to_string(), p.to_string()))
            }
        }
    }
}

impl Drop for Subscriber {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
