//! `gaitopt report --html`: the page of a solution and of a sweep, written by the binary
//! and opened in a real browser, Debian's `chromium` run headless (`scripts/test.sh`
//! installs it when missing; without it these tests fail, they are not skipped). The
//! browser loads the page from disk with the network unused, runs its script for a few
//! seconds of virtual time and dumps the resulting document: the walk's clock must have
//! advanced, the console must have stayed silent, and a screenshot must come out.

mod common;
use common::{gaitopt, run};

use std::path::{Path, PathBuf};
use std::process::Command;

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/opensim-amputee.json")
}

/// A folder holding the default-case solution, and its page written by the binary.
fn page(dir: &Path) -> PathBuf {
    let sol = dir.join("amputee");
    std::fs::create_dir_all(&sol).unwrap();
    std::fs::copy(fixture(), sol.join("solution.json")).unwrap();
    let (code, out, err) = run(gaitopt().args(["report", "--html"]).arg(&sol));
    assert_eq!(code, 0, "{err}");
    let html = sol.join("report.html");
    assert!(out.contains(&format!("wrote {}", html.display())), "{out}");
    html
}

fn chromium() -> Command {
    let found = Command::new("chromium")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    assert!(
        found,
        "Debian's chromium is needed to test the HTML report: apt-get install chromium (scripts/test.sh does so)"
    );
    let mut c = Command::new("chromium");
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--disable-extensions",
        "--enable-logging=stderr",
        "--v=0",
    ]);
    c
}

/// The page's document after `ms` of virtual time, and the browser's log lines that
/// carry the page's console output.
fn open(html: &Path, ms: u32) -> (String, Vec<String>) {
    let (code, dom, log) = run(chromium()
        .arg(format!("--virtual-time-budget={ms}"))
        .arg("--dump-dom")
        .arg(format!("file://{}", html.display())));
    assert_eq!(code, 0, "chromium failed: {log}");
    let console = log
        .lines()
        .filter(|l| l.contains("CONSOLE"))
        .map(String::from)
        .collect();
    (dom, console)
}

/// The value of attribute `attr` on the element with id `id` in a dumped document.
fn attribute(dom: &str, id: &str, attr: &str) -> Option<String> {
    let at = dom.find(&format!("id=\"{id}\""))?;
    let start = dom[..at].rfind('<')?;
    let end = at + dom[at..].find('>')?;
    let tag = &dom[start..end];
    let k = tag.find(&format!("{attr}=\""))? + attr.len() + 2;
    Some(tag[k..k + tag[k..].find('"')?].to_string())
}

#[test]
fn the_solution_page_renders_without_console_errors_and_its_walk_advances() {
    let dir = tempfile::tempdir().unwrap();
    let html = page(dir.path());
    let (early, console) = open(&html, 200);
    assert!(console.is_empty(), "console output: {console:?}");
    let (late, console) = open(&html, 3000);
    assert!(console.is_empty(), "console output: {console:?}");
    let time = |dom: &str| -> f64 {
        attribute(dom, "walk-player", "data-time")
            .unwrap_or_else(|| {
                panic!(
                    "the player set no time: {:.400}",
                    &dom[dom.find("walk-player").unwrap_or(0)..]
                )
            })
            .parse()
            .unwrap()
    };
    let loop_s: f64 = attribute(&late, "walk-player", "data-loop")
        .unwrap()
        .parse()
        .unwrap();
    let (t0, t1) = (time(&early), time(&late));
    // 3 s of virtual time, modulo the loop: the clock has moved, and by about 3 s
    let moved = (t1 - t0).rem_euclid(loop_s);
    assert!(
        moved > 0.5,
        "the walk did not advance: {t0} s after 0.2 s, {t1} s after 3 s (loop {loop_s} s)"
    );
    assert_eq!(
        attribute(&late, "walk-player", "data-playing").as_deref(),
        Some("true")
    );
    // the scrubber follows the clock
    let scrub: f64 = attribute(&late, "walk-scrub", "value")
        .unwrap()
        .parse()
        .unwrap();
    assert!((0.0..=loop_s).contains(&scrub));
}

#[test]
fn the_solution_page_draws_a_screenshot_in_the_browser() {
    let dir = tempfile::tempdir().unwrap();
    let html = page(dir.path());
    let shot = dir.path().join("shot.png");
    let (code, _, log) = run(chromium()
        .arg(format!("--screenshot={}", shot.display()))
        .arg("--window-size=1400,2400")
        .arg("--virtual-time-budget=1000")
        .arg(format!("file://{}", html.display())));
    assert_eq!(code, 0, "{log}");
    let png = std::fs::read(&shot).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(
        png.len() > 50_000,
        "a near-empty screenshot: {} bytes",
        png.len()
    );
}

#[test]
fn a_sweep_page_renders_without_console_errors_and_links_its_jobs() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("fig3a");
    for (lambda, job) in [(0.5, "lambda=0.5"), (0.9, "lambda=0.9")] {
        std::fs::create_dir_all(sweep.join(job)).unwrap();
        let mut doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(fixture()).unwrap()).unwrap();
        doc["problem"]["lambda"] = serde_json::json!(lambda);
        std::fs::write(sweep.join(job).join("solution.json"), doc.to_string()).unwrap();
    }
    let summary = serde_json::json!({
        "format": "gaitopt-sweep-summary/1", "sweep": "fig3a.toml", "varied": ["lambda"],
        "jobs": ["lambda=0.5", "lambda=0.9"],
        "columns": ["job", "status", "converged", "lambda", "human_cost_rate", "prosthesis_cost_rate", "total_cost_rate"],
        "rows": [
            {"job": "lambda=0.5", "status": "Solve_Succeeded", "converged": true, "lambda": 0.5,
             "human_cost_rate": 0.2, "prosthesis_cost_rate": 0.1, "total_cost_rate": 0.15},
            {"job": "lambda=0.9", "status": "Solve_Succeeded", "converged": true, "lambda": 0.9,
             "human_cost_rate": 0.15, "prosthesis_cost_rate": 0.4, "total_cost_rate": 0.175}],
        "dirs": {"lambda=0.5": "lambda=0.5", "lambda=0.9": "lambda=0.9"}
    });
    std::fs::write(sweep.join("summary.json"), summary.to_string()).unwrap();
    std::fs::write(
        sweep.join("summary.csv"),
        "job,status,converged,lambda,human_cost_rate,prosthesis_cost_rate,total_cost_rate\n\
         lambda=0.5,Solve_Succeeded,true,0.5,0.2,0.1,0.15\nlambda=0.9,Solve_Succeeded,true,0.9,0.15,0.4,0.175\n",
    )
    .unwrap();
    // one job's own page first: the sweep's page links to it
    let (code, _, err) = run(gaitopt()
        .args(["report", "--html"])
        .arg(sweep.join("lambda=0.9")));
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run(gaitopt().args(["report", "--html"]).arg(&sweep));
    assert_eq!(code, 0, "{err}");
    let html = sweep.join("report.html");
    let (dom, console) = open(&html, 500);
    assert!(console.is_empty(), "console output: {console:?}");
    assert!(
        dom.contains("href=\"lambda=0.9/report.html\""),
        "{dom:.2000}"
    );
    assert!(dom.contains("href=\"lambda=0.5/solution.json\""));
    assert!(dom.contains("id=\"front\""));
    // the page refuses to be replaced without --force, and is replaced with it
    let (code, _, err) = run(gaitopt().args(["report", "--html"]).arg(&sweep));
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("report.html exists; give --force"), "{err}");
    let (code, _, err) = run(gaitopt().args(["report", "--html", "--force"]).arg(&sweep));
    assert_eq!(code, 0, "{err}");
}
