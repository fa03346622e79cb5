//! Tests of whole cases across the setup files, and the helpers the test modules share.

mod chamber_case;

use crate::setup::case::CaseSource;

/// A case from `text`, as if read from `test.toml`.
pub(crate) fn src(text: &str) -> CaseSource {
    CaseSource {
        file: "test.toml".into(),
        text: text.into(),
    }
}
