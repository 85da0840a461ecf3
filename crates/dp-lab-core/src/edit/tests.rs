//! The keys' parsing and their edits.

use super::*;

#[test]
fn every_edit_reads_back_from_its_short_text() {
    let mut c = ScenarioConfig::paper2();
    c.wave.noise = 1e-12;
    c.corrector.mode = crate::scenario::ModeSetting::WaveFilter;
    for &k in Key::ALL {
        let edit = Edit::parse(k.name(), &get(&c, k)).unwrap_or_else(|e| panic!("{}: {e}", k.name()));
        let text = edit.value_text();
        let back = Edit::parse(k.name(), &text).unwrap_or_else(|e| panic!("{}={text}: {e}", k.name()));
        assert_eq!(back, edit, "{}={text}", k.name());
    }
    let noise = Edit::parse("wave.noise", &get(&c, Key::WaveNoise)).map(|e| e.value_text());
    assert_eq!(noise.ok().as_deref(), Some("1e-12"), "numbers in their shortest form");
    let mode = Edit::parse("corrector.mode", &get(&c, Key::CorrectorMode)).map(|e| e.value_text());
    assert_eq!(mode.ok().as_deref(), Some("wave_filter"), "a word without its TOML quotes");
}

#[test]
fn every_key_reads_back_what_it_wrote() {
    let c = ScenarioConfig::paper2();
    for &k in Key::ALL {
        let text = get(&c, k);
        let e = Edit::parse(k.name(), &text).unwrap_or_else(|e| panic!("{}={text}: {e}", k.name()));
        assert_eq!(e.key(), k);
        let mut d = c.clone();
        e.apply_to(&mut d);
        if !matches!(k, Key::WaveOmega | Key::Setpoint) {
            assert_eq!(d, c, "{} round trip", k.name());
        }
    }
}

#[test]
fn text_is_read_leniently_and_refusals_name_the_key_and_shape() {
    assert_eq!(Edit::parse("wave.amplitude", "1,2,3").ok(), Some(Edit::WaveAmplitude([1.0, 2.0, 3.0])));
    assert_eq!(Edit::parse("corrector.mode", "off").ok(), Some(Edit::CorrectorMode(ModeSetting::Off)));
    assert_eq!(Edit::parse("dt", ".05").ok(), Some(Edit::Dt(0.05)));
    assert_eq!(Edit::parse("t_end", "500").ok(), Some(Edit::TEnd(500.0)));
    let e = Edit::parse("wave.schedule", "[[0, 1, 2]]").expect_err("row of 3");
    let msg = e.to_string();
    assert!(msg.starts_with("wave.schedule:") && msg.contains("[t s, ω rad/s]"), "{msg}");
    let long = "9".repeat(100_000);
    let msg = Edit::parse("dt", &long).expect_err("too long").to_string();
    assert!(msg.len() < 300, "clipped: {msg}");
}
