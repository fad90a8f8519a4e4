//! The realism flags, one per row of the realism table (`--control-rate`,
//! `--delay`, `--enc-counts`, …; the rail's is `--rail`), so a knob added to
//! the table is a flag without a line here; plus the measurement noise's
//! six σ and its seed, and `--believe`. A flag left out keeps the preset's
//! value: a preset's realism cannot be softened by omission.

use clap::{Arg, ArgAction, ArgMatches, Command};

use dipc::control::{Belief, NoiseSpec, Realism, REALISM_FIELDS};
use dipc::model::{Field, Params, PARAM_FIELDS};

use super::values::{parse_param, parse_state_sigma};

/// Rows with a flag of their own shape: the one-knob noise is `--noise`'s
/// six σ on the command line.
const OWN_FLAG: [&str; 1] = ["noise"];

/// The flag of a realism row: its name, dashed (the rail's is short).
pub fn flag(field: &str) -> String {
    match field {
        "rail_half" => "--rail".to_owned(),
        f => format!("--{}", f.replace('_', "-")),
    }
}

/// What the realism flags gave.
#[derive(Clone, Debug, Default)]
pub struct RealismArgs {
    /// Every row given, with its value.
    pub rows: Vec<(&'static Field<Realism>, f64)>,
    /// `--noise SX,SXD,STH1,STH1D,STH2,STH2D`.
    pub noise: Option<[f64; 6]>,
    /// `--noise-seed`.
    pub noise_seed: Option<u64>,
    /// `--believe NAME=VALUE`, repeatable.
    pub believe: Vec<(String, f64)>,
    /// `--without ROW[,ROW…]`: the preset's rows switched off, by name
    /// (a method may refuse a row the preset has on).
    pub without: Vec<String>,
}

fn rows() -> impl Iterator<Item = &'static Field<Realism>> {
    REALISM_FIELDS
        .iter()
        .filter(|f| !OWN_FLAG.contains(&f.name))
}

impl RealismArgs {
    /// Sets every knob given on `r`; the rest keep their values.
    pub fn apply(&self, r: &mut Realism) -> Result<(), String> {
        for row in &self.without {
            if !r.clear(row) {
                let names: Vec<&str> = REALISM_FIELDS.iter().map(|f| f.name).collect();
                return Err(format!(
                    "--without: no realism row `{row}` (rows: {})",
                    names.join(", ")
                ));
            }
        }
        for (f, v) in &self.rows {
            (f.set)(r, *v);
        }
        if let Some(seed) = self.noise_seed {
            r.seed = seed;
            if let Some(n) = r.noise.as_mut() {
                n.seed = seed;
            }
        }
        if let Some(sigma) = self.noise {
            r.noise = Some(NoiseSpec {
                sigma,
                seed: self.noise_seed.unwrap_or(r.seed),
            });
        }
        for (name, value) in &self.believe {
            let i = PARAM_FIELDS
                .iter()
                .position(|f| Params::field(name).is_ok_and(|g| g.name == f.name))
                .ok_or_else(|| format!("--believe: unknown parameter `{name}`"))?;
            r.believe[i] = Belief::Value(*value);
        }
        Ok(())
    }
}

impl clap::FromArgMatches for RealismArgs {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let mut out = Self::default();
        out.update_from_arg_matches(m)?;
        Ok(out)
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        self.rows = rows()
            .filter_map(|f| m.get_one::<f64>(f.name).map(|v| (f, *v)))
            .collect();
        self.noise = m.get_one::<[f64; 6]>("noise").copied();
        self.noise_seed = m.get_one::<u64>("noise_seed").copied();
        self.believe = m
            .get_many::<(String, f64)>("believe")
            .map(|v| v.cloned().collect())
            .unwrap_or_default();
        self.without = m
            .get_many::<String>("without")
            .map(|v| v.cloned().collect())
            .unwrap_or_default();
        Ok(())
    }
}

impl clap::Args for RealismArgs {
    fn augment_args(mut cmd: Command) -> Command {
        for f in rows() {
            // Built once per process: the flag names live as long as it.
            let long: &'static str = Box::leak(flag(f.name)[2..].to_owned().into_boxed_str());
            let (name, unit) = match f.unit {
                "" => ("VALUE", String::new()),
                u => (u, format!(" ({u})")),
            };
            cmd = cmd.arg(
                Arg::new(f.name)
                    .long(long)
                    .value_name(name)
                    .value_parser(clap::value_parser!(f64))
                    .allow_negative_numbers(true)
                    .help(format!("Realism: {}{unit}", f.help)),
            );
        }
        cmd.arg(
            Arg::new("noise")
                .long("noise")
                .value_name("SX,SXD,STH1,STH1D,STH2,STH2D")
                .value_parser(parse_state_sigma)
                .allow_negative_numbers(true)
                .help("Realism: measurement noise σ per state the controller sees (m, m/s, rad, rad/s)"),
        )
        .arg(
            Arg::new("noise_seed")
                .long("noise-seed")
                .value_name("SEED")
                .value_parser(clap::value_parser!(u64))
                .help("Seed of the measurement and input noise (default 1)"),
        )
        .arg(
            Arg::new("believe")
                .long("believe")
                .value_name("NAME=VALUE")
                .value_parser(parse_param)
                .action(ArgAction::Append)
                .allow_negative_numbers(true)
                .help("Model mismatch: the controller believes this parameter value, e.g. --believe m2=0.12 (repeatable; the plant keeps --param's). Friction (b0, c0, b1, b2) is unknown to the controller unless believed"),
        )
        .arg(
            Arg::new("without")
                .long("without")
                .value_name("ROW[,ROW]")
                .value_delimiter(',')
                .action(ArgAction::Append)
                .help("Realism: switch these rows of the preset off, by their names (e.g. --preset rig --controller optimal --without integral,friction_ff,balance_edge); a flag of the same row given too sets it again"),
        )
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}
