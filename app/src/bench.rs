//! `underarm bench`: plant and end-to-end speed, measured in one run.
pub fn run(_quick: bool) {}
