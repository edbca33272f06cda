//! Every ```fuzz block in README.md and docs/*.md is a complete rule file
//! that parses and checks, so the language reference cannot drift from the
//! checker. A block meant to show an error is marked ```fuzz,fails and must
//! be rejected. A failure names the Markdown file and the line of the
//! diagnostic inside it.

use flexnav_grammar::render;
use std::path::{Path, PathBuf};

/// A fenced ```fuzz block: where it starts and what it holds.
#[derive(Debug)]
struct Block {
    /// 1-based line of the block's first line of code (after the fence).
    first_line: usize,
    text: String,
    fails: bool,
}

/// The ```fuzz and ```fuzz,fails blocks of a Markdown text, in order. An
/// unterminated fence is an error rather than a silently skipped example.
fn fuzz_blocks(markdown: &str) -> Result<Vec<Block>, String> {
    let mut blocks = Vec::new();
    // Inside a fence: `Some(None)` for another language, `Some(Some(_))` for fuzz.
    let mut open: Option<(usize, Option<Block>)> = None;
    for (i, line) in markdown.lines().enumerate() {
        let fence = line.trim_start().strip_prefix("```");
        match (&mut open, fence) {
            (Some(_), Some(_)) => {
                if let Some((_, Some(block))) = open.take() {
                    blocks.push(block);
                }
            }
            (Some((_, Some(block))), None) => {
                block.text.push_str(line);
                block.text.push('\n');
            }
            (Some((_, None)), None) | (None, None) => {}
            (None, Some(info)) => {
                let info = info.trim();
                let block = matches!(info, "fuzz" | "fuzz,fails").then(|| Block {
                    first_line: i + 2,
                    text: String::new(),
                    fails: info == "fuzz,fails",
                });
                open = Some((i + 1, block));
            }
        }
    }
    match open {
        Some((line, _)) => Err(format!("the fence opened at line {line} is never closed")),
        None => Ok(blocks),
    }
}

/// Checks one block; `Err` says why it is wrong, with diagnostics rendered
/// at the Markdown file's own lines.
fn check_block(path: &str, block: &Block) -> Result<(), String> {
    // Padding with the lines before the block makes every span, and so every
    // rendered `path:line:col`, point into the Markdown file itself.
    let padded = "\n".repeat(block.first_line - 1) + &block.text;
    let result = flexnav_engine::compile_source(&padded);
    match (result, block.fails) {
        (Ok(_), false) | (Err(_), true) => Ok(()),
        (Err(d), false) => Err(format!(
            "{path}:{}: this ```fuzz block does not check:\n{}",
            block.first_line,
            render(&d, path, &padded)
        )),
        (Ok(_), true) => Err(format!(
            "{path}:{}: this ```fuzz,fails block checks without errors",
            block.first_line
        )),
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every docs/*.md, as paths relative to the repository root.
fn documents() -> Vec<PathBuf> {
    let mut docs = vec![PathBuf::from("README.md")];
    let mut under: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .map(|e| e.expect("docs/ entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .map(|p| Path::new("docs").join(p.file_name().expect("file name")))
        .collect();
    under.sort();
    docs.extend(under);
    docs
}

#[test]
fn every_fuzz_example_in_the_docs_checks() {
    let mut failures = Vec::new();
    let mut checked = 0;
    for doc in documents() {
        let name = doc.to_string_lossy().to_string();
        let text = std::fs::read_to_string(root().join(&doc)).expect("read document");
        let blocks = fuzz_blocks(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        for block in &blocks {
            checked += 1;
            if let Err(e) = check_block(&name, block) {
                failures.push(e);
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // README.md and docs/language.md hold examples; finding none means the
    // extractor is broken, not that everything passed.
    assert!(checked >= 10, "only {checked} ```fuzz blocks found");
}

#[test]
fn the_readme_language_example_is_a_checked_block() {
    let text = std::fs::read_to_string(root().join("README.md")).expect("read README");
    let blocks = fuzz_blocks(&text).expect("well-formed fences");
    assert!(
        blocks.iter().any(|b| !b.fails && b.text.contains("rules ")),
        "README.md has no ```fuzz example with rules"
    );
}

#[test]
fn a_failing_block_is_reported_at_its_markdown_line() {
    let markdown = "# doc\n\ntext\n\n```fuzz\ninput x [0, 1]\n  LOW = rmap(1, 0)\n```\n";
    let blocks = fuzz_blocks(markdown).expect("well-formed");
    assert_eq!(blocks.len(), 1);
    let err = check_block("doc.md", &blocks[0]).expect_err("unknown shape");
    assert!(err.contains("doc.md:6: this ```fuzz block"), "{err}");
    assert!(
        err.contains("doc.md:7:9: error: unknown shape `rmap`"),
        "{err}"
    );
}

#[test]
fn a_fails_block_must_fail_and_other_fences_are_skipped() {
    let good = "input x [0, 1]\n  LOW = ramp(1, 0)\noutput y [0, 1]\n  A = triangle(0, 0, 1)\n  \
                defuzzify centroid\nrules (aggregation: max)\n  if x is LOW then y is A\n";
    let markdown = format!(
        "```sh\nnot fuzz at all\n```\n```fuzz,fails\n{good}```\n```fuzz,fails\nbroken\n```\n"
    );
    let blocks = fuzz_blocks(&markdown).expect("well-formed");
    assert_eq!(blocks.len(), 2, "{blocks:?}");
    let err = check_block("doc.md", &blocks[0]).expect_err("a valid file marked fails");
    assert!(
        err.contains("doc.md:5: this ```fuzz,fails block checks"),
        "{err}"
    );
    check_block("doc.md", &blocks[1]).expect("a broken file marked fails passes");
    assert!(fuzz_blocks("```fuzz\ninput x [0, 1]\n").is_err());
}
