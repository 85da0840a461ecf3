//! The keys' parsing and their edits.

use super::*;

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
