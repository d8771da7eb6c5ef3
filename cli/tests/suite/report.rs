//! `report.html` in a real browser: headless Chromium opens the page `analyze` wrote for
//! the paper's arm and for a 4R arm, takes a screenshot, and dumps the DOM. The page must
//! render (a screenshot of the requested size, not blank), hold its tables, and log no
//! console error or failed load. CI installs Debian's `chromium` and sets
//! `NULLSPACE_REQUIRE_BROWSER=1`, so there a missing browser fails the test; elsewhere the
//! browser part is skipped with a message and the page is checked statically.

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn browser() -> Option<String> {
    let candidates = std::env::var("NULLSPACE_BROWSER")
        .into_iter()
        .chain(["chromium", "chromium-browser", "google-chrome"].map(String::from));
    candidates.into_iter().find(|b| {
        Command::new(b)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

fn chromium(browser: &str, profile: &Path) -> Command {
    let mut c = Command::new(browser);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--hide-scrollbars",
        "--no-first-run",
        "--enable-logging=stderr",
        "--v=0",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

/// Writes a study with `args` and returns its report's path.
fn analyze(dir: &Path, arm: &Path, args: &[&str]) -> PathBuf {
    let out = dir.join("out");
    let status = Command::new(env!("CARGO_BIN_EXE_nullspace"))
        .arg("analyze")
        .arg(arm)
        .args(args)
        .args(["-q", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    out.join("report.html")
}

/// What a page must hold without a browser: the tables, inline figures, the command, no
/// script and nothing fetched from elsewhere.
fn check_statically(html: &str, points: usize) {
    for id in [
        "critical-points",
        "components",
        "tracking",
        "algorithmic",
        "command",
        "options",
    ] {
        assert!(html.contains(&format!("id=\"{id}\"")), "no #{id}");
    }
    assert!(html.contains("data:image/png;base64,"));
    assert!(!html.contains("<script") && !html.contains("http://") && !html.contains("https://"));
    let table = &html[html.find("id=\"critical-points\"").unwrap()..];
    let table = &table[..table.find("</table>").unwrap()];
    assert_eq!(
        table.matches("<tr>").count(),
        points + 1,
        "a row per critical point"
    );
}

fn check_in_browser(browser: &str, dir: &Path, page: &Path, points: usize) {
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    let shot = dir.join("shot.png");
    let (w, h) = (1280u32, 2400u32);
    let out = chromium(browser, &dir.join("profile"))
        .arg(format!("--window-size={w},{h}"))
        .arg(format!("--screenshot={}", shot.display()))
        .arg(&url)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = String::from_utf8_lossy(&out.stderr);
    for bad in [
        "CONSOLE",
        "Failed to load resource",
        "Not allowed to load",
        "Uncaught",
    ] {
        assert!(!log.contains(bad), "the browser logged `{bad}`:\n{log}");
    }
    // the screenshot: the requested size, and not blank
    let decoder = png::Decoder::new(std::fs::File::open(&shot).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (w, h));
    let channels = info.color_type.samples();
    let pixels: Vec<&[u8]> = buf[..info.buffer_size()].chunks(channels).collect();
    let inked = pixels
        .iter()
        .filter(|p| p[..3].iter().any(|&c| c < 200))
        .count();
    let mut colours: Vec<[u8; 3]> = pixels.iter().map(|p| [p[0], p[1], p[2]]).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        inked > pixels.len() / 100,
        "nearly blank: {inked} dark pixels"
    );
    assert!(colours.len() > 50, "{} colours", colours.len());
    // the DOM as the browser parsed it holds the tables
    let dom = chromium(browser, &dir.join("profile"))
        .arg("--dump-dom")
        .arg(&url)
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom.contains("<table id=\"critical-points\">"),
        "{}",
        &dom[..dom.len().min(500)]
    );
    let table = &dom[dom.find("id=\"critical-points\"").unwrap()..];
    let table = &table[..table.find("</table>").unwrap()];
    assert_eq!(table.matches("<tr>").count(), points + 1);
    assert_eq!(
        dom.matches("<img").count(),
        dom.matches("src=\"data:image/").count()
    );
}

#[test]
fn the_report_renders_in_a_browser() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = scratch("report");
    let four_r = dir.join("four_r.toml");
    std::fs::write(
        &four_r,
        "[[joint]]\nkind = \"revolute\"\na = 1.2\n[[joint]]\nkind = \"revolute\"\na = 1.0\n[[joint]]\nkind = \"revolute\"\na = 0.8\n[[joint]]\nkind = \"revolute\"\na = 0.6\n",
    )
    .unwrap();
    let cases = [
        (
            root.join("examples/paper.toml"),
            vec!["--grid", "64", "--frames", "4"],
            "paper",
        ),
        (
            four_r,
            vec!["--circle", "0.3,2.0", "--grid", "64", "--no-animations"],
            "four_r",
        ),
    ];
    let browser = browser();
    if browser.is_none() {
        assert!(
            std::env::var_os("NULLSPACE_REQUIRE_BROWSER").is_none(),
            "NULLSPACE_REQUIRE_BROWSER is set but no chromium was found"
        );
        eprintln!("report: no chromium on this machine; the page is checked without a browser");
    }
    for (arm, args, name) in cases {
        let case = dir.join(name);
        std::fs::create_dir_all(&case).unwrap();
        let page = analyze(&case, &arm, &args);
        let html = std::fs::read_to_string(&page).unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(case.join("out/study.json")).unwrap())
                .unwrap();
        let points = json["critical_points"].as_array().unwrap().len();
        check_statically(&html, points);
        if let Some(b) = &browser {
            check_in_browser(b, &case, &page, points);
        }
    }
}
