//! `metrics.csv`: a header, then one row per iteration, each appended in one write so that a
//! killed run keeps every finished iteration and no part of one.

use super::checkpoint::atomically;
use crate::error::{Error, Result};
use std::io::Write;
use std::path::Path;

pub struct MetricsCsv {
    file: std::fs::File,
    path: std::path::PathBuf,
}

impl MetricsCsv {
    /// Opens `path` for `columns`; `append` keeps the rows already there (a resumed run) up to
    /// and including iteration `keep` (the first column), dropping any written after the
    /// checkpoint it resumes from.
    pub fn open(path: &Path, columns: &[&str], append: Option<usize>) -> Result<Self> {
        let fail = |e: std::io::Error| Error::Output {
            file: path.to_path_buf(),
            message: format!("cannot write: {e}"),
        };
        let header = columns.join(",");
        let mut text = format!("{header}\n");
        if let (Some(keep), Ok(old)) = (append, std::fs::read_to_string(path)) {
            for line in old.lines().skip(1) {
                let it: Option<usize> = line.split(',').next().and_then(|v| v.parse().ok());
                if it.is_some_and(|i| i <= keep) {
                    text.push_str(line);
                    text.push('\n');
                }
            }
        }
        atomically(path, |tmp| {
            std::fs::write(tmp, &text).map_err(|e| Error::Output {
                file: tmp.to_path_buf(),
                message: format!("cannot write: {e}"),
            })
        })?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(fail)?;
        Ok(MetricsCsv {
            file,
            path: path.to_path_buf(),
        })
    }

    /// Appends one row in a single write, so that a kill leaves it whole or absent.
    pub fn row(&mut self, values: &[String]) -> Result<()> {
        let mut line = values.join(",");
        line.push('\n');
        self.file
            .write_all(line.as_bytes())
            .map_err(|e| Error::Output {
                file: self.path.clone(),
                message: format!("cannot write: {e}"),
            })
    }
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::Output {
        file: path.to_path_buf(),
        message: format!("cannot read: {e}"),
    })
}

/// The column names of the CSV at `path`.
pub fn read_header(path: &Path) -> Result<Vec<String>> {
    let text = read(path)?;
    Ok(text
        .lines()
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::to_string)
        .collect())
}

/// Reads the columns `names` of a metrics file written by `MetricsCsv`.
pub fn read_columns(path: &Path, names: &[&str]) -> Result<Vec<Vec<f32>>> {
    let text = read(path)?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let idx: Vec<Option<usize>> = names
        .iter()
        .map(|n| header.iter().position(|h| h == n))
        .collect();
    let mut cols = vec![Vec::new(); names.len()];
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        for (c, i) in cols.iter_mut().zip(&idx) {
            let v = i.and_then(|i| cells.get(i)).and_then(|s| s.parse().ok());
            c.push(v.unwrap_or(f32::NAN));
        }
    }
    Ok(cols)
}
