//! The signal table: every logged quantity once, with its name (the CSV column of spec §15), unit,
//! meaning, how to read it from a [`Sample`], and the magnitude beyond which the run counts as
//! diverged. The CSV header and rows, the plot series, `dpLab.state()` and the names in a
//! divergence error all come from here, so adding a signal is one entry.

use super::sample::Sample;

/// How a signal is written in the CSV.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// A real number, `{:.15e}` (16 significant digits).
    Real,
    /// A small integer code (the corrector mode of spec §15).
    Code,
}

/// One logged quantity.
#[derive(Debug, Clone, Copy)]
pub struct Signal {
    /// Column name of spec §15 (units in the name where the spec puts them).
    pub name: &'static str,
    /// Unit, for axes and legends (`""` for codes).
    pub unit: &'static str,
    /// What it is, in the paper's terms (hover text).
    pub description: &'static str,
    /// Reads it from a sample.
    pub read: fn(&Sample) -> f64,
    /// Largest magnitude of a run that has not diverged (a blow-up, not only NaN, stops the run).
    pub bound: f64,
    /// How the CSV writes it.
    pub format: Format,
}

/// Positions: 1000 km is far beyond any DP operation, yet reached within seconds by an unstable loop.
const POSITION_BOUND_M: f64 = 1e6;
/// Headings \[rad\]: 160 turns.
const HEADING_BOUND_RAD: f64 = 1e3;
/// Speeds \[m/s\] and yaw rates \[rad/s\].
const SPEED_BOUND: f64 = 1e3;
/// Forces \[N\] and moments \[N·m\]: 10⁸ times the largest thrust the presets ever ask for (an
/// absurd but stable gain set may ask 10¹³ at the start; a blow-up passes 10¹⁵ within steps).
const FORCE_BOUND: f64 = 1e15;
/// Frequencies \[rad/s\].
const FREQUENCY_BOUND: f64 = 1e3;

const fn real(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    read: fn(&Sample) -> f64,
    bound: f64,
) -> Signal {
    Signal { name, unit, description, read, bound, format: Format::Real }
}

/// Every logged signal: the columns of spec §15 in its order, then the appended ones (the
/// thrusts u1…u6), so that readers of the spec §15 columns keep working.
pub const SIGNALS: [Signal; 41] = [
    real("t", "s", "simulated time t_k", |s| s.t, f64::INFINITY),
    real("eta_x_m", "m", "north position x of η", |s| s.eta.x, POSITION_BOUND_M),
    real("eta_y_m", "m", "east position y of η", |s| s.eta.y, POSITION_BOUND_M),
    real("eta_psi_rad", "rad", "heading ψ of η", |s| s.eta.z, HEADING_BOUND_RAD),
    real("eta_hat_x_m", "m", "observer estimate x̂ (5)", |s| s.eta_hat.x, POSITION_BOUND_M),
    real("eta_hat_y_m", "m", "observer estimate ŷ (5)", |s| s.eta_hat.y, POSITION_BOUND_M),
    real("eta_hat_psi_rad", "rad", "observer estimate ψ̂ (5)", |s| s.eta_hat.z, HEADING_BOUND_RAD),
    real("nu_u_mps", "m/s", "surge speed u of ν", |s| s.nu.x, SPEED_BOUND),
    real("nu_v_mps", "m/s", "sway speed v of ν", |s| s.nu.y, SPEED_BOUND),
    real("nu_r_radps", "rad/s", "yaw rate r of ν", |s| s.nu.z, SPEED_BOUND),
    real("nu_hat_u_mps", "m/s", "observer estimate û (5)", |s| s.nu_hat.x, SPEED_BOUND),
    real("nu_hat_v_mps", "m/s", "observer estimate v̂ (5)", |s| s.nu_hat.y, SPEED_BOUND),
    real("nu_hat_r_radps", "rad/s", "observer estimate r̂ (5)", |s| s.nu_hat.z, SPEED_BOUND),
    real("tau_X_N", "N", "thrust τ_X = τ_dp + τ_f, surge (7)", |s| s.tau.x, FORCE_BOUND),
    real("tau_Y_N", "N", "thrust τ_Y, sway (7)", |s| s.tau.y, FORCE_BOUND),
    real("tau_N_Nm", "N·m", "thrust moment τ_N, yaw (7)", |s| s.tau.z, FORCE_BOUND),
    real("tau_f_X_N", "N", "corrector output τ_f, surge (8)", |s| s.tau_f.x, FORCE_BOUND),
    real("tau_f_Y_N", "N", "corrector output τ_f, sway (8)", |s| s.tau_f.y, FORCE_BOUND),
    real("tau_f_N_Nm", "N·m", "corrector output τ_f, yaw (8)", |s| s.tau_f.z, FORCE_BOUND),
    real("y_x_m", "m", "measured x, y = η + η_w", |s| s.y.x, POSITION_BOUND_M),
    real("y_y_m", "m", "measured y", |s| s.y.y, POSITION_BOUND_M),
    real("y_psi_rad", "rad", "measured heading", |s| s.y.z, HEADING_BOUND_RAD),
    real("ytilde_x_m", "m", "residual ỹ = y − η̂, x", |s| s.y_tilde.x, POSITION_BOUND_M),
    real("ytilde_y_m", "m", "residual ỹ, y", |s| s.y_tilde.y, POSITION_BOUND_M),
    real("ytilde_psi_rad", "rad", "residual ỹ, ψ", |s| s.y_tilde.z, HEADING_BOUND_RAD),
    real("eta_w_x", "m", "wave motion plus noise η_w, x (57)", |s| s.eta_w.x, POSITION_BOUND_M),
    real("eta_w_y", "m", "wave motion plus noise η_w, y (57)", |s| s.eta_w.y, POSITION_BOUND_M),
    real("eta_w_psi", "rad", "wave motion plus noise η_w, ψ (57)", |s| s.eta_w.z, HEADING_BOUND_RAD),
    real("eta_star_x_m", "m", "set-point x*", |s| s.eta_star.x, POSITION_BOUND_M),
    real("eta_star_y_m", "m", "set-point y*", |s| s.eta_star.y, POSITION_BOUND_M),
    real("eta_star_psi_rad", "rad", "set-point ψ*", |s| s.eta_star.z, HEADING_BOUND_RAD),
    real(
        "w_true",
        "rad/s",
        "true wave frequency ω (the peak ω_p of an irregular sea)",
        |s| s.w_true,
        FREQUENCY_BOUND,
    ),
    real("omega_hat", "rad/s", "estimated wave frequency ω̂ (37)–(51)", |s| s.omega_hat, FREQUENCY_BOUND),
    real("w_tuned", "rad/s", "frequency the corrector is tuned to", |s| s.w_tuned, FREQUENCY_BOUND),
    Signal {
        name: "mode",
        unit: "",
        description: "corrector mode: 0 astatic, 1 dynamical, 2 off, 3 fixed notch",
        read: |s| f64::from(s.mode.code()),
        bound: f64::INFINITY,
        format: Format::Code,
    },
    // --- Appended after spec §15: thrusts u1…u6 ---
    real("u1_N", "N", "thrust u1, bow tunnel (x = 30 m, along body y)", |s| s.u[0], FORCE_BOUND),
    real("u2_N", "N", "thrust u2, bow tunnel (x = 22 m, along body y)", |s| s.u[1], FORCE_BOUND),
    real("u3_N", "N", "thrust u3, stern tunnel (x = −22 m, along body y)", |s| s.u[2], FORCE_BOUND),
    real("u4_N", "N", "thrust u4, stern tunnel (x = −30 m, along body y)", |s| s.u[3], FORCE_BOUND),
    real("u5_N", "N", "thrust u5, starboard main propeller (y = 8 m, along body x)", |s| s.u[4], FORCE_BOUND),
    real("u6_N", "N", "thrust u6, port main propeller (y = −8 m, along body x)", |s| s.u[5], FORCE_BOUND),
];

/// Number of columns of spec §15 (the first ones of [`SIGNALS`]).
pub const SPEC_15_COLUMNS: usize = 35;

/// The index in [`SIGNALS`] of a name; usable in constants, where a wrong name is a compile error.
pub const fn signal_index(name: &str) -> usize {
    let mut i = 0;
    while i < SIGNALS.len() {
        if str_eq(SIGNALS[i].name, name) {
            return i;
        }
        i += 1;
    }
    panic!("no such signal")
}

const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The CSV header of spec §15.
pub fn csv_header() -> String {
    SIGNALS.iter().map(|s| s.name).collect::<Vec<_>>().join(",")
}

/// Appends one CSV row of spec §15 (SI units, newline-terminated).
///
/// Reals are written as the shortest text that reads back as the same `f64` (zmij, the formatter
/// of serde_json): lossless, as spec §15's "at least 10 significant digits" asks. `{:.15e}` was
/// most of the CLI's time with `--csv`; the figure with zmij is in docs/PERFORMANCE.md.
/// The columns are written out with constant indices (as in [`first_out_of_bounds`]), so that
/// each `read` and each format is known where it is used (through the table's function pointers
/// a row took 4 % more instructions).
pub fn write_csv_row(s: &Sample, out: &mut String) {
    write_row(s, out, None);
}

/// The columns that keep one value for long stretches (the set-point and the true ω follow
/// schedules): [`CsvRows`] keeps their text instead of formatting the same number again.
const HELD: [usize; 4] = [
    signal_index("eta_star_x_m"),
    signal_index("eta_star_y_m"),
    signal_index("eta_star_psi_rad"),
    signal_index("w_true"),
];

/// The place of column `k` in [`HELD`].
const fn held_slot(k: usize) -> Option<usize> {
    let mut i = 0;
    while i < HELD.len() {
        if HELD[i] == k {
            return Some(i);
        }
        i += 1;
    }
    None
}

/// A writer of consecutive CSV rows, the bytes of [`write_csv_row`]: the set-point's columns and
/// the true ω, which follow schedules, are formatted only when their value changes (their bits);
/// they are a tenth of a row's numbers.
#[derive(Debug, Clone, Default)]
pub struct CsvRows {
    held: [(Option<u64>, String); HELD.len()],
}

impl CsvRows {
    /// Appends the row of `s` (newline-terminated).
    pub fn write(&mut self, s: &Sample, out: &mut String) {
        write_row(s, out, Some(&mut self.held));
    }
}

/// [`write_csv_row`], with the texts of the [`HELD`] columns kept in `held` if given.
fn write_row(s: &Sample, out: &mut String, mut held: Option<&mut [(Option<u64>, String); HELD.len()]>) {
    macro_rules! columns {
        // `tt`, not `literal`: a forwarded literal fragment is opaque and would not match `(32)`.
        ($first:tt $($i:tt)*) => {{
            const _: () = {
                let indices = [$first, $($i),*];
                assert!(indices.len() == SIGNALS.len());
                let mut k = 0;
                while k < indices.len() {
                    assert!(indices[k] == k);
                    k += 1;
                }
            };
            let mut real = zmij::Buffer::new();
            let mut code = itoa::Buffer::new();
            // ω̂ and the frequency tuned from it are the same bits whenever the policy re-tunes
            // at every step: the text of ω̂ is written again (a fortieth of a row's formatting).
            const _: () = assert!(signal_index("omega_hat") == 32 && signal_index("w_tuned") == 33);
            let mut omega_buffer = zmij::Buffer::new();
            let omega_text: &str;
            macro_rules! column {
                (32) => {{
                    omega_text = omega_buffer.format((SIGNALS[32].read)(s));
                    out.push_str(omega_text);
                }};
                (33) => {{
                    let w = (SIGNALS[33].read)(s);
                    if w.to_bits() == (SIGNALS[32].read)(s).to_bits() {
                        out.push_str(omega_text);
                    } else {
                        out.push_str(real.format(w));
                    }
                }};
                ($k:tt) => {
                    match (SIGNALS[$k].format, const { held_slot($k) }, held.as_deref_mut()) {
                        (Format::Real, Some(i), Some(held)) => {
                            let v = (SIGNALS[$k].read)(s);
                            let (bits, text) = &mut held[i];
                            if *bits != Some(v.to_bits()) {
                                text.clear();
                                text.push_str(real.format(v));
                                *bits = Some(v.to_bits());
                            }
                            out.push_str(text);
                        }
                        (Format::Real, _, _) => out.push_str(real.format((SIGNALS[$k].read)(s))),
                        (Format::Code, _, _) => out.push_str(code.format((SIGNALS[$k].read)(s) as i64)),
                    }
                };
            }
            column!($first);
            $(
                out.push(',');
                column!($i);
            )*
        }};
    }
    columns!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40);
    out.push('\n');
}

/// The first signal of a sample that is not finite or beyond its bound, with its value.
///
/// Run at every step (spec §14: a blow-up stops the run at the step it happens), so in two passes:
/// one without branches over the whole table that only says whether every signal is in bounds,
/// with constant indices (written out below) so that each `read` is a known function the
/// compiler inlines, and, only when one is not, the walk that finds the first. Through the
/// table's function pointers the check was 9 % of a run's instructions.
pub fn first_out_of_bounds(s: &Sample) -> Option<(&'static Signal, f64)> {
    macro_rules! all_in_bounds {
        ($($i:literal)*) => {{
            // Every index of the table, in order (a compile error otherwise): a signal added to
            // the table must be added here.
            const _: () = {
                let indices = [$($i),*];
                assert!(indices.len() == SIGNALS.len());
                let mut k = 0;
                while k < indices.len() {
                    assert!(indices[k] == k);
                    k += 1;
                }
            };
            let mut ok = true;
            $(
                // |v| < ∞ and |v| ≤ bound: false for NaN, ±∞ and beyond the bound alike.
                let a = (SIGNALS[$i].read)(s).abs();
                ok &= (a < f64::INFINITY) & (a <= SIGNALS[$i].bound);
            )*
            ok
        }};
    }
    if all_in_bounds!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40)
    {
        return None;
    }
    SIGNALS.iter().find_map(|sig| {
        let v = (sig.read)(s);
        (!v.is_finite() || v.abs() > sig.bound).then_some((sig, v))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every column reads back as its signal's value, with ω̂ and ω_tuned equal or not, through
    /// both writers (the row's text of ω̂ is reused for an equal ω_tuned).
    #[test]
    fn every_column_reads_back_as_its_value() {
        let mut sim = crate::Simulation::with_history(crate::ScenarioConfig::paper1(), 1).expect("sim");
        let mut samples = Vec::new();
        for _ in 0..300 {
            samples.push(sim.step().expect("step"));
        }
        let mut other = samples[299];
        other.w_tuned = 0.25;
        samples.push(other);
        assert!(samples.iter().any(|s| s.w_tuned.to_bits() == s.omega_hat.to_bits()));
        let mut rows = CsvRows::default();
        for s in &samples {
            let (mut one, mut kept) = (String::new(), String::new());
            write_csv_row(s, &mut one);
            rows.write(s, &mut kept);
            assert_eq!(one, kept);
            for (sig, text) in SIGNALS.iter().zip(one.trim_end().split(',')) {
                let v: f64 = text.parse().expect("a number");
                assert_eq!(v.to_bits(), (sig.read)(s).to_bits(), "{} at t = {}: {text}", sig.name, s.t);
            }
        }
    }

    #[test]
    fn names_are_unique_and_the_header_is_spec_15() {
        let header = csv_header();
        assert!(header.starts_with("t,eta_x_m,eta_y_m,eta_psi_rad,eta_hat_x_m"));
        let spec: Vec<&str> = SIGNALS[..SPEC_15_COLUMNS].iter().map(|s| s.name).collect();
        assert!(spec.join(",").ends_with("eta_star_psi_rad,w_true,omega_hat,w_tuned,mode"));
        assert!(header.ends_with(",mode,u1_N,u2_N,u3_N,u4_N,u5_N,u6_N"), "appended after spec §15");
        let mut names: Vec<_> = SIGNALS.iter().map(|s| s.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), SIGNALS.len());
    }

    #[test]
    fn a_blow_up_is_named_by_its_own_column() {
        let mut sim = crate::Simulation::with_history(crate::ScenarioConfig::paper1(), 1).expect("sim");
        let mut s = sim.step().expect("step");
        assert!(first_out_of_bounds(&s).is_none());
        s.tau.y = f64::NAN;
        assert_eq!(first_out_of_bounds(&s).map(|(g, _)| g.name), Some("tau_Y_N"));
        s.tau.y = 0.0;
        s.nu.z = -2e3;
        assert_eq!(first_out_of_bounds(&s).map(|(g, v)| (g.name, v)), Some(("nu_r_radps", -2e3)));
    }

    #[test]
    fn consecutive_rows_are_the_bytes_of_single_rows() {
        let mut rows = CsvRows::default();
        let (mut kept, mut single) = (String::new(), String::new());
        for config in [crate::ScenarioConfig::paper1(), crate::ScenarioConfig::paper2()] {
            let mut sim = crate::Simulation::with_history(config, 1).expect("sim");
            for k in 0..3000 {
                let mut s = sim.step().expect("step");
                // Held columns that change, and back (−0 and 0 are different texts).
                match k % 7 {
                    0 => s.eta_star.x = -0.0,
                    1 => s.eta_star.x = 0.0,
                    2 => s.w_true = 1.0 / (k as f64),
                    _ => {}
                }
                rows.write(&s, &mut kept);
                write_csv_row(&s, &mut single);
            }
        }
        assert_eq!(kept, single);
        assert!(single.contains(",-0.0,") && single.lines().count() == 6000);
    }

    #[test]
    fn a_csv_row_reads_back_to_the_same_bits() {
        let mut sim = crate::Simulation::with_history(crate::ScenarioConfig::paper2(), 1).expect("sim");
        let mut line = String::new();
        for _ in 0..500 {
            let s = sim.step().expect("step");
            line.clear();
            write_csv_row(&s, &mut line);
            let fields: Vec<&str> = line.trim_end().split(',').collect();
            assert_eq!(fields.len(), SIGNALS.len());
            for (sig, text) in SIGNALS.iter().zip(fields) {
                let v = (sig.read)(&s);
                let back: f64 = text.parse().expect("a number");
                match sig.format {
                    Format::Real => assert_eq!(back.to_bits(), v.to_bits(), "{}: {text}", sig.name),
                    Format::Code => assert_eq!(back, v, "{}", sig.name),
                }
            }
        }
    }
}
