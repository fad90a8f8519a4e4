//! Share links saved from the app before the single-source redesign
//! (`tests/data/share_links_v1.txt`, one `NAME #v1&…` per line) must load
//! unchanged: without a message, into the scenario they describe, and
//! encode back to the very same text plus the keys added since, at their
//! defaults.

use dipc::control::{ControllerKind, EnergyTarget};
use dipc::sim::share::{decode, encode, find_link, mass_factors, noise, Resume, Shared};
use dipc::sim::{Perturbation, Preset, Scenario};

/// Keys written since the links were saved, each at the value that keeps
/// the old meaning: friction none, the rig's knobs off, the input noise's
/// seed at its default, no lesson mode, no ghost, and the paper preset's
/// horizon, solver, peak grid and open-loop inputs (issue 37).
const ADDED: [&str; 34] = [
    "believed=off",
    "b0=0",
    "c0=0",
    "b1=0",
    "b2=0",
    "control_rate=off",
    "delay=off",
    "actuator_lag=off",
    "u1_noise=off",
    "u2_noise=off",
    "enc_counts=off",
    "enc_cart=off",
    "enc_filter=off",
    "dlqr=off",
    "integral=off",
    "friction_ff=off",
    "predict_delay=off",
    "predict_lag=off",
    "invert_lag=off",
    "estimator=off",
    "ekf=off",
    "balance_edge=off",
    "seed=1",
    "lesson=off",
    "ghost=off",
    "t_end=6",
    "solver=dopri5",
    "rtol=0.00000001",
    "atol=0.0000000001",
    "h_max=0.05",
    "h_min=0.000000000001",
    "max_steps=off",
    "peak_dt=0.01",
    "inputs=0,0",
];

const SAVED: &str = include_str!("data/share_links_v1.txt");

fn load(name: &str) -> (Shared, String) {
    let line = SAVED
        .lines()
        .find(|l| l.split_once(' ').is_some_and(|(n, _)| n == name))
        .unwrap_or_else(|| panic!("no saved link `{name}`"));
    let link = line.split_once(' ').unwrap().1.to_owned();
    let (shared, messages) = decode(&link, Shared::default());
    assert!(messages.is_empty(), "{name}: {messages:?}");
    (shared, link)
}

#[test]
fn every_saved_link_loads_without_a_message_and_encodes_back_to_itself() {
    let names: Vec<&str> = SAVED
        .lines()
        .filter_map(|l| l.split_once(' '))
        .map(|(n, _)| n)
        .collect();
    assert!(names.len() >= 7, "{names:?}");
    for name in names {
        let (shared, link) = load(name);
        let again = encode(&shared);
        let kept: Vec<&str> = again.split('&').filter(|i| !ADDED.contains(i)).collect();
        assert_eq!(kept.join("&"), link, "{name}");
        assert_eq!(
            again.split('&').count(),
            link.split('&').count() + ADDED.len()
        );
    }
}

#[test]
fn saved_links_restore_what_they_say() {
    let (d, _) = load("default");
    // Saved when link 1's rate weighed 1 in LQR (the default since is 10):
    // the link keeps its own.
    let mut then = Shared::default();
    then.scenario.gains.lqr.q[3] = 1.0;
    assert_eq!(d, then);

    let (g, _) = load("gains");
    let scn = &g.scenario;
    assert_eq!(
        (scn.gains.k1, scn.gains.alpha, scn.gains.lqr.q[0]),
        (1.7, 0.15, 30.0)
    );
    assert_eq!(
        (scn.gains.remove_gain, scn.params.m2, scn.params.l1),
        (2.5, 0.12, 0.41)
    );
    assert_eq!(g.speed, 2.0);

    let (c, _) = load("cart-energy");
    assert_eq!(c.scenario.controller, ControllerKind::CART_ENERGY);
    assert_eq!(c.scenario.gains.kd, 25.0);
    assert_eq!(c.scenario.gains.e2_target, EnergyTarget::Custom(0.6));

    let (p, _) = load("preset-PaperPrintedE2t");
    assert_eq!(p.scenario.gains.e2_target, EnergyTarget::Printed);
    let (h, _) = load("preset-Hanging");
    assert_eq!(
        h.scenario.initial.to_array(),
        [0.0, 0.0, -std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0]
    );

    let (r, _) = load("realism");
    let re = &r.scenario.realism;
    assert_eq!(
        (re.u1_max, re.u2_max, re.rail_half),
        (Some(300.0), Some(40.0), Some(0.6))
    );
    assert_eq!(re.noise, Some(noise(0.001, 7)));
    assert_eq!(re.noise.unwrap().sigma[1], 0.01);
    assert_eq!(mass_factors(re), Some([1.1, 0.9, 1.2]));
    let believed = re.believed(&r.scenario.params);
    assert_eq!(believed.m2, 0.1 * 1.2);
    assert_eq!(
        r.scenario.initial.to_array(),
        [0.1, -0.2, 1.3, 0.7, -0.4, 2.1]
    );
    assert_eq!(r.speed, 0.25);
}

#[test]
fn perturbations_are_one_item_each_in_list_order_and_read_back_exactly() {
    let (mut s, _) = load("realism");
    s.scenario.perturbations = [
        ("hold", "tip2:3:8"),
        ("drag", "tip2:1:1.5:0.3:0.4"),
        ("push", "tip2:2:0.05"),
        ("drag", "cart:0.1:inf:-0.2:0"),
        ("push", "joint2:1.6612345678901235:-0.1"),
    ]
    .map(|(k, v)| Perturbation::parse(k, v).unwrap())
    .to_vec();
    let link = encode(&s);
    let items: Vec<&str> = link
        .split('&')
        .filter(|i| ["push=", "drag=", "hold="].iter().any(|k| i.starts_with(k)))
        .collect();
    assert_eq!(
        items,
        [
            "hold=tip2:3:8",
            "drag=tip2:1:1.5:0.3:0.4",
            "push=tip2:2:0.05",
            "drag=cart:0.1:inf:-0.2:0",
            "push=joint2:1.6612345678901235:-0.1"
        ]
    );
    assert!(link.ends_with("&speed=0.25&lesson=off&ghost=off"), "{link}");
    let (back, messages) = decode(&link, Shared::default());
    assert!(messages.is_empty(), "{messages:?}");
    assert_eq!(back, s);
    // Found in a file: a bare line or a URL.
    let file = format!("saved from the app\nhttp://127.0.0.1:8080/?speed=2{link}\n");
    assert_eq!(find_link(&file), Some(link.as_str()));
    // A link without perturbation items has none, whatever the defaults.
    let (plain, _) = decode(&encode(&Shared::default()), s.clone());
    assert!(plain.scenario.perturbations.is_empty());
    // A bad item is reported in the flag's words and left out.
    let bad = link.replacen("hold=tip2:3:8", "hold=tip2:8:3", 1);
    let (back, messages) = decode(&bad, Shared::default());
    assert_eq!(back.scenario.perturbations.len(), 4);
    assert_eq!(
        messages,
        ["link item `hold=tip2:8:3`: T1 (3 s) must be after T0 (8 s), ignored"]
    );
}

/// The app's screen around the scenario: lesson mode, the ghost as its
/// differences from the live run plus its own perturbations, and each
/// "Continue from here" as the gains it changed; all read back exactly,
/// in any item order, and a bad one is reported and left out.
#[test]
fn the_ghost_continues_and_lesson_mode_round_trip() {
    let mut s = Shared::default();
    s.scenario.gains.k1 = 1.5;
    s.lesson = true;
    let mut ghost = Scenario {
        controller: ControllerKind::CART_ENERGY,
        ..s.scenario.clone()
    };
    (ghost.gains.kd, ghost.params.m2) = (30.0, 0.15);
    ghost.perturbations = vec![Perturbation::parse("push", "tip2:2:0.05").unwrap()];
    s.ghost = Some(ghost);
    let mut later = s.scenario.gains;
    later.k1 = 2.0;
    let mut last = later;
    (last.alpha, last.e2_target) = (0.3, EnergyTarget::Printed);
    s.resumes = vec![
        Resume {
            t: 0.93,
            gains: later,
        },
        Resume {
            t: 1.6612345678901235,
            gains: last,
        },
    ];
    let link = encode(&s);
    let tail = "&lesson=on&ghost=on&ghost.strategy=cart-energy&ghost.m2=0.15&ghost.kd=30\
                &ghost.push=tip2:2:0.05&continue=0.93:k1=2&continue=1.6612345678901235:alpha=0.3:e2t=printed";
    assert!(link.ends_with(tail), "{link}");
    assert!(link.contains("&k1=1.5&"), "the start's gains: {link}");
    let (back, messages) = decode(&link, Shared::default());
    assert!(messages.is_empty(), "{messages:?}");
    assert_eq!(back, s);
    // Hand-written, the screen's items first: the same screen.
    let (head, _) = link.split_once("&lesson=").unwrap();
    let first = format!("#v1&{}{}", &tail[1..], &head["#v1".len()..]);
    assert_eq!(decode(&first, Shared::default()), (s.clone(), vec![]));
    // Bad items are named and left out; the rest is kept.
    let bad = link.replacen("ghost.kd=30", "ghost.rail=0.5", 1).replacen(
        "continue=1.66",
        "continue=0.66",
        1,
    );
    let (back, messages) = decode(&bad, Shared::default());
    assert_eq!(
        messages,
        [
            "link item `ghost.rail=0.5`: not a ghost's setting, ignored",
            "link item `continue=0.6612345678901235:alpha=0.3:e2`: \
             0.6612345678901235 s is before the previous continue, ignored",
        ]
    );
    assert_eq!(back.ghost.unwrap().gains.kd, s.scenario.gains.kd);
    assert_eq!(back.resumes, s.resumes[..1]);
    let bad = link.replacen("continue=0.93:k1=2", "continue=0.93:k9=2", 1);
    let (back, messages) = decode(&bad, Shared::default());
    assert_eq!(
        messages,
        ["link item `continue=0.93:k9=2`: `k9` is not a gain, ignored"]
    );
    assert_eq!(back.resumes.len(), 1);
    assert_eq!(back.resumes[0].gains.k1, 1.5, "on the start's gains");
    // Ghost items with the ghost off do nothing but say so.
    let off = link.replacen("ghost=on", "ghost=off", 1);
    let (back, messages) = decode(&off, Shared::default());
    assert_eq!(back.ghost, None);
    assert_eq!(messages.len(), 4, "{messages:?}");
}

/// A link of each preset gives its scenario back, the believed model
/// included: the rig's controller believes the bench's friction (c0 = 1 N,
/// b0 = 2 N·s/m), which the masses' factors of `believe` cannot say.
#[test]
fn a_presets_link_restores_its_believed_model() {
    for p in Preset::ALL {
        let s = Shared {
            scenario: p.scenario(),
            ..Shared::default()
        };
        let (back, messages) = decode(&encode(&s), Shared::default());
        assert!(messages.is_empty(), "{p:?}: {messages:?}");
        assert_eq!(back.scenario.realism, s.scenario.realism, "{p:?}");
    }
    let rig = Preset::Rig.scenario();
    let link = encode(&Shared {
        scenario: rig,
        ..Shared::default()
    });
    assert!(link.contains("&believed=b0:2,c0:1&"), "{link}");
    let (_, messages) = decode(
        &link.replace("believed=b0:2", "believed=q9:2"),
        Shared::default(),
    );
    assert!(messages.iter().any(|m| m.contains("q9")), "{messages:?}");
}
