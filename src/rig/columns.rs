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
}
