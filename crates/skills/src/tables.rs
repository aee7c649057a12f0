//! The low-level tables as one bundle: the three final tables of §3.5 and the dead-end
//! turnaround, their file names, loading and saving, and the mean of several bundles
//! (the pipeline's ensemble).

use std::path::Path;

use maze::Exit;
use tabular::{Format, Table};

use crate::SkillsError;
use crate::action::ACTIONS;
use crate::discretize::STATES;
use crate::transform::mirror_table;

/// The three final low-level tables of §3.5, and the dead-end turnaround.
///
/// The thesis turns round in dead ends with the forward table (its reward table covers
/// dead-end poses, §3.4.1). Here the turnaround has a table of its own, a copy of the
/// forward table fine-tuned in dead ends only: learning the turnaround in the forward
/// table's rows changed rows that corridor following and doors share, and the doors
/// next to a dead end failed where they had not.
#[derive(Clone, Debug, PartialEq)]
pub struct Skills {
    /// Corridors and the forward action at doors.
    pub forward: Table,
    /// Left corners and the left action at doors (the mirror of `right`).
    pub left: Table,
    /// Right corners and the right action at doors.
    pub right: Table,
    /// Turning round in a dead end (every entry fine-tuning writes, it writes in
    /// mirror image too).
    pub turnaround: Table,
}

/// Which of the four tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Skill {
    /// The forward table.
    Forward,
    /// The left table.
    Left,
    /// The right table.
    Right,
    /// The dead-end turnaround table.
    Turnaround,
}

impl Skill {
    /// Every skill, in table-file order.
    pub const ALL: [Skill; 4] = [Skill::Forward, Skill::Left, Skill::Right, Skill::Turnaround];
}

impl Skill {
    /// The skill of a door exit.
    pub fn of_exit(e: Exit) -> Skill {
        match e {
            Exit::Forward => Skill::Forward,
            Exit::Left => Skill::Left,
            Exit::Right => Skill::Right,
        }
    }

    /// `"forward"`, `"left"`, `"right"` or `"turnaround"` (also the table file stem).
    pub fn name(self) -> &'static str {
        match self {
            Skill::Forward => "forward",
            Skill::Left => "left",
            Skill::Right => "right",
            Skill::Turnaround => "turnaround",
        }
    }
}

impl Skills {
    /// The forward and right tables, the left one by mirror symmetry (§3.5), and the
    /// turnaround as a copy of the forward table (to be fine-tuned in dead ends).
    pub fn from_forward_right(forward: Table, right: Table) -> Skills {
        let left = mirror_table(&right);
        let turnaround = forward.clone();
        Skills {
            forward,
            left,
            right,
            turnaround,
        }
    }

    /// The mean of `sets`, table by table and value by value, over the states any set has
    /// touched (the others keep the first set's untouched values; its metadata is kept
    /// too): in each state the greedy action is the one whose values add up highest over
    /// the sets. A constant added to all of one set's values (R-learning fixes them only
    /// up to one) changes no greedy choice of the mean. `None` for no sets.
    pub fn mean(sets: &[&Skills]) -> Option<Skills> {
        let (first, rest) = sets.split_first()?;
        let mut mean = (*first).clone();
        let n = sets.len() as f32;
        for skill in Skill::ALL {
            let t = mean.table_mut(skill);
            for st in 0..t.states() {
                if !sets.iter().any(|x| x.table(skill).is_touched(st)) {
                    continue;
                }
                let row = t.row_mut(st);
                for other in rest {
                    for (v, w) in row.iter_mut().zip(other.table(skill).row(st)) {
                        *v += w;
                    }
                }
                for v in row {
                    *v /= n;
                }
            }
        }
        Some(mean)
    }

    /// The table of a skill.
    pub fn table(&self, s: Skill) -> &Table {
        match s {
            Skill::Forward => &self.forward,
            Skill::Left => &self.left,
            Skill::Right => &self.right,
            Skill::Turnaround => &self.turnaround,
        }
    }

    /// The table of a skill, writable.
    pub fn table_mut(&mut self, s: Skill) -> &mut Table {
        match s {
            Skill::Forward => &mut self.forward,
            Skill::Left => &mut self.left,
            Skill::Right => &mut self.right,
            Skill::Turnaround => &mut self.turnaround,
        }
    }

    /// Loads `forward.table`, `left.table`, `right.table` and `turnaround.table` from
    /// `dir`. Each must be 46 656 × 9 and, if its `name` metadata names a skill, hold
    /// that skill (so swapped files are refused).
    pub fn load(dir: &Path) -> Result<Skills, SkillsError> {
        let read = |name: &'static str| -> Result<Table, SkillsError> {
            let path = dir.join(format!("{name}.table"));
            let t = Table::read_file(&path).map_err(|source| SkillsError::Table {
                path: path.display().to_string(),
                source,
            })?;
            check_skill_table(&t, &path.display().to_string(), name)?;
            Ok(t)
        };
        Ok(Skills {
            forward: read("forward")?,
            left: read("left")?,
            right: read("right")?,
            turnaround: read("turnaround")?,
        })
    }

    /// Loads the four tables from their file bytes (e.g. fetched by the page), in the
    /// order of [`Skill::ALL`].
    pub fn from_bytes(
        forward: &[u8],
        left: &[u8],
        right: &[u8],
        turnaround: &[u8],
    ) -> Result<Skills, SkillsError> {
        let read = |name: &'static str, b: &[u8]| -> Result<Table, SkillsError> {
            let t = Table::from_bytes(b).map_err(|source| SkillsError::Table {
                path: name.to_string(),
                source: source.in_file(Path::new(name)),
            })?;
            check_skill_table(&t, name, name)?;
            Ok(t)
        };
        Ok(Skills {
            forward: read("forward", forward)?,
            left: read("left", left)?,
            right: read("right", right)?,
            turnaround: read("turnaround", turnaround)?,
        })
    }

    /// Writes the four tables to `dir` (sparse format), creating it: all four or none
    /// (a `files::Batch`), so that a failure does not leave a directory of mixed old and
    /// new tables.
    pub fn save(&self, dir: &Path) -> Result<(), SkillsError> {
        let mut batch = files::Batch::new();
        for (path, bytes) in self.files(dir)? {
            batch.add(&path, &bytes).map_err(|e| SkillsError::Table {
                path: path.display().to_string(),
                source: e.into(),
            })?;
        }
        batch.commit().map_err(|e| SkillsError::Table {
            path: e.path().to_string(),
            source: e.into(),
        })
    }

    /// The four table files [`Skills::save`] writes to `dir` (created), as paths and
    /// bytes, for a caller that writes them together with other outputs. A table holding
    /// NaN or an infinity is refused, naming its file.
    pub fn files(&self, dir: &Path) -> Result<Vec<(std::path::PathBuf, Vec<u8>)>, SkillsError> {
        let err = |path: &Path, source| SkillsError::Table {
            path: path.display().to_string(),
            source,
        };
        files::create_dir(dir).map_err(|e| {
            err(
                dir,
                tabular::TableError::Io {
                    path: dir.display().to_string(),
                    message: e.reason(),
                },
            )
        })?;
        Skill::ALL
            .iter()
            .map(|&s| {
                let path = dir.join(format!("{}.table", s.name()));
                let bytes = self
                    .table(s)
                    .file_bytes(&path, Format::Sparse)
                    .map_err(|e| err(&path, e))?;
                Ok((path, bytes))
            })
            .collect()
    }
}

/// A loaded low-level table is 46 656 × 9 and holds the skill `name` (when its `name`
/// metadata says which).
fn check_skill_table(t: &Table, path: &str, name: &'static str) -> Result<(), SkillsError> {
    if t.states() != STATES || t.actions() != ACTIONS {
        return Err(SkillsError::Dimensions {
            path: path.to_string(),
            states: t.states(),
            actions: t.actions(),
        });
    }
    match t.meta_value("name") {
        Some(found) if found != name => Err(SkillsError::WrongSkill {
            path: path.to_string(),
            expected: name,
            found: found.to_string(),
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(values: &[(usize, [f32; ACTIONS])]) -> Skills {
        let mut t = Table::new(STATES, ACTIONS);
        for (s, row) in values {
            t.row_mut(*s).copy_from_slice(row);
        }
        Skills::from_forward_right(t.clone(), t)
    }

    #[test]
    fn the_mean_takes_the_highest_sum_and_ignores_each_sets_constant() {
        let mut a = [0.0; ACTIONS];
        let mut b = [0.0; ACTIONS];
        // Set a prefers action 1 by 3, set b action 2 by 1 and sits 1 000 higher
        // everywhere: the sum prefers 1 (3 + 0 against 0 + 1).
        a[1] = 3.0;
        b.iter_mut().for_each(|v| *v = 1000.0);
        b[2] = 1001.0;
        let (x, y) = (set(&[(7, a)]), set(&[(7, b), (9, [5.0; ACTIONS])]));
        let m = Skills::mean(&[&x, &y]).expect("two sets");
        assert_eq!(m.forward.best_action(7), 1);
        assert_eq!(m.forward.get(7, 2), (0.0 + 1001.0) / 2.0);
        // A state touched in one set only is averaged with the other's untouched values
        // and touched in the mean; one touched in none stays untouched.
        assert!(m.forward.is_touched(9));
        assert_eq!(m.forward.get(9, 0), 2.5);
        assert!(!m.forward.is_touched(8));
        assert_eq!(m.forward.touched_count(), 2);
        assert!(Skills::mean(&[]).is_none());
    }
}
