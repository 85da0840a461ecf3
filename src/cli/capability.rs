//! `dp-sim capability`: the thrust capability rose of a scenario's thrusters
//! ([`crate::sim::capability`]): the static rose of the thrusters as configured (`static_N`,
//! `thrusters.failed` off), intact and after the worst single failure, and with `--dynamic` the
//! largest constant load the closed loop holds, per direction (`dynamic_N`, a column only then),
//! the directions' searches run in parallel on the command's own pool (`response::in_parallel`).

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
use crate::sim::capability::{StaticRose, directions, failed_off, least_n, rose as static_rose, with_off};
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
    let configured = with_off(&th, &failed_off(&c.thrusters.failed));
    let configured_n = static_rose(&configured, c.thrusters.allocation, &theta);
    let dynamic = if args.dynamic { Some(run_dynamic(&c, &theta)?) } else { None };
    let roses = Roses { configured_n, rose, dynamic: dynamic.as_deref() };
    let (csv, json) = (csv_text(&roses), json_text(&c, &roses)?);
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

/// The static roses beside the dynamic one: of the thrusters as configured (`thrusters.failed`
/// off, the thrusters `dynamic_N` runs with, bar later `thrusters.failures` rows), intact, and
/// after each single failure of the intact layout.
struct Roses<'a> {
    configured_n: Vec<f64>,
    rose: StaticRose,
    dynamic: Option<&'a [f64]>,
}

/// What each column holds, for the JSON (the CSV's header names the same).
const COLUMNS: &[(&str, &str)] = &[
    ("theta_deg", "body-frame direction θ of the force [deg]: 0 ahead, 90 to starboard"),
    ("static_N", "static capability of the thrusters as configured: thrusters.failed off [N]"),
    ("static_intact_N", "static capability with every thruster working [N]"),
    ("static_worst_failure_N", "the least over the single failures of the intact layout [N]"),
    ("worst_failure_thruster", "the thruster whose failure gives static_worst_failure_N (1…6)"),
    ("dynamic_N", "with --dynamic only: the largest load the closed loop holds [N]"),
    ("static_uK_off_N", "static capability of the intact layout with thruster K off [N]"),
];

fn csv_text(r: &Roses<'_>) -> String {
    let mut t =
        String::from("theta_deg,static_N,static_intact_N,static_worst_failure_N,worst_failure_thruster");
    if r.dynamic.is_some() {
        t.push_str(",dynamic_N");
    }
    for i in 1..=r.rose.single_n.len() {
        let _ = write!(t, ",static_u{i}_off_N");
    }
    t.push('\n');
    let rose = &r.rose;
    for (k, theta) in rose.theta_deg.iter().enumerate() {
        let _ = write!(
            t,
            "{theta},{:.6e},{:.6e},{:.6e},{}",
            r.configured_n[k], rose.intact_n[k], rose.worst_n[k], rose.worst_thruster[k]
        );
        if let Some(d) = r.dynamic {
            let _ = write!(t, ",{:.6e}", d[k]);
        }
        for single in &rose.single_n {
            let _ = write!(t, ",{:.6e}", single[k]);
        }
        t.push('\n');
    }
    t
}

fn json_rows(r: &Roses<'_>) -> Vec<serde_json::Value> {
    let rose = &r.rose;
    (0..rose.theta_deg.len())
        .map(|k| {
            let mut row = serde_json::json!({
                "theta_deg": rose.theta_deg[k],
                "static_N": r.configured_n[k],
                "static_intact_N": rose.intact_n[k],
                "static_worst_failure_N": rose.worst_n[k],
                "worst_failure_thruster": rose.worst_thruster[k],
                "static_single_failure_N": rose.single_n.iter().map(|s| s[k]).collect::<Vec<_>>(),
            });
            if let (Some(d), Some(o)) = (r.dynamic, row.as_object_mut()) {
                o.insert("dynamic_N".into(), d[k].into());
            }
            row
        })
        .collect()
}

fn json_text(c: &ScenarioConfig, r: &Roses<'_>) -> Result<String, Failure> {
    let theta = &r.rose.theta_deg;
    let value = serde_json::json!({
        "what": "thrust capability, for teaching only (in the spirit of DNV-ST-0111 level 1: a static \
                 balance of maximum thrusts against a steady force with zero moment, body-frame direction θ \
                 of the force; no environment model, interactions or margins)",
        "scenario": c.name,
        "allocation": c.thrusters.allocation.name(),
        "failed": c.thrusters.failed,
        "columns": COLUMNS.iter().map(|(k, v)| ((*k).to_string(), serde_json::Value::from(*v)))
            .collect::<serde_json::Map<_, _>>(),
        "summary": r.rose.summary(),
        "summary_configured": {
            "bow_n": least_n(theta, &r.configured_n, true),
            "all_round_n": least_n(theta, &r.configured_n, false),
        },
        "dynamic": r.dynamic.map(|_| serde_json::json!({
            "footprint_m": c.capability.footprint_m,
            "footprint_deg": c.capability.footprint_deg,
            "run_s": c.capability.run_s,
            "ramp_s": c.capability.ramp_s,
            "start": "on station: the vessel and the observers' estimates at the set-point, at rest",
            "judged": "from the end of the load's ramp to the end of the run",
            "corrector_mode": c.corrector.mode.name(),
            "thrusters": "limited",
            "failed": c.thrusters.failed,
        })),
        "rows": json_rows(r),
    });
    serde_json::to_string_pretty(&value).map(|s| s + "\n").map_err(|e| Failure::Run(e.into()))
}
