//! Chapter II: the minimum-time deterministic model: reproduced in `cargo xtask reproduce`.

use anyhow::Result;

use crate::report::{Context, Section};

/// Builds this chapter's section of the report.
pub(crate) fn run(_ctx: &Context) -> Result<Section> {
    let mut s = Section::new("ch2", "Chapter II: the minimum-time deterministic model");
    s.text("This chapter's reproduction is not built yet; its issue tracks it.");
    Ok(s)
}
