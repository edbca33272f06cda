//! stub
use crate::cli::CliError;
use std::path::Path;
pub fn draw(_: &Path, _: impl Sized) -> Result<String, CliError> {
    todo!()
}
