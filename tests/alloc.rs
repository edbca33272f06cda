//! Evaluation allocates nothing: a counting global allocator proves it for
#![allow(unsafe_code)] // a global allocator is unsafe by nature
//! every shipped ruleset and every integration scheme.

mod common;

use flexnav_engine::Scratch;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn variants(source: &str) -> Vec<String> {
    let schemes = [
        "centroid(exact)",
        "centroid(midpoint, 100)",
        "bisector(endpoint, 51)",
        "mean_of_maximum(exact)",
        "bisector(exact)",
    ];
    let mut out = vec![source.to_string()];
    if source.contains("defuzzify centroid(exact)") {
        for s in schemes {
            out.push(source.replace("defuzzify centroid(exact)", &format!("defuzzify {s}")));
        }
    }
    out
}

#[test]
fn evaluation_allocates_nothing() {
    for path in common::shipped_rulesets() {
        let source = std::fs::read_to_string(&path).expect("read");
        for variant in variants(&source) {
            let table = common::compile_text(&variant, &path.display().to_string());
            let sig = table.signature();
            let mut scratch = Scratch::new(&table);
            let mut outputs = vec![0.0; sig.outputs.len()];
            let grid: Vec<Vec<f64>> = (0..64)
                .map(|k| {
                    sig.inputs
                        .iter()
                        .enumerate()
                        .map(|(i, p)| {
                            p.min + (p.max - p.min) * (((k * 7 + i * 3) % 17) as f64 / 16.0)
                        })
                        .collect()
                })
                .collect();
            let before = ALLOCATIONS.load(Ordering::SeqCst);
            for inputs in &grid {
                table
                    .eval(inputs, &mut outputs, &mut scratch)
                    .expect("eval");
            }
            let after = ALLOCATIONS.load(Ordering::SeqCst);
            assert_eq!(
                after - before,
                0,
                "{} allocated during evaluation",
                path.display()
            );
        }
    }
}
