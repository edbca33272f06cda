//! Property tests: parsing never panics, and evaluation stays in range.

mod common;

use flexnav_engine::Scratch;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn parser_never_panics_on_arbitrary_text(text in "\\PC{0,200}") {
        let _ = flexnav_grammar::parse(&text);
        let _ = flexnav_engine::compile_source(&text);
    }

    #[test]
    fn parser_never_panics_on_mangled_rulesets(cut in 0usize..6000, len in 0usize..40, junk in "[a-z()=,.#\\[\\] \n0-9-]{0,12}") {
        let source = common::flexnav_source();
        let start = floor_char(&source, cut.min(source.len()));
        let end = floor_char(&source, (start + len).min(source.len()));
        let mangled = format!("{}{}{}", &source[..start], junk, &source[end..]);
        let _ = flexnav_engine::compile_source(&mangled);
    }
}

fn floor_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn in_range_or_default(v: f64, min: f64, max: f64, default: f64) -> bool {
    (v >= min - 1e-12 && v <= max + 1e-12) || (v == default) || (v.is_nan() && default.is_nan())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// Inputs anywhere (even far outside the declared ranges) give outputs in
    /// the output range or the declared `no rule fired` value.
    #[test]
    fn mamdani_outputs_stay_in_range(seed in prop::collection::vec(-0.5f64..1.5, 4)) {
        for path in common::shipped_rulesets() {
            let table = common::compile_path(&path);
            if !table.signature().output_ids().all(|o| table.is_integral(o)) {
                continue;
            }
            let sig = table.signature();
            let inputs: Vec<f64> = sig.inputs.iter().enumerate()
                .map(|(i, p)| p.min + (p.max - p.min) * seed[i % seed.len()])
                .collect();
            let mut outputs = vec![0.0; sig.outputs.len()];
            table.eval(&inputs, &mut outputs, &mut Scratch::new(&table)).expect("eval");
            for (port, v) in sig.outputs.iter().zip(&outputs) {
                prop_assert!(in_range_or_default(*v, port.min, port.max, port.default),
                    "{}: {} = {} for {:?}", path.display(), port.name, v, inputs);
            }
        }
    }
}
