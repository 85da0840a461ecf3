//! `dp-sim capability`: the thrust capability rose of a scenario's thrusters
//! ([`crate::sim::capability`]): the static rose (intact, the worst single failure) and with
//! `--dynamic` the largest constant load the closed loop holds, per direction, the directions'
//! searches run in parallel on the command's own pool (`response::in_parallel`).

use std::fmt::Write as _;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Result, anyhow};

use super::ScenarioArgs;
use super::exit::{Failure, to_stdout};
use super::files::{OutputPath, check_clashes};
use super::progress::Progress;
use super::response::in_parallel;
use crate::sim::ScenarioConfig;
use crate::sim::capability::dynamic::{DirectionSearch, DynamicCapability, RUNS_PER_DIRECTION};
use crate::sim::capability::{StaticRose, directions};
use crate::sim::error::num;
use crate::sim::scenario::validate::bounds::{DIRECTIONS_MAX, WORK_MAX};
use crate::sim::thrusters::Thrusters;

/// `dp-sim capability`.
#[derive(Debug, clap::Args)]
pub(super) struct CapabilityArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Also the dynamic rose: the largest constant load the closed loop holds within
    /// capability.footprint_m and capability.footprint_deg (bisection to 2 %, in parallel).
    #[arg(long)]
    dynamic: bool,
    /// Number of directions, evenly spaced from 0° (1 … 360).
    #[arg(long, default_value_t = crate::sim::capability::DIRECTIONS as i64, allow_negative_numbers = true)]
    directions: i64,
    /// CSV output file (a regular file, replaced only at the end); default: stdout unless --json.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// JSON output file: the rose, the four summary numbers and the settings.
    #[arg(long)]
    json: Option<PathBuf>,
}

/// The work of the dynamic rose in paper1 steps: directions × runs × steps × step cost.
fn dynamic_work(c: &ScenarioConfig, directions: usize) -> f64 {
    let steps = (c.capability.run_s / c.dt).ceil();
    directions as f64 * RUNS_PER_DIRECTION as f64 * steps * c.step_cost()
}

/// `dp-sim capability`.
pub(super) fn capability(args: &CapabilityArgs) -> Result<(), Failure> {
    let c = args.scenario.build()?;
    let n = usize::try_from(args.directions).unwrap_or(0);
    if !(1..=DIRECTIONS_MAX).contains(&n) {
        return Err(anyhow!("--directions {}: must be in [1, {DIRECTIONS_MAX}]", args.directions).into());
    }
    let work = dynamic_work(&c, n);
    if args.dynamic && work > WORK_MAX {
        return Err(anyhow!(
            "--dynamic: the rose would cost {} steps of paper1 ({n} --directions × {RUNS_PER_DIRECTION} runs × \
             capability.run_s/dt), more than {}: give fewer --directions or a shorter capability.run_s",
            num(work),
            num(WORK_MAX)
        )
        .into());
    }
    let outputs: Vec<OutputPath> = [("--csv", &args.csv), ("--json", &args.json)]
        .into_iter()
        .filter_map(|(o, p)| p.as_ref().map(|p| OutputPath::new(o, p)))
        .collect::<Result<_>>()?;
    check_clashes(&outputs.iter().collect::<Vec<_>>(), args.scenario.config.as_deref())?;
    let theta = directions(n);
    let th = Thrusters::from_config(&c.thrusters).map_err(|e| Failure::Usage(e.into()))?;
    let rose = StaticRose::new(&th, c.thrusters.allocation, &theta);
    let dynamic = if args.dynamic { Some(run_dynamic(&c, &theta)?) } else { None };
    let csv = csv_text(&rose, dynamic.as_deref());
    let json = json_text(&c, &rose, dynamic.as_deref())?;
    let mut written = false;
    for o in &outputs {
        let text = if o.option == "--csv" { &csv } else { &json };
        let mut w = BufWriter::new(o.temporary()?);
        w.write_all(text.as_bytes()).map_err(|e| o.write_error(e))?;
        o.persist(w)?;
        written |= o.option == "--csv";
    }
    if !written && args.json.is_none() {
        return to_stdout(|out| out.write_all(csv.as_bytes()));
    }
    Ok(())
}

/// The dynamic rose, the directions' searches in parallel, with progress on stderr.
fn run_dynamic(c: &ScenarioConfig, theta: &[f64]) -> Result<Vec<f64>, Failure> {
    let searches = DynamicCapability::new(c, theta).map_err(|e| Failure::Usage(e.into()))?.into_searches();
    let steps = (c.capability.run_s / c.dt).ceil() as u64;
    let total = searches.len() as u64 * RUNS_PER_DIRECTION * steps;
    let progress = Mutex::new(Progress::new("capability", total, 0));
    let done = AtomicU64::new(0);
    let run = |s: &DirectionSearch| {
        let mut s = s.clone();
        while !s.done() {
            let n = s.advance(10_000);
            let all = done.fetch_add(n, Ordering::Relaxed) + n;
            if let Ok(mut p) = progress.lock() {
                p.set(all.min(total));
            }
        }
        s.result_n().unwrap_or(0.0)
    };
    let results = in_parallel(&searches, run, &progress);
    if let Ok(p) = progress.lock() {
        p.finish();
    }
    Ok(results)
}

fn csv_text(rose: &StaticRose, dynamic: Option<&[f64]>) -> String {
    let mut t = String::from(
        "theta_deg,static_N,static_worst_failure_N,worst_failure_thruster,dynamic_N,\
         static_u1_off_N,static_u2_off_N,static_u3_off_N,static_u4_off_N,static_u5_off_N,static_u6_off_N\n",
    );
    for (k, theta) in rose.theta_deg.iter().enumerate() {
        let dynamic = dynamic.map_or(String::new(), |d| format!("{:.6e}", d[k]));
        let _ = write!(
            t,
            "{theta},{:.6e},{:.6e},{},{dynamic}",
            rose.intact_n[k], rose.worst_n[k], rose.worst_thruster[k]
        );
        for single in &rose.single_n {
            let _ = write!(t, ",{:.6e}", single[k]);
        }
        t.push('\n');
    }
    t
}

fn json_text(c: &ScenarioConfig, rose: &StaticRose, dynamic: Option<&[f64]>) -> Result<String, Failure> {
    let rows: Vec<serde_json::Value> = (0..rose.theta_deg.len())
        .map(|k| {
            serde_json::json!({
                "theta_deg": rose.theta_deg[k],
                "static_N": rose.intact_n[k],
                "static_worst_failure_N": rose.worst_n[k],
                "worst_failure_thruster": rose.worst_thruster[k],
                "static_single_failure_N": rose.single_n.iter().map(|s| s[k]).collect::<Vec<_>>(),
                "dynamic_N": dynamic.map(|d| d[k]),
            })
        })
        .collect();
    let value = serde_json::json!({
        "what": "thrust capability, for teaching only (in the spirit of DNV-ST-0111 level 1: a static \
                 balance of maximum thrusts against a steady force with zero moment, body-frame direction θ \
                 of the force; no environment model, interactions or margins)",
        "scenario": c.name,
        "allocation": c.thrusters.allocation.name(),
        "summary": rose.summary(),
        "dynamic": dynamic.map(|_| serde_json::json!({
            "footprint_m": c.capability.footprint_m,
            "footprint_deg": c.capability.footprint_deg,
            "run_s": c.capability.run_s,
            "judged": "the last third of each run",
            "corrector_mode": format!("{:?}", c.corrector.mode).to_lowercase(),
            "thrusters": "limited",
            "failed": c.thrusters.failed,
        })),
        "rows": rows,
    });
    serde_json::to_string_pretty(&value).map(|s| s + "\n").map_err(|e| Failure::Run(e.into()))
}
