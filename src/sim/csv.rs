//! CSV output with the columns of DESIGN.md §2:
//! `t,x,xdot,th1,th1dot,th2,th2dot,u1,u2,E2,mode,law`.
//! Numbers are written in Rust's shortest round-trip form, so reading a file
//! back gives the same f64 values.

use std::fmt::Write as _;
use std::io::Write;

use super::Sample;

/// The header, in order.
pub const COLUMNS: [&str; 12] = [
    "t", "x", "xdot", "th1", "th1dot", "th2", "th2dot", "u1", "u2", "E2", "mode", "law",
];

/// Writes samples as CSV rows under a header.
pub struct CsvWriter<W: Write> {
    inner: ::csv::Writer<W>,
    /// Reused for formatting numbers: no allocation per field.
    buf: String,
}

impl<W: Write> CsvWriter<W> {
    pub fn new(out: W) -> Result<Self, ::csv::Error> {
        let mut inner = ::csv::Writer::from_writer(out);
        inner.write_record(COLUMNS)?;
        Ok(Self {
            inner,
            buf: String::with_capacity(32),
        })
    }

    pub fn write(&mut self, s: &Sample) -> Result<(), ::csv::Error> {
        let st = s.state;
        let nums = [
            s.t, st.x, st.xd, st.th1, st.th1d, st.th2, st.th2d, s.u[0], s.u[1], s.e2,
        ];
        for v in nums {
            self.buf.clear();
            let _ = write!(self.buf, "{v}");
            self.inner.write_field(&self.buf)?;
        }
        self.inner.write_field(s.mode)?;
        self.inner.write_field(s.law.as_str())?;
        self.inner.write_record(None::<&[u8]>)
    }

    pub fn flush(&mut self) -> Result<(), std::io::Error> {
        self.inner.flush()
    }
}
