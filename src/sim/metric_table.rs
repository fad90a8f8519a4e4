//! The one table of a run's scalar results: each row's key, its name for
//! people, its unit, which way is better and how to read it from an
//! [`Outcome`]. The JSON writer, the CLI's sweep and basin columns, tune's
//! objectives and the app's metric menus all read these rows, so a metric
//! is named once.

use super::Outcome;

/// Which way a metric improves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Better {
    /// Smaller is better (times, peaks, travel, work).
    Lower,
    /// Neither: a count or a level to read, not to rank.
    Neither,
}

/// One scalar result of a run.
#[derive(Debug)]
pub struct MetricRow {
    /// The CSV column, the tune objective's name, the JSON key.
    pub key: &'static str,
    /// Its JSON key where an older file format named it otherwise.
    pub json_key: &'static str,
    /// For people: menus, tooltips, legends.
    pub label: &'static str,
    /// SI unit ("" for counts).
    pub unit: &'static str,
    /// Which way it improves.
    pub better: Better,
    /// A whole number (written without a fraction in JSON).
    pub count: bool,
    /// Its value; `None` when the run never got there (no catch) or did
    /// not start.
    pub get: fn(&Outcome) -> Option<f64>,
}

impl MetricRow {
    /// "label (unit)", or the label alone for a count.
    pub fn titled(&self) -> String {
        if self.unit.is_empty() {
            self.label.to_owned()
        } else {
            format!("{} ({})", self.label, self.unit)
        }
    }
}

const fn row(
    key: &'static str,
    label: &'static str,
    unit: &'static str,
    better: Better,
    get: fn(&Outcome) -> Option<f64>,
) -> MetricRow {
    MetricRow {
        key,
        json_key: key,
        label,
        unit,
        better,
        count: false,
        get,
    }
}

/// Every metric. The first ten are the sweep CSV's columns, in order.
pub static METRICS: [MetricRow; 12] = [
    row(
        "t_lqr",
        "swing-up time (LQR takes over)",
        "s",
        Better::Lower,
        |o| o.metrics.as_ref()?.t_lqr,
    ),
    row(
        "t_E2_reaches_E2T",
        "E2 reaches E2T",
        "s",
        Better::Lower,
        |o| o.t_energy,
    ),
    row("max_abs_u1", "peak |u1|", "N", Better::Lower, |o| {
        Some(o.metrics.as_ref()?.max_abs_u1)
    }),
    row("max_abs_u2", "peak |u2|", "N·m", Better::Lower, |o| {
        Some(o.metrics.as_ref()?.max_abs_u2)
    }),
    row(
        "max_abs_u1_sampled_10ms",
        "peak |u1| on the 10 ms grid",
        "N",
        Better::Lower,
        |o| Some(o.metrics.as_ref()?.max_abs_u1_sampled),
    ),
    row(
        "max_abs_u2_sampled_10ms",
        "peak |u2| on the 10 ms grid",
        "N·m",
        Better::Lower,
        |o| Some(o.metrics.as_ref()?.max_abs_u2_sampled),
    ),
    row("max_abs_x", "max cart travel", "m", Better::Lower, |o| {
        Some(o.metrics.as_ref()?.max_abs_x)
    }),
    row(
        "max_abs_x_swingup",
        "max cart travel before the catch",
        "m",
        Better::Lower,
        |o| Some(o.metrics.as_ref()?.max_abs_x_swingup),
    ),
    MetricRow {
        count: true,
        ..row("n_maneuvers", "manoeuvres", "", Better::Neither, |o| {
            Some(o.n_maneuvers as f64)
        })
    },
    row("max_E2", "largest E2", "J", Better::Neither, |o| {
        Some(o.metrics.as_ref()?.max_e2)
    }),
    MetricRow {
        json_key: "stable_since",
        ..row("t_stab", "stable since", "s", Better::Lower, |o| {
            o.metrics.as_ref()?.stable_since
        })
    },
    row(
        "energy",
        "actuators' work ∫ |u1·ẋ| + |u2·θ̇1| dt",
        "J",
        Better::Lower,
        |o| Some(o.metrics.as_ref()?.work),
    ),
];

/// The row called `key`.
pub fn metric(key: &str) -> Option<&'static MetricRow> {
    METRICS.iter().find(|m| m.key == key)
}

/// The row called `key`, for keys the code itself names.
pub fn named(key: &str) -> &'static MetricRow {
    metric(key).unwrap_or_else(|| panic!("no metric `{key}` in the table"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_labels_are_for_people() {
        for (i, m) in METRICS.iter().enumerate() {
            assert!(
                METRICS[..i]
                    .iter()
                    .all(|o| o.key != m.key && o.json_key != m.json_key),
                "{}",
                m.key
            );
            assert!(!m.label.contains('_'), "{}: {}", m.key, m.label);
            assert!(std::ptr::eq(named(m.key), m));
        }
        assert!(metric("nothing").is_none());
    }

    #[test]
    fn a_title_is_the_label_and_its_unit_a_count_has_none() {
        assert_eq!(
            named("t_lqr").titled(),
            "swing-up time (LQR takes over) (s)"
        );
        assert_eq!(named("n_maneuvers").titled(), "manoeuvres");
    }
}
