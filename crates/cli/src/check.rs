//! `hrlnav check FILE...`: validates maze files and reports their topology — cell
//! classes, door labels with arrival headings, and the door graph (`docs/design.md`).

use std::path::PathBuf;

use maze::{Cell, CellClass, Maze, Place};
use serde_json::{Value, json};

use crate::output::{CmdResult, Report};

/// Arguments of `hrlnav check`.
#[derive(clap::Args)]
pub struct Args {
    /// Maze files to validate.
    #[arg(required = true)]
    files: Vec<PathBuf>,
}

fn cell(c: Cell) -> Value {
    json!([c.col, c.row])
}

fn place_name(m: &Maze, p: Place) -> (String, &'static str) {
    let t = m.topology();
    match p {
        Place::Door(d) => (
            t.door_at(d)
                .map_or_else(|| "?".into(), |d| d.label.to_string()),
            "door",
        ),
        Place::Goal(g, _) => (
            m.goal(g).map_or_else(|| "?".into(), |g| g.name.clone()),
            "goal",
        ),
        Place::DeadEnd(_) => ("dead-end".into(), "dead_end"),
    }
}

fn edge_json(m: &Maze, from: String, exit: &str, e: &maze::Edge) -> Value {
    let (to, kind) = place_name(m, e.to);
    let mut v = json!({
        "from": from,
        "exit": exit,
        "to": to,
        "to_kind": kind,
        "length_m": (e.length_m as f64 * 1000.0).round() / 1000.0,
        "cells": e.cells.len(),
    });
    match e.to {
        Place::Goal(_, h) => v["heading"] = json!(h.letter()),
        Place::DeadEnd(c) => v["cell"] = cell(c),
        Place::Door(_) => {}
    }
    v
}

/// The per-file report of a valid maze, and its human summary.
fn describe(path: &str, m: &Maze) -> (Value, String) {
    let t = m.topology();
    let of = |class: CellClass| -> Vec<Value> {
        m.cells()
            .filter(|&c| m.class(c) == class)
            .map(cell)
            .collect()
    };
    let (corners, dead_ends) = (of(CellClass::Corner), of(CellClass::DeadEnd));
    let doors: Vec<Value> = t
        .doors()
        .iter()
        .map(|d| {
            json!({
                "label": d.label.to_string(),
                "junction": cell(d.junction),
                "approach": cell(d.approach),
                "heading": d.heading.letter(),
                "exits": d.label.kind.exits().map(|e| e.name()),
            })
        })
        .collect();
    let mut graph = Vec::new();
    let mut text_graph = String::new();
    for (i, d) in t.door_ids().zip(t.doors()) {
        for exit in t.exits(i) {
            let e = t.follow(i, exit);
            let (mut to, _) = place_name(m, e.to);
            match e.to {
                Place::Goal(_, h) => to = format!("{to} ({h})"),
                Place::DeadEnd(c) => to = format!("{to} {c}"),
                Place::Door(_) => {}
            }
            text_graph += &format!(
                "    {:<6} {:<8} -> {:<28} {:>6.2} m\n",
                d.label.to_string(),
                exit.name(),
                to,
                e.length_m
            );
            graph.push(edge_json(m, d.label.to_string(), exit.name(), e));
        }
    }
    let mut start_edges = Vec::new();
    for (i, s) in m.starts.iter().enumerate() {
        let e = t.follow_from(s.cell, s.heading);
        start_edges.push(edge_json(m, format!("start{i}"), "forward", &e));
    }
    let goals: Vec<&str> = m.goals.iter().map(|g| g.name.as_str()).collect();
    let json = json!({
        "ok": true,
        "file": path,
        "name": m.name,
        "description": m.description,
        "cols": m.cols(),
        "rows": m.rows(),
        "cell_size_m": (m.cell_size as f64 * 1e6).round() / 1e6,
        "junctions": t.junctions().len(),
        "corners": corners.len(),
        "dead_ends": dead_ends.len(),
        "door_states": t.doors().len(),
        "junction_cells": t.junctions().iter().map(|&c| cell(c)).collect::<Vec<_>>(),
        "corner_cells": corners,
        "dead_end_cells": dead_ends,
        "goals": goals,
        "goal_cells": m.goals.iter().map(|g| json!({"name": g.name, "cell": cell(g.cell)})).collect::<Vec<_>>(),
        "starts": m.starts.iter().map(|s| json!({"cell": cell(s.cell), "heading": s.heading.letter()})).collect::<Vec<_>>(),
        "blocked": m.blocked.iter().map(|&c| cell(c)).collect::<Vec<_>>(),
        "doors": doors,
        "graph": graph,
        "start_edges": start_edges,
    });
    let mut text = format!(
        "{path}: ok — {} ({}×{} cells): {} junctions ({} door states), {} corners, {} dead-ends, goals [{}], {} starts\n",
        m.name,
        m.cols(),
        m.rows(),
        t.junctions().len(),
        t.doors().len(),
        json["corners"],
        json["dead_ends"],
        goals.join(", "),
        m.starts.len()
    );
    if !text_graph.is_empty() {
        text += "  door graph:\n";
        text += &text_graph;
    }
    (json, text)
}

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    let mut objects = Vec::new();
    let mut text = String::new();
    let mut errors = Vec::new();
    for path in &args.files {
        let name = path.display().to_string();
        match Maze::load(path) {
            Ok(m) => {
                let (j, t) = describe(&name, &m);
                objects.push(j);
                text += &t;
            }
            Err(e) => {
                let message = e.to_string();
                objects.push(json!({ "ok": false, "file": name, "error": message }));
                errors.push(message);
            }
        }
    }
    if args.files.len() == 1 {
        if let Some(message) = errors.pop() {
            return Err(message);
        }
        let json = objects.pop().unwrap_or(Value::Null);
        return Ok(Report {
            json,
            text,
            status: 0,
        });
    }
    for message in &errors {
        crate::output::print_error(message);
    }
    let ok = errors.is_empty();
    Ok(Report {
        json: json!({ "ok": ok, "files": objects }),
        text,
        status: if ok { 0 } else { 1 },
    })
}
