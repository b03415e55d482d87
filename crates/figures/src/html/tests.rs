use super::*;
use gaitopt_results::summary::SummaryFile;
use serde_json::json;
use std::path::{Path, PathBuf};

fn fixture_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../cli/tests/golden/opensim-amputee.json")
}

fn fixture() -> Solution {
    Solution::load(&fixture_path()).unwrap()
}

/// Every `src=` and `href=` of the page that points outside it (anything but a relative
/// file or a fragment), and every element that loads a resource.
fn external_references(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        for (k, _) in html.match_indices(attr) {
            let rest = &html[k + attr.len()..];
            let value = &rest[..rest.find('"').unwrap_or(rest.len())];
            if value.contains("://") || value.starts_with("//") {
                out.push(value.to_string());
            }
        }
    }
    for tag in ["<link", "<script src", "<img", "<iframe", "@import", "url("] {
        if html.contains(tag) {
            out.push(tag.to_string());
        }
    }
    out
}

#[test]
fn a_solutions_page_holds_status_summary_search_walk_figures_and_problem() {
    let s = fixture();
    let html = solution_page(&s).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    for id in [
        "status", "summary", "search", "walk", "figures", "report", "problem",
    ] {
        assert!(
            html.contains(&format!("id=\"{id}\"")),
            "section {id} missing"
        );
    }
    assert!(
        html.contains("Converged: solver status Solve_Succeeded"),
        "{}",
        &html[..2000]
    );
    // three inline SVGs: the walk, the gait figure, the kinetics figure
    assert_eq!(html.matches("<svg").count(), 3);
    assert!(!html.contains("<?xml"));
    // the player: its controls and a loop as long as two strides in real time
    for id in ["walk-player", "walk-play", "walk-scrub", "walk-clock"] {
        assert!(html.contains(&format!("id=\"{id}\"")), "{id}");
    }
    let lap = 2.0 * s.summary.stride_time * s.units.time_s();
    assert!(html.contains(&format!("data-loop=\"{lap:.4}\"")));
    assert!(html.contains("<animate"), "the walk is animated");
    assert!(html.contains("pauseAnimations") && html.contains("setCurrentTime"));
    // the summary's numbers, in SI too
    let torque = s.summary.prosthesis.peak_torque * s.units.torque_nm();
    assert!(html.contains(&format!("{torque:.1} N m")));
    assert!(html.contains("lowest swing clearance, prosthetic leg"));
    assert_eq!(external_references(&html), Vec::<String>::new());
}

#[test]
fn an_unconverged_solutions_page_says_so_first() {
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture_path()).unwrap()).unwrap();
    doc["status"]["converged"] = json!(false);
    doc["status"]["solver_status"] = json!("Restoration_Failed");
    let s = Solution::parse(&doc.to_string(), Path::new("s.json")).unwrap();
    let html = solution_page(&s).unwrap();
    assert!(html.contains("class=\"status bad\">NOT CONVERGED: solver status Restoration_Failed"));
    assert!(
        html.contains("NOT CONVERGED: Restoration_Failed"),
        "the figures carry the mark too"
    );
}

#[test]
fn a_non_amputees_search_table_has_no_prosthesis_column() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../cli/tests/golden/opensim-non-amputee.json"),
    )
    .unwrap();
    let s = Solution::parse(&text, Path::new("s.json")).unwrap();
    let html = solution_page(&s).unwrap();
    let search = &html[html.find("id=\"search\"").unwrap()..html.find("id=\"walk\"").unwrap()];
    assert!(
        search.contains("<th>human</th>") && !search.contains("<th>prosthesis</th>"),
        "{search}"
    );
    let amputee = solution_page(&fixture()).unwrap();
    assert!(amputee.contains("<th>objective</th><th>human</th><th>prosthesis</th>"));
}

#[test]
fn text_from_the_file_is_escaped() {
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture_path()).unwrap()).unwrap();
    doc["status"]["solver_status"] = json!("<script>alert(1)</script>");
    let s = Solution::parse(&doc.to_string(), Path::new("s.json")).unwrap();
    let html = solution_page(&s).unwrap();
    assert!(!html.contains("<script>alert"));
    assert!(html.contains("&lt;script&gt;alert(1)"));
}

/// A sweep folder of two lambdas x symmetry from the fixture; the symmetric 0.5 job has
/// a page of its own, the free 0.9 one was beaten.
fn sweep(dir: &Path) {
    let text = std::fs::read_to_string(fixture_path()).unwrap();
    let mut rows = Vec::new();
    let mut dirs = std::collections::BTreeMap::new();
    for (k, (lambda, sym)) in [(0.5, false), (0.5, true), (0.9, false), (0.9, true)]
        .into_iter()
        .enumerate()
    {
        let job = format!("lambda={lambda}_symmetry={sym}");
        let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
        doc["problem"]["lambda"] = json!(lambda);
        doc["problem"]["symmetry"] = json!(sym);
        std::fs::create_dir_all(dir.join(&job)).unwrap();
        std::fs::write(dir.join(&job).join("solution.json"), doc.to_string()).unwrap();
        let h = 0.2 - 0.1 * lambda + if sym { 0.02 } else { 0.0 };
        let p = 0.3 * lambda;
        rows.push(
            json!({"job": job, "status": "Solve_Succeeded", "converged": true, "lambda": lambda,
                   "symmetry": sym, "human_cost_rate": h, "prosthesis_cost_rate": p,
                   "total_cost_rate": lambda * h + (1.0 - lambda) * p, "certified": k != 2,
                   "repairs": 0, "duty_factor_bio": 0.6, "duty_factor_pros": 0.55})
            .as_object()
            .unwrap()
            .clone(),
        );
        dirs.insert(job.clone(), job);
    }
    std::fs::write(
        dir.join("lambda=0.5_symmetry=true/report.html"),
        "<!DOCTYPE html>",
    )
    .unwrap();
    let columns = [
        "job",
        "status",
        "converged",
        "lambda",
        "symmetry",
        "human_cost_rate",
        "prosthesis_cost_rate",
        "total_cost_rate",
        "duty_factor_bio",
        "duty_factor_pros",
        "certified",
        "repairs",
    ];
    let summary = SummaryFile {
        format: Some(gaitopt_results::summary::FORMAT.into()),
        sweep: Some("fig3a.toml".into()),
        varied: vec!["lambda".into(), "symmetry".into()],
        columns: columns.map(String::from).to_vec(),
        jobs: rows
            .iter()
            .map(|r| r["job"].as_str().unwrap().to_string())
            .collect(),
        rows,
        dirs,
        certify: Some(json!({"rounds": 2})),
        ..SummaryFile::default()
    };
    summary.write(&dir.join("summary.json")).unwrap();
    std::fs::write(
        dir.join("summary.csv"),
        gaitopt_results::summary::to_csv(
            &summary.columns,
            &summary.table_rows(&dir.join("summary.json")).unwrap(),
        ),
    )
    .unwrap();
}

#[test]
fn a_sweeps_page_links_every_job_and_draws_its_front() {
    let dir = tempfile::tempdir().unwrap();
    sweep(dir.path());
    let html = sweep_page(dir.path()).unwrap();
    assert!(html.contains("<h1>Sweep fig3a.toml</h1>"));
    assert!(
        html.contains(
            "4 of 4 jobs converged (4 in the sweep); certified 3 of 4 marked jobs after 2 rounds"
        ),
        "{}",
        &html[..3000]
    );
    assert!(
        html.contains("href=\"lambda=0.5_symmetry=true/report.html\""),
        "a job with a page links to it"
    );
    assert!(
        html.contains("href=\"lambda=0.5_symmetry=false/solution.json\""),
        "else to its solution"
    );
    assert_eq!(
        html.matches("<tr class=\"bad\">").count(),
        1,
        "the beaten job is marked"
    );
    assert!(html.contains("id=\"front\"") && html.matches("<svg").count() == 1);
    for col in [
        "duty_factor_bio",
        "certified",
        "human_cost_rate",
        "symmetry",
    ] {
        assert!(html.contains(&format!("<th>{col}</th>")), "{col}");
    }
    assert_eq!(external_references(&html), Vec::<String>::new());
}

#[test]
fn a_folder_without_a_sweep_summary_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let e = sweep_page(dir.path()).unwrap_err().to_string();
    assert!(e.contains("summary.json"), "{e}");
}
