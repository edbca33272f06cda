//! The session owns table, binding and scratch: a swapped-in table with
//! another input layout is evaluated with its own slots, a table that does
//! not fit is refused while the old one keeps running, a live generation
//! the navigator refuses is reported, and a table handed to
//! `Navigator::step` without a rebind is never indexed with stale slots.

use flexnav_engine::live::Generation;
use flexnav_engine::Table;
use flexnav_nav::error::BindError;
use flexnav_nav::log::Sample;
use flexnav_nav::navigator::{Estimate, Mode, Navigator};
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::{Session, SwapEvent, TableSource};
use flexnav_nav::sim::{self, Noise, Spec};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// Rules on `omega_t` and `dax` whose gains change from sample to sample;
/// `inputs` declares the inputs (any order, any extra).
fn rules(inputs: &[&str]) -> Arc<Table> {
    let mut text = String::from("system s \"session test\"\n");
    for name in inputs {
        text.push_str(match *name {
            "omega_t" => "input omega_t [0, 60] deg/s\n  SLOW = trapezoid(0, 0, 2, 5)\n",
            "dax" => "input dax [0, 0.5] m/s^2\n  LOW = trapezoid(0, 0, 0.05, 0.1)\n",
            "day" => "input day [0, 0.5] m/s^2\n  LOW = trapezoid(0, 0, 0.05, 0.1)\n",
            other => panic!("no input {other}"),
        });
    }
    let gain = "  GYRO = triangle(0, 0, 0.01)\n  ACC = triangle(0.01, 0.02, 0.02)\n  defuzzify centroid(midpoint, 100)\n";
    text.push_str(&format!(
        "output phi_tau [0, 0.02] 1\n{gain}output theta_tau [0, 0.02] 1\n{gain}"
    ));
    text.push_str("rules (and: min, or: max, implication: min, aggregation: max)\n");
    text.push_str("  if omega_t is not SLOW then phi_tau is GYRO and theta_tau is GYRO\n");
    if inputs.contains(&"dax") {
        text.push_str(
            "  if omega_t is SLOW and dax is LOW then phi_tau is ACC and theta_tau is ACC\n",
        );
        text.push_str("  if dax is not LOW then phi_tau is GYRO and theta_tau is GYRO\n");
    } else {
        text.push_str("  if omega_t is SLOW then phi_tau is ACC and theta_tau is ACC\n");
    }
    Arc::new(
        flexnav_engine::compile_source(&text)
            .unwrap_or_else(|e| panic!("{e:?}"))
            .table,
    )
}

/// A table the navigator refuses: an output it does not read.
fn misfit() -> Arc<Table> {
    let text = "system m\ninput omega_t [0, 60] deg/s\n  SLOW = trapezoid(0, 0, 2, 5)\n\
                output phi_tau [0, 0.02] 1\n  GYRO = triangle(0, 0, 0.01)\n  defuzzify centroid(midpoint, 100)\n\
                output theta_tau [0, 0.02] 1\n  GYRO = triangle(0, 0, 0.01)\n  defuzzify centroid(midpoint, 100)\n\
                output speed [0, 1] 1\n  LOW = triangle(0, 0, 1)\n  defuzzify centroid(midpoint, 100)\n\
                rules (and: min, or: max, implication: min, aggregation: max)\n  if omega_t is SLOW then phi_tau is GYRO and theta_tau is GYRO and speed is LOW\n";
    Arc::new(
        flexnav_engine::compile_source(text)
            .expect("compiles")
            .table,
    )
}

fn samples() -> Vec<Sample> {
    let spec = Spec::new("asphalt", true, Platform::Segway, 1, Noise::Realistic);
    let mut s = sim::samples(&spec).expect("simulate");
    s.truncate(4000);
    s
}

fn robot() -> Robot {
    Robot::default_for(Platform::Segway)
}

fn run(session: &mut Session, samples: &[Sample]) -> Vec<Estimate> {
    samples.iter().map(|s| session.step(s)).collect()
}

/// Bit-for-bit equal estimates (NaN included), naming the first difference.
fn assert_same(found: &[Estimate], expected: &[Estimate]) {
    assert_eq!(found.len(), expected.len());
    let key = |e: &Estimate| format!("{e:?}");
    if let Some(i) = (0..found.len()).find(|&i| key(&found[i]) != key(&expected[i])) {
        panic!("sample {i}: {:?}\n  expected {:?}", found[i], expected[i]);
    }
}

const SWAP_AT: usize = 2000;

#[test]
fn a_swapped_table_with_another_input_order_is_evaluated_with_its_own_slots() {
    let samples = samples();
    let (first, second) = (
        rules(&["omega_t", "dax"]),
        rules(&["day", "dax", "omega_t"]),
    );
    let mut swapped = Session::new(robot(), Mode::Flexnav, Some(first)).expect("bind");
    let mut before = run(&mut swapped, &samples[..SWAP_AT]);
    swapped.swap(second.clone()).expect("fits");
    assert_eq!(swapped.generation(), 2);
    before.extend(run(&mut swapped, &samples[SWAP_AT..]));
    // The same rules on differently ordered inputs: the swapped session
    // must navigate exactly as one that ran the second table throughout.
    let mut fresh = Session::new(robot(), Mode::Flexnav, Some(second)).expect("bind");
    let reference = run(&mut fresh, &samples);
    assert_same(&before[SWAP_AT..], &reference[SWAP_AT..]);
    let mut gains: Vec<u64> = before[SWAP_AT..]
        .iter()
        .map(|e| e.phi_tau.to_bits())
        .collect();
    gains.sort_unstable();
    gains.dedup();
    assert!(gains.len() > 10, "the rules barely vary: {}", gains.len());
    assert_eq!(swapped.navigator().stale_table_samples(), 0);
}

#[test]
fn a_table_that_does_not_fit_is_refused_and_the_old_one_keeps_running() {
    let samples = samples();
    let table = rules(&["omega_t", "dax"]);
    let mut session = Session::new(robot(), Mode::Flexnav, Some(table.clone())).expect("bind");
    let mut estimates = run(&mut session, &samples[..SWAP_AT]);
    let err = session.swap(misfit()).expect_err("refused");
    let BindError::Misfit { problems } = &err else {
        panic!("not a misfit: {err:?}");
    };
    assert!(
        problems.iter().any(|p| p
            .message
            .contains("output `speed` is not one the navigator reads")),
        "{err}"
    );
    assert_eq!(session.generation(), 1);
    estimates.extend(run(&mut session, &samples[SWAP_AT..]));
    let mut unswapped = Session::new(robot(), Mode::Flexnav, Some(table)).expect("bind");
    assert_same(&estimates, &run(&mut unswapped, &samples));
}

#[test]
fn a_session_without_rules_refuses_a_table() {
    let mut session = Session::new(robot(), Mode::Gyro3d, None).expect("no rules needed");
    let err = session.swap(rules(&["omega_t"])).expect_err("refused");
    assert_eq!(err, BindError::NoRules { mode: "gyro3d" });
    assert!(
        err.to_string()
            .contains("mode `gyro3d` evaluates no ruleset"),
        "{err}"
    );
}

/// A live source a test publishes to by hand.
struct Source {
    number: AtomicU64,
    current: Mutex<Arc<Generation>>,
}

impl Source {
    fn new(table: &Table) -> Arc<Source> {
        Arc::new(Source {
            number: AtomicU64::new(1),
            current: Mutex::new(Arc::new(Generation {
                table: table.clone(),
                number: 1,
            })),
        })
    }

    fn publish(&self, table: &Table) {
        let number = self.number.load(Ordering::SeqCst) + 1;
        *self.current.lock().unwrap() = Arc::new(Generation {
            table: table.clone(),
            number,
        });
        self.number.store(number, Ordering::SeqCst);
    }
}

impl TableSource for Source {
    fn generation(&self) -> u64 {
        self.number.load(Ordering::SeqCst)
    }

    fn latest(&self) -> Arc<Generation> {
        self.current.lock().unwrap().clone()
    }
}

#[test]
fn a_live_generation_the_navigator_refuses_is_reported_and_the_old_one_runs() {
    let samples = samples();
    let good = rules(&["omega_t", "dax"]);
    let source = Source::new(&good);
    let events = Arc::new(Mutex::new(Vec::new()));
    let heard = events.clone();
    let mut session = Session::live(
        robot(),
        source.clone(),
        Box::new(move |e: &SwapEvent| heard.lock().unwrap().push(e.clone())),
    )
    .expect("bind");
    let mut estimates = run(&mut session, &samples[..SWAP_AT]);
    source.publish(&misfit());
    estimates.extend(run(&mut session, &samples[SWAP_AT..3000]));
    {
        let events = events.lock().unwrap();
        let [SwapEvent::Refused {
            generation: 2,
            keeping: 1,
            error,
        }] = events.as_slice()
        else {
            panic!("{events:?}");
        };
        assert!(error.to_string().contains("output `speed`"), "{error}");
    }
    assert_eq!(session.generation(), 1);
    let mut unswapped = Session::new(robot(), Mode::Flexnav, Some(good)).expect("bind");
    assert_same(&estimates, &run(&mut unswapped, &samples[..3000]));
    // The next good generation is taken up at the next sample.
    source.publish(&rules(&["dax", "omega_t"]));
    session.step(&samples[3000]);
    assert_eq!(session.generation(), 3);
    assert_eq!(
        events.lock().unwrap().last(),
        Some(&SwapEvent::Swapped { generation: 3 })
    );
}

#[test]
fn a_table_passed_without_rebind_counts_as_no_table_instead_of_stale_slots() {
    let samples = samples();
    let bound = rules(&["omega_t", "dax"]);
    // One input: the bound slot of `dax` (1) would be past its end.
    let other = rules(&["omega_t"]);
    let mut nav = Navigator::new(robot(), Mode::Flexnav, Some(bound.signature())).expect("bind");
    let mut gyro_only = nav.clone();
    let mut scratch = flexnav_engine::Scratch::new(&other);
    for s in &samples {
        let e = nav.step(s, Some((&other, &mut scratch)));
        assert_same(&[e], &[gyro_only.step(s, None)]);
    }
    // Every sample but the first, which only starts the navigator.
    assert_eq!(nav.stale_table_samples(), samples.len() as u64 - 1);
}

#[test]
fn the_table_inputs_a_session_exposes_are_the_ones_its_gains_came_from() {
    let table = rules(&["dax", "omega_t"]);
    let samples = samples();
    let mut session = Session::new(robot(), Mode::Flexnav, Some(table.clone())).expect("binds");
    let mut scratch = flexnav_engine::Scratch::new(&table);
    let mut outputs = vec![0.0; table.signature().outputs.len()];
    let phi = table
        .signature()
        .output("phi_tau")
        .expect("phi_tau")
        .index();
    let mut fed = 0;
    for (i, s) in samples.iter().enumerate() {
        let e = session.step(s);
        let Some(inputs) = session.table_inputs() else {
            // Only the first sample (which only levels the navigator) has none.
            assert_eq!(i, 0, "no table inputs at sample {i}");
            continue;
        };
        fed += 1;
        table
            .eval(inputs, &mut outputs, &mut scratch)
            .expect("evaluates");
        assert_eq!(outputs[phi].to_bits(), e.phi_tau.to_bits(), "sample {i}");
    }
    assert_eq!(fed, samples.len() - 1);
    // Without a table in the loop there is nothing to expose.
    let mut gyro = Session::new(robot(), Mode::Gyro3d, Some(table)).expect("gyro3d");
    for s in &samples[..10] {
        gyro.step(s);
        assert!(gyro.table_inputs().is_none());
    }
}
