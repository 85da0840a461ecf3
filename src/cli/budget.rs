//! What a command may cost: every value can be within its bound while their product is not (a
//! JONSWAP sea of 1000 components at a tiny dt, 60 000 windows, a sweep of 10 000 frequencies), so
//! the work — steps × the cost of a step × runs — is bounded as a whole, and the CSV's size is
//! estimated before anything is written and checked against a cap and the disk's free space (the
//! `fs4` crate: `statvfs` on Unix, `GetDiskFreeSpaceExW` on Windows). The caps are those of
//! `dp-sim bounds`.

use anyhow::{Result, anyhow};

use super::files::OutputPath;
use crate::sim::ScenarioConfig;
use crate::sim::error::num;
use crate::sim::scenario::validate::bounds::{CSV_BYTES_MAX, WINDOW_STEP_COST, WORK_MAX};

/// The bytes of one CSV row, estimated: paper1's rows average 724 bytes (41 columns of shortest
/// round-trip numbers; at most 24 characters each, 984 a row).
pub(super) const CSV_ROW_BYTES: u64 = 740;

/// The work of one run of `c` with `windows` fit windows, in paper1 steps.
pub(super) fn run_work(c: &ScenarioConfig, windows: usize) -> f64 {
    c.steps() as f64 * (c.step_cost() + windows as f64 * WINDOW_STEP_COST)
}

/// Refuses a run whose work is above [`WORK_MAX`] unless `--allow-large`, naming what multiplies.
pub(super) fn check_work(c: &ScenarioConfig, windows: usize, allow_large: bool) -> Result<()> {
    let work = run_work(c, windows);
    if work <= WORK_MAX || allow_large {
        return Ok(());
    }
    let sea = match c.irregular_sea() {
        Some(s) => format!("wave.components = {}", s.components),
        None => "a regular sea".to_string(),
    };
    Err(anyhow!(
        "the run would cost {} steps of paper1 ({} steps t_end/dt × {} per step with {sea}, and {windows} \
         --window), more than {} (about 10 minutes): shorten t_end, raise dt, use fewer wave.components \
         or --window options, or give --allow-large",
        num(work),
        c.steps(),
        num(c.step_cost() + windows as f64 * WINDOW_STEP_COST),
        num(WORK_MAX)
    ))
}

/// Refuses a sweep whose runs together cost more than [`WORK_MAX`].
pub(super) fn check_sweep_work(configs: &[&ScenarioConfig], omegas: usize) -> Result<()> {
    let work: f64 = configs.iter().map(|c| run_work(c, 1)).sum();
    if work <= WORK_MAX {
        return Ok(());
    }
    Err(anyhow!(
        "the sweep would cost {} steps of paper1 ({} runs: {omegas} --omega × 3 DOF, of {} steps each), \
         more than {} (about 10 minutes of one core): give fewer --omega or a shorter t_end",
        num(work),
        configs.len(),
        configs.first().map_or(0, |c| c.steps()),
        num(WORK_MAX)
    ))
}

/// Refuses a comparison whose arms together cost more than [`WORK_MAX`].
pub(super) fn check_compare_work(configs: &[ScenarioConfig]) -> Result<()> {
    let work: f64 = configs.iter().map(|c| run_work(c, 1)).sum();
    if work <= WORK_MAX {
        return Ok(());
    }
    Err(anyhow!(
        "the comparison would cost {} steps of paper1 ({} arms of {} steps each), more than {} (about \
         10 minutes of one core): give fewer --arm, a shorter t_end or a larger dt",
        num(work),
        configs.len(),
        configs.first().map_or(0, ScenarioConfig::steps),
        num(WORK_MAX)
    ))
}

/// Refuses a CSV of `rows` rows that would be larger than [`CSV_BYTES_MAX`] (unless
/// `allow_large`) or than the free space of its file system (always: the write would fail).
pub(super) fn check_csv_size(o: &OutputPath, rows: u64, every: u64, allow_large: bool) -> Result<()> {
    let bytes = (rows.saturating_add(1)).saturating_mul(CSV_ROW_BYTES) as f64;
    let name = o.given.display();
    if bytes > CSV_BYTES_MAX && !allow_large {
        return Err(anyhow!(
            "--csv {name}: the CSV would be about {} ({rows} rows of about {CSV_ROW_BYTES} bytes at --every \
             {every}), more than {}: log fewer rows (a larger --every), shorten t_end, or give --allow-large",
            size(bytes),
            size(CSV_BYTES_MAX)
        ));
    }
    let dir = o.target.parent().unwrap_or(std::path::Path::new("."));
    // The space the existing target takes is given back by the rename.
    let existing = o.existing.as_ref().map_or(0, std::fs::Metadata::len);
    if let Ok(free) = fs4::available_space(dir) {
        let free = free.saturating_add(existing) as f64;
        if bytes > free {
            return Err(anyhow!(
                "--csv {name}: the CSV would be about {} ({rows} rows at --every {every}) but its disk has {} \
                 free: log fewer rows (a larger --every), shorten t_end, or write elsewhere",
                size(bytes),
                size(free)
            ));
        }
    }
    Ok(())
}

/// A size in bytes for a message (`8.4 MB`, `69 GB`).
fn size(bytes: f64) -> String {
    let (value, unit) = if bytes >= 1e9 {
        (bytes / 1e9, "GB")
    } else if bytes >= 1e6 {
        (bytes / 1e6, "MB")
    } else {
        (bytes / 1e3, "kB")
    };
    format!("{} {unit}", num((value * 10.0).round() / 10.0))
}
