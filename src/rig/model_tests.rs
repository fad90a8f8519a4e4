//! Pins `--fix` parsing, the excitation sentence, the model a fit gives
//! (kept combinations, friction rows, fixes), `apply` and `believe_args`.
use super::*;
use crate::rig::identify::tests::fit_of;
use crate::rig::identify::{Estimate, EXCITED};
use crate::rig::regressor::tests::uneven;
use crate::rig::regressor::THETA;

/// The scenario's parameters: the paper's masses and lengths, a longer l2
/// and friction in every row (so a kept row shows).
fn base() -> Params {
    Params {
        l2: 0.5,
        b0: 0.9,
        c0: 0.35,
        b1: 0.003,
        b2: 0.0015,
        ..Params::paper()
    }
}

/// What the fit finds: d1, m2, l2 as the base's, the rest different.
fn truth() -> Params {
    Params {
        m0: 1.25,
        m1: 0.21,
        l1: 0.40,
        d2: 0.22,
        i1: 0.003,
        i2: 0.0018,
        ..base()
    }
}

fn est(value: f64, half: f64) -> Estimate {
    Estimate { value, half }
}

/// The friction rows a fit clearly determines.
const FRICTION_FIT: [(f64, f64); 4] = [(1.2, 0.1), (0.4, 0.05), (0.005, 0.001), (0.002, 0.0005)];

/// A fit of `truth`'s combinations (M set to 2, a power of two, so that
/// a half-width of 0.2 is exactly [`EXCITED`] relative), each at 0.1 %,
/// and [`FRICTION_FIT`].
fn theta() -> [Estimate; THETA] {
    let mut c = Combos::of(&truth()).0;
    c[0] = 2.0;
    std::array::from_fn(|i| match i {
        0..6 => est(c[i], 1e-3 * c[i]),
        _ => est(FRICTION_FIT[i - 6].0, FRICTION_FIT[i - 6].1),
    })
}

fn values(t: &[Estimate]) -> Vec<f64> {
    t.iter().map(|e| e.value).collect()
}

/// `base` with its friction rows set to `f` (b0, c0, b1, b2).
fn with_friction(p: Params, f: [f64; 4]) -> Params {
    Params {
        b0: f[0],
        c0: f[1],
        b1: f[2],
        b2: f[3],
        ..p
    }
}

const FITTED_FRICTION: [f64; 4] = [1.2, 0.4, 0.005, 0.002];

#[test]
fn parse_reads_each_name_and_skips_blanks() {
    let f = Fixes::parse("m2=0.1,m1=0.2,l2=0.5").unwrap();
    assert_eq!(
        f,
        Fixes {
            m2: Some(0.1),
            m1: Some(0.2),
            d1: None,
            l2: Some(0.5)
        }
    );
    let f = Fixes::parse(" d1=0.312 , ,m2=1e-1,").unwrap();
    assert_eq!(
        f,
        Fixes {
            m2: Some(0.1),
            m1: None,
            d1: Some(0.312),
            l2: None
        }
    );
    assert_eq!(Fixes::parse("").unwrap(), Fixes::default());
    assert_eq!(Fixes::parse(" , ").unwrap(), Fixes::default());
}

/// Every refusal, by its distinctive text.
#[test]
fn parse_refuses_bad_items_by_name() {
    let cases = [
        ("m2", "--fix: `m2` is not NAME=VALUE"),
        ("m2=0.1,d1", "--fix: `d1` is not NAME=VALUE"),
        ("m2=0", "--fix m2: `0` is not a positive number"),
        ("d1=-0.3", "--fix d1: `-0.3` is not a positive number"),
        ("l2=NaN", "--fix l2: `NaN` is not a positive number"),
        ("m1=inf", "--fix m1: `inf` is not a positive number"),
        ("m2=abc", "--fix m2: `abc` is not a positive number"),
        ("m2=", "--fix m2: `` is not a positive number"),
        (
            "m0=1.0",
            "--fix: `m0` cannot be fixed (m2, and m1 or d1; l2)",
        ),
        ("m1=0.2,d1=0.3", "--fix: give m1 or d1, not both"),
    ];
    for (text, want) in cases {
        let e = Fixes::parse(text).unwrap_err();
        assert!(e.starts_with(want), "{text}: {e}");
    }
}

fn identified(kept: Vec<usize>) -> Identified {
    Identified {
        params: base(),
        kept,
        zeroed: vec![],
        kept_friction: vec![],
    }
}

#[test]
fn excitation_says_every_one_or_lists_the_kept_by_name_and_meaning() {
    assert_eq!(
        identified(vec![]).excitation(),
        "every combination excited (relative 95 % interval ≤ 10 %)"
    );
    assert_eq!(
        identified(vec![2, 5]).excitation(),
        "not excited by this log (relative 95 % interval > 10 %): P2 (m2·d2), \
         P3 (m2·l1·d2); kept from the scenario, not fitted"
    );
    assert!(identified(vec![0])
        .excitation()
        .contains(": M (m0+m1+m2); kept"));
}

/// A combination at exactly [`EXCITED`] relative is fitted; one just
/// above it, and one not determined, keep the base's value and are listed.
#[test]
fn model_fits_the_excited_and_keeps_the_rest() {
    let mut t = theta();
    t[0].half = 0.2;
    assert_eq!(t[0].relative(), EXCITED, "the test's edge");
    t[2].half = EXCITED * t[2].value * (1.0 + 1e-9);
    t[4].half = f64::INFINITY;
    let id = model(&fit_of(t), &base(), &Fixes::default()).unwrap();
    assert_eq!(id.kept, vec![2, 4]);
    assert!(id.zeroed.is_empty() && id.kept_friction.is_empty());
    let b = Combos::of(&base()).0;
    let v = values(&t);
    let combos = Combos([v[0], v[1], b[2], v[3], b[4], v[5]]);
    let from = with_friction(base(), FITTED_FRICTION);
    let want = combos.params(&from, base().m2, Fix::D1(base().d1)).unwrap();
    assert_eq!(id.params, want);
    // Every combination fitted: no kept, and the model is the fit's.
    let id = model(&fit_of(theta()), &base(), &Fixes::default()).unwrap();
    assert!(id.kept.is_empty());
    let combos = Combos(values(&theta())[..6].try_into().unwrap());
    let want = combos.params(&from, base().m2, Fix::D1(base().d1)).unwrap();
    assert_eq!(id.params, want);
}

/// Per friction row: no interval → the base's value, listed as kept; the
/// interval holds 0 (also at its edge, also a negative value) → 0, listed
/// as zeroed; a value beyond its interval → that value.
#[test]
fn model_friction_rows_kept_zeroed_or_fitted() {
    let cases = [
        // (estimates, value in the model, kept, zeroed)
        (
            [
                (1.2, f64::INFINITY),
                (0.3, 0.3),
                (-0.002, 0.005),
                (0.004, 0.001),
            ],
            [0.9, 0.0, 0.0, 0.004],
            vec!["b0"],
            vec!["c0", "b1"],
        ),
        (
            [
                (1.2, 0.1),
                (0.0021, 0.002),
                (0.001, 0.002),
                (0.002, f64::INFINITY),
            ],
            [1.2, 0.0021, 0.0, 0.0015],
            vec!["b2"],
            vec!["b1"],
        ),
    ];
    for (rows, want, kept, zeroed) in cases {
        let mut t = theta();
        for (j, (v, h)) in rows.into_iter().enumerate() {
            t[6 + j] = est(v, h);
        }
        let id = model(&fit_of(t), &base(), &Fixes::default()).unwrap();
        assert_eq!(id.kept_friction, kept);
        assert_eq!(id.zeroed, zeroed);
        for (name, w) in FRICTION.iter().zip(want) {
            assert_eq!(id.params.get(name).unwrap(), w, "{name}");
        }
        // The rest as with the friction fitted.
        let combos = Combos(values(&t)[..6].try_into().unwrap());
        let want = combos
            .params(&with_friction(base(), want), base().m2, Fix::D1(base().d1))
            .unwrap();
        assert_eq!(id.params, want);
    }
}

/// A friction row negative beyond its interval (also just beyond) is an
/// error that gives it.
#[test]
fn model_refuses_a_negative_friction() {
    for (v, h, want) in [
        (
            -0.01,
            0.002,
            "b1 = -1.0000e-2 ± 2.0e-3: a negative friction",
        ),
        (
            -0.0021,
            0.002,
            "b1 = -2.1000e-3 ± 2.0e-3: a negative friction",
        ),
    ] {
        let mut t = theta();
        t[8] = est(v, h);
        let e = model(&fit_of(t), &base(), &Fixes::default()).unwrap_err();
        assert!(e.starts_with(want), "{e}");
        assert!(e.contains("the model does not fit the log"), "{e}");
    }
}

/// m2 and l2 fixed replace the base's; m1 fixed, d1 fixed or neither (the
/// base's d1) choose the fix.
#[test]
fn model_applies_the_fixes() {
    let t = theta();
    let combos = Combos(values(&t)[..6].try_into().unwrap());
    let from = with_friction(base(), FITTED_FRICTION);
    let run = |fixes: Fixes| model(&fit_of(t), &base(), &fixes).unwrap().params;
    let want = |from: &Params, m2: f64, fix: Fix| combos.params(from, m2, fix).unwrap();

    let neither = run(Fixes::default());
    assert_eq!(neither, want(&from, base().m2, Fix::D1(base().d1)));
    assert_eq!(neither.d1, base().d1);
    assert!((neither.m1 - truth().m1).abs() < 1e-12, "the fit's m1");

    let m1 = run(Fixes {
        m1: Some(0.24),
        ..Fixes::default()
    });
    assert_eq!(m1, want(&from, base().m2, Fix::M1(0.24)));
    assert_eq!(m1.m1, 0.24);

    let d1 = run(Fixes {
        d1: Some(0.3),
        ..Fixes::default()
    });
    assert_eq!(d1, want(&from, base().m2, Fix::D1(0.3)));
    assert_eq!(d1.d1, 0.3);

    let m2 = run(Fixes {
        m2: Some(0.13),
        ..Fixes::default()
    });
    assert_eq!(m2, want(&from, 0.13, Fix::D1(base().d1)));
    assert_eq!(m2.m2, 0.13);

    let l2 = run(Fixes {
        l2: Some(0.61),
        ..Fixes::default()
    });
    let from_l2 = Params { l2: 0.61, ..from };
    assert_eq!(l2, want(&from_l2, base().m2, Fix::D1(base().d1)));
    assert_eq!(l2.l2, 0.61);
    assert_eq!(neither.l2, base().l2);
}

/// An unphysical result is refused with the parameter's rule: an l2 fixed
/// below the fitted d2 (the fix is applied before the check), a negative P3.
#[test]
fn model_refuses_an_unphysical_fit() {
    let fixes = Fixes {
        l2: Some(0.2),
        ..Fixes::default()
    };
    let e = model(&fit_of(theta()), &base(), &fixes).unwrap_err();
    assert!(
        e.starts_with("the fit gives an unphysical model: d2 = "),
        "{e}"
    );
    assert!(e.contains("must not exceed l2 = 0.2"), "{e}");
    let mut t = theta();
    t[5].value = -t[5].value;
    let e = model(&fit_of(t), &base(), &Fixes::default()).unwrap_err();
    assert!(
        e.starts_with("the fit gives an unphysical model: l1 must be positive"),
        "{e}"
    );
}

/// The plant is replaced; the believed rows: friction at its fitted value,
/// the other fitted rows nominal (the plant's), l2 and g untouched.
#[test]
fn apply_sets_the_plant_and_the_believed_rows() {
    let mut scn = Scenario::default();
    scn.realism.believe = [Belief::Scale(1.5); PARAM_FIELDS.len()];
    let params = Params {
        b0: 0.8,
        c0: 0.3,
        b1: 0.004,
        b2: 0.002,
        ..truth()
    };
    let id = Identified {
        params,
        ..identified(vec![1])
    };
    let out = apply(&scn, &id);
    assert_eq!(out.params, params);
    for (f, b) in PARAM_FIELDS.iter().zip(out.realism.believe) {
        let want = match f.name {
            "b0" => Belief::Value(0.8),
            "c0" => Belief::Value(0.3),
            "b1" => Belief::Value(0.004),
            "b2" => Belief::Value(0.002),
            "l2" | "g" => Belief::Scale(1.5),
            _ => Belief::Nominal,
        };
        assert_eq!(b, want, "{}", f.name);
    }
    let mut rest = out.clone();
    (rest.params, rest.realism.believe) = (scn.params, scn.realism.believe);
    assert_eq!(rest, scn, "nothing else changes");
}

#[test]
fn believe_args_lists_every_fitted_row_in_order() {
    let p = uneven();
    assert_eq!(
        believe_args(&p),
        "--believe m0=1.3 --believe m1=0.27 --believe m2=0.11 --believe l1=0.41 \
         --believe d1=0.23 --believe d2=0.19 --believe I1=0.0031 --believe I2=0.0017 \
         --believe b0=2.1 --believe c0=0.7 --believe b1=0.004 --believe b2=0.0025"
    );
}
