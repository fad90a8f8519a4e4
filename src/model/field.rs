//! One row per tunable number: the single place that states its name (the
//! CLI, share-link, sweep and JSON key), label, unit, slider range, scale,
//! default and help. Sliders, flag parsing, links, sweeps and exports all
//! iterate these tables, so a new parameter is one row plus its physics.

/// How a slider over the field's range moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Even steps: angles, lengths, anything that may be zero or negative.
    Linear,
    /// Even ratios: masses, gains and weights spanning decades.
    Log,
}

/// A named `f64` inside a `T`, with everything a user sees of it.
#[derive(Clone, Copy)]
pub struct Field<T> {
    /// The key in `--param`/`--gain`, share links, sweep axes and JSON.
    pub name: &'static str,
    /// What a slider shows (often the name, e.g. `α` for `alpha`).
    pub label: &'static str,
    /// SI unit, empty if dimensionless.
    pub unit: &'static str,
    /// The slider's range (typed values may go beyond it).
    pub range: (f64, f64),
    /// How the slider moves over `range`.
    pub scale: Scale,
    /// The value `T::default()` holds: stated here, next to the help, so
    /// documentation and default cannot drift apart.
    pub default: f64,
    /// One line: what the number does.
    pub help: &'static str,
    /// Reads the field.
    pub get: fn(&T) -> f64,
    /// Writes the field (no validation: the owner validates the whole set).
    pub set: fn(&mut T, f64),
}

impl<T> std::fmt::Debug for Field<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Field").field("name", &self.name).finish()
    }
}

/// The row called `name` in `fields`.
pub fn find<'a, T>(fields: &'a [Field<T>], name: &str) -> Option<&'a Field<T>> {
    fields.iter().find(|f| f.name == name)
}

/// A value with every field of `fields` at its default, starting from `base`.
pub fn defaults<T>(mut base: T, fields: &[Field<T>]) -> T {
    for f in fields {
        (f.set)(&mut base, f.default);
    }
    base
}

/// The names of `fields`, in order, for `const` name lists.
pub const fn names<T, const N: usize>(fields: &[Field<T>; N]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut i = 0;
    while i < N {
        out[i] = fields[i].name;
        i += 1;
    }
    out
}

/// A table row; `Field { .. }` literals would repeat every key name.
#[macro_export]
#[doc(hidden)]
macro_rules! field {
    ($t:ty, $name:literal, $label:literal, $unit:literal, ($lo:expr, $hi:expr), $scale:ident,
     $default:expr, $help:literal, |$v:ident| $place:expr) => {
        $crate::model::field::Field::<$t> {
            name: $name,
            label: $label,
            unit: $unit,
            range: ($lo, $hi),
            scale: $crate::model::field::Scale::$scale,
            default: $default,
            help: $help,
            get: |$v: &$t| $place,
            set: |$v: &mut $t, x: f64| $place = x,
        }
    };
}
