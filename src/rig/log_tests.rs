//! Pins a rig log's columns, its writing and reading (through a column
//! map), every refusal's line and column, and the command files' reading.
use super::*;
use crate::control::rig_loop::Sensed;

const HEADER: &str = "t,x,th1,th2,u1,u2";

fn reading(t: f64, positions: [f64; 3], rates: Option<[f64; 3]>, sent: [f64; 2]) -> Reading {
    Reading {
        t,
        sensed: Sensed { positions, rates },
        sent,
    }
}

/// A log of distinct values in every column (rates if `rates`).
fn sample_log(rates: bool) -> RigLog {
    let n = 5;
    let col = |a: f64| (0..n).map(|k| a * (k as f64 + 1.0)).collect::<Vec<f64>>();
    RigLog {
        t: (0..n).map(|k| k as f64 * 0.1).collect(),
        q: [col(0.01), col(-1.0 / 3.0), col(2.5e-7)],
        u: [col(6.02e23), col(-1e-5)],
        rates: rates.then(|| [col(std::f64::consts::PI), col(-7.0), col(1e16)]),
    }
}

fn read(text: &str) -> Result<RigLog, LogError> {
    RigLog::read(text.as_bytes(), &ColumnMap::default())
}

fn refusal(text: &str) -> String {
    read(text).unwrap_err().0
}

/// The default header and `rows`, a line each.
fn file(rows: &[&str]) -> String {
    let mut s = format!("{HEADER}\n");
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

/// A file whose times are `t`, every other field 0.
fn times(t: &[f64]) -> String {
    let rows: Vec<String> = t.iter().map(|t| format!("{t},0,0,0,0,0")).collect();
    file(&rows.iter().map(String::as_str).collect::<Vec<_>>())
}

#[test]
fn from_readings_puts_each_reading_in_its_column() {
    let readings = [
        reading(0.0, [1.0, 2.0, 3.0], Some([4.0, 5.0, 6.0]), [7.0, 8.0]),
        reading(0.5, [11.0, 12.0, 13.0], None, [17.0, 18.0]),
        reading(
            1.0,
            [21.0, 22.0, 23.0],
            Some([24.0, 25.0, 26.0]),
            [27.0, 28.0],
        ),
    ];
    let log = RigLog::from_readings(&readings, false);
    assert_eq!(log.t, [0.0, 0.5, 1.0]);
    assert_eq!(log.q[0], [1.0, 11.0, 21.0]);
    assert_eq!(log.q[1], [2.0, 12.0, 22.0]);
    assert_eq!(log.q[2], [3.0, 13.0, 23.0]);
    assert_eq!(log.u[0], [7.0, 17.0, 27.0]);
    assert_eq!(log.u[1], [8.0, 18.0, 28.0]);
    assert_eq!(log.rates, None, "rates kept only when asked");
    let with = RigLog::from_readings(&readings, true);
    let r = with.rates.expect("rates asked for");
    // NaN where a sample read no rates (encoders).
    for (i, want) in [[4.0, 24.0], [5.0, 25.0], [6.0, 26.0]].iter().enumerate() {
        assert_eq!([r[i][0], r[i][2]], *want, "rate {i}");
        assert!(r[i][1].is_nan(), "rate {i}: {}", r[i][1]);
    }
    assert_eq!(with.q, log.q);
    assert!(RigLog::from_readings(&[], true).is_empty());
}

#[test]
fn len_and_is_empty_count_samples() {
    let empty = RigLog::default();
    assert_eq!(empty.len(), 0);
    assert!(empty.is_empty());
    let log = sample_log(false);
    assert_eq!(log.len(), 5);
    assert!(!log.is_empty());
    let one = log.slice(0..1);
    assert_eq!(one.len(), 1);
    assert!(!one.is_empty());
}

/// The median interval: with an even count the upper of the middle two;
/// intervals sorted first; NaN with fewer than two samples.
#[test]
fn period_is_the_median_interval() {
    let at = |t: &[f64]| {
        RigLog {
            t: t.to_vec(),
            ..Default::default()
        }
        .period()
    };
    // Intervals 1, 2, 0.5, 3.5: sorted 0.5, 1, 2, 3.5; mean 1.75.
    assert_eq!(at(&[0.0, 1.0, 3.0, 3.5, 7.0]), 2.0);
    // Intervals 1, 2, 0.5: sorted 0.5, 1, 2; mean 7/6.
    assert_eq!(at(&[0.0, 1.0, 3.0, 3.5]), 1.0);
    assert_eq!(at(&[2.0, 2.25]), 0.25);
    assert!(at(&[1.0]).is_nan());
    assert!(at(&[]).is_nan());
}

#[test]
fn slice_cuts_every_column() {
    let log = sample_log(true);
    let s = log.slice(1..3);
    let cut = |v: &Vec<f64>| v[1..3].to_vec();
    assert_eq!(s.t, [0.1, 0.2]);
    assert_eq!(s.q, [cut(&log.q[0]), cut(&log.q[1]), cut(&log.q[2])]);
    assert_eq!(s.u, [cut(&log.u[0]), cut(&log.u[1])]);
    let r = log.rates.as_ref().unwrap();
    assert_eq!(s.rates, Some([cut(&r[0]), cut(&r[1]), cut(&r[2])]));
    assert_eq!(s.q[1], [-2.0 / 3.0, -1.0]);
    assert_eq!(sample_log(false).slice(2..5).rates, None);
    assert_eq!(log.slice(0..5), log);
}

/// Written, the log reads back bit for bit; the header is COLUMNS, then
/// RATE_COLUMNS if it has rates; one line per sample.
#[test]
fn write_then_read_round_trips_exactly() {
    for (rates, header) in [
        (false, "t,x,th1,th2,u1,u2"),
        (true, "t,x,th1,th2,u1,u2,xdot,th1dot,th2dot"),
    ] {
        let log = sample_log(rates);
        let mut out = Vec::new();
        log.write(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], header);
        assert_eq!(lines.len(), log.len() + 1);
        assert_eq!(lines[2], {
            let r = if rates {
                ",6.283185307179586,-14,2e16"
            } else {
                ""
            };
            format!("0.1,0.02,-0.6666666666666666,5e-7,1.204e24,-2e-5{r}")
        });
        let back = read(&text).unwrap();
        assert_eq!(back, log);
        let bits = |l: &RigLog| {
            let mut v: Vec<u64> = l.t.iter().map(|x| x.to_bits()).collect();
            for c in l.q.iter().chain(&l.u).chain(l.rates.iter().flatten()) {
                v.extend(c.iter().map(|x| x.to_bits()));
            }
            v
        };
        assert_eq!(bits(&back), bits(&log));
    }
}

/// Each reading is taken from its mapped column and converted (units,
/// signs, offsets); other columns are not read; time is checked after
/// conversion (a reversed clock rises) and its errors name its column.
#[test]
fn read_through_a_map_converts_each_column() {
    let map = ColumnMap::parse(
        "t=ms:unit=ms:sign=-1,x=cart:unit=mm,th1=q1:unit=deg:offset=-90,\
         th2=q2:unit=counts/4096,u1=F,u2=T:sign=-1,xdot=v:unit=mm/s,\
         th1dot=w1:unit=deg/s,th2dot=w2:unit=rpm",
    )
    .unwrap();
    let text = "note,ms,cart,q1,q2,F,T,v,w1,w2\n\
                a,0,100,0,1024,2,3,10,180,60\n\
                b,-10,200,90,2048,4,5,20,360,30\n";
    let log = RigLog::read(text.as_bytes(), &map).unwrap();
    let pi = std::f64::consts::PI;
    let near = |got: &[f64], want: [f64; 2]| {
        assert!(
            got.len() == 2 && (0..2).all(|k| (got[k] - want[k]).abs() < 1e-12),
            "{got:?} vs {want:?}"
        )
    };
    near(&log.t, [0.0, 0.01]);
    near(&log.q[0], [0.1, 0.2]);
    near(&log.q[1], [-pi / 2.0, 0.0]);
    near(&log.q[2], [pi / 2.0, pi]);
    near(&log.u[0], [2.0, 4.0]);
    near(&log.u[1], [-3.0, -5.0]);
    let r = log.rates.unwrap();
    near(&r[0], [0.01, 0.02]);
    near(&r[1], [pi, 2.0 * pi]);
    near(&r[2], [2.0 * pi, pi]);
    // The default map wants `t`.
    assert!(RigLog::read(text.as_bytes(), &ColumnMap::default())
        .unwrap_err()
        .0
        .starts_with("line 1: no column `t`;"));
    let back = "note,ms,cart,q1,q2,F,T\na,0,0,0,0,0,0\nb,-10,0,0,0,0,0\nc,-5,0,0,0,0,0\n";
    assert_eq!(
        RigLog::read(back.as_bytes(), &map).unwrap_err().0,
        "line 4, column `ms`: time 0.005 does not come after 0.01 (the row before)"
    );
}

/// Rates are read only when all three rate columns are there.
#[test]
fn rates_need_all_three_rate_columns() {
    let row = "0,0,0,0,0,0,1,2,3\n0.1,0,0,0,0,0,4,5,6\n";
    let all = read(&format!("{HEADER},xdot,th1dot,th2dot\n{row}")).unwrap();
    assert_eq!(
        all.rates,
        Some([vec![1.0, 4.0], vec![2.0, 5.0], vec![3.0, 6.0]])
    );
    for missing in RATE_COLUMNS {
        let names: Vec<&str> = RATE_COLUMNS
            .iter()
            .map(|c| if *c == missing { "other" } else { c })
            .collect();
        let log = read(&format!("{HEADER},{}\n{row}", names.join(","))).unwrap();
        assert_eq!(log.rates, None, "without {missing}");
        assert_eq!(log.u[1], [0.0, 0.0]);
    }
}

/// The first missing required column, in READINGS' order, with the header
/// listed; a missing rate is no error.
#[test]
fn a_missing_column_is_refused_listing_the_header() {
    for (j, name) in COLUMNS.iter().enumerate() {
        let mut names: Vec<&str> = COLUMNS.to_vec();
        names[j] = "other";
        let text = format!("{}\n0,0,0,0,0,0\n1,0,0,0,0,0\n", names.join(","));
        assert_eq!(
            refusal(&text),
            format!(
                "line 1: no column `{name}`; the header has: {}",
                names.join(", ")
            )
        );
    }
    assert_eq!(
        refusal("u1, th1 ,x\n0,0,0\n1,0,0\n"),
        "line 1: no column `t`; the header has: u1, th1, x"
    );
}

/// Each field is a finite number: empty (blank after trimming), not a
/// number, NaN and the infinities refused naming the line and the column.
#[test]
fn a_bad_field_is_refused_naming_its_line_and_column() {
    let names = [&COLUMNS[..], &RATE_COLUMNS[..]].concat();
    for (j, name) in names.iter().enumerate() {
        for (bad, why) in [
            ("", "empty".to_owned()),
            ("   ", "empty".to_owned()),
            ("abc", "not a number: `abc`".to_owned()),
            ("0x10", "not a number: `0x10`".to_owned()),
            ("NaN", "NaN is not a reading".to_owned()),
            ("inf", "inf is not a reading".to_owned()),
            ("-inf", "-inf is not a reading".to_owned()),
            ("1e400", "inf is not a reading".to_owned()),
        ] {
            let mut row: Vec<String> = (0..9).map(|k| (k + 2).to_string()).collect();
            row[j] = bad.to_owned();
            let text = format!(
                "{}\n1,0,0,0,0,0,0,0,0\n{}\n3,0,0,0,0,0,0,0,0\n",
                names.join(","),
                row.join(",")
            );
            assert_eq!(
                read(&text).unwrap_err().0,
                format!("line 3, column `{name}`: {why}"),
                "{bad} in {name}"
            );
        }
    }
    // Fields are trimmed before they are read.
    assert_eq!(
        read(&file(&[" 0 , 1,2 ,3,4,5", "1,1,2,3,4,5 "])).unwrap().u[1],
        [5.0, 5.0]
    );
}

/// Time must rise: a step back or standing still is refused at the row
/// that does it, the first pair of rows included.
#[test]
fn time_must_rise() {
    assert_eq!(
        refusal(&times(&[0.0, 0.5, 1.0, 0.75, 2.0])),
        "line 5, column `t`: time 0.75 does not come after 1 (the row before)"
    );
    assert_eq!(
        refusal(&times(&[0.0, 0.5, 0.5, 1.0])),
        "line 4, column `t`: time 0.5 does not come after 0.5 (the row before)"
    );
    assert_eq!(
        refusal(&times(&[1.0, 0.5, 1.0, 1.5])),
        "line 3, column `t`: time 0.5 does not come after 1 (the row before)"
    );
    assert_eq!(read(&times(&[-1.0, -0.5])).unwrap().t, [-1.0, -0.5]);
}

/// An interval above JUMP median intervals is refused; one at or just
/// below it is read. The median is the sorted intervals' upper middle.
#[test]
fn a_jump_above_jump_median_intervals_is_refused() {
    // Period 0.5; the last interval JUMP · 0.5 = 0.75, then just above.
    let at = |last: f64| read(&times(&[0.0, 0.5, 1.0, 1.5, 2.0, 2.0 + last]));
    assert_eq!(JUMP, 1.5);
    assert!(at(0.75).is_ok());
    assert!(at(0.75 - 1e-9).is_ok());
    let e = at(0.75 + 1e-9).unwrap_err().0;
    assert!(
        e.starts_with("line 7, column `t`: time jumps from 2 to 2.75")
            && e.ends_with(" s (the sample period is 0.5 s): samples are missing"),
        "{e}"
    );
    // A jump in the first interval is found too.
    assert!(refusal(&times(&[0.0, 2.0, 3.0, 4.0, 5.0]))
        .starts_with("line 3, column `t`: time jumps from 0 to 2 s (the sample period is 1 s)"));
    // Intervals 2, 1, 2, 1, 2.9, 1: the median is 2 (sorted 1, 1, 1, 2, 2,
    // 2.9; the lower middle, or the unsorted fourth, would be 1).
    assert!(read(&times(&[0.0, 2.0, 3.0, 5.0, 6.0, 8.9, 9.9])).is_ok());
    assert!(refusal(&times(&[0.0, 2.0, 3.0, 5.0, 6.0, 9.1, 10.1]))
        .contains("(the sample period is 2 s)"));
}

#[test]
fn a_log_needs_a_header_and_two_rows() {
    for empty in ["", "\n", "\n\n", ",,\n", "# only a comment\n"] {
        assert_eq!(
            refusal(empty),
            "line 1: the file is empty: no header",
            "{empty:?}"
        );
    }
    for header_only in [
        HEADER.to_owned(),
        format!("{HEADER}\n"),
        format!("{HEADER}\n# c\n\n"),
    ] {
        assert_eq!(
            refusal(&header_only),
            "line 1: no data rows (a log needs at least two)"
        );
    }
    for one in [file(&["0,0,0,0,0,0"]), format!("{HEADER}\n0,0,0,0,0,0")] {
        assert_eq!(
            refusal(&one),
            "line 2: only one data row (a log needs at least two)"
        );
    }
    assert_eq!(
        read(&file(&["0,0,0,0,0,0", "1,0,0,0,0,0"])).unwrap().len(),
        2
    );
}

#[test]
fn a_row_with_too_many_or_too_few_fields_is_refused() {
    assert_eq!(
        refusal(&file(&["0,0,0,0,0,0", "1,0,0,0,0,0,0"])),
        "line 3: 7 fields where the header has 6"
    );
    assert_eq!(
        refusal(&file(&["0,0,0,0,0,0", "1,0,0,0,0,0", "2,0,0,0,0"])),
        "line 4: 5 fields where the header has 6"
    );
}

/// Bytes that are not UTF-8 are refused: in the header as unreadable, in
/// a row with the reader's message.
#[test]
fn bytes_that_are_not_utf8_are_refused() {
    let map = ColumnMap::default();
    let e = RigLog::read(b"t,x,th1,th2,u1,u2\xff\n0,0,0,0,0,0\n1,0,0,0,0,0\n", &map).unwrap_err();
    assert!(e.0.starts_with("line 1: unreadable header: "), "{e}");
    let e = RigLog::read(b"t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n1,0,0,0,0,\xff\n", &map).unwrap_err();
    assert!(
        e.0.starts_with("line 3: ") && e.0.contains("invalid utf-8"),
        "{e}"
    );
}

/// `#` comment lines and blank lines are no data but are lines: an error
/// names the line as an editor numbers it, right after a comment too (the
/// csv crate's own position there is the comment's line), and in a file
/// with CRLF line ends (where the csv crate's is a line early).
#[test]
fn comments_and_blank_lines_are_not_data_but_count_as_lines() {
    let rows = [
        "# bench v2",
        "0,0,0,0,0,0",
        "",
        "1,0,0,0,0,0",
        "# a gap",
        "2,0,0,0,0,0",
    ];
    assert_eq!(read(&file(&rows)).unwrap().t, [0.0, 1.0, 2.0]);
    for (bad_row, line) in [(1, 3), (3, 5), (5, 7)] {
        let mut rows = rows;
        let bad = rows[bad_row].replace(",0,0,0,0,0", ",0,0,x,0,0");
        rows[bad_row] = &bad;
        assert_eq!(
            refusal(&file(&rows)),
            format!("line {line}, column `th2`: not a number: `x`")
        );
    }
    assert_eq!(
        refusal(&file(&["0,0,0,0,0,0", "# c", "#", "1,0,0,0,0"])),
        "line 5: 5 fields where the header has 6"
    );
    assert_eq!(
        refusal(&file(&[
            "0,0,0,0,0,0",
            "1,0,0,0,0,0",
            "",
            "# c",
            "0.5,0,0,0,0,0"
        ])),
        "line 6, column `t`: time 0.5 does not come after 1 (the row before)"
    );
    assert_eq!(
        refusal(&format!("# rig 3\n{HEADER}\n0,0,0,0,0,0\n1,0,0,0,0,x\n")),
        "line 4, column `u2`: not a number: `x`"
    );
    let crlf = format!("{HEADER}\r\n0,0,0,0,0,0\r\n\r\n1,0,0,0,0,x\r\n");
    assert_eq!(refusal(&crlf), "line 4, column `u2`: not a number: `x`");
    let crlf = format!("{HEADER}\r\n0,0,0,0,0,0\r\n1,0,0,0,0,0\r\n");
    assert_eq!(read(&crlf).unwrap().len(), 2);
}

/// Comments and blank lines above the header move it down, and the file's
/// own refusals with it: a missing column, no rows, one row (named by its
/// line), a half-stated PD; a last comment without a line end is no row.
#[test]
fn the_header_and_a_lone_row_are_named_by_their_lines() {
    let above = "# bench v2\n\n# 2026-12-25\n";
    assert_eq!(
        refusal(&format!("{above}t,u1,th1,x\n0,0,0,0\n")),
        "line 4: no column `th2`; the header has: t, u1, th1, x"
    );
    assert_eq!(
        refusal(&format!("{above}{HEADER}\n# none\n")),
        "line 4: no data rows (a log needs at least two)"
    );
    assert_eq!(
        refusal(&format!("{above}{HEADER}\n\n# one\n0,0,0,0,0,0\n")),
        "line 7: only one data row (a log needs at least two)"
    );
    assert_eq!(
        read_commands(format!("{above}t,u1,u2,kp\n0,0,0,1\n1,0,0,1\n").as_bytes())
            .unwrap_err()
            .0,
        "line 4: a stated PD needs both columns `kp` and `kd`"
    );
    let log = read(&format!(
        "{}# the end",
        file(&["0,0,0,0,0,0", "1,0,0,0,0,0"])
    ));
    assert_eq!(log.expect("a log").len(), 2);
}

#[test]
fn a_rig_header_has_every_required_column_and_no_mode() {
    let map = ColumnMap::default();
    for yes in [
        HEADER,
        " t , x,th1 ,th2,u1, u2 ",
        "u2,foo,t,th2,x,u1,th1",
        "t,x,th1,th2,u1,u2,xdot,th1dot,th2dot",
    ] {
        assert!(RigLog::is_rig_header(yes, &map), "{yes}");
    }
    // The app's own trajectory has every required column, and `mode`.
    let trajectory = crate::sim::csv::COLUMNS.join(",");
    assert!(COLUMNS
        .iter()
        .all(|c| trajectory.split(',').any(|h| h == *c)));
    assert!(!RigLog::is_rig_header(&trajectory, &map));
    assert!(!RigLog::is_rig_header(&format!("{HEADER}, mode"), &map));
    for name in COLUMNS {
        let without: Vec<&str> = COLUMNS.iter().filter(|c| **c != name).copied().collect();
        assert!(
            !RigLog::is_rig_header(&without.join(","), &map),
            "without {name}"
        );
    }
    assert!(!RigLog::is_rig_header("", &map));
    // Through a map: its names, rates not required.
    let mapped = ColumnMap::parse("t=time,x=cart,u2=tau,xdot=v").unwrap();
    assert!(RigLog::is_rig_header("time,cart,th1,th2,u1,tau", &mapped));
    assert!(!RigLog::is_rig_header(HEADER, &mapped));
    assert!(!RigLog::is_rig_header("time,cart,th1,th2,u1,tau", &map));
}

fn commands(text: &str) -> Result<Commands, LogError> {
    read_commands(text.as_bytes())
}

/// The columns t, u1, u2 in rows; the others ignored, even non-numbers.
#[test]
fn read_commands_takes_t_u1_u2() {
    let c = commands("x,u2,t,note,u1\n9,2,0,a,1\n9,4,0.5,b,3\n9,6,1,c,5\n").unwrap();
    let want = Commands::new(vec![[0.0, 1.0, 2.0], [0.5, 3.0, 4.0], [1.0, 5.0, 6.0]]).unwrap();
    assert_eq!(c, want);
    assert_eq!(c.pd(), None);
    assert_eq!(
        commands("t,u1\n0,1\n1,2\n").unwrap_err().0,
        "line 1: no column `u2`; the header has: t, u1"
    );
    // Checked as a log is.
    assert_eq!(
        commands("t,u1,u2\n0,0,0\n1,0,0\n0.5,0,0\n").unwrap_err().0,
        "line 4, column `t`: time 0.5 does not come after 1 (the row before)"
    );
    assert!(commands("t,u1,u2\n0,0,0\n1,0,0\n2,0,0\n4,0,0\n")
        .unwrap_err()
        .0
        .starts_with("line 5, column `t`: time jumps from 2 to 4 s"));
    assert_eq!(
        commands("t,u1,u2\n0,0,0\n1,,0\n").unwrap_err().0,
        "line 3, column `u1`: empty"
    );
    assert_eq!(
        commands("t,u1,u2\n0,0,0\n").unwrap_err().0,
        "line 2: only one data row (a log needs at least two)"
    );
}

/// Constant columns kp and kd state the cart-centring PD.
#[test]
fn read_commands_takes_a_constant_pd() {
    let c = commands("t,u1,u2,kd,kp\n0,1,2,0.5,5\n1,3,4,0.5,5\n2,5,6,0.5,5\n").unwrap();
    assert_eq!(c.pd(), Some([5.0, 0.5]));
    let want = Commands::new(vec![[0.0, 1.0, 2.0], [1.0, 3.0, 4.0], [2.0, 5.0, 6.0]])
        .unwrap()
        .with_pd([5.0, 0.5])
        .unwrap();
    assert_eq!(c, want);
    assert!(commands("t,u1,u2,kp,kd\n0,0,0,-5,0\n1,0,0,-5,0\n")
        .unwrap_err()
        .0
        .contains("gains must be finite and ≥ 0, got -5"));
}

/// One pair of gains for the file: a change refused at its line, naming
/// the column; one of the two columns alone refused.
#[test]
fn read_commands_refuses_a_pd_that_changes_or_is_half_stated() {
    assert_eq!(
        commands("t,u1,u2,kp,kd\n0,0,0,5,0.5\n1,0,0,6,0.5\n2,0,0,5,0.5\n")
            .unwrap_err()
            .0,
        "line 3, column `kp`: 6 differs from 5 above: the stated PD is one pair of gains"
    );
    assert_eq!(
        commands("t,u1,u2,kp,kd\n0,0,0,5,0.5\n1,0,0,5,0.5\n2,0,0,5,0.7\n")
            .unwrap_err()
            .0,
        "line 4, column `kd`: 0.7 differs from 0.5 above: the stated PD is one pair of gains"
    );
    for half in ["kp", "kd"] {
        assert_eq!(
            commands(&format!("t,u1,u2,{half}\n0,0,0,1\n1,0,0,1\n"))
                .unwrap_err()
                .0,
            "line 1: a stated PD needs both columns `kp` and `kd`"
        );
    }
}

/// An output that takes every byte but fails to flush.
struct FailsToFlush;

impl Write for FailsToFlush {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Err(std::io::Error::other("disk full"))
    }
}

/// The output's error is the writer's (a full disk shows at the flush).
#[test]
fn write_reports_the_outputs_error() {
    let e = sample_log(false).write(FailsToFlush).unwrap_err();
    assert_eq!(e.to_string(), "disk full");
}
