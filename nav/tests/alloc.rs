//! The per-sample pipeline (reading a row, the navigator step with the
//! compiled table) allocates nothing once running: a counting global
//! allocator proves it. One test in this file, so no other test thread
//! allocates while it counts.
#![allow(unsafe_code)] // a global allocator is unsafe by nature

use flexnav_engine::Scratch;
use flexnav_nav::log::LogReader;
use flexnav_nav::navigator::{Mode, Navigator};
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::sim::{simulate, Noise, Spec};
use std::path::Path;
#[path = "../../tests/support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;

#[test]
fn reading_and_navigating_allocate_nothing_per_sample() {
    let spec = Spec::new("grass", true, Platform::Segway, 8, Noise::Realistic);
    let mut log = Vec::new();
    simulate(&spec, &mut log).expect("simulate");
    let rules = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rulesets/flexnav.fuzz");
    let table = flexnav_nav::rulefile::load(&rules).expect("ruleset").table;
    let mut scratch = Scratch::new(&table);
    for mode in [Mode::Flexnav, Mode::Gyro3d, Mode::Complementary] {
        let robot = Robot::default_for(Platform::Segway);
        let mut nav = Navigator::new(robot, mode, Some(table.signature())).expect("bind");
        let mut reader = LogReader::new(log.as_slice()).expect("header");
        let mut steps = 0usize;
        let mut before = 0;
        while let Some(s) = reader.next_sample(true) {
            if steps == 100 {
                before = allocations();
            }
            let e = nav.step(&s.expect("valid"), Some((&table, &mut scratch)));
            assert!(e.position[0].is_finite());
            steps += 1;
        }
        let after = allocations();
        assert!(steps > 10_000, "{steps}");
        assert_eq!(
            after - before,
            0,
            "{mode:?}: {} allocations over {steps} samples",
            after - before
        );
    }
}
