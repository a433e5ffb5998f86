//! Benchmark suites: the worlds a benchmark runs. A suite is a directory of world files, a single
//! world file, or a RON manifest that lists files, directories and generated worlds:
//!
//! ```ron
//! Suite(
//!     name: "mixed",
//!     worlds: [
//!         File("../worlds/u_trap.ron"),
//!         Dir("../worlds/barn"),
//!         Generate(kind: Maze(()), seed: 1, count: 10),
//!         Generate(kind: Clutter((fill: (0.2, 0.2))), seed: 7, count: 5),
//!     ],
//! )
//! ```
//!
//! Paths in a manifest are relative to the manifest. A world that cannot be read or generated
//! stays in the suite with the reason, so a benchmark reports it instead of dropping it; a suite
//! that cannot be read at all, or has no worlds, is an error.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::bench::generate::{self, Kind};
use crate::ron_file::{self, FileError, RonFile};
use crate::world::World;

/// The worlds of one suite, in a stable order.
#[derive(Clone, Debug)]
pub struct Suite {
    /// The suite's name (the manifest's, or the directory's or file's name).
    pub name: String,
    /// Its worlds, in order.
    pub worlds: Vec<SuiteWorld>,
}

/// One world of a suite, or why it could not be had.
#[derive(Clone, Debug)]
pub struct SuiteWorld {
    /// The world's file as found (a manifest's entries resolved against the manifest), or none
    /// for a generated world.
    pub file: Option<PathBuf>,
    /// The world's name for reports and for its episodes' seeds: the file's stem, or the
    /// generated world's name; unique in the suite (a repeated name gets `~2`, `~3`…). It does
    /// not depend on how the suite's path is written or where the command runs, so the same
    /// world gets the same seeds wherever it is run from.
    pub id: String,
    /// The world, or why it could not be read or generated.
    pub world: Result<World, String>,
}

/// Why a suite cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum SuiteError {
    #[error(transparent)]
    /// The manifest or world file cannot be read.
    File(#[from] FileError),
    /// A directory of the suite cannot be read.
    #[error("{}: cannot read the directory: {source}", path.display())]
    Dir {
        /// The directory.
        path: PathBuf,
        /// Why it cannot be read.
        source: std::io::Error,
    },
    #[error("{}: the suite has no worlds", .0.display())]
    /// The suite lists no worlds.
    Empty(PathBuf),
}

#[derive(Deserialize)]
#[serde(rename = "Suite", deny_unknown_fields)]
struct Manifest {
    name: String,
    worlds: Vec<Entry>,
}

#[derive(Deserialize)]
enum Entry {
    File(PathBuf),
    Dir(PathBuf),
    Generate { kind: Kind, seed: u64, count: u32 },
}

impl Suite {
    /// Reads a suite: a directory of `.ron` world files, a world file, or a manifest.
    pub fn load(path: &Path) -> Result<Suite, SuiteError> {
        let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("suite").to_string();
        let worlds = if path.is_dir() {
            dir_worlds(path)?
        } else {
            let text = crate::ron_file::read_text(path)?;
            if leading_identifier(&text) == "Suite" {
                let manifest: Manifest = ron_file::from_str(&text, path)?;
                let base = path.parent().unwrap_or(Path::new("."));
                let mut worlds = Vec::new();
                for entry in manifest.worlds {
                    match entry {
                        Entry::File(f) => worlds.push(file_world(&base.join(f))),
                        Entry::Dir(d) => worlds.extend(dir_worlds(&base.join(d))?),
                        Entry::Generate { kind, seed, count } => worlds.extend(generated(&kind, seed, count)),
                    }
                }
                return non_empty(Suite { name: manifest.name, worlds }, path);
            }
            vec![file_world(path)]
        };
        non_empty(Suite { name, worlds }, path)
    }

    /// A suite of generated worlds.
    pub fn generated(name: &str, kind: &Kind, seed: u64, count: u32) -> Suite {
        Suite { name: name.to_string(), worlds: generated(kind, seed, count) }
    }
}

fn non_empty(mut suite: Suite, path: &Path) -> Result<Suite, SuiteError> {
    if suite.worlds.is_empty() {
        return Err(SuiteError::Empty(path.to_path_buf()));
    }
    let mut seen = std::collections::HashMap::<String, u32>::new();
    for w in &mut suite.worlds {
        let n = seen.entry(w.id.clone()).or_default();
        *n += 1;
        if *n > 1 {
            w.id = format!("{}~{n}", w.id);
        }
    }
    Ok(suite)
}

fn file_world(path: &Path) -> SuiteWorld {
    SuiteWorld {
        file: Some(path.to_path_buf()),
        id: path.file_stem().map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned()),
        world: World::load(path).map_err(|e| e.to_string()),
    }
}

fn dir_worlds(dir: &Path) -> Result<Vec<SuiteWorld>, SuiteError> {
    let read =
        std::fs::read_dir(dir).map_err(|source| SuiteError::Dir { path: dir.to_path_buf(), source })?;
    let mut files: Vec<PathBuf> = read
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron") && p.is_file())
        .collect();
    files.sort_by(|a, b| natural_cmp(&a.to_string_lossy(), &b.to_string_lossy()));
    Ok(files.iter().map(|f| file_world(f)).collect())
}

fn generated(kind: &Kind, seed: u64, count: u32) -> Vec<SuiteWorld> {
    (0..count)
        .map(|i| {
            let id = format!("{}_{seed}_{i:03}", kind.stem());
            SuiteWorld {
                file: None,
                world: generate::generate(kind, seed, i).map_err(|e| format!("{id}: {e}")),
                id,
            }
        })
        .collect()
}

/// The first identifier of RON text, past whitespace and comments (`World` or `Suite`).
fn leading_identifier(text: &str) -> &str {
    let mut rest = text;
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix("//") {
            rest = r.split_once('\n').map_or("", |(_, after)| after);
        } else if let Some(r) = rest.strip_prefix("/*") {
            rest = r.split_once("*/").map_or("", |(_, after)| after);
        } else {
            break;
        }
    }
    let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(rest.len());
    &rest[..end]
}

/// Orders `world_2` before `world_10`: runs of digits compare as numbers.
pub fn natural_cmp(a: &str, b: &str) -> std::cmp::Ordering {
    let (mut a, mut b) = (a, b);
    loop {
        match (a.chars().next(), b.chars().next()) {
            (None, None) => return std::cmp::Ordering::Equal,
            (None, _) => return std::cmp::Ordering::Less,
            (_, None) => return std::cmp::Ordering::Greater,
            (Some(x), Some(y)) if x.is_ascii_digit() && y.is_ascii_digit() => {
                let da = a.find(|c: char| !c.is_ascii_digit()).unwrap_or(a.len());
                let db = b.find(|c: char| !c.is_ascii_digit()).unwrap_or(b.len());
                let (na, nb) = (a[..da].trim_start_matches('0'), b[..db].trim_start_matches('0'));
                let ord = na.len().cmp(&nb.len()).then_with(|| na.cmp(nb)).then_with(|| da.cmp(&db));
                if ord.is_ne() {
                    return ord;
                }
                (a, b) = (&a[da..], &b[db..]);
            }
            (Some(x), Some(y)) => {
                if x != y {
                    return x.cmp(&y);
                }
                (a, b) = (&a[x.len_utf8()..], &b[y.len_utf8()..]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn natural_order_and_leading_identifier() {
        let mut v = vec!["world_10.ron", "world_2.ron", "world_1.ron", "a.ron"];
        v.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(v, ["a.ron", "world_1.ron", "world_2.ron", "world_10.ron"]);
        assert_eq!(leading_identifier("// c\n /* x */ Suite(name: \"s\")"), "Suite");
        assert_eq!(leading_identifier("World(\n"), "World");
    }

    #[test]
    fn a_worlds_id_is_its_name_however_its_path_is_written() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let direct = Suite::load(&root.join("worlds/u_trap.ron")).unwrap();
        let roundabout = Suite::load(&root.join("worlds/suites/../noise/../u_trap.ron")).unwrap();
        assert_eq!((direct.worlds[0].id.as_str(), roundabout.worlds[0].id.as_str()), ("u_trap", "u_trap"));
        // The same name twice in one manifest: the second is told apart.
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("b")).unwrap();
        let u_trap = std::fs::read_to_string(root.join("worlds/u_trap.ron")).unwrap();
        std::fs::write(dir.path().join("w.ron"), &u_trap).unwrap();
        std::fs::write(dir.path().join("b/w.ron"), &u_trap).unwrap();
        let manifest = dir.path().join("s.ron");
        std::fs::write(&manifest, r#"Suite(name: "s", worlds: [File("w.ron"), File("b/w.ron")])"#).unwrap();
        let ids: Vec<String> = Suite::load(&manifest).unwrap().worlds.into_iter().map(|w| w.id).collect();
        assert_eq!(ids, ["w", "w~2"]);
    }
}
