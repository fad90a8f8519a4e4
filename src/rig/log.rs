//! A rig's log, as a bench writes it: a header, then one row per control
//! sample: `t` (s), the measured `x` (m), `th1`, `th2` (rad), the commanded
//! `u1` (N) and `u2` (N·m), and optionally the measured rates `xdot`,
//! `th1dot`, `th2dot`; other columns are ignored. Any other layout reads
//! through a [`ColumnMap`]. A bad file is refused with one line naming the
//! line and the column: nothing is dropped or guessed.

use std::io::Write;

use super::columns::{ColumnMap, READINGS};
use crate::control::recorded::Commands;
use crate::control::Reading;
use crate::sim::csv::shortest;

/// The required columns, in the order they are written.
pub const COLUMNS: [&str; 6] = ["t", "x", "th1", "th2", "u1", "u2"];
/// The rate columns, written where the sensors read rates.
pub const RATE_COLUMNS: [&str; 3] = ["xdot", "th1dot", "th2dot"];
/// A sample interval above this many median intervals is a jump: samples
/// are missing.
pub const JUMP: f64 = 1.5;

/// A rig's log, column by column, in SI and the CLI's conventions.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RigLog {
    /// Sample times (s), strictly increasing.
    pub t: Vec<f64>,
    /// Measured positions x (m), θ1, θ2 (rad).
    pub q: [Vec<f64>; 3],
    /// Commands sent u1 (N), u2 (N·m).
    pub u: [Vec<f64>; 2],
    /// Measured rates ẋ, θ̇1, θ̇2, if the log has them.
    pub rates: Option<[Vec<f64>; 3]>,
}

/// Why a log cannot be read: one line, naming the line and the column.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct LogError(pub String);

impl RigLog {
    /// The log a simulated rig recorded; the rates kept if `rates` (the
    /// sensors read them: no encoders).
    pub fn from_readings(readings: &[Reading], rates: bool) -> Self {
        let col = |f: &dyn Fn(&Reading) -> f64| readings.iter().map(f).collect::<Vec<f64>>();
        let pos = |i: usize| col(&|r| r.sensed.positions[i]);
        let rate = |i: usize| col(&|r| r.sensed.rates.map_or(f64::NAN, |v| v[i]));
        Self {
            t: col(&|r| r.t),
            q: [pos(0), pos(1), pos(2)],
            u: [col(&|r| r.sent[0]), col(&|r| r.sent[1])],
            rates: rates.then(|| [rate(0), rate(1), rate(2)]),
        }
    }

    /// Samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// No samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The median sample interval (s).
    pub fn period(&self) -> f64 {
        let mut dt: Vec<f64> = self.t.windows(2).map(|w| w[1] - w[0]).collect();
        if dt.is_empty() {
            return f64::NAN;
        }
        dt.sort_by(f64::total_cmp);
        dt[dt.len() / 2]
    }

    /// Samples `range` only.
    pub fn slice(&self, range: std::ops::Range<usize>) -> Self {
        let cut = |v: &Vec<f64>| v[range.clone()].to_vec();
        Self {
            t: cut(&self.t),
            q: self.q.each_ref().map(cut),
            u: self.u.each_ref().map(cut),
            rates: self.rates.as_ref().map(|r| r.each_ref().map(cut)),
        }
    }

    /// Writes the log: [`COLUMNS`], then [`RATE_COLUMNS`] if it has rates;
    /// numbers in their shortest round-trip form.
    pub fn write<W: Write>(&self, out: W) -> Result<(), std::io::Error> {
        let mut w = ::csv::Writer::from_writer(out);
        let mut header: Vec<&str> = COLUMNS.to_vec();
        if self.rates.is_some() {
            header.extend(RATE_COLUMNS);
        }
        w.write_record(&header).map_err(std::io::Error::other)?;
        let mut buf = String::new();
        for k in 0..self.len() {
            let mut row = vec![
                self.t[k],
                self.q[0][k],
                self.q[1][k],
                self.q[2][k],
                self.u[0][k],
                self.u[1][k],
            ];
            if let Some(r) = &self.rates {
                row.extend([r[0][k], r[1][k], r[2][k]]);
            }
            for v in row {
                buf.clear();
                shortest(&mut buf, v);
                w.write_field(&buf).map_err(std::io::Error::other)?;
            }
            w.write_record(None::<&[u8]>)
                .map_err(std::io::Error::other)?;
        }
        w.flush()
    }

    /// Reads a log through `map` (lines counted from 1, the header's
    /// included). Refuses a missing or non-numeric column, NaN or an
    /// infinity, time that goes back, stands or jumps ([`JUMP`]), and an
    /// empty or one-row file.
    pub fn read(bytes: &[u8], map: &ColumnMap) -> Result<Self, LogError> {
        let wanted: Vec<(&str, bool)> = READINGS
            .iter()
            .zip(&map.columns)
            .map(|((_, _, required), c)| (c.header.as_str(), *required))
            .collect();
        let mut table = Table::read(bytes, &wanted)?;
        for (col, c) in table.columns.iter_mut().zip(&map.columns) {
            col.iter_mut().for_each(|v| *v = c.convert(*v));
        }
        table.check_time(&map.columns[0].header)?;
        let mut cols = table.columns.into_iter();
        let mut next = || cols.next().expect("one column per reading");
        let t = next();
        let q = [next(), next(), next()];
        let u = [next(), next()];
        let r = [next(), next(), next()];
        let rates = table.present[6..].iter().all(|p| *p).then_some(r);
        Ok(Self { t, q, u, rates })
    }
    /// Whether a CSV header is a rig log's rather than the app's own
    /// trajectory (which has `mode` and `E2`): it has every required
    /// column of `map`.
    pub fn is_rig_header(first_line: &str, map: &ColumnMap) -> bool {
        let names: Vec<&str> = first_line.split(',').map(str::trim).collect();
        !names.contains(&"mode")
            && READINGS
                .iter()
                .zip(&map.columns)
                .filter(|((_, _, required), _)| *required)
                .all(|(_, c)| names.contains(&c.header.as_str()))
    }
}

/// Reads a command sequence (`dipc simulate --inputs FILE`): the columns
/// `t`, `u1`, `u2` of a CSV (others ignored: a rig log is one), checked as
/// a log's are; and, if the file states one (`dipc excite`'s do), the
/// cart-centring PD of its columns `kp`, `kd`: one pair for the whole file.
pub fn read_commands(bytes: &[u8]) -> Result<Commands, LogError> {
    let wanted = [
        ("t", true),
        ("u1", true),
        ("u2", true),
        ("kp", false),
        ("kd", false),
    ];
    let mut table = Table::read(bytes, &wanted)?;
    table.check_time("t")?;
    let present = [table.present[3], table.present[4]];
    let [t, u1, u2, kp, kd] = std::mem::take(&mut table.columns)
        .try_into()
        .expect("five columns asked for");
    let rows = (0..t.len()).map(|k| [t[k], u1[k], u2[k]]).collect();
    let commands = Commands::new(rows).map_err(LogError)?;
    match present {
        [false, false] => Ok(commands),
        [true, true] => {
            for (name, col) in [("kp", &kp), ("kd", &kd)] {
                if let Some(k) = (1..col.len()).find(|&k| col[k] != col[0]) {
                    return Err(fail(
                        table.lines[k],
                        Some(name),
                        format!(
                            "{} differs from {} above: the stated PD is one pair of gains",
                            col[k], col[0]
                        ),
                    ));
                }
            }
            commands.with_pd([kp[0], kd[0]]).map_err(LogError)
        }
        _ => Err(fail(
            table.header_line,
            None,
            "a stated PD needs both columns `kp` and `kd`".into(),
        )),
    }
}

/// Columns of a CSV, by header, read as finite numbers.
struct Table {
    /// Per wanted column, its values (empty if absent and optional).
    columns: Vec<Vec<f64>>,
    /// Which wanted columns the header has.
    present: Vec<bool>,
    /// The file line of the header (after any comments and blank lines).
    header_line: u64,
    /// The file line of each row.
    lines: Vec<u64>,
}

impl Table {
    fn read(bytes: &[u8], wanted: &[(&str, bool)]) -> Result<Self, LogError> {
        let bytes = without_open_comment(bytes);
        let mut rd = ::csv::ReaderBuilder::new()
            .trim(::csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(bytes);
        let header_line = start_line(bytes, &::csv::Position::new());
        let header = rd
            .headers()
            .map_err(|e| fail(header_line, None, format!("unreadable header: {e}")))?
            .clone();
        if header.is_empty() || header.iter().all(str::is_empty) {
            return Err(fail(1, None, "the file is empty: no header".into()));
        }
        let index: Vec<Option<usize>> = wanted
            .iter()
            .map(|(name, _)| header.iter().position(|h| h == *name))
            .collect();
        if let Some((name, _)) = wanted
            .iter()
            .zip(&index)
            .find(|((_, req), i)| *req && i.is_none())
            .map(|(w, _)| w)
        {
            return Err(fail(
                header_line,
                None,
                format!(
                    "no column `{name}`; the header has: {}",
                    header.iter().collect::<Vec<_>>().join(", ")
                ),
            ));
        }
        let mut table = Table {
            columns: vec![Vec::new(); wanted.len()],
            present: index.iter().map(Option::is_some).collect(),
            header_line,
            lines: Vec::new(),
        };
        for record in rd.records() {
            let after = table.lines.last().copied().unwrap_or(header_line) + 1;
            let record = record.map_err(|e| {
                let line = e.position().map_or(after, |p| start_line(bytes, p));
                let why = match e.kind() {
                    ::csv::ErrorKind::UnequalLengths {
                        len, expected_len, ..
                    } => {
                        format!("{len} fields where the header has {expected_len}")
                    }
                    _ => e.to_string(),
                };
                fail(line, None, why)
            })?;
            let line = record.position().map_or(after, |p| start_line(bytes, p));
            table.lines.push(line);
            for ((name, _), (slot, col)) in wanted.iter().zip(index.iter().zip(&mut table.columns))
            {
                let Some(j) = *slot else { continue };
                let raw = record.get(j).unwrap_or_default();
                let x: f64 = raw.parse().map_err(|_| {
                    let why = if raw.is_empty() {
                        "empty".to_owned()
                    } else {
                        format!("not a number: `{raw}`")
                    };
                    fail(line, Some(name), why)
                })?;
                if !x.is_finite() {
                    return Err(fail(line, Some(name), format!("{x} is not a reading")));
                }
                col.push(x);
            }
        }
        match table.lines[..] {
            [] => Err(fail(
                header_line,
                None,
                "no data rows (a log needs at least two)".into(),
            )),
            [line] => Err(fail(
                line,
                None,
                "only one data row (a log needs at least two)".into(),
            )),
            _ => Ok(table),
        }
    }

    /// Time (the first column) must rise at a steady rate: no step back or
    /// standing still, no jump above [`JUMP`] median intervals.
    fn check_time(&self, name: &str) -> Result<(), LogError> {
        let t = &self.columns[0];
        if let Some(k) = (1..t.len()).find(|&k| t[k] <= t[k - 1]) {
            return Err(fail(
                self.lines[k],
                Some(name),
                format!(
                    "time {} does not come after {} (the row before)",
                    t[k],
                    t[k - 1]
                ),
            ));
        }
        let mut dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        dt.sort_by(f64::total_cmp);
        let period = dt[dt.len() / 2];
        if let Some(k) = (1..t.len()).find(|&k| t[k] - t[k - 1] > JUMP * period) {
            return Err(fail(
                self.lines[k],
                Some(name),
                format!(
                    "time jumps from {} to {} s (the sample period is {period} s): samples are missing",
                    t[k - 1],
                    t[k]
                ),
            ));
        }
        Ok(())
    }
}

/// The line a record starts on. The csv crate's position is where it began
/// reading, before the line ends, blank lines and comments it skips at a
/// record's start (BurntSushi/rust-csv#208): counted here as it counts them.
fn start_line(bytes: &[u8], p: &::csv::Position) -> u64 {
    let mut line = p.line();
    let mut rest = usize::try_from(p.byte())
        .ok()
        .and_then(|b| bytes.get(b..))
        .unwrap_or_default();
    while let Some(&c) = rest.first() {
        let skip = match c {
            b'\n' => {
                line += 1;
                1
            }
            b'\r' => 1,
            // A comment runs up to its line's end, counted above.
            b'#' => match rest.iter().position(|&c| c == b'\n') {
                Some(i) => i,
                None => break,
            },
            _ => break,
        };
        rest = &rest[skip..];
    }
    line
}

/// `bytes` without a last comment that has no line end, which the csv
/// crate would read as a row of one field (a comment is one whatever
/// follows).
fn without_open_comment(bytes: &[u8]) -> &[u8] {
    let last = bytes
        .iter()
        .rposition(|&c| c == b'\n' || c == b'\r')
        .map_or(0, |i| i + 1);
    match bytes.get(last) {
        Some(b'#') => &bytes[..last],
        _ => bytes,
    }
}

/// One line naming the file's line and, if one, the column.
fn fail(line: u64, col: Option<&str>, why: String) -> LogError {
    LogError(match col {
        Some(c) => format!("line {line}, column `{c}`: {why}"),
        None => format!("line {line}: {why}"),
    })
}

#[cfg(test)]
#[path = "log_tests.rs"]
mod tests;
