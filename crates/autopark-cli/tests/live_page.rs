//! The live page of `autopark serve --http` (issue #17): loaded in headless Chromium
//! against a running server twice, some wall seconds apart, the two screenshots
//! (kept in `target/live-page-1.png`, `-2.png`) differ where the car is and nowhere
//! else on the lot; and the server's routes: a fixed, read-only set on 127.0.0.1 by
//! default. Needs Mosquitto and Chromium: skipped with a message without them, failed
//! under `CI=true`.

mod common;

use common::broker::{self, Broker};
use common::browser;
use serde_json::Value;
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const SCENARIO: &str = "scenarios/movie1-no-obstacle.toml";

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

/// `autopark serve` of movie 1 on the ideal car with the page on `http`.
fn serve(b: &Broker, http: &str, speed: &str, out: &Path) -> Child {
    let scenario = common::repo(SCENARIO);
    Command::new(env!("CARGO_BIN_EXE_autopark"))
        .arg("serve")
        .arg(&scenario)
        .args(["--broker", &b.url(), "--speed", speed, "--http", http])
        .args(["--plant", "ideal", "--exit-when-done", "--out"])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("serve starts")
}

/// Ends `child` (a `serve` this test started) if it still runs.
struct Kill(Child);

impl Drop for Kill {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// One raw HTTP exchange: `(status code, head, body)`.
fn http(port: u16, request: &[u8]) -> (u16, String, Vec<u8>) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).expect("connects");
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    s.write_all(request).expect("request written");
    let mut raw = Vec::new();
    let _ = s.read_to_end(&mut raw);
    let split = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .unwrap_or_else(|| panic!("a response head: {:?}", String::from_utf8_lossy(&raw)));
    let head = String::from_utf8_lossy(&raw[..split]).to_string();
    let code = head
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or_else(|| panic!("a status code: {head}"));
    (code, head, raw[split + 4..].to_vec())
}

fn get(port: u16, target: &str) -> (u16, String, Vec<u8>) {
    http(
        port,
        format!("GET {target} HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").as_bytes(),
    )
}

fn state(port: u16) -> Value {
    let (code, _, body) = get(port, "/state");
    assert_eq!(code, 200);
    serde_json::from_slice(&body).expect("/state is JSON")
}

/// Waits until the page's server answers and the car moves on its plan.
fn wait_until_driving(port: u16, child: &mut Child) -> Value {
    let t0 = Instant::now();
    loop {
        if let Some(s) = child.try_wait().expect("serve waits") {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = e.read_to_string(&mut err);
            }
            panic!("serve ended early ({s}): {err}");
        }
        if TcpStream::connect(("127.0.0.1", port)).is_ok() {
            let st = state(port);
            let moving = st["pose"]["v"].as_f64().is_some_and(|v| v.abs() > 0.1);
            if moving && !st["plans"].as_array().is_none_or(|p| p.is_empty()) {
                return st;
            }
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the car did not start driving"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// An RGBA screenshot.
struct Shot {
    w: usize,
    h: usize,
    rgba: Vec<u8>,
}

impl Shot {
    fn read(p: &Path) -> Shot {
        let dec = png::Decoder::new(std::fs::File::open(p).expect("screenshot"));
        let mut r = dec.read_info().expect("a PNG");
        let mut buf = vec![0; r.output_buffer_size()];
        let info = r.next_frame(&mut buf).expect("a frame");
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        let n = info.color_type.samples();
        assert!(n >= 3, "colour screenshot");
        let (w, h) = (info.width as usize, info.height as usize);
        let mut rgba = Vec::with_capacity(w * h * 4);
        for px in buf[..w * h * n].chunks(n) {
            rgba.extend_from_slice(&[px[0], px[1], px[2], 255]);
        }
        Shot { w, h, rgba }
    }

    fn differs(&self, o: &Shot, x: usize, y: usize) -> bool {
        let k = (y * self.w + x) * 4;
        (0..3).any(|c| self.rgba[k + c].abs_diff(o.rgba[k + c]) > 24)
    }
}

/// One load of the page: its screenshot and its `#status` element (the same load).
struct Load {
    shot: Shot,
    status: String,
}

fn load(b: &Path, profile: &Path, port: u16, png: &Path) -> Load {
    let o = browser::run(
        b,
        profile,
        &[
            "--window-size=1400,1100".into(),
            format!("--screenshot={}", png.display()),
            "--dump-dom".into(),
        ],
        &format!("http://127.0.0.1:{port}/"),
    );
    let dom = String::from_utf8_lossy(&o.stdout).to_string();
    let status = dom
        .lines()
        .find(|l| l.contains("id=\"status\""))
        .unwrap_or_else(|| {
            panic!(
                "status element in the DOM: {} / {}",
                &dom[..dom.len().min(2000)],
                String::from_utf8_lossy(&o.stderr)
            )
        })
        .to_string();
    assert_eq!(browser::attr(&status, "data-error"), Some(""), "{status}");
    assert_eq!(
        browser::attr(&status, "data-car-drawn"),
        Some("yes"),
        "{status}"
    );
    assert!(common::is_png(png), "screenshot {} written", png.display());
    Load {
        shot: Shot::read(png),
        status,
    }
}

fn floats(status: &str, name: &str) -> Vec<f64> {
    browser::attr(status, name)
        .unwrap_or_else(|| panic!("{name} in {status}"))
        .split(',')
        .map(|x| x.parse().expect("a number"))
        .collect()
}

/// World to screenshot pixels, as the page maps it: the canvas's place on the page,
/// the page's scale and margin, the lot's bounds.
struct Map {
    left: f64,
    top: f64,
    width: f64,
    height: f64,
    scale: f64,
    pad: f64,
    x0: f64,
    y0: f64,
}

impl Map {
    fn new(status: &str, lot: &Value) -> Map {
        let c = floats(status, "data-canvas");
        let b: Vec<f64> = lot["bounds"]
            .as_array()
            .expect("bounds")
            .iter()
            .map(|v| v.as_f64().expect("a bound"))
            .collect();
        Map {
            left: c[0],
            top: c[1],
            width: c[2],
            height: c[3],
            scale: floats(status, "data-scale")[0],
            pad: floats(status, "data-pad")[0],
            x0: b[0],
            y0: b[1],
        }
    }

    fn px(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.left + self.pad + (x - self.x0) * self.scale,
            self.top + self.height - self.pad - (y - self.y0) * self.scale,
        )
    }

    fn in_canvas(&self, x: usize, y: usize) -> bool {
        let (x, y) = (x as f64, y as f64);
        x >= self.left && x < self.left + self.width && y >= self.top && y < self.top + self.height
    }
}

/// The car's outline in pixels at rear-axle pose `(x, y, theta)`.
fn footprint(m: &Map, v: &Value, (x, y, th): (f64, f64, f64)) -> Vec<(f64, f64)> {
    let g = |k: &str| v[k].as_f64().expect("a vehicle dimension");
    let (f, r, w) = (
        g("wheelbase") + g("front_overhang"),
        g("rear_overhang"),
        g("width") / 2.0,
    );
    let (c, s) = (th.cos(), th.sin());
    [(-r, -w), (f, -w), (f, w), (-r, w)]
        .iter()
        .map(|&(u, q)| m.px(x + u * c - q * s, y + u * s + q * c))
        .collect()
}

/// Whether pixel `(x, y)` lies within `grow` pixels of the convex polygon `p`.
fn near(p: &[(f64, f64)], x: f64, y: f64, grow: f64) -> bool {
    let n = p.len();
    let area2: f64 = (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum();
    let sign = area2.signum();
    (0..n).all(|i| {
        let (a, b) = (p[i], p[(i + 1) % n]);
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let len = ex.hypot(ey);
        // Signed distance to the edge's line, positive inside.
        sign * (ex * (y - a.1) - ey * (x - a.0)) / len >= -grow
    })
}

/// A step of the run: simulated time and rear-axle pose.
#[derive(Debug, Clone, Copy)]
struct Step {
    t: f64,
    pose: (f64, f64, f64),
}

fn steps(run: &Value) -> Vec<Step> {
    run["steps"]
        .as_array()
        .expect("steps")
        .iter()
        .map(|s| {
            let g = |k: &str| s[k].as_f64().expect("a step's number");
            Step {
                t: g("t"),
                pose: (g("x"), g("y"), g("theta")),
            }
        })
        .collect()
}

/// The car as a screenshot shows it: the pixels of its fill (the drawing's
/// `rgba(30,160,60,0.55)` over the white aisle) inside the canvas.
fn car_pixels(shot: &Shot, m: &Map) -> Vec<(f64, f64)> {
    let mut px = Vec::new();
    for y in 0..shot.h {
        for x in 0..shot.w {
            let k = (y * shot.w + x) * 4;
            let c = &shot.rgba[k..k + 3];
            let near = |v: u8, want: u8| v.abs_diff(want) <= 12;
            if m.in_canvas(x, y) && near(c[0], 131) && near(c[1], 203) && near(c[2], 148) {
                px.push((x as f64 + 0.5, y as f64 + 0.5));
            }
        }
    }
    px
}

fn centroid(p: &[(f64, f64)]) -> (f64, f64) {
    let n = p.len() as f64;
    (
        p.iter().map(|q| q.0).sum::<f64>() / n,
        p.iter().map(|q| q.1).sum::<f64>() / n,
    )
}

/// The step of the run whose drawn car the car pixels `car` are: the nearest by
/// centroid, checked to hold (nearly) all of them.
fn step_shown(m: &Map, vehicle: &Value, run: &[Step], car: &[(f64, f64)]) -> (Step, f64) {
    let c = centroid(car);
    let (best, d) = run
        .iter()
        .map(|s| {
            let f = footprint(m, vehicle, s.pose);
            let fc = centroid(&f);
            (*s, (fc.0 - c.0).hypot(fc.1 - c.1))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("the run has steps");
    let f = footprint(m, vehicle, best.pose);
    let inside = car.iter().filter(|q| near(&f, q.0, q.1, 1.0)).count();
    assert!(
        inside * 100 >= car.len() * 99,
        "the car drawn ({} px) is not the run's car at t {}: {inside} inside",
        car.len(),
        best.t
    );
    (best, d)
}

/// A page loaded at the start and left open: with a virtual-time budget, headless
/// Chromium waits while the event stream is open, so its DOM is dumped when the run
/// ends and the stream closes; it must have followed the run by the stream alone.
fn follower(b: &Path, profile: &Path, port: u16) -> Child {
    Command::new(b)
        .args(browser::args(profile))
        .args(["--virtual-time-budget=1000", "--dump-dom"])
        .arg(format!("http://127.0.0.1:{port}/"))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium starts")
}

#[test]
fn the_live_page_shows_the_car_moving() {
    if !broker::available("the_live_page_shows_the_car_moving") {
        return;
    }
    let Some(b) = browser::browser_or_skip("the_live_page_shows_the_car_moving") else {
        return;
    };
    let dir = common::tmp("live-page");
    let broker = Broker::start(&dir, "");
    let port = free_port();
    let out = dir.join("out");
    let t_start = Instant::now();
    let mut child = Kill(serve(&broker, &format!("127.0.0.1:{port}"), "2", &out));
    let st = wait_until_driving(port, &mut child.0);
    let lot = &st["lot"];
    let vehicle = &lot["vehicle"];
    let mut open_page = Kill(follower(&b, &dir.join("profile-open"), port));
    let target = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target");
    let shots = [
        target.join("live-page-1.png"),
        target.join("live-page-2.png"),
    ];
    let profile = dir.join("profile");
    let first = load(&b, &profile, port, &shots[0]);
    std::thread::sleep(Duration::from_secs(1));
    let second = load(&b, &profile, port, &shots[1]);
    let status = child.0.wait().expect("serve ends");
    assert!(status.success(), "serve failed");
    let run: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).expect("run.json"))
            .expect("JSON");
    assert_eq!(run["outcome"], "parked");
    let run_steps = steps(&run);

    // Where each screenshot shows the car: a pose the run went through.
    let m = Map::new(&first.status, lot);
    let (s1, s2) = (&first.shot, &second.shot);
    assert_eq!((s1.w, s1.h), (s2.w, s2.h), "same window");
    let (c1, c2) = (car_pixels(s1, &m), car_pixels(s2, &m));
    assert!(
        c1.len() > 1000 && c2.len() > 1000,
        "no car on the page: {} / {} px",
        c1.len(),
        c2.len()
    );
    let ((k1, d1), (k2, d2)) = (
        step_shown(&m, vehicle, &run_steps, &c1),
        step_shown(&m, vehicle, &run_steps, &c2),
    );
    let moved = (k2.pose.0 - k1.pose.0).hypot(k2.pose.1 - k1.pose.1);
    eprintln!(
        "screenshot 1 shows the run's car at t {:.2} s ({d1:.1} px off), screenshot 2 at t {:.2} s ({d2:.1} px off): {moved:.2} m apart",
        k1.t, k2.t
    );
    assert!(
        d1 < 3.0 && d2 < 3.0,
        "the car drawn is off the run's by {d1:.1} / {d2:.1} px"
    );
    assert!(
        k2.t > k1.t + 1.0,
        "the second screenshot is later: {} {}",
        k1.t,
        k2.t
    );
    assert!(
        moved > 1.0,
        "the car moved {moved:.2} m between the screenshots"
    );
    let (f1, f2) = (
        footprint(&m, vehicle, k1.pose),
        footprint(&m, vehicle, k2.pose),
    );
    // Everywhere the car went between the two.
    let swept: Vec<Vec<(f64, f64)>> = run_steps
        .iter()
        .filter(|s| s.t >= k1.t - 0.05 && s.t <= k2.t + 0.05)
        .map(|s| footprint(&m, vehicle, s.pose))
        .collect();

    // In the canvas every changed pixel is the car's: within a few pixels of where it
    // went between the screenshots (its outline at either time, the new trail); and
    // the car's outline at each time, where the other does not cover it, changed.
    // `only[k]`: such pixels; `on_car[k]`: those that changed.
    let (mut changed, mut only, mut on_car, mut elsewhere) =
        (0usize, [0usize; 2], [0usize; 2], Vec::new());
    for y in 0..s1.h {
        for x in 0..s1.w {
            if !m.in_canvas(x, y) {
                continue;
            }
            let (fx, fy) = (x as f64 + 0.5, y as f64 + 0.5);
            let (in1, in2) = (near(&f1, fx, fy, 0.0), near(&f2, fx, fy, 0.0));
            let differs = s1.differs(s2, x, y);
            for (k, inside) in [(0, in1 && !in2), (1, in2 && !in1)] {
                if inside {
                    only[k] += 1;
                    on_car[k] += usize::from(differs);
                }
            }
            if !differs {
                continue;
            }
            changed += 1;
            if !swept.iter().any(|f| near(f, fx, fy, 4.0)) {
                elsewhere.push((x, y));
            }
        }
    }
    eprintln!(
        "{changed} changed pixels in the canvas; of the car's outline at t1 only, {} of {} changed, at t2 only {} of {}; {} away from the car's way (first {:?})",
        on_car[0],
        only[0],
        on_car[1],
        only[1],
        elsewhere.len(),
        elsewhere.first()
    );
    assert!(
        changed > 0,
        "the two screenshots are the same in the canvas"
    );
    assert!(
        only[0] > 100 && on_car[0] * 10 >= only[0] * 9 && on_car[1] * 10 >= only[1] * 9,
        "the car's place did not change on the page: {on_car:?} of {only:?} pixels"
    );
    assert!(
        elsewhere.is_empty(),
        "{} of {changed} changed pixels are away from the car, e.g. {:?}",
        elsewhere.len(),
        &elsewhere[..elsewhere.len().min(5)]
    );

    // The page left open followed the run to its end by the event stream.
    let t0 = Instant::now();
    while open_page.0.try_wait().expect("chromium waits").is_none() {
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "the open page did not end with the run"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    let mut dom = String::new();
    if let Some(mut o) = open_page.0.stdout.take() {
        let _ = o.read_to_string(&mut dom);
    }
    let status = dom
        .lines()
        .find(|l| l.contains("id=\"status\""))
        .unwrap_or_else(|| panic!("the open page's status: {}", &dom[..dom.len().min(2000)]))
        .to_string();
    eprintln!("the page left open: {status}");
    assert_eq!(browser::attr(&status, "data-error"), Some(""), "{status}");
    let last = run_steps.last().expect("a last step");
    let (t0_page, t_page) = (floats(&status, "data-t0")[0], floats(&status, "data-t")[0]);
    let updates = floats(&status, "data-updates")[0];
    assert!(
        t_page - t0_page > 10.0 && (t_page - last.t).abs() < 0.2,
        "the open page went from t {t0_page} to {t_page} by the stream, the run to {}",
        last.t
    );
    assert!(updates > 20.0, "{updates} updates streamed");
    assert!(
        dom.contains("<td>state</td><td>parked</td>"),
        "the open page does not say the car parked"
    );
    let car = floats(&status, "data-car");
    assert!(
        (car[0] - last.pose.0).hypot(car[1] - last.pose.1) < 0.01,
        "the open page's car {car:?} is not where the run ended {:?}",
        last.pose
    );
    eprintln!(
        "screenshots: {} and {}; the test took {:?}",
        shots[0].display(),
        shots[1].display(),
        t_start.elapsed()
    );
}

#[test]
fn the_page_server_has_fixed_read_only_routes_on_loopback() {
    if !broker::available("the_page_server_has_fixed_read_only_routes") {
        return;
    }
    let dir = common::tmp("live-page-routes");
    let broker = Broker::start(&dir, "");
    let port = free_port();
    // A port alone: the server binds 127.0.0.1.
    let mut child = Kill(serve(&broker, &port.to_string(), "1", &dir.join("out")));
    wait_until_driving(port, &mut child.0);

    let (code, head, body) = get(port, "/");
    assert_eq!(code, 200, "{head}");
    assert!(head.contains("Content-Type: text/html"), "{head}");
    assert!(
        head.contains("Content-Security-Policy: default-src 'none'"),
        "{head}"
    );
    let html = String::from_utf8_lossy(&body);
    assert!(
        !html.contains("/*RUN_DATA*/") && !html.contains("/*LOT_VIEW*/"),
        "inlined"
    );
    assert!(
        !html.contains("http://") && !html.contains("https://") && !html.contains("<script src"),
        "the page loads nothing from elsewhere"
    );
    let st = state(port);
    assert_eq!(st["lot"]["lot"], "paper-lot");
    assert_eq!(st["spaces"]["S1"]["state"], "occupied");
    assert_eq!(st["status"]["state"], "driving");
    assert!(st["marking"]["tokens"].is_object(), "the net's marking");

    // The stream: pose events come, each later than the one before.
    let mut s = TcpStream::connect(("127.0.0.1", port)).expect("connects");
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    s.write_all(b"GET /events HTTP/1.1\r\n\r\n").unwrap();
    let (mut text, mut buf, t0) = (String::new(), [0u8; 4096], Instant::now());
    while text.matches("event: pose").count() < 5 && t0.elapsed() < Duration::from_secs(5) {
        let n = s.read(&mut buf).expect("the stream is read");
        assert!(n > 0, "the stream ended: {text}");
        text.push_str(&String::from_utf8_lossy(&buf[..n]));
    }
    assert!(text.starts_with("HTTP/1.1 200 OK\r\n"), "{text}");
    assert!(text.contains("Content-Type: text/event-stream"));
    for name in ["plan", "marking", "spaces", "status"] {
        assert!(
            text.contains(&format!("event: {name}\n")),
            "no {name} event: {text}"
        );
    }
    let times: Vec<f64> = text
        .split("event: pose\ndata: ")
        .skip(1)
        .map(|e| {
            let line = e.lines().next().unwrap_or("");
            serde_json::from_str::<Value>(line).expect("pose JSON")["t"]
                .as_f64()
                .expect("t")
        })
        .collect();
    assert!(times.len() >= 5, "{text}");
    assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
    drop(s);

    // Nothing else is served, whatever the target or the method.
    for target in [
        "/index.html",
        "/../../etc/passwd",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/state/",
        "//etc/passwd",
        "/assets/live.html",
        "/run.json",
    ] {
        let (code, head, _) = get(port, target);
        assert_eq!(code, 404, "{target}: {head}");
    }
    let (code, head, _) = http(
        port,
        b"POST /state HTTP/1.1\r\nContent-Length: 11\r\n\r\n{\"speed\":9}",
    );
    assert_eq!(code, 405, "{head}");
    assert!(head.contains("Allow: GET"), "{head}");
    for method in ["PUT", "DELETE", "HEAD", "OPTIONS"] {
        let (code, _, _) = http(port, format!("{method} / HTTP/1.1\r\n\r\n").as_bytes());
        assert_eq!(code, 405, "{method}");
    }
    assert_eq!(http(port, b"GARBAGE\r\n\r\n").0, 400);
    let big = format!("GET / HTTP/1.1\r\nX: {}\r\n\r\n", "a".repeat(20_000));
    assert_eq!(http(port, big.as_bytes()).0, 431);
    // On loopback, another name for this machine is refused (DNS rebinding).
    let (code, head, _) = http(
        port,
        format!("GET /state HTTP/1.1\r\nHost: rebound.example:{port}\r\n\r\n").as_bytes(),
    );
    assert_eq!(code, 403, "{head}");
    let (code, _, _) = http(
        port,
        format!("GET /state HTTP/1.1\r\nHost: localhost:{port}\r\n\r\n").as_bytes(),
    );
    assert_eq!(code, 200);
    // The POST changed nothing.
    assert_eq!(state(port)["lot"]["lot"], "paper-lot");

    // Bound to loopback only: another address of this machine does not answer.
    match outward_address() {
        Some(ip) => {
            let r = TcpStream::connect_timeout(
                &std::net::SocketAddr::new(ip, port),
                Duration::from_secs(2),
            );
            assert!(r.is_err(), "the page answers on {ip}:{port}");
        }
        None => eprintln!("no non-loopback address here: the bind checked on 127.0.0.1 only"),
    }
}

/// This machine's address on its default route, if it has one (no packet is sent).
fn outward_address() -> Option<std::net::IpAddr> {
    let s = std::net::UdpSocket::bind("0.0.0.0:0").ok()?;
    s.connect("192.0.2.1:9").ok()?;
    let ip = s.local_addr().ok()?.ip();
    (!ip.is_loopback() && !ip.is_unspecified()).then_some(ip)
}

#[test]
fn a_bad_or_taken_http_address_is_an_error_before_the_broker() {
    // Port taken: the error names --http (the broker is never reached: none runs there).
    let taken = std::net::TcpListener::bind("127.0.0.1:0").expect("a port");
    let port = taken.local_addr().unwrap().port();
    let scenario = common::repo(SCENARIO);
    let sc = scenario.to_str().unwrap();
    let o = common::autopark(&[
        "serve",
        sc,
        "--broker",
        "mqtt://127.0.0.1:9",
        "--http",
        &format!("127.0.0.1:{port}"),
    ]);
    common::fails_naming(&o, "--http 127.0.0.1:");
    common::fails_naming(&o, "cannot listen there");
    let o = common::autopark(&[
        "serve",
        sc,
        "--broker",
        "mqtt://127.0.0.1:9",
        "--http",
        "localhost",
    ]);
    common::fails_naming(&o, "expected PORT (on 127.0.0.1) or IP:PORT");
}
