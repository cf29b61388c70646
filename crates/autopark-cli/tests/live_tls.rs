//! `autopark serve --broker mqtts://... --tls-ca FILE` against a real Mosquitto with a
//! TLS listener (issue #17), with the `tls` feature only (`.ci/run`: `cargo test -p
//! autopark-cli --features tls --test live_tls`). A CA and a server certificate for
//! 127.0.0.1 are made with `openssl` for the test; the car parks over TLS, a client
//! without TLS is refused by that listener, and a CA that did not sign the broker's
//! certificate is a clear error at once, not a hang. Skipped with a message without
//! Mosquitto or openssl, failed under `CI=true`.
#![cfg(feature = "tls")]

mod common;

use common::broker::{self, Broker};
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn openssl(dir: &Path, args: &[&str]) {
    let o = Command::new("openssl")
        .current_dir(dir)
        .args(args)
        .output()
        .expect("openssl runs");
    assert!(
        o.status.success(),
        "openssl {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A self-signed CA `NAME.pem` (key `NAME.key`) in `dir`.
fn make_ca(dir: &Path, name: &str) {
    let (key, pem) = (format!("{name}.key"), format!("{name}.pem"));
    openssl(
        dir,
        &[
            "req",
            "-x509",
            "-newkey",
            "ec",
            "-pkeyopt",
            "ec_paramgen_curve:prime256v1",
            "-nodes",
            "-keyout",
            &key,
            "-out",
            &pem,
            "-days",
            "2",
            "-subj",
            &format!("/CN=autopark test {name}"),
            "-addext",
            "basicConstraints=critical,CA:TRUE",
            "-addext",
            "keyUsage=critical,keyCertSign,cRLSign",
        ],
    );
}

/// `server.pem` / `server.key` for 127.0.0.1, signed by CA `ca`.
fn make_server_cert(dir: &Path, ca: &str) {
    openssl(
        dir,
        &[
            "req",
            "-newkey",
            "ec",
            "-pkeyopt",
            "ec_paramgen_curve:prime256v1",
            "-nodes",
            "-keyout",
            "server.key",
            "-out",
            "server.csr",
            "-subj",
            "/CN=127.0.0.1",
        ],
    );
    std::fs::write(
        dir.join("server.ext"),
        "subjectAltName=IP:127.0.0.1\nbasicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature\nextendedKeyUsage=serverAuth\n",
    )
    .expect("extensions written");
    openssl(
        dir,
        &[
            "x509",
            "-req",
            "-in",
            "server.csr",
            "-CA",
            &format!("{ca}.pem"),
            "-CAkey",
            &format!("{ca}.key"),
            "-CAcreateserial",
            "-out",
            "server.pem",
            "-days",
            "2",
            "-extfile",
            "server.ext",
        ],
    );
}

fn openssl_available() -> bool {
    let found = Command::new("openssl")
        .arg("version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "openssl is needed under CI"
        );
        eprintln!("live_tls: SKIPPED, openssl is not installed");
    }
    found
}

fn serve(broker: &str, ca: Option<&Path>, out: &Path) -> (Output, Duration) {
    let scenario = common::repo("scenarios/movie1-no-obstacle.toml");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_autopark"));
    cmd.arg("serve")
        .arg(&scenario)
        .args(["--broker", broker, "--speed", "20", "--plant", "ideal"])
        .args(["--settle-ms", "100", "--exit-when-done", "--out"])
        .arg(out);
    if let Some(ca) = ca {
        cmd.arg("--tls-ca").arg(ca);
    }
    let t0 = Instant::now();
    let o = cmd.output().expect("serve runs");
    (o, t0.elapsed())
}

#[test]
fn serve_parks_over_tls_and_a_wrong_ca_is_a_clear_error() {
    if !broker::available("serve_over_tls") || !openssl_available() {
        return;
    }
    let dir = common::tmp("live-tls");
    std::fs::create_dir_all(&dir).expect("dir");
    make_ca(&dir, "ca");
    make_ca(&dir, "other-ca");
    make_server_cert(&dir, "ca");
    // Mosquitto started as root drops to its own user before it reads the key, which
    // openssl wrote for us alone (0600): `user root` keeps it able to (no effect when
    // the tests do not run as root).
    let b = Broker::start(
        &dir,
        &format!(
            "user root\ncafile {}\ncertfile {}\nkeyfile {}",
            dir.join("ca.pem").display(),
            dir.join("server.pem").display(),
            dir.join("server.key").display()
        ),
    );
    let url = format!("mqtts://127.0.0.1:{}", b.port);

    // Over TLS, checked against the CA that signed the broker's certificate: parked.
    let out = dir.join("out");
    let (o, took) = serve(&url, Some(&dir.join("ca.pem")), &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "serve over TLS failed: {err}");
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).expect("run.json"))
            .expect("JSON");
    assert_eq!(run["outcome"], "parked", "{}", run["reason"]);
    assert_eq!(run["space"], "S5");
    assert_eq!(run["live"]["broker"], url.as_str());
    assert_eq!(run["live"]["counters"]["connect_errors"], 0);
    assert!(run["live"]["counters"]["published"].as_u64().unwrap_or(0) > 10);
    eprintln!("parked over TLS in {took:?}");

    // The listener is TLS only: a plain MQTT client does not get through.
    let (o, took) = serve(
        &format!("mqtt://127.0.0.1:{}", b.port),
        None,
        &dir.join("plain"),
    );
    assert!(!o.status.success(), "plain MQTT got through a TLS listener");
    eprintln!(
        "plain MQTT to the TLS listener ({took:?}): {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(took < Duration::from_secs(15), "plain client took {took:?}");

    // A CA that did not sign the broker's certificate: refused at once, with the reason.
    let (o, took) = serve(&url, Some(&dir.join("other-ca.pem")), &dir.join("wrong"));
    let err = String::from_utf8_lossy(&o.stderr);
    eprintln!("wrong CA ({took:?}): {err}");
    common::fails_naming(&o, "cannot reach the broker at mqtts://127.0.0.1:");
    assert!(
        err.to_lowercase().contains("certificate") || err.contains("UnknownIssuer"),
        "the error should say the certificate was not trusted: {err}"
    );
    assert!(took < Duration::from_secs(15), "wrong CA took {took:?}");
    assert!(!dir.join("wrong/run.json").exists(), "nothing written");

    // A CA file that holds no certificate: an error naming it.
    std::fs::write(dir.join("empty.pem"), "not a certificate\n").expect("written");
    let (o, took) = serve(&url, Some(&dir.join("empty.pem")), &dir.join("empty"));
    assert!(
        !o.status.success(),
        "a CA file without a certificate was accepted"
    );
    let err = String::from_utf8_lossy(&o.stderr);
    eprintln!("a CA file without a certificate ({took:?}): {err}");
    common::fails_naming(&o, "empty.pem: no PEM certificate");
    assert!(took < Duration::from_secs(15), "empty CA took {took:?}");
}
