//! The demo's report as a reader's browser shows it: rendered in headless
//! Chromium, with no script error, every player advancing when played,
//! every figure drawn with no text beyond its box, and a screenshot per
//! scenario under `OUT/screenshots/`. Skipped, saying so, where no Chromium
//! can be found (`.ci/run` installs Debian's `chromium`; set
//! `MANIP_BROWSER` to use another binary). The output directory is removed
//! after a passing run unless `MANIP_KEEP_REPORT` is set.

use std::path::{Path, PathBuf};
use std::process::Command;

/// A Chromium that answers `--version`, if there is one.
fn browser() -> Option<String> {
    let candidates = std::env::var("MANIP_BROWSER").into_iter().chain(
        ["chromium", "chromium-browser", "google-chrome"]
            .into_iter()
            .map(str::to_owned),
    );
    candidates.into_iter().find(|b| {
        Command::new(b)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

fn headless(browser: &str) -> Command {
    let mut command = Command::new(browser);
    command.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--hide-scrollbars",
        "--window-size=1400,1800",
        "--virtual-time-budget=8000",
    ]);
    command
}

/// Runs `command` to its end, or kills it after `seconds` (`None`).
fn output_within(mut command: Command, seconds: u64) -> Option<std::process::Output> {
    use std::process::Stdio;
    let mut child = command
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .ok()?;
    let mut stdout = child.stdout.take()?;
    let reader = std::thread::spawn(move || {
        let mut text = Vec::new();
        let _ = std::io::Read::read_to_end(&mut stdout, &mut text);
        text
    });
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(seconds);
    let status = loop {
        if let Ok(Some(status)) = child.try_wait() {
            break status;
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    Some(std::process::Output {
        status,
        stdout: reader.join().unwrap_or_default(),
        stderr: Vec::new(),
    })
}

/// Whether `browser` renders a page and runs its script here (a browser
/// may be installed in a sandbox it cannot start in).
fn renders(browser: &str) -> bool {
    let probe = std::env::temp_dir().join(format!("manip-probe-{}.html", std::process::id()));
    let page = "<html><body><script>document.body.textContent = 'manip' + '-probe-ok';</script></body></html>";
    if std::fs::write(&probe, page).is_err() {
        return false;
    }
    let mut command = headless(browser);
    command
        .arg("--dump-dom")
        .arg(format!("file://{}", probe.display()));
    let dump = output_within(command, 60);
    let _ = std::fs::remove_file(&probe);
    dump.is_some_and(|o| String::from_utf8_lossy(&o.stdout).contains("manip-probe-ok"))
}

fn page(out: &Path, fragment: &str) -> String {
    format!("file://{}#{fragment}", out.join("index.html").display())
}

/// The self-check's findings (`#selftest`, written by the page itself).
fn selftest(browser: &str, out: &Path) -> serde_json::Value {
    let mut command = headless(browser);
    command.arg("--dump-dom").arg(page(out, "selftest"));
    let dump =
        output_within(command, 300).expect("the browser renders the report within 5 minutes");
    let dom = String::from_utf8_lossy(&dump.stdout);
    let open = "<pre id=\"selftest\">";
    let start = dom.rfind(open).expect("the page wrote its self-check") + open.len();
    let end = start + dom[start..].find("</pre>").expect("a closed self-check");
    let text = dom[start..end]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    serde_json::from_str(&text).expect("the self-check is JSON")
}

#[test]
fn the_report_renders_plays_and_keeps_every_label_inside_its_figure() {
    let Some(browser) = browser() else {
        eprintln!(
            "skipped: no Chromium found (install Debian's `chromium`, or set MANIP_BROWSER); \
             the report was not rendered"
        );
        return;
    };
    if !renders(&browser) {
        eprintln!(
            "skipped: {browser} is installed but cannot render a page here (a sandbox?); \
             the report was not rendered"
        );
        return;
    }
    let out: PathBuf = std::env::temp_dir().join(format!("manip-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let demo = Command::new(env!("CARGO_BIN_EXE_manip"))
        .args(["demo", "--out"])
        .arg(&out)
        .output()
        .expect("manip runs");
    assert!(
        demo.status.success(),
        "{}",
        String::from_utf8_lossy(&demo.stderr)
    );
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    // Self-contained and small enough to open.
    assert!(html.len() < 20 << 20, "{} bytes", html.len());
    assert!(!html.contains("https://"));
    assert_eq!(
        html.matches("http://").count(),
        html.matches("http://www.w3.org/2000/svg").count()
    );

    let report = selftest(&browser, &out);
    assert_eq!(report["errors"], serde_json::json!([]), "script errors");
    let players = report["players"].as_array().unwrap();
    assert!(!players.is_empty());
    for p in players {
        assert!(
            p["frame"].as_u64().unwrap() > 0,
            "{p}: did not advance when played"
        );
    }
    let figures = report["figures"].as_array().unwrap();
    assert!(figures.len() > 50, "{} figures", figures.len());
    for f in figures {
        assert!(
            f["width"].as_f64().unwrap() > 0.0 && f["height"].as_f64().unwrap() > 0.0,
            "{f}: an empty figure"
        );
        assert_eq!(
            f["outside"],
            serde_json::json!([]),
            "{f}: text beyond the figure"
        );
    }

    let shots = out.join("screenshots");
    std::fs::create_dir_all(&shots).unwrap();
    for b in manip_sim::BUNDLED {
        let file = shots.join(format!("{}.png", b.name));
        let mut command = headless(&browser);
        command
            .arg(format!("--screenshot={}", file.display()))
            .arg(page(&out, &format!("only={}", b.name)));
        let status = output_within(command, 120)
            .unwrap_or_else(|| panic!("{}: no screenshot within 2 minutes", b.name));
        assert!(status.status.success(), "{}", b.name);
        let size = std::fs::metadata(&file).map_or(0, |m| m.len());
        assert!(size > 10_000, "{}: a {size}-byte screenshot", b.name);
    }
    if std::env::var_os("MANIP_KEEP_REPORT").is_some() {
        eprintln!("the report and its screenshots: {}", out.display());
    } else {
        let _ = std::fs::remove_dir_all(&out);
    }
}
