//! The maze file format (`docs/design.md`) — the one place in the crate that knows JSON.
//! [`MazeFile`] mirrors the file exactly (unknown fields refused); it is turned into
//! plain [`Parts`] for validation, and a [`crate::Maze`] is written back by [`write`].

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};

use crate::{Heading, MazeError, Rule};

/// The default `cell_size_m`: the thesis' 30 cm corridor width (§3.1.2).
pub const DEFAULT_CELL_SIZE_M: f32 = 0.30;

/// The smallest `cell_size_m`: 1 mm. Any smaller and a cell is finer than anything the
/// simulator resolves (and 1e-40 would even round to 0 in `f32`).
pub const MIN_CELL_SIZE_M: f64 = 0.001;
/// The largest `cell_size_m`: 10 m.
pub const MAX_CELL_SIZE_M: f64 = 10.0;

/// Inputs longer than this many bytes are refused before parsing.
pub const MAX_INPUT_BYTES: usize = 4 * 1024 * 1024;

/// The raw file, field for field.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MazeFile {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    cell_size_m: Option<f64>,
    rows: Vec<String>,
    #[serde(default)]
    goals: GoalMap,
    #[serde(default)]
    starts: Vec<StartEntry>,
    #[serde(default)]
    blocked: Vec<[i64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StartEntry {
    cell: [i64; 2],
    heading: String,
}

/// `"goals": { "home": [2, 1], … }` in file order, duplicate names refused.
#[derive(Default)]
struct GoalMap(Vec<(String, [i64; 2])>);

impl<'de> Deserialize<'de> for GoalMap {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<GoalMap, D::Error> {
        struct GoalVisitor;
        impl<'de> Visitor<'de> for GoalVisitor {
            type Value = GoalMap;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an object mapping goal names to [col, row]")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<GoalMap, A::Error> {
                let mut goals: Vec<(String, [i64; 2])> = Vec::new();
                let mut seen = std::collections::HashSet::new();
                while let Some((name, cell)) = map.next_entry::<String, [i64; 2]>()? {
                    if !seen.insert(name.clone()) {
                        return Err(de::Error::custom(format!("goal `{name}` is listed twice")));
                    }
                    goals.push((name, cell));
                }
                Ok(GoalMap(goals))
            }
        }
        deserializer.deserialize_map(GoalVisitor)
    }
}

/// A maze before validation, in plain types; coordinates may still be out of range.
#[derive(Clone, Debug)]
pub(crate) struct Parts {
    pub name: String,
    pub description: String,
    pub cell_size: f32,
    pub rows: Vec<String>,
    pub goals: Vec<(String, [i64; 2])>,
    pub starts: Vec<([i64; 2], Heading)>,
    pub blocked: Vec<[i64; 2]>,
}

/// Parses the bytes of a maze file (rule 1 and the size limit); `file` names it in errors.
pub(crate) fn parse(file: &str, text: &[u8]) -> Result<Parts, MazeError> {
    if text.len() > MAX_INPUT_BYTES {
        return Err(MazeError::new(
            file,
            Rule::InputSize,
            None,
            format!("more than {MAX_INPUT_BYTES} bytes (4 MiB); a 100×100 maze needs far less"),
        ));
    }
    let json = |message: String| MazeError::new(file, Rule::Json, None, message);
    let raw: MazeFile = serde_json::from_slice(text).map_err(|e| json(e.to_string()))?;
    let cell_size = match raw.cell_size_m {
        None => DEFAULT_CELL_SIZE_M,
        Some(s) if (MIN_CELL_SIZE_M..=MAX_CELL_SIZE_M).contains(&s) => s as f32,
        Some(s) => {
            return Err(json(format!(
                "cell_size_m is {s}; it must be in [{MIN_CELL_SIZE_M}, {MAX_CELL_SIZE_M}] metres"
            )));
        }
    };
    let mut starts = Vec::with_capacity(raw.starts.len());
    for (i, s) in raw.starts.into_iter().enumerate() {
        let heading = Heading::from_letter(&s.heading).ok_or_else(|| {
            json(format!(
                "start {i}: heading {:?} is not one of \"E\", \"N\", \"W\", \"S\"",
                s.heading
            ))
        })?;
        starts.push((s.cell, heading));
    }
    Ok(Parts {
        name: raw.name,
        description: raw.description,
        cell_size,
        rows: raw.rows,
        goals: raw.goals.0,
        starts,
        blocked: raw.blocked,
    })
}

fn string(s: &str) -> String {
    // Serializing a &str cannot fail; the fallback keeps this free of unwrap.
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".to_string())
}

fn pair(c: [i64; 2]) -> String {
    format!("[{}, {}]", c[0], c[1])
}

/// Writes the parts in the file format, pretty, one row per line.
pub(crate) fn write(p: &Parts) -> String {
    let mut out = String::from("{\n");
    out += &format!("  \"name\": {},\n", string(&p.name));
    out += &format!("  \"description\": {},\n", string(&p.description));
    let size = serde_json::to_string(&p.cell_size).unwrap_or_else(|_| "0.3".to_string());
    out += &format!("  \"cell_size_m\": {size},\n");
    let rows: Vec<String> = p
        .rows
        .iter()
        .map(|r| format!("    {}", string(r)))
        .collect();
    out += &format!("  \"rows\": [\n{}\n  ],\n", rows.join(",\n"));
    let goals: Vec<String> = p
        .goals
        .iter()
        .map(|(n, c)| format!("    {}: {}", string(n), pair(*c)))
        .collect();
    if goals.is_empty() {
        out += "  \"goals\": {},\n";
    } else {
        out += &format!("  \"goals\": {{\n{}\n  }},\n", goals.join(",\n"));
    }
    let starts: Vec<String> = p
        .starts
        .iter()
        .map(|(c, h)| format!("    {{ \"cell\": {}, \"heading\": \"{h}\" }}", pair(*c)))
        .collect();
    if starts.is_empty() {
        out += "  \"starts\": [],\n";
    } else {
        out += &format!("  \"starts\": [\n{}\n  ],\n", starts.join(",\n"));
    }
    let blocked: Vec<String> = p.blocked.iter().map(|c| pair(*c)).collect();
    out += &format!("  \"blocked\": [{}]\n}}\n", blocked.join(", "));
    out
}
