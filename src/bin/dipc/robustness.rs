//! `dipc robustness`: the robustness scorecard of the library
//! (`study::robustness`), every run a job in parallel with rayon; a table
//! with a row per criterion, the worst run, and one summary line.

use std::time::Instant;

use rayon::prelude::*;
use serde_json::{json, Map, Value};

use dipc::sim::json::{num, opt};
use dipc::study::robustness::{run_job, score, twins, worst, Card, Job, JobResult, Score, HOLD};

use super::args::RobustnessArgs;
use super::simulate::write_file;

pub fn run(args: &RobustnessArgs) -> Result<(), String> {
    if !(args.t_end.is_finite() && args.t_end > HOLD) {
        return Err(format!(
            "--t-end must exceed the {HOLD} s hold window, got {}",
            args.t_end
        ));
    }
    if args.runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    let base = args.base.scenario(None)?;
    let mut card = Card::new(base, args.seed);
    card.runs = args.runs;
    card.t_end = args.t_end;
    for (c, levels) in &args.levels {
        for l in card.ladders.iter_mut().filter(|l| l.criterion == *c) {
            l.levels.clone_from(levels);
        }
    }
    let pool = args.threads.pool()?;
    let jobs = card.jobs();
    // A twin (an earlier job of its level with the same scenario) takes
    // that one's result instead of running again: same bits, less time.
    let twin = twins(&jobs);
    let started = Instant::now();
    let ran: Vec<Option<(JobResult, f64)>> = pool.install(|| {
        jobs.par_iter()
            .zip(&twin)
            .map(|(j, twin)| {
                twin.is_none().then(|| {
                    let t0 = Instant::now();
                    let r = run_job(j);
                    (r, t0.elapsed().as_secs_f64() * 1e3)
                })
            })
            .collect()
    });
    let wall_ms = started.elapsed().as_secs_f64() * 1e3;
    let cpu_ms: Vec<f64> = card
        .ladders
        .iter()
        .map(|l| {
            jobs.iter()
                .zip(&ran)
                .filter(|(j, _)| j.criterion == l.criterion)
                .filter_map(|(_, r)| r.as_ref().map(|r| r.1))
                .sum()
        })
        .collect();
    let results: Vec<(Job, JobResult)> = jobs
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let k = twin[i].unwrap_or(i);
            let r = ran[k].as_ref().expect("a twin points at a job that ran");
            (j.clone(), r.0.clone())
        })
        .collect();
    let (scores, total) = score(&card, &results);
    if let Some(path) = &args.json {
        let v = card_json(args, &card, &scores, total, &results);
        let text = serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?;
        write_file(path, text.as_bytes())?;
    }
    print_table(
        &card,
        &scores,
        &cpu_ms,
        &results,
        pool.current_num_threads(),
    );
    let per: Vec<String> = scores
        .iter()
        .map(|s| format!("{}={:.3}", s.criterion.name(), s.score))
        .collect();
    println!("score={total:.3} {} wall_ms={wall_ms:.1}", per.join(" "));
    Ok(())
}

/// The table: a row per criterion (its levels, the fraction balanced at
/// each, its score and the CPU time its runs took), then the worst run.
fn print_table(
    card: &Card,
    scores: &[Score],
    cpu_ms: &[f64],
    results: &[(Job, JobResult)],
    threads: usize,
) {
    println!(
        "threads={threads} runs={} seed={} t_end={}",
        card.runs, card.seed, card.t_end
    );
    println!(
        "{:<16} {:<7} {:<34} {:<34} {:>6} {:>9}",
        "criterion", "unit", "levels", "fractions", "score", "cpu_ms"
    );
    for (s, ms) in scores.iter().zip(cpu_ms) {
        let levels: Vec<String> = s.levels.iter().map(f64::to_string).collect();
        let fractions: Vec<String> = s.fractions.iter().map(|f| format!("{f:.2}")).collect();
        println!(
            "{:<16} {:<7} {:<34} {:<34} {:>6.3} {ms:>9.1}",
            s.criterion.name(),
            s.criterion.unit(),
            levels.join(" "),
            fractions.join(" "),
            s.score
        );
    }
    if let Some(job) = worst(results) {
        let r = results
            .iter()
            .find(|(j, _)| std::ptr::eq(j, job))
            .map(|(_, r)| r);
        let level = card
            .ladders
            .iter()
            .find(|l| l.criterion == job.criterion)
            .and_then(|l| l.levels.get(job.level))
            .copied()
            .unwrap_or(f64::NAN);
        let why = r.map_or(String::new(), |r| match &r.error {
            Some(e) => format!(": {e}"),
            None => format!(
                ": hold angle {:.3} rad, |ẋ| {:.3} m/s, |θ̇| {:.3} rad/s",
                r.hold_angle, r.hold_xdot, r.hold_rate
            ),
        });
        println!(
            "worst: {} level {} ({} {}) run {}{why}",
            job.criterion.name(),
            job.level,
            level,
            job.criterion.unit(),
            job.run
        );
    }
}

/// One run's outcome in the JSON.
fn outcome(job: &Job, r: &JobResult) -> Value {
    let mut o = Map::new();
    o.insert("run".into(), json!(job.run));
    o.insert("success".into(), json!(r.success));
    o.insert(
        "error".into(),
        r.error.as_ref().map_or(Value::Null, |e| json!(e)),
    );
    o.insert("t_catch".into(), opt(r.t_catch));
    o.insert("max_abs_x".into(), num(r.max_abs_x));
    o.insert("max_abs_u1".into(), num(r.max_abs_u1));
    o.insert("max_abs_u2".into(), num(r.max_abs_u2));
    o.insert("hold_angle".into(), num(r.hold_angle));
    o.insert("hold_xdot".into(), num(r.hold_xdot));
    o.insert("hold_rate".into(), num(r.hold_rate));
    o.insert("final_angle".into(), num(r.final_angle));
    // The push's key as it was before pushes were perturbations.
    for p in &job.scenario.perturbations {
        if let dipc::sim::Perturbation::Push { t, j, .. } = *p {
            let duration = dipc::sim::perturb::PUSH_TIME;
            o.insert(
                "push".into(),
                json!({ "t": t, "force": [j / duration, 0.0, 0.0], "duration": duration }),
            );
        }
    }
    Value::Object(o)
}

fn card_json(
    args: &RobustnessArgs,
    card: &Card,
    scores: &[Score],
    total: f64,
    results: &[(Job, JobResult)],
) -> Value {
    let mut criteria = Map::new();
    for s in scores {
        let outcomes: Vec<Value> = (0..s.levels.len())
            .map(|level| {
                let mut at: Vec<&(Job, JobResult)> = results
                    .iter()
                    .filter(|(j, _)| j.criterion == s.criterion && j.level == level)
                    .collect();
                at.sort_by_key(|(j, _)| j.run);
                Value::Array(at.iter().map(|(j, r)| outcome(j, r)).collect())
            })
            .collect();
        criteria.insert(
            s.criterion.name().into(),
            json!({
                "levels": s.levels.iter().map(|&l| num(l)).collect::<Vec<_>>(),
                "unit": s.criterion.unit(),
                "help": s.criterion.help(),
                "fractions": s.fractions.iter().map(|&f| num(f)).collect::<Vec<_>>(),
                "score": num(s.score),
                "outcomes": outcomes,
            }),
        );
    }
    json!({
        "version": dipc::VERSION,
        "score": num(total),
        "seed": card.seed,
        "runs": card.runs,
        "t_end": card.t_end,
        "preset": args.base.preset.name(),
        "controller": card.base.controller.as_str(),
        "criteria": criteria,
    })
}
