//! The per-sample pipeline (reading a row, the session's step with the
//! compiled table, live or not) allocates nothing once running: a counting global
//! allocator proves it. One test in this file, so no other test thread
//! allocates while it counts.
#![allow(unsafe_code)] // a global allocator is unsafe by nature

use flexnav_engine::live::LiveTable;
use flexnav_nav::log::LogReader;
use flexnav_nav::navigator::Mode;
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use flexnav_nav::sim::{simulate, Noise, Spec};
use std::path::Path;
use std::sync::Arc;
#[path = "../../tests/support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;

#[test]
fn reading_and_navigating_allocate_nothing_per_sample() {
    let spec = Spec::new("grass", true, Platform::Segway, 8, Noise::Realistic);
    let mut log = Vec::new();
    simulate(&spec, &mut log).expect("simulate");
    let rules = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rulesets/flexnav.fuzz");
    let table = Arc::new(flexnav_engine::load::load(&rules).expect("ruleset").table);
    let live = Arc::new(LiveTable::new((*table).clone()));
    let robot = || Robot::default_for(Platform::Segway);
    let sessions = [Mode::Flexnav, Mode::Gyro3d, Mode::Complementary].map(|mode| {
        (
            mode.name(),
            Session::new(robot(), mode, Some(table.clone())),
        )
    });
    let live_session = Session::live(robot(), live, Box::new(|_| {}));
    for (mode, session) in sessions.into_iter().chain([("live", live_session)]) {
        let mut session = session.expect("bind");
        let mut reader = LogReader::new(log.as_slice()).expect("header");
        let mut steps = 0usize;
        let mut before = 0;
        while let Some(s) = reader.next_sample(true) {
            if steps == 100 {
                before = allocations();
            }
            let e = session.step(&s.expect("valid"));
            assert!(e.position[0].is_finite());
            steps += 1;
        }
        let after = allocations();
        assert!(steps > 10_000, "{steps}");
        assert_eq!(
            after - before,
            0,
            "{mode}: {} allocations over {steps} samples",
            after - before
        );
    }
}
