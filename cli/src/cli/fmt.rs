//! `flexnav fmt`: canonical formatting, in place, to stdout (`-`), or `--check`.

use super::CliError;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// Every file is formatted (or checked) whatever became of the ones
/// before it ([`super::each_file`]).
pub fn run(files: &[PathBuf], check: bool) -> Result<u8, CliError> {
    Ok(super::each_file(files, |path| format_one(path, check)))
}

/// One file: 0 when it is (or now is) formatted, 1 when it does not parse
/// or, with `check`, is not formatted.
fn format_one(path: &Path, check: bool) -> Result<u8, CliError> {
    let stdin = path.as_os_str() == "-";
    let source = read(path, stdin)?;
    let name = super::shown_input(path);
    let file = match flexnav_grammar::parse(&source) {
        Ok(f) => f,
        Err(diagnostics) => {
            eprint!("{}", flexnav_grammar::render(&diagnostics, &name, &source));
            return Ok(1);
        }
    };
    let formatted = flexnav_grammar::format(&file, &source);
    if check {
        if formatted != source {
            outln!("{name}: not formatted");
            return Ok(1);
        }
    } else if stdin {
        std::io::stdout()
            .write_all(formatted.as_bytes())
            .map_err(|e| CliError::Usage(format!("<stdout>: error: {e}")))?;
    } else if formatted != source {
        std::fs::write(path, formatted)
            .map_err(|e| CliError::Usage(format!("{name}: error: cannot write: {e}")))?;
    }
    Ok(0)
}

fn read(path: &Path, stdin: bool) -> Result<String, CliError> {
    if stdin {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| CliError::Usage(format!("<stdin>: error: {e}")))?;
        Ok(s)
    } else {
        super::read_text(path)
    }
}
