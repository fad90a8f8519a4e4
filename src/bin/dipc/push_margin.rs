//! `dipc push-margin`: the largest push the balance takes
//! (`study::push_margin`), as one line.

use dipc::study::push_margin::{self, RESOLUTION};

use super::args::PushMarginArgs;

pub fn run(args: &PushMarginArgs) -> Result<(), String> {
    let scn = args.base.scenario(None)?;
    let m = push_margin::largest_push(&scn, args.body)?;
    let refused = m.refused.map_or("none".to_owned(), |r| format!("{r:.4}"));
    println!(
        "body={} taken_Ns={:.4} refused_Ns={refused} resolution_Ns={RESOLUTION} pushed_at={:.3} runs={}",
        m.body.as_str(),
        m.taken,
        m.at,
        m.runs
    );
    if let Some(why) = &m.why {
        println!("refused because: {why}");
    }
    Ok(())
}
