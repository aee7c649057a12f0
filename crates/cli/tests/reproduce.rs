//! `hrlnav reproduce --quick` into a temporary directory: every item of the report is
//! produced, each figure a well-formed SVG with data in it, each table with its rows, and
//! the README names every item.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The items the report must hold (issue 16's list, as far as today's code computes it).
const ITEMS: [&str; 20] = [
    "fig-2.3",
    "fig-2.4",
    "fig-2.5",
    "table-2.1.3",
    "reward-3.4.1",
    "fig-3.11",
    "fig-3.12",
    "fig-3.14",
    "fig-3.16",
    "fig-3.17",
    "table-3.4",
    "table-3.4-recipes",
    "fig-4.3-4.6-maze1",
    "fig-4.3-4.6-maze2",
    "fig-4.9",
    "fig-4.7",
    "table-4-presets",
    "table-flat",
    "fig-A",
    "fig-B.4",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Checks that `text` is one well-formed XML element tree rooted at `<svg>`: every tag
/// closed in order, attributes quoted, no bare `<` or `&` in text. Returns the number
/// of elements.
fn well_formed(text: &str) -> Result<usize, String> {
    let mut stack: Vec<&str> = Vec::new();
    let mut elements = 0;
    let mut rest = text.trim();
    if !rest.starts_with("<svg") {
        return Err("does not start with <svg".into());
    }
    while !rest.is_empty() {
        let Some(open) = rest.find('<') else {
            if !stack.is_empty() {
                return Err(format!("unclosed <{}>", stack.join("> <")));
            }
            break;
        };
        check_text(&rest[..open])?;
        let tail = &rest[open..];
        let close = tag_end(tail).ok_or("a tag is not closed")?;
        let tag = &tail[1..close];
        if let Some(name) = tag.strip_prefix('/') {
            match stack.pop() {
                Some(top) if top == name.trim() => {}
                other => return Err(format!("</{name}> closes {other:?}")),
            }
        } else {
            let self_closing = tag.ends_with('/');
            let body = tag.trim_end_matches('/');
            let name = body.split_whitespace().next().ok_or("an empty tag")?;
            check_attributes(&body[name.len()..])?;
            elements += 1;
            if !self_closing {
                stack.push(name);
            }
        }
        rest = &tail[close + 1..];
        if stack.is_empty() && !rest.trim().is_empty() {
            return Err("content after the root element".into());
        }
    }
    if !stack.is_empty() {
        return Err(format!("unclosed <{}>", stack.join("> <")));
    }
    Ok(elements)
}

/// The index of the `>` that ends the tag at the start of `s`, outside quotes.
fn tag_end(s: &str) -> Option<usize> {
    let mut quoted = false;
    for (i, c) in s.char_indices() {
        match c {
            '"' => quoted = !quoted,
            '>' if !quoted => return Some(i),
            _ => {}
        }
    }
    None
}

fn check_text(t: &str) -> Result<(), String> {
    for (i, _) in t.match_indices('&') {
        let ent = &t[i..];
        if !["&amp;", "&lt;", "&gt;", "&quot;", "&#"]
            .iter()
            .any(|e| ent.starts_with(e))
        {
            return Err(format!("a bare & in {:?}", &t[i..(i + 12).min(t.len())]));
        }
    }
    if t.contains('>') {
        return Err(format!("a stray > in {t:?}"));
    }
    Ok(())
}

fn check_attributes(mut a: &str) -> Result<(), String> {
    loop {
        a = a.trim_start();
        if a.is_empty() {
            return Ok(());
        }
        let eq = a
            .find('=')
            .ok_or_else(|| format!("attribute without value: {a:?}"))?;
        let name = a[..eq].trim();
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Err(format!("bad attribute name {name:?}"));
        }
        let v = a[eq + 1..].trim_start();
        let v = v
            .strip_prefix('"')
            .ok_or_else(|| format!("unquoted attribute {name}"))?;
        let end = v.find('"').ok_or("unterminated attribute")?;
        check_text(&v[..end])?;
        a = &v[end + 1..];
    }
}

/// Data in a figure: a drawn line with at least two points, more cells than a frame, or
/// at least two scatter points (outlined circles; a legend's marks have no outline).
fn has_data(svg: &str) -> bool {
    let lines = svg
        .split("<path d=\"")
        .skip(1)
        .any(|p| p.split('"').next().is_some_and(|d| d.contains('L')));
    let cells = svg.matches("<rect").count() > 20;
    let points = svg
        .split("<circle")
        .skip(1)
        .filter(|c| c.split('>').next().is_some_and(|t| t.contains("stroke=")))
        .count()
        >= 2;
    lines || cells || points
}

#[test]
fn svg_checker_refuses_broken_documents() {
    #[track_caller]
    fn check(text: &str, ok: bool) {
        assert_eq!(well_formed(text).is_ok(), ok, "{text}");
    }
    check(r#"<svg a="1"><g><rect x="0"/></g></svg>"#, true);
    check(r#"<svg><text>a &amp; b</text></svg>"#, true);
    check(r#"<svg><g></svg>"#, false);
    check(r#"<svg><text>a & b</text></svg>"#, false);
    check(r#"<svg><rect x=0/></svg>"#, false);
    check(r#"<svg></svg><svg></svg>"#, false);
    check(r#"<html></html>"#, false);
    assert!(has_data(r#"<svg><path d="M0,0 L1,1"/></svg>"#));
    assert!(!has_data(r#"<svg><path d="M0,0 "/><rect/></svg>"#));
    assert!(has_data(
        r#"<svg><circle r="4" stroke="red"/><circle r="4" stroke="red"/></svg>"#
    ));
    assert!(!has_data(
        r#"<svg><circle r="4" fill="red"/><circle r="4" fill="red"/></svg>"#
    ));
}

#[test]
fn quick_report_produces_every_item() {
    let out = std::env::temp_dir().join(format!("hrlnav-reproduce-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let run = Command::new(env!("CARGO_BIN_EXE_hrlnav"))
        .current_dir(root())
        .args(["--json", "reproduce", "--quick", "--out"])
        .arg(&out)
        .output()
        .expect("hrlnav runs");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "hrlnav reproduce failed: {stderr}");
    // A progress line per item group.
    assert!(
        stderr.lines().filter(|l| l.starts_with('[')).count() >= 10,
        "{stderr}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&run.stdout).expect("one JSON object on stdout");
    let items = json["items"].as_array().expect("items");
    let ids: Vec<&str> = items.iter().filter_map(|i| i["id"].as_str()).collect();
    assert_eq!(ids, ITEMS, "the report's items");
    let readme = std::fs::read_to_string(out.join("README.md")).expect("README.md");
    for item in items {
        let id = item["id"].as_str().unwrap_or("");
        for key in ["figure", "caption", "thesis", "ours", "command", "differs"] {
            let v = item[key].as_str().unwrap_or("");
            assert!(!v.is_empty(), "{id}: empty {key}");
        }
        assert!(
            readme.contains(item["caption"].as_str().unwrap_or("?")),
            "{id}: caption not in README"
        );
        let figures = item["figures"].as_array().expect("figures");
        let localise_off = id == "fig-B.4" && !cfg!(feature = "localise");
        // A table item (Table 3.4, the 27 configurations) has its rows instead of a figure.
        let table_item = id.starts_with("table-");
        assert!(
            !figures.is_empty() || localise_off || table_item,
            "{id}: no figure"
        );
        for f in figures {
            let name = f.as_str().expect("file name");
            let text = std::fs::read_to_string(out.join(name)).expect(name);
            let n = well_formed(&text).unwrap_or_else(|e| panic!("{id} {name}: {e}"));
            assert!(n > 5 && has_data(&text), "{id} {name}: no data drawn");
            let bad = ["NaN", "\"inf", ",inf", "inf,", "\"-inf"];
            assert!(
                !bad.iter().any(|b| text.contains(b)),
                "{id} {name}: a NaN or infinity"
            );
            assert!(
                readme.contains(&format!("]({name})")),
                "{id}: {name} not linked"
            );
        }
        for t in item["tables"].as_array().expect("tables") {
            let width = t["header"].as_array().map_or(0, |h| h.len());
            let rows = t["rows"].as_array().expect("rows");
            assert!(!rows.is_empty(), "{id}: a table without rows");
            for r in rows {
                assert_eq!(r.as_array().map_or(0, |r| r.len()), width, "{id}: {r}");
                let first = r[0].as_str().unwrap_or("");
                assert!(readme.contains(first), "{id}: row {first:?} not in README");
            }
        }
    }
    // Table sizes the thesis fixes: 27 configurations, 3 door actions.
    let rows = |id: &str| {
        items
            .iter()
            .find(|i| i["id"] == id)
            .and_then(|i| i["tables"][0]["rows"].as_array())
            .map_or(0, |r| r.len())
    };
    assert_eq!(rows("table-2.1.3"), 27);
    assert_eq!(rows("table-3.4"), 3);
    // The thesis's row, then each recipe by each protocol.
    assert_eq!(rows("table-3.4-recipes"), 1 + 2 * 2);
    // Each preset on maze 1 and maze 2.
    assert_eq!(rows("table-4-presets"), 4);
    // Each learner on maze 1 and maze 2.
    assert_eq!(rows("table-flat"), 4);
    let _ = std::fs::remove_dir_all(&out);
}

/// `--thesis-study FILE`: a thesis-recipe study saved by `hrlnav skills study --json`
/// stands in for the report's own thesis-recipe training in Table 3.4 (its seeds, its
/// corridor steps, the file named); a file that is no such study is refused, naming it.
#[test]
fn a_saved_thesis_study_stands_in_for_the_trained_one() {
    let dir = std::env::temp_dir().join(format!("hrlnav-thesis-study-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let hrlnav = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_hrlnav"))
            .current_dir(root())
            .args(args)
            .output()
            .expect("hrlnav runs")
    };
    let study = hrlnav(&[
        "--json",
        "skills",
        "study",
        "--recipe",
        "thesis",
        "--steps",
        "30000",
        "--seeds",
        "7-8",
        "--per-action",
        "2",
        "--random",
        "0",
        "--groups",
        "lowlevel=mazes/lowlevel.json",
    ]);
    assert!(
        study.status.success(),
        "{}",
        String::from_utf8_lossy(&study.stderr)
    );
    let saved = dir.join("thesis.json");
    std::fs::write(&saved, &study.stdout).expect("write the study");
    let saved_s = saved.to_string_lossy().to_string();
    let out = dir.join("report");
    let out_s = out.to_string_lossy().to_string();
    // Table 3.4 alone, on the quick budget, with `study` as the thesis recipe's study.
    let table34 = |study: &str, json: bool| {
        let mut args = vec![
            "reproduce",
            "--quick",
            "--only",
            "ch3-table-3.4",
            "--out",
            &out_s,
            "--thesis-study",
            study,
        ];
        if json {
            args.insert(0, "--json");
        }
        hrlnav(&args)
    };
    let run = table34(&saved_s, true);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).expect("JSON");
    let item = &json["items"][0];
    assert_eq!(item["id"], "table-3.4-recipes");
    let differs = item["differs"].as_str().unwrap_or("");
    assert!(
        differs.contains(&saved_s) && differs.contains("30000 steps"),
        "{differs}"
    );
    let rows = item["tables"][0]["rows"].as_array().expect("rows");
    let labels: Vec<&str> = rows.iter().filter_map(|r| r[0].as_str()).collect();
    assert!(labels.contains(&"thesis recipe (7–8)"), "{labels:?}");
    assert!(labels.contains(&"default (1)"), "{labels:?}");

    // The thesis's recipe is driven by the thesis's switching unless told otherwise.
    let saved_json: serde_json::Value = serde_json::from_slice(&study.stdout).expect("JSON");
    assert_eq!(saved_json["driver"], "thesis");
    // Another recipe's study, one driven by another driver, and a file that is no study,
    // are refused by name.
    let mut other = saved_json.clone();
    other["recipe"] = "default".into();
    let wrong = dir.join("default.json");
    std::fs::write(&wrong, other.to_string()).expect("write");
    let mut driven = saved_json.clone();
    driven["driver"] = "default".into();
    let wrong_driver = dir.join("driven.json");
    std::fs::write(&wrong_driver, driven.to_string()).expect("write");
    let broken = dir.join("broken.json");
    std::fs::write(&broken, "{\"recipe\": ").expect("write");
    for (file, says) in [
        (&wrong, "not `thesis`"),
        (&wrong_driver, "driven by the `default` driver"),
        (&broken, "not one study"),
    ] {
        let f = file.to_string_lossy().to_string();
        let run = table34(&f, false);
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{f} accepted");
        assert!(err.contains(&f) && err.contains(says), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
