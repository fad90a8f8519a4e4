//! CSV output and input with the columns of docs/design.md §2:
//! `t,x,xdot,th1,th1dot,th2,th2dot,u1,u2,E2,mode,law`, and, only for a run
//! whose controller runs on an observer (the `estimator` row,
//! docs/rig.md §4), six more after them: [`ERROR_COLUMNS`], the estimate's
//! error (estimate − true) at each row. A run without an observer writes the
//! twelve columns as it always did, to the byte; [`read`] reads both forms.
//! Numbers are written in Rust's shortest round-trip form, so reading a file
//! back gives the same f64 values; very small or large magnitudes in
//! exponent form (1.534e-24, not 24 zeros), which every CSV reader parses.

use std::fmt::Write as _;
use std::io::Write;

use super::Sample;
use crate::control::{Law, ModeId, Role};
use crate::model::State;

/// The header, in order.
pub const COLUMNS: [&str; 12] = [
    "t", "x", "xdot", "th1", "th1dot", "th2", "th2dot", "u1", "u2", "E2", "mode", "law",
];

/// The estimate's error columns (estimate − true, per state component),
/// after [`COLUMNS`] in a run with an observer.
pub const ERROR_COLUMNS: [&str; 6] = [
    "err_x",
    "err_xdot",
    "err_th1",
    "err_th1dot",
    "err_th2",
    "err_th2dot",
];

/// Writes samples as CSV rows under a header.
pub struct CsvWriter<W: Write> {
    inner: ::csv::Writer<W>,
    /// Reused for formatting numbers: no allocation per field.
    buf: String,
    /// Whether the header has the [`ERROR_COLUMNS`]; `None` until the
    /// header is written (by the first row, or on flushing without one).
    errors: Option<bool>,
}

impl<W: Write> CsvWriter<W> {
    /// Wraps `out`. The header follows from the first row: [`COLUMNS`],
    /// and the [`ERROR_COLUMNS`] if that row carries an estimate error
    /// (a sample with an estimate error); a writer flushed with no row
    /// writes the [`COLUMNS`] alone. (The `Result` is kept for callers: the
    /// header's bytes are buffered until then, as they always were.)
    pub fn new(out: W) -> Result<Self, ::csv::Error> {
        Ok(Self {
            inner: ::csv::Writer::from_writer(out),
            buf: String::with_capacity(32),
            errors: None,
        })
    }

    /// Writes the header once: with the error columns if `errors`.
    fn header(&mut self, errors: bool) -> Result<bool, ::csv::Error> {
        if let Some(e) = self.errors {
            return Ok(e);
        }
        if errors {
            self.inner
                .write_record(COLUMNS.iter().chain(ERROR_COLUMNS.iter()))?;
        } else {
            self.inner.write_record(COLUMNS)?;
        }
        self.errors = Some(errors);
        Ok(errors)
    }

    /// One row, numbers by [`shortest`] so they read back bit for bit,
    /// with the estimate's error if the sample has one (estimate − true,
    /// per component [x, ẋ, θ1, θ̇1, θ2, θ̇2]). The first row decides the
    /// header: a file whose first row has no error has no error columns (a
    /// later row's error is then not written), and a row without an error
    /// under the error columns leaves them empty.
    pub fn write(&mut self, s: &Sample) -> Result<(), ::csv::Error> {
        let error = s.estimate_error.as_ref();
        let with_errors = self.header(error.is_some())?;
        let st = s.state;
        let nums = [
            s.t, st.x, st.xd, st.th1, st.th1d, st.th2, st.th2d, s.u[0], s.u[1], s.e2,
        ];
        for v in nums {
            self.number(v)?;
        }
        self.inner.write_field(s.mode.as_str())?;
        self.inner.write_field(s.law.as_str())?;
        if with_errors {
            match error {
                Some(e) => {
                    for &v in e {
                        self.number(v)?;
                    }
                }
                None => {
                    for _ in ERROR_COLUMNS {
                        self.inner.write_field("")?;
                    }
                }
            }
        }
        self.inner.write_record(None::<&[u8]>)
    }

    fn number(&mut self, v: f64) -> Result<(), ::csv::Error> {
        self.buf.clear();
        shortest(&mut self.buf, v);
        self.inner.write_field(&self.buf)
    }

    /// Pushes buffered rows on to the output (the header too, if no row
    /// has been written yet).
    pub fn flush(&mut self) -> Result<(), std::io::Error> {
        self.header(false).map_err(std::io::Error::other)?;
        self.inner.flush()
    }

    /// Flushes and returns the output.
    pub fn into_inner(mut self) -> Result<W, std::io::Error> {
        self.header(false).map_err(std::io::Error::other)?;
        self.inner.into_inner().map_err(|e| e.into_error())
    }
}

/// Writes `v` in the shortest form that reads back exactly: plain
/// decimals for 1e-4 ≤ |v| < 1e16 (and 0), exponent form otherwise (`inf`
/// and `NaN` read the same in both).
pub fn shortest(buf: &mut String, v: f64) {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e16).contains(&a) {
        let _ = write!(buf, "{v}");
    } else {
        let _ = write!(buf, "{v:e}");
    }
}

/// A bad CSV file, naming the row (1 is the header) and the column.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("row {row}, column {column}: {message}")]
pub struct ReadError {
    /// 1-based row; the header is row 1.
    pub row: usize,
    /// The column's name, or `-` when the row (or header) as a whole is bad.
    pub column: String,
    /// What is wrong.
    pub message: String,
}

/// Reads rows written by [`CsvWriter`] (extra columns are ignored). Times
/// must be finite and non-decreasing. A sample's estimate error is `None`
/// in a file without the [`ERROR_COLUMNS`] (a run without an observer) and
/// in a row whose six error fields are empty; a header with some of the six
/// but not all is an error naming the first missing one.
pub fn read(bytes: &[u8]) -> Result<Vec<Sample>, ReadError> {
    let err = |row: usize, column: &str, message: String| ReadError {
        row,
        column: column.to_owned(),
        message,
    };
    let mut r = ::csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(bytes);
    let header = r.headers().map_err(|e| err(1, "-", e.to_string()))?.clone();
    let mut idx = [0usize; 12];
    for (k, name) in COLUMNS.iter().enumerate() {
        idx[k] = header
            .iter()
            .position(|h| h.trim() == *name)
            .ok_or_else(|| err(1, name, "missing column".into()))?;
    }
    let find = |name: &str| header.iter().position(|h| h.trim() == name);
    let errors: Option<[usize; 6]> = if ERROR_COLUMNS.iter().any(|c| find(c).is_some()) {
        let mut e = [0usize; 6];
        for (k, name) in ERROR_COLUMNS.iter().enumerate() {
            e[k] = find(name).ok_or_else(|| err(1, name, "missing column".into()))?;
        }
        Some(e)
    } else {
        None
    };
    let mut out: Vec<Sample> = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let row = i + 2;
        let rec = rec.map_err(|e| err(row, "-", e.to_string()))?;
        let field = |k: usize| rec.get(idx[k]).unwrap_or("").trim();
        let mut nums = [0.0; 10];
        for (k, v) in nums.iter_mut().enumerate() {
            *v = field(k)
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    err(
                        row,
                        COLUMNS[k],
                        format!("`{}` is not a finite number", field(k)),
                    )
                })?;
        }
        if out.last().is_some_and(|p| nums[0] < p.t) {
            return Err(err(row, "t", "time goes backwards".into()));
        }
        let mode = ModeId::parse(field(10))
            .ok_or_else(|| err(row, "mode", format!("unknown mode `{}`", field(10))))?;
        let law = Law::all()
            .into_iter()
            .find(|l| l.as_str() == field(11))
            .ok_or_else(|| err(row, "law", format!("unknown law `{}`", field(11))))?;
        let error = match errors {
            None => None,
            Some(e)
                if e.iter()
                    .all(|&c| rec.get(c).unwrap_or("").trim().is_empty()) =>
            {
                None
            }
            Some(e) => {
                let mut v = [0.0; 6];
                for k in 0..6 {
                    let f = rec.get(e[k]).unwrap_or("").trim();
                    v[k] = f
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| {
                            err(
                                row,
                                ERROR_COLUMNS[k],
                                format!("`{f}` is not a finite number"),
                            )
                        })?;
                }
                Some(v)
            }
        };
        let sample = Sample {
            t: nums[0],
            state: State::from_array([nums[1], nums[2], nums[3], nums[4], nums[5], nums[6]]),
            u: [nums[7], nums[8]],
            e2: nums[9],
            mode,
            law,
            estimate_error: error,
        };
        out.push(sample);
    }
    if out.is_empty() {
        return Err(err(2, "-", "no data rows".into()));
    }
    // A name two methods share (`lqr`) reads as the first's: in a
    // trajectory whose other modes are another method's, it is that one's.
    let own = |m: &ModeId| !m.shared_name() && m.role() != Role::Held;
    if let Some(method) = out.iter().map(|s| s.mode).find(own) {
        for s in &mut out {
            s.mode = s.mode.of_method(method);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Mode;

    fn sample(t: f64) -> Sample {
        Sample {
            t,
            state: State::from_array([0.1, -0.2, 1.45, 1e-300, -2.0943951023931953, 3.0]),
            u: [1.0 / 3.0, -7e9],
            e2: 0.123456789,
            mode: Mode::PumpCcw.id(),
            law: crate::control::SwingUp::CASE1,
            estimate_error: None,
        }
    }

    #[test]
    fn written_rows_read_back_exactly() {
        let mut w = CsvWriter::new(Vec::new()).unwrap();
        let rows = [sample(0.0), sample(0.5), sample(0.5)];
        for s in &rows {
            w.write(s).unwrap();
        }
        let bytes = w.into_inner().unwrap();
        assert_eq!(read(&bytes).unwrap(), rows);
    }

    #[test]
    fn error_columns_only_when_a_row_has_an_error_and_read_back() {
        // Without an error: the twelve columns, as before.
        let mut w = CsvWriter::new(Vec::new()).unwrap();
        w.write(&sample(0.0)).unwrap();
        let plain = w.into_inner().unwrap();
        let text = String::from_utf8(plain.clone()).unwrap();
        assert!(text.starts_with("t,x,xdot,th1,th1dot,th2,th2dot,u1,u2,E2,mode,law\n"));
        assert_eq!(text.lines().nth(1).unwrap().split(',').count(), 12);
        assert_eq!(read(&plain).unwrap(), vec![sample(0.0)]);
        // With: six more, read back exactly.
        let e = [1e-6, -2.5e-3, 7.7e-4, 1.0 / 3.0, -1e-300, 0.0];
        let with_e = Sample {
            estimate_error: Some(e),
            ..sample(0.0)
        };
        let mut w = CsvWriter::new(Vec::new()).unwrap();
        w.write(&with_e).unwrap();
        w.write(&sample(0.5)).unwrap();
        let with = w.into_inner().unwrap();
        let text = String::from_utf8(with.clone()).unwrap();
        assert!(text.starts_with(
            "t,x,xdot,th1,th1dot,th2,th2dot,u1,u2,E2,mode,law,\
             err_x,err_xdot,err_th1,err_th1dot,err_th2,err_th2dot\n"
        ));
        assert_eq!(read(&with).unwrap(), vec![with_e, sample(0.5)]);
        // An empty writer still writes the plain header.
        let empty = CsvWriter::new(Vec::new()).unwrap().into_inner().unwrap();
        assert_eq!(empty, format!("{}\n", COLUMNS.join(",")).into_bytes());
        // A bad error field names its column; a partial set of columns is refused.
        let bad = text.replacen("1e-6,", "oops,", 1);
        let e = read(bad.as_bytes()).unwrap_err();
        assert_eq!((e.row, e.column.as_str()), (2, "err_x"));
        let partial = text.replacen(",err_th2dot", "", 1);
        let e = read(partial.as_bytes()).unwrap_err();
        assert_eq!((e.row, e.column.as_str()), (1, "err_th2dot"));
    }

    #[test]
    fn numbers_are_short_and_read_back_exactly() {
        let mut buf = String::new();
        shortest(&mut buf, 1.534e-24);
        assert_eq!(buf, "1.534e-24");
        // Plain from 1e-4 to below 1e16, and zero; exponents outside.
        for (v, text) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (1e-4, "0.0001"),
            (9.9e-5, "9.9e-5"),
            (9.5e15, "9500000000000000"),
            (1e16, "1e16"),
            (f64::INFINITY, "inf"),
            (f64::NAN, "NaN"),
        ] {
            buf.clear();
            shortest(&mut buf, v);
            assert_eq!(buf, text);
        }
        let mut x: f64 = 0.7;
        for _ in 0..2000 {
            x = (x * 3.9 * (1.0 - x)).clamp(1e-300, 1.0); // chaotic digits
            for v in [x, -x * 1e-30, x * 1e20, x * 1e-4, x * 1e15] {
                buf.clear();
                shortest(&mut buf, v);
                assert!(buf.len() <= 24, "{buf}");
                assert_eq!(buf.parse::<f64>().unwrap(), v);
            }
        }
    }

    #[test]
    fn bad_files_name_the_row_and_column() {
        let good =
            "t,x,xdot,th1,th1dot,th2,th2dot,u1,u2,E2,mode,law\n0,0,0,1,0,0,0,0,0,0,hold,case2\n";
        assert!(read(good.as_bytes()).is_ok());
        let e = read(
            good.replace(",1,0,0,0,0,0,0,hold", ",x,0,0,0,0,0,0,hold")
                .as_bytes(),
        )
        .unwrap_err();
        assert_eq!((e.row, e.column.as_str()), (2, "th1"));
        let e = read(good.replace("hold", "jump").as_bytes()).unwrap_err();
        assert_eq!((e.row, e.column.as_str()), (2, "mode"));
        let e = read(good.replace("th2dot,", "").as_bytes()).unwrap_err();
        assert_eq!((e.row, e.column.as_str()), (1, "th2dot"));
        let back = format!("{good}-1,0,0,1,0,0,0,0,0,0,hold,case2\n");
        let e = read(back.as_bytes()).unwrap_err();
        assert_eq!((e.row, e.column.as_str()), (3, "t"));
        assert!(e.to_string().starts_with("row 3, column t:"));
        let e = read(b"t,x,xdot,th1,th1dot,th2,th2dot,u1,u2,E2,mode,law\n").unwrap_err();
        assert_eq!(e.row, 2);
    }

    /// Rows reach the output when flushed (a run watched while it writes),
    /// the header first even before any row.
    #[test]
    fn flush_pushes_the_header_and_the_rows_so_far() {
        #[derive(Clone, Default)]
        struct Shared(std::rc::Rc<std::cell::RefCell<Vec<u8>>>);
        impl Write for Shared {
            fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
                self.0.borrow_mut().extend_from_slice(b);
                Ok(b.len())
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let out = Shared::default();
        let lines = || {
            String::from_utf8(out.0.borrow().clone())
                .unwrap()
                .lines()
                .count()
        };
        let mut w = CsvWriter::new(out.clone()).unwrap();
        assert_eq!(lines(), 0);
        w.flush().unwrap();
        assert_eq!(lines(), 1);
        w.write(&sample(0.0)).unwrap();
        w.write(&sample(0.1)).unwrap();
        w.flush().unwrap();
        assert_eq!(lines(), 3);
        assert_eq!(read(&out.0.borrow()).unwrap(), [sample(0.0), sample(0.1)]);
    }

    /// A name two methods share reads as the trajectory's own method's
    /// (the first mode of one method only, a hand's hold not counted): a
    /// cart-energy run's `lqr` is the baseline's, though `lqr` alone reads
    /// as the swing-up's.
    #[test]
    fn a_shared_mode_name_reads_as_the_runs_method() {
        use crate::control::EnergyMode;
        let rows: Vec<Sample> = [ModeId::HELD, EnergyMode::Pump.id(), EnergyMode::Lqr.id()]
            .into_iter()
            .enumerate()
            .map(|(i, mode)| Sample {
                mode,
                ..sample(i as f64)
            })
            .collect();
        let mut w = CsvWriter::new(Vec::new()).unwrap();
        rows.iter().for_each(|s| w.write(s).unwrap());
        let back = read(&w.into_inner().unwrap()).unwrap();
        assert_eq!(back, rows);
        assert_eq!(back[2].mode.method(), "cart-energy");
        assert_eq!(ModeId::parse("lqr").unwrap().method(), "swing-up");
    }
}
