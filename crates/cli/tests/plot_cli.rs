//! `gaitopt plot` (the gait figure of solutions and the paper figures from sweep folders)
//! and `gaitopt animate`, on the committed solution fixture and on small summary.csv files
//! written by hand. Each test works in its own temporary folder; the figures are checked
//! for their files, titles and legend labels (SVG keeps text as text).

mod common;
use common::{fixture, gaitopt, run};

use std::path::{Path, PathBuf};

/// Runs `gaitopt plot ARGS --out OUT` and expects success.
fn plot(out: &Path, args: &[&str]) -> String {
    let (code, stdout, err) = run(gaitopt().arg("plot").args(args).arg("--out").arg(out));
    assert_eq!(code, 0, "plot {args:?}: {err}");
    stdout
}

/// Reads `dir/name.svg` and checks that `name.png` is a non-empty PNG.
fn outputs(dir: &Path, name: &str) -> String {
    let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
    assert!(svg.starts_with("<svg") && svg.len() > 1000, "{name}.svg");
    let png = std::fs::read(dir.join(format!("{name}.png"))).unwrap();
    assert!(png.len() > 10_000, "{name}.png is only {} bytes", png.len());
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png is not a PNG");
    svg
}

fn assert_has(svg: &str, texts: &[&str]) {
    for t in texts {
        assert!(svg.contains(t), "the figure lacks {t:?}");
    }
}

/// The fixture relabelled as a non-amputee: legs `right` and `left`.
fn non_amputee_text() -> String {
    std::fs::read_to_string(fixture())
        .unwrap()
        .replace("\"bio\"", "\"right\"")
        .replace("\"pros\"", "\"left\"")
        .replace("_bio\"", "_right\"")
        .replace("_pros\"", "_left\"")
}

/// A solution.json for a job: the fixture with some problem keys set.
fn job_solution(dir: &Path, job: &str, problem: &[(&str, serde_json::Value)]) {
    let text = std::fs::read_to_string(fixture()).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    for (k, v) in problem {
        let mut slot = &mut doc["problem"];
        for part in k.split('.') {
            slot = &mut slot[part];
        }
        *slot = v.clone();
    }
    let d = dir.join(job);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("solution.json"), doc.to_string()).unwrap();
}

/// A Fig. 3A-style sweep: lambda x symmetry with an extra unused column; one job did not
/// converge.
fn pareto_sweep(dir: &Path) -> PathBuf {
    let sweep = dir.join("fig3a");
    std::fs::create_dir_all(&sweep).unwrap();
    let mut csv = String::from(
        "job,status,converged,exit_code,lambda,symmetry,extra,human_cost_rate,prosthesis_cost_rate,total_cost_rate\n",
    );
    for (sym, dh, dp) in [(false, 0.0, 0.0), (true, 0.02, 0.05)] {
        for (k, l) in [0.1, 0.5, 0.8, 0.95].iter().enumerate() {
            let h = 0.03 + 0.07 * (1.0f64 - l).powf(1.5) + dh;
            let p = 0.2 * l * l + dp;
            let converged = !(sym && k == 1);
            csv.push_str(&format!(
                "\"lambda={l},symmetry={sym}\",Solve_Succeeded,{converged},0,{l},{sym},x,{h},{p},{}\n",
                l * h + (1.0 - l) * p
            ));
        }
    }
    std::fs::write(sweep.join("summary.csv"), csv).unwrap();
    sweep
}

#[test]
fn gait_of_one_solution_writes_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let stdout = plot(dir.path(), &[fixture().to_str().unwrap()]);
    assert!(
        stdout.contains("gait.svg") && stdout.contains("gait.png"),
        "{stdout}"
    );
    let svg = outputs(dir.path(), "gait");
    assert_has(
        &svg,
        &[
            "Gait over one stride: amputee, asymmetric, λ = 0.95",
            "biological leg",
            "prosthetic leg",
            "hip angle (deg)",
            "ankle angle: amputee",
            "stride (%)",
        ],
    );
}

#[test]
fn gait_of_a_non_amputee_has_right_and_left_legs() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("solution.json");
    std::fs::write(&path, non_amputee_text()).unwrap();
    plot(dir.path(), &[path.to_str().unwrap()]);
    let svg = outputs(dir.path(), "gait");
    assert_has(
        &svg,
        &["Gait over one stride: non-amputee", "right leg", "left leg"],
    );
    assert!(!svg.contains("prosthesis cost rate"));
}

#[test]
fn a_solution_without_a_legs_points_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("solution.json");
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture()).unwrap()).unwrap();
    doc["samples"]["points"]
        .as_object_mut()
        .unwrap()
        .remove("knee_pros");
    std::fs::write(&path, doc.to_string()).unwrap();
    let (code, _, err) = run(gaitopt().arg("plot").arg(&path));
    assert_eq!(code, 1);
    assert!(
        err.contains("`knee_pros`") && err.contains("solution.json"),
        "{err}"
    );
}

#[test]
fn fig2_of_several_solutions_has_a_row_per_label() {
    let dir = tempfile::tempdir().unwrap();
    let f = fixture();
    let f = f.to_str().unwrap();
    plot(
        dir.path(),
        &[
            f,
            f,
            "--figure",
            "fig2",
            "--label",
            "asymmetric",
            "--label",
            "symmetric",
        ],
    );
    let svg = outputs(dir.path(), "fig2");
    assert_has(
        &svg,
        &[
            "Fig. 2: optimal gait kinematics",
            "A: asymmetric (period",
            "A: symmetric (period",
            "knee angle: symmetric",
        ],
    );
}

#[test]
fn fig3a_from_a_hand_written_summary() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = pareto_sweep(dir.path());
    // a non-amputee reference: the fixture relabelled
    let reference = dir.path().join("non-amputee.json");
    std::fs::write(&reference, non_amputee_text()).unwrap();
    // passive prostheses in their own sweep
    let passive = dir.path().join("passive");
    std::fs::create_dir_all(&passive).unwrap();
    std::fs::write(
        passive.join("summary.csv"),
        "job,status,converged,prosthesis.stiffness,human_cost_rate,prosthesis_cost_rate\n\
         k1,ok,true,0.1,0.09,0.05\nk2,ok,true,1.5,0.1,0.09\n",
    )
    .unwrap();
    let out = dir.path().join("figs");
    plot(
        &out,
        &[
            "--figure",
            "fig3a",
            "--sweep",
            sweep.to_str().unwrap(),
            "--passive",
            passive.to_str().unwrap(),
            "--non-amputee",
            reference.to_str().unwrap(),
        ],
    );
    let svg = outputs(&out, "fig3a");
    assert_has(
        &svg,
        &[
            "Fig. 3A: human vs prosthesis cost rate",
            "asymmetric",
            "symmetric",
            "λ = 0.1",
            "λ = 0.95",
            "human cost rate (non-dimensional)",
            "prosthesis cost rate (non-dimensional)",
            "non-amputee: 0.1463",
            "replacement strategy: 0.1064",
            "passive prosthesis (stiffness K)",
            "K = 1.5",
            // the job that did not converge is named, not drawn
            "Not drawn (1 did not converge or did not run)",
            "lambda=0.5,symmetry=true",
        ],
    );
}

#[test]
fn a_front_grouped_by_another_key_says_so_in_its_title() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = pareto_sweep(dir.path());
    let s = sweep.to_str().unwrap();
    plot(
        dir.path(),
        &[
            "--figure", "fig3a", "--sweep", s, "--group", "extra", "--format", "svg",
        ],
    );
    let svg = std::fs::read_to_string(dir.path().join("fig3a.svg")).unwrap();
    assert_has(&svg, &["one line per extra"]);
    assert!(!svg.contains("without and with symmetry"));
}

#[test]
fn fig4b_and_s3_group_by_speed_and_panel_by_cost_model() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("fig4b");
    std::fs::create_dir_all(&sweep).unwrap();
    let mut csv = String::from(
        "job,status,converged,speed,cost_model,lambda,human_cost_rate,prosthesis_cost_rate\n",
    );
    for (v, m) in [(0.7, "alexander-minetti"), (1.3, "work")] {
        for l in [0.1, 0.9] {
            csv.push_str(&format!(
                "j{v}-{l},ok,true,{v},{m},{l},{},{}\n",
                0.05 * v * (1.1 - l),
                0.1 * l
            ));
        }
    }
    std::fs::write(sweep.join("summary.csv"), csv).unwrap();
    let s = sweep.to_str().unwrap();
    plot(&sweep, &["--figure", "fig4b", "--sweep", s]);
    assert_has(
        &outputs(&sweep, "fig4b"),
        &[
            "Fig. 4B: Pareto fronts for walking speeds",
            "0.7 m/s",
            "1.3 m/s",
            "Every job converged.",
        ],
    );
    plot(&sweep, &["--figure", "s3", "--sweep", s]);
    assert_has(
        &outputs(&sweep, "s3"),
        &["Fig. S3", "Alexander-Minetti", "work-based"],
    );
}

#[test]
fn fig3b_reads_each_jobs_solution() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("sweep");
    std::fs::create_dir_all(&sweep).unwrap();
    let mut csv = String::from("job,status,converged,lambda,symmetry\n");
    for (l, sym) in [(0.5, false), (0.95, false), (0.95, true)] {
        let job = format!("l{l}-s{sym}");
        csv.push_str(&format!("{job},ok,true,{l},{sym}\n"));
        job_solution(
            &sweep,
            &job,
            &[("lambda", l.into()), ("symmetry", sym.into())],
        );
    }
    std::fs::write(sweep.join("summary.csv"), csv).unwrap();
    plot(
        &sweep,
        &["--figure", "fig3b", "--sweep", sweep.to_str().unwrap()],
    );
    assert_has(
        &outputs(&sweep, "fig3b"),
        &[
            "Fig. 3B: prosthesis torque",
            "asymmetric",
            "symmetric",
            "λ = 0.5",
            "prosthesis torque (N m)",
        ],
    );
}

#[test]
fn s4_fits_a_line_per_lambda_and_prints_r2() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("mass");
    std::fs::create_dir_all(&sweep).unwrap();
    let mut csv = String::from(
        "job,status,converged,prosthesis.mass_factor,lambda,human_cost_rate,prosthesis_cost_rate\n",
    );
    for m in [0.5, 1.0, 1.5] {
        for l in [0.5, 0.95] {
            // exact lines: human = 0.05 + 0.01 m, prosthesis = 0.1 l + 0.02 m
            csv.push_str(&format!(
                "m{m}l{l},ok,true,{m},{l},{},{}\n",
                0.05 + 0.01 * m,
                0.1 * l + 0.02 * m
            ));
        }
    }
    std::fs::write(sweep.join("summary.csv"), csv).unwrap();
    plot(
        &sweep,
        &["--figure", "s4", "--sweep", sweep.to_str().unwrap()],
    );
    assert_has(
        &outputs(&sweep, "s4"),
        &[
            "Fig. S4",
            "λ = 0.5: 0.0500 + 0.0100 m, R² = 1.000",
            "λ = 0.95: 0.0950 + 0.0200 m, R² = 1.000",
            "prosthetic foot mass (× biological foot)",
        ],
    );
}

#[test]
fn s5_draws_each_leg_with_and_without_symmetry() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("duty");
    std::fs::create_dir_all(&sweep).unwrap();
    std::fs::write(
        sweep.join("summary.csv"),
        "job,status,converged,lambda,symmetry,duty_factor_bio,duty_factor_pros\n\
         a,ok,true,0.1,false,0.6,0.62\nb,ok,true,0.95,false,0.55,0.66\n\
         c,ok,true,0.1,true,0.6,0.6\nd,ok,true,0.95,true,0.59,0.61\n",
    )
    .unwrap();
    plot(
        &sweep,
        &["--figure", "s5", "--sweep", sweep.to_str().unwrap()],
    );
    assert_has(
        &outputs(&sweep, "s5"),
        &[
            "Fig. S5: duty factor",
            "biological leg, asymmetric",
            "prosthetic leg, symmetric",
            "duty factor (stance time / stride time)",
        ],
    );
}

#[test]
fn table_s5_writes_markdown_and_csv_beside_the_papers_values() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("s3");
    std::fs::create_dir_all(&sweep).unwrap();
    std::fs::write(
        sweep.join("summary.csv"),
        "job,status,converged,cost_model,lambda,human_cost_rate\n\
         am,ok,true,alexander-minetti,0.95,0.0312\nam5,ok,true,alexander-minetti,0.5,0.07\n\
         w,ok,false,work,0.95,0.03\n",
    )
    .unwrap();
    let reference = dir.path().join("ref");
    std::fs::create_dir_all(&reference).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&non_amputee_text()).unwrap();
    doc["summary"]["human_cost_rate"] = 0.1054.into();
    doc["summary"]["ankle_muscle_cost_share"] = serde_json::json!({"right": 0.41, "left": 0.40});
    std::fs::write(reference.join("solution.json"), doc.to_string()).unwrap();
    let out = dir.path().join("out");
    let stdout = plot(
        &out,
        &[
            "--figure",
            "table-s5",
            "--sweep",
            sweep.to_str().unwrap(),
            "--non-amputee",
            reference.to_str().unwrap(),
        ],
    );
    // 0.1054 x (1 - 0.41) = 0.0622 (41%); 0.0312 is 70% below 0.1054
    let row = "| Alexander-Minetti | 0.1054 | 0.0622 (41%) | 0.0312 (70%) | 0.1054 | 0.0622 (41%) | 0.0312 (73%) |";
    assert!(stdout.contains(row), "{stdout}");
    let md = std::fs::read_to_string(out.join("table-s5.md")).unwrap();
    assert!(md.contains(row), "{md}");
    // the work-based job did not converge: no amputee value
    assert!(md.contains("| work-based | – | – | – | 0.0437 |"), "{md}");
    let csv = std::fs::read_to_string(out.join("table-s5.csv")).unwrap();
    assert!(
        csv.starts_with("cost_model,non_amputee,ankle_share,replacement"),
        "{csv}"
    );
    assert!(
        csv.contains("alexander-minetti,0.105400,0.410000,0.062186,41.0,0.031200,70.4,am,0.105400,0.062200,41.0,0.031200,73.0"),
        "{csv}"
    );
}

#[test]
fn a_missing_column_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("bad");
    std::fs::create_dir_all(&sweep).unwrap();
    std::fs::write(
        sweep.join("summary.csv"),
        "job,status,converged,lambda,symmetry,prosthesis_cost_rate\na,ok,true,0.5,false,0.1\n",
    )
    .unwrap();
    let (code, _, err) = run(gaitopt()
        .args(["plot", "--figure", "fig3a", "--sweep"])
        .arg(&sweep));
    assert_eq!(code, 1);
    assert!(
        err.contains("`human_cost_rate`") && err.contains("summary.csv"),
        "{err}"
    );
    assert!(err.contains("fig3a"), "{err}");
}

#[test]
fn a_missing_job_column_is_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("summary.csv"), "name,converged\na,true\n").unwrap();
    let (code, _, err) = run(gaitopt()
        .args(["plot", "--figure", "s5", "--sweep"])
        .arg(dir.path()));
    assert_eq!(code, 1);
    assert!(err.contains("`job`"), "{err}");
}

#[test]
fn a_missing_sweep_or_solution_is_named() {
    let (code, _, err) =
        run(gaitopt().args(["plot", "--figure", "fig4a", "--sweep", "/no/such/sweep"]));
    assert_eq!(code, 1);
    assert!(err.contains("/no/such/sweep/summary.csv"), "{err}");
    let (code, _, err) = run(gaitopt().args(["plot", "/no/such/solution.json"]));
    assert_eq!(code, 3, "invalid input");
    assert!(err.contains("/no/such/solution.json"), "{err}");
    let (code, _, err) = run(gaitopt().args(["plot", "--figure", "fig3b"]));
    assert_eq!(code, 1);
    assert!(err.contains("--sweep"), "{err}");
}

#[test]
fn an_unknown_figure_is_named_with_the_choices() {
    let (code, _, err) = run(gaitopt().args(["plot", "--figure", "fig9", "--sweep", "x"]));
    assert_eq!(code, 2);
    assert!(
        err.contains("fig9") && err.contains("fig3a") && err.contains("table-s5"),
        "{err}"
    );
}

#[test]
fn kinetics_of_one_solution_draw_every_part_and_each_part_alone() {
    let dir = tempfile::tempdir().unwrap();
    let fixture = fixture();
    let f = fixture.to_str().unwrap();
    let out = plot(dir.path(), &[f, "--figure", "kinetics"]);
    assert!(out.contains("kinetics.svg"), "{out}");
    let svg = outputs(dir.path(), "kinetics");
    assert_has(
        &svg,
        &[
            "Kinetics over one stride: amputee",
            "ground reaction force, fore-aft",
            "hip moment",
            "ankle power",
            "vasti, force",
            "tibialis_anterior, activation",
            "heel height",
            "biological leg",
            "prosthetic leg",
            "shaded: stance",
        ],
    );
    for (kind, caption) in [
        ("grf", "ground reaction force, vertical"),
        ("moments", "knee moment"),
        ("muscles", "soleus, force"),
        ("clearance", "toe height"),
    ] {
        plot(dir.path(), &[f, "--figure", kind]);
        let svg = outputs(dir.path(), kind);
        assert_has(&svg, &[caption]);
        assert!(
            !svg.contains("hip moment") || kind == "moments",
            "{kind} draws only its part"
        );
    }
}

#[test]
fn kinetics_of_a_non_amputee_have_right_and_left_legs() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("solution.json");
    std::fs::write(&path, non_amputee_text()).unwrap();
    plot(
        dir.path(),
        &[
            path.to_str().unwrap(),
            "--figure",
            "moments",
            "--format",
            "both",
        ],
    );
    let svg = outputs(dir.path(), "moments");
    assert_has(&svg, &["right leg", "left leg", "non-amputee"]);
}

#[test]
fn kinetics_draw_one_solution_at_a_time() {
    let dir = tempfile::tempdir().unwrap();
    let f = fixture();
    let (code, _, err) = run(gaitopt()
        .arg("plot")
        .arg(&f)
        .arg(&f)
        .args(["--figure", "kinetics", "--out"])
        .arg(dir.path()));
    assert_ne!(code, 0);
    assert!(
        err.contains("kinetics draws one solution; 2 were given"),
        "{err}"
    );
    assert!(!dir.path().join("kinetics.svg").exists());
}

#[test]
fn sweep_figures_refuse_solution_files() {
    let (code, _, err) = run(gaitopt()
        .arg("plot")
        .arg(fixture())
        .args(["--figure", "fig3a"]));
    assert_eq!(code, 1);
    assert!(err.contains("--sweep"), "{err}");
}

#[test]
fn animate_writes_a_looping_smil_svg_at_real_time_speed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.svg");
    let (code, _, err) = run(gaitopt()
        .arg("animate")
        .arg(fixture())
        .arg("--out")
        .arg(&out));
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<svg"));
    assert!(svg.contains("repeatCount=\"indefinite\""));
    assert!(
        svg.contains("stroke=\"#1f5fbf\""),
        "the prosthetic leg is blue"
    );
    // two strides of 3.54265 x sqrt(0.9538 / 9.81) s each
    let expected = 2.0 * 3.54265 * (0.9538f64 / 9.81).sqrt();
    let dur: f64 = svg
        .split("dur=\"")
        .nth(1)
        .and_then(|s| s.split('s').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!((dur - expected).abs() < 1e-3, "{dur} vs {expected}");
    // every animated attribute has the same number of frames
    let counts: Vec<usize> = svg
        .split("values=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap().split(';').count())
        .collect();
    assert!(
        counts.len() > 40 && counts.iter().all(|&c| c == counts[0] && c > 30),
        "{counts:?}"
    );
}
