//! Reading back the JSON-lines file of `nfnav bench --out`: the records with the line each came
//! from, and where an interrupted run's unfinished last line starts, so a summary can leave it
//! out and a resumed run can cut it off and run that episode again.

use std::path::{Path, PathBuf};

use super::Record;

/// The records of one file, in file order.
#[derive(Clone, Debug, Default)]
pub struct RecordLines {
    /// Each record with its 1-based line number.
    pub records: Vec<(usize, Record)>,
    /// The line number of an unfinished last line (a run killed while writing it), left out.
    pub unfinished_line: Option<usize>,
    /// Bytes before the unfinished line (the whole file if there is none): what a resumed run
    /// keeps.
    pub whole_len: u64,
    /// Whether those bytes end in a newline (a resumed run writes one first when not).
    pub ends_with_newline: bool,
}

/// Why a records file cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum LinesError {
    /// The file cannot be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A line is not a record (and not an unfinished last line).
    #[error("{}:{line}:{column}: not a benchmark record: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
}

/// Reads every record of `path`. Blank lines are skipped; a last line that ends before its
/// record does, or that does not parse and has no newline (the writer was killed mid-line:
/// every line is written whole, in one write), is reported in [`RecordLines::unfinished_line`];
/// anything else that does not parse is an error naming its line and column.
pub fn read_record_lines(path: &Path) -> Result<RecordLines, LinesError> {
    let bytes = std::fs::read(path).map_err(|source| LinesError::Io { path: path.to_path_buf(), source })?;
    let mut out = RecordLines::default();
    let mut start = 0usize;
    for (i, text) in bytes.split_inclusive(|&b| b == b'\n').enumerate() {
        let end = start + text.len();
        if !text.iter().all(u8::is_ascii_whitespace) {
            match serde_json::from_slice::<Record>(text) {
                Ok(record) => out.records.push((i + 1, record)),
                // Every record is written whole, newline included, in one write: a last line
                // without its newline is one the writer did not finish (or garbage after a crash).
                Err(e) if end == bytes.len() && (e.is_eof() || !text.ends_with(b"\n")) => {
                    out.unfinished_line = Some(i + 1);
                    break;
                }
                Err(e) => {
                    return Err(LinesError::Parse {
                        path: path.to_path_buf(),
                        line: i + 1,
                        column: e.column(),
                        // serde's own text ends with the position, given already.
                        message: e.to_string().split(" at line ").next().unwrap_or_default().to_string(),
                    });
                }
            }
        }
        start = end;
    }
    out.whole_len = start as u64;
    out.ends_with_newline = start == 0 || bytes[start - 1] == b'\n';
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines_of(text: &[u8]) -> Result<RecordLines, LinesError> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.jsonl");
        std::fs::write(&path, text).unwrap();
        read_record_lines(&path)
    }

    #[test]
    fn an_unfinished_last_line_is_told_apart_from_damage() {
        let record = r#"{"suite":"s","world_file":null,"world_id":"w","episode":0,"episodes_total":1,"shard":"0/1","replicate":0,"seed":1,"label":"l","settings":null,"status":"error","error":"x","optimal_length_m":null,"path_ratio":null,"barn_score":null,"wall_time_s":0.0}"#;
        let whole = format!("{record}\n\n");
        // Cut mid-record, or garbage (NUL bytes after a crash) without a newline: unfinished.
        for tail in [&record[..30], "\0\0\0"] {
            let lines = lines_of(format!("{whole}{tail}").as_bytes()).unwrap();
            assert_eq!((lines.records.len(), lines.unfinished_line), (1, Some(3)), "{tail:?}");
            assert_eq!((lines.whole_len, lines.ends_with_newline), (whole.len() as u64, true));
        }
        // A whole last record without its newline counts; a resumed run writes the newline.
        let lines = lines_of(record.as_bytes()).unwrap();
        assert_eq!((lines.records.len(), lines.unfinished_line, lines.ends_with_newline), (1, None, false));
        // Damage before the last line is an error at its line and column, said once.
        let e =
            lines_of(format!("{record}\n{{\"suite\": 1}}\n{record}\n").as_bytes()).unwrap_err().to_string();
        assert!(e.contains("r.jsonl:2:11: not a benchmark record: invalid type"), "{e}");
        assert!(!e.contains(" at line "), "{e}");
    }
}
