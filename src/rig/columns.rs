//! Which column of a rig's CSV holds which reading, in what unit, with
//! which sign and offset: `--columns t=time,x=cart_mm:unit=mm,th1=q1:unit=deg:offset=-90`.
//! A value is read as `scale · (sign · raw + offset)`: the offset is in the
//! column's own unit (degrees above, counts for `unit=counts/4096`). The
//! CLI's conventions (docs/design.md §2): θ1 from the +x axis, hanging
//! = −π/2; θ2 relative to link 1.

use std::f64::consts::TAU;

/// What a reading measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// s.
    Time,
    /// m.
    Length,
    /// rad.
    Angle,
    /// m/s.
    Speed,
    /// rad/s.
    Rate,
    /// N.
    Force,
    /// N·m.
    Torque,
}

impl Dim {
    fn name(self) -> &'static str {
        match self {
            Dim::Time => "a time",
            Dim::Length => "a length",
            Dim::Angle => "an angle",
            Dim::Speed => "a speed",
            Dim::Rate => "an angular rate",
            Dim::Force => "a force",
            Dim::Torque => "a torque",
        }
    }
}

/// The readings a rig log holds: name, dimension, required.
pub const READINGS: [(&str, Dim, bool); 9] = [
    ("t", Dim::Time, true),
    ("x", Dim::Length, true),
    ("th1", Dim::Angle, true),
    ("th2", Dim::Angle, true),
    ("u1", Dim::Force, true),
    ("u2", Dim::Torque, true),
    ("xdot", Dim::Speed, false),
    ("th1dot", Dim::Rate, false),
    ("th2dot", Dim::Rate, false),
];

/// Named units: SI per unit.
const UNITS: [(&str, Dim, f64); 17] = [
    ("s", Dim::Time, 1.0),
    ("ms", Dim::Time, 1e-3),
    ("us", Dim::Time, 1e-6),
    ("m", Dim::Length, 1.0),
    ("cm", Dim::Length, 1e-2),
    ("mm", Dim::Length, 1e-3),
    ("rad", Dim::Angle, 1.0),
    ("deg", Dim::Angle, TAU / 360.0),
    ("rev", Dim::Angle, TAU),
    ("m/s", Dim::Speed, 1.0),
    ("mm/s", Dim::Speed, 1e-3),
    ("rad/s", Dim::Rate, 1.0),
    ("deg/s", Dim::Rate, TAU / 360.0),
    ("rpm", Dim::Rate, TAU / 60.0),
    ("N", Dim::Force, 1.0),
    ("N·m", Dim::Torque, 1.0),
    ("Nm", Dim::Torque, 1.0),
];

/// How one reading is found and converted.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// The header name in the file.
    pub header: String,
    /// SI per unit of the column.
    pub scale: f64,
    /// ±1.
    pub sign: f64,
    /// Added after the sign, in the column's unit.
    pub offset: f64,
}

impl Column {
    /// The reading in SI from the raw value.
    pub fn convert(&self, raw: f64) -> f64 {
        self.scale * (self.sign * raw + self.offset)
    }
}

/// A column per reading; unmapped readings are read from the column of
/// their own name, in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnMap {
    /// Per [`READINGS`] row.
    pub columns: [Column; READINGS.len()],
}

impl Default for ColumnMap {
    fn default() -> Self {
        Self {
            columns: READINGS.map(|(name, _, _)| Column {
                header: name.to_owned(),
                scale: 1.0,
                sign: 1.0,
                offset: 0.0,
            }),
        }
    }
}

impl ColumnMap {
    /// Parses `t=time,x=cart_m:unit=mm,...` (see the module's doc).
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut map = Self::default();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, rest) = item
                .split_once('=')
                .ok_or_else(|| format!("--columns: `{item}` is not READING=COLUMN"))?;
            let i = READINGS.iter().position(|r| r.0 == name).ok_or_else(|| {
                let known: Vec<&str> = READINGS.iter().map(|r| r.0).collect();
                format!(
                    "--columns: `{name}` is no reading (known: {})",
                    known.join(", ")
                )
            })?;
            let dim = READINGS[i].1;
            let mut parts = rest.split(':');
            let header = parts.next().unwrap_or_default();
            if header.is_empty() {
                return Err(format!("--columns: `{item}` names no column"));
            }
            let col = &mut map.columns[i];
            col.header = header.to_owned();
            for part in parts {
                let (key, value) = part.split_once('=').ok_or_else(|| {
                    format!("--columns {name}: `{part}` is not unit=, sign= or offset=")
                })?;
                let number = |v: &str| {
                    v.parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| format!("--columns {name}: {key}=`{v}` is not a number"))
                };
                match key {
                    "unit" => col.scale = unit(name, dim, value)?,
                    "sign" => {
                        col.sign = match value {
                            "1" | "+1" | "+" => 1.0,
                            "-1" | "-" => -1.0,
                            _ => {
                                return Err(format!(
                                    "--columns {name}: sign=`{value}` is not 1 or -1"
                                ))
                            }
                        }
                    }
                    "offset" => col.offset = number(value)?,
                    _ => {
                        return Err(format!(
                            "--columns {name}: `{key}` is not unit, sign or offset"
                        ))
                    }
                }
            }
        }
        Ok(map)
    }
}

/// SI per unit of `value` for a reading of dimension `dim`: a named unit,
/// `counts/N` for an angle (N counts per revolution), or a number.
fn unit(name: &str, dim: Dim, value: &str) -> Result<f64, String> {
    if let Some(n) = value.strip_prefix("counts/") {
        let n: f64 = n
            .parse()
            .ok()
            .filter(|n: &f64| n.is_finite() && *n > 0.0)
            .ok_or_else(|| {
                format!("--columns {name}: unit=`{value}`: counts per revolution must be positive")
            })?;
        if dim != Dim::Angle {
            return Err(format!("--columns {name}: unit=`{value}` is for angles; {name} is {} (give its size per count as a number)", dim.name()));
        }
        return Ok(TAU / n);
    }
    if let Some(&(_, d, scale)) = UNITS.iter().find(|u| u.0 == value) {
        if d != dim {
            return Err(format!(
                "--columns {name}: unit `{value}` is {}, {name} is {}",
                d.name(),
                dim.name()
            ));
        }
        return Ok(scale);
    }
    match value.parse::<f64>() {
        Ok(v) if v.is_finite() && v != 0.0 => Ok(v),
        _ => {
            let known: Vec<&str> = UNITS.iter().filter(|u| u.1 == dim).map(|u| u.0).collect();
            Err(format!(
                "--columns {name}: unknown unit `{value}` (for {}: {}, or a number: SI per unit)",
                dim.name(),
                known.join(", ")
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_converts_units_signs_and_offsets() {
        let m = ColumnMap::parse(
            "t=time:unit=ms,th1=q1:unit=deg:sign=-1:offset=90,th2=q2:unit=counts/4096",
        )
        .unwrap();
        assert_eq!(m.columns[0].header, "time");
        assert!((m.columns[0].convert(1500.0) - 1.5).abs() < 1e-15);
        // −(0°) + 90°: the encoder's zero at hanging, counting the other way.
        assert!((m.columns[2].convert(0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((m.columns[3].convert(1024.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(
            m.columns[1].header, "x",
            "unmapped readings keep their names"
        );
        for (bad, says) in [
            ("th3=q", "`th3` is no reading"),
            ("x=c:unit=deg", "unit `deg` is an angle, x is a length"),
            ("x=c:unit=counts/10", "is for angles"),
            ("t=c:sign=2", "not 1 or -1"),
            ("t", "not READING=COLUMN"),
            ("u1=f:unit=kN", "unknown unit `kN`"),
        ] {
            let e = ColumnMap::parse(bad).unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    /// The reading of each dimension and the text its errors call it by.
    const BY_DIM: [(&str, &str); 7] = [
        ("t", "a time"),
        ("x", "a length"),
        ("th1", "an angle"),
        ("xdot", "a speed"),
        ("th1dot", "an angular rate"),
        ("u1", "a force"),
        ("u2", "a torque"),
    ];

    fn scale_of(reading: &str, unit: &str) -> Result<f64, String> {
        let m = ColumnMap::parse(&format!("{reading}=c:unit={unit}"))?;
        let i = READINGS.iter().position(|r| r.0 == reading).unwrap();
        Ok(m.columns[i].scale)
    }

    fn refusal(text: &str) -> String {
        ColumnMap::parse(text).unwrap_err()
    }

    /// Every named unit's SI size, worked by hand, read on a reading of its
    /// dimension; and refused on each reading of another dimension with a
    /// message naming both dimensions.
    #[test]
    fn every_named_unit_has_its_si_size_and_its_dimension() {
        let pi = std::f64::consts::PI;
        // (unit, a reading of its dimension, SI per unit)
        let table = [
            ("s", "t", 1.0),
            ("ms", "t", 0.001),
            ("us", "t", 0.000_001),
            ("m", "x", 1.0),
            ("cm", "x", 0.01),
            ("mm", "x", 0.001),
            ("rad", "th1", 1.0),
            ("deg", "th2", pi / 180.0),
            ("rev", "th1", 2.0 * pi),
            ("m/s", "xdot", 1.0),
            ("mm/s", "xdot", 0.001),
            ("rad/s", "th1dot", 1.0),
            ("deg/s", "th2dot", pi / 180.0),
            ("rpm", "th1dot", 2.0 * pi / 60.0),
            ("N", "u1", 1.0),
            ("N·m", "u2", 1.0),
            ("Nm", "u2", 1.0),
        ];
        assert_eq!(table.len(), UNITS.len(), "a unit not pinned here");
        for (unit, reading, si) in table {
            let got = scale_of(reading, unit).unwrap();
            assert!((got - si).abs() <= 1e-15 * si, "{unit}: {got} vs {si}");
            let own = BY_DIM
                .iter()
                .find(|(r, _)| scale_of(r, unit).is_ok())
                .unwrap()
                .1;
            for (other, says) in BY_DIM.iter().filter(|(_, d)| *d != own) {
                assert_eq!(
                    scale_of(other, unit).unwrap_err(),
                    format!("--columns {other}: unit `{unit}` is {own}, {other} is {says}")
                );
            }
        }
    }

    /// `counts/N` is a revolution per N counts, only for angles; N must be
    /// a positive finite number, checked before the dimension.
    #[test]
    fn counts_per_revolution_are_for_angles_and_positive() {
        let tau = 2.0 * std::f64::consts::PI;
        for (reading, n) in [("th1", 4096.0), ("th2", 2000.0), ("th1", 0.5)] {
            let got = scale_of(reading, &format!("counts/{n}")).unwrap();
            assert!((got - tau / n).abs() <= 1e-15 * got, "{reading} {n}: {got}");
        }
        for n in ["0", "-4096", "abc", "", "inf", "NaN"] {
            let e = scale_of("th1", &format!("counts/{n}")).unwrap_err();
            assert_eq!(
                e,
                format!("--columns th1: unit=`counts/{n}`: counts per revolution must be positive")
            );
        }
        assert!(scale_of("x", "counts/0")
            .unwrap_err()
            .contains("must be positive"));
        for (reading, says) in BY_DIM.iter().filter(|(_, d)| *d != "an angle") {
            assert_eq!(
                scale_of(reading, "counts/10").unwrap_err(),
                format!(
                    "--columns {reading}: unit=`counts/10` is for angles; {reading} is {says} \
                     (give its size per count as a number)"
                )
            );
        }
    }

    /// A number is the SI size per unit as is (negative too); zero, an
    /// infinity, NaN and other words are unknown units, listing the units
    /// of the reading's dimension.
    #[test]
    fn a_number_is_a_unit_unless_zero_or_not_finite() {
        assert_eq!(scale_of("u1", "9.81").unwrap(), 9.81);
        assert_eq!(scale_of("x", "-2.5e-4").unwrap(), -2.5e-4);
        assert_eq!(scale_of("th1dot", "1e-300").unwrap(), 1e-300);
        for bad in ["0", "-0", "0.0", "inf", "-inf", "NaN", "1e400", "kN", ""] {
            assert_eq!(
                scale_of("x", bad).unwrap_err(),
                format!(
                    "--columns x: unknown unit `{bad}` (for a length: m, cm, mm, or a number: SI per unit)"
                ),
            );
        }
        assert!(scale_of("th1dot", "x")
            .unwrap_err()
            .ends_with("(for an angular rate: rad/s, deg/s, rpm, or a number: SI per unit)"));
        assert!(scale_of("u2", "x")
            .unwrap_err()
            .ends_with("(for a torque: N·m, Nm, or a number: SI per unit)"));
    }

    #[test]
    fn sign_is_spelled_one_or_minus_one() {
        for (text, sign) in [
            ("1", 1.0),
            ("+1", 1.0),
            ("+", 1.0),
            ("-1", -1.0),
            ("-", -1.0),
        ] {
            // Start from the other sign so a spelling that is ignored shows.
            let m = ColumnMap::parse(&format!("x=c:sign={},x=c:sign={text}", -sign)).unwrap();
            assert_eq!(m.columns[1].sign, sign, "sign={text}");
        }
        for bad in ["2", "0", "-1.0", "1.0", "+-", "−1", "", "minus"] {
            assert_eq!(
                refusal(&format!("th2=c:sign={bad}")),
                format!("--columns th2: sign=`{bad}` is not 1 or -1")
            );
        }
    }

    #[test]
    fn offset_is_a_finite_number() {
        let m = ColumnMap::parse("th1=c:offset=-90,u2=d:offset=2.5e-3").unwrap();
        assert_eq!(m.columns[2].offset, -90.0);
        assert_eq!(m.columns[5].offset, 2.5e-3);
        for bad in ["abc", "", "inf", "NaN", "1e400", "9O"] {
            assert_eq!(
                refusal(&format!("u1=c:offset={bad}")),
                format!("--columns u1: offset=`{bad}` is not a number")
            );
        }
    }

    /// scale · (sign · raw + offset), with values for which any other
    /// arrangement of the operations gives another number.
    #[test]
    fn convert_is_scale_times_signed_raw_plus_offset() {
        let c = Column {
            header: "c".into(),
            scale: 2.0,
            sign: -1.0,
            offset: 3.0,
        };
        assert_eq!(c.convert(5.0), 2.0 * (-5.0 + 3.0));
        assert_eq!(c.convert(-1.5), 2.0 * (1.5 + 3.0));
        // Parsed: mm, reversed, offset 250 mm: 100 mm reads as 0.15 m.
        let m = ColumnMap::parse("x=cart:unit=mm:sign=-:offset=250").unwrap();
        assert!((m.columns[1].convert(100.0) - 0.15).abs() < 1e-15);
        // An encoder's offset in counts: 2048 counts less 1024 is a quarter turn.
        let m = ColumnMap::parse("th2=enc:unit=counts/4096:offset=-1024").unwrap();
        assert!((m.columns[3].convert(2048.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn malformed_items_are_refused_naming_the_item() {
        for (bad, says) in [
            ("x=", "--columns: `x=` names no column"),
            ("x=:unit=mm", "--columns: `x=:unit=mm` names no column"),
            ("t", "--columns: `t` is not READING=COLUMN"),
            ("t=a,th1", "--columns: `th1` is not READING=COLUMN"),
            ("x=c:mm", "--columns x: `mm` is not unit=, sign= or offset="),
            ("x=c:unit=mm:", "--columns x: `` is not unit=, sign= or offset="),
            ("x=c:scale=2", "--columns x: `scale` is not unit, sign or offset"),
            ("x=c:Unit=mm", "--columns x: `Unit` is not unit, sign or offset"),
            (
                "q=c",
                "--columns: `q` is no reading (known: t, x, th1, th2, u1, u2, xdot, th1dot, th2dot)",
            ),
        ] {
            assert_eq!(refusal(bad), says, "{bad}");
        }
    }

    /// Items are trimmed and empty ones skipped: an empty text is the
    /// default map.
    #[test]
    fn empty_items_and_surrounding_whitespace_are_ignored() {
        assert_eq!(ColumnMap::parse("").unwrap(), ColumnMap::default());
        assert_eq!(ColumnMap::parse(" , ,, ").unwrap(), ColumnMap::default());
        let m = ColumnMap::parse(" t=time ,, x=cart:unit=mm ,").unwrap();
        assert_eq!(m.columns[0].header, "time");
        assert_eq!(m.columns[1].header, "cart");
        assert_eq!(m.columns[1].scale, 1e-3);
    }

    #[test]
    fn the_default_map_reads_each_reading_from_its_own_name_in_si() {
        let names = [
            "t", "x", "th1", "th2", "u1", "u2", "xdot", "th1dot", "th2dot",
        ];
        let m = ColumnMap::default();
        for (c, name) in m.columns.iter().zip(names) {
            let want = Column {
                header: name.into(),
                scale: 1.0,
                sign: 1.0,
                offset: 0.0,
            };
            assert_eq!(*c, want);
        }
        assert_eq!(m.columns.len(), names.len());
    }

    /// `RigLog::read` takes READINGS in this order: the six required
    /// columns as written ([`crate::rig::log::COLUMNS`]), then the three
    /// optional rates ([`crate::rig::log::RATE_COLUMNS`]).
    #[test]
    fn readings_are_the_logs_columns_then_its_optional_rates() {
        use crate::rig::log::{COLUMNS, RATE_COLUMNS};
        let names: Vec<&str> = READINGS.iter().map(|r| r.0).collect();
        assert_eq!(names, [&COLUMNS[..], &RATE_COLUMNS[..]].concat());
        let required: Vec<bool> = READINGS.iter().map(|r| r.2).collect();
        assert_eq!(required, [[true; 6].as_slice(), &[false; 3]].concat());
        let dims: Vec<Dim> = READINGS.iter().map(|r| r.1).collect();
        use Dim::*;
        assert_eq!(
            dims,
            [Time, Length, Angle, Angle, Force, Torque, Speed, Rate, Rate]
        );
    }
}
