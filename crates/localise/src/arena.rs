//! The arena of Fig. B.1: an empty square room, described by a small JSON file
//! (`mazes/arena/square.json`: `{"name", "description", "side_m"}`). The maze format
//! cannot hold it: its corridors are one cell wide and a single open cell is refused.
//!
//! Range readings cannot tell apart two poses that a symmetry of the walls maps onto each
//! other: in a square room the robot at `(x, y, θ)` reads exactly what it reads at the
//! pose turned by 90° about the centre. A pose is therefore only determined up to that
//! rotation group, of order [`Arena::symmetry`] (4 for the square). [`crate::target`]
//! encodes poses so that this is no obstacle.

use std::path::Path;

use sim::{KheperaConfig, Sim};

/// The thesis' arena side, metres (§B.1: "a 1-meter wide square arena").
pub const THESIS_SIDE_M: f32 = 1.0;

/// A square room for the wander: walls on the four sides of `[0, side]²`.
#[derive(Clone, Debug, PartialEq)]
pub struct Arena {
    /// Its name (from the file).
    pub name: String,
    /// Side length, metres.
    pub side: f32,
    /// Centre, metres (the symmetry centre).
    pub centre: (f32, f32),
    /// Order of the rotation group about `centre` that maps the walls onto themselves
    /// (4 for a square).
    pub symmetry: u32,
}

/// The arena file's fields.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: String,
    #[serde(default)]
    #[allow(dead_code)]
    description: Option<String>,
    side_m: f64,
}

impl Arena {
    /// A square arena of `side` metres.
    pub fn square(side: f32) -> crate::Result<Arena> {
        if !(side.is_finite() && (0.2..=20.0).contains(&side)) {
            return Err(crate::Error::Arena(format!(
                "side {side} m must be within 0.2–20 m (the robot is 0.14 m wide)"
            )));
        }
        Ok(Arena {
            name: "square".into(),
            side,
            centre: (side / 2.0, side / 2.0),
            symmetry: 4,
        })
    }

    /// The thesis arena (Fig. B.1), 1 m × 1 m.
    pub fn thesis() -> Arena {
        Arena {
            name: "square".into(),
            side: THESIS_SIDE_M,
            centre: (0.5, 0.5),
            symmetry: 4,
        }
    }

    /// Loads an arena file.
    pub fn load(path: &Path) -> crate::Result<Arena> {
        let name = path.display().to_string();
        let text = files::read(path, 4 * files::MIB, "an arena file")?;
        Arena::from_json(&name, &text)
    }

    /// Parses arena JSON; `source` names it in errors (with serde's line and column).
    pub fn from_json(source: &str, text: &[u8]) -> crate::Result<Arena> {
        let f: File = serde_json::from_slice(text).map_err(|e| {
            crate::Error::Arena(format!(
                "{source}: line {}, column {}: {e}",
                e.line(),
                e.column()
            ))
        })?;
        let mut a = Arena::square(f.side_m as f32)
            .map_err(|e| crate::Error::Arena(format!("{source}: {e}")))?;
        a.name = f.name;
        Ok(a)
    }

    /// A simulated Khepera IV in the arena, at its centre heading east; a configuration
    /// out of range is refused ([`KheperaConfig::check`]).
    pub fn sim(&self, config: KheperaConfig, seed: u64) -> crate::Result<Sim<KheperaConfig>> {
        Ok(Sim::room(self.side, config, seed)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_file_is_the_thesis_square() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../mazes/arena/square.json");
        let a = Arena::load(&path).expect("mazes/arena/square.json loads");
        assert_eq!((a.side, a.centre, a.symmetry), (1.0, (0.5, 0.5), 4));
        assert_eq!(Arena::thesis().side, a.side);
    }

    #[track_caller]
    fn check_bad(text: &str, want: &str) {
        let e = Arena::from_json("a.json", text.as_bytes()).expect_err("refused");
        assert!(e.to_string().contains(want), "`{e}` lacks `{want}`");
    }

    #[test]
    fn bad_arena_files_are_refused_with_the_place() {
        check_bad("{", "a.json: line 1, column 1");
        check_bad(r#"{"name":"x","side_m":0.1}"#, "a.json: side 0.1 m");
        check_bad(
            r#"{"name":"x","side_m":1,"walls":[]}"#,
            "unknown field `walls`",
        );
        check_bad(r#"{"name":"x"}"#, "missing field `side_m`");
    }

    #[test]
    fn the_robot_fits_at_the_centre_and_sees_the_walls() {
        let a = Arena::thesis();
        let s = a
            .sim(KheperaConfig::noiseless(), 0)
            .expect("a checked configuration");
        assert_eq!(s.pose().x, 0.5);
        assert!(s.fits(0.5, 0.5) && !s.fits(0.05, 0.5));
        assert!(
            (s.readings()[8] - 0.43).abs() < 1e-5,
            "front sonar: {:?}",
            s.readings()
        );
    }
}
