//! Share links: a link's start-up `t=` is bounded by its cost (steps × the cost of a step, which
//! grows with the sea's components), not by its step count, so that a link within every bound
//! cannot freeze the page; such a link opens at t = 0 with a notice naming why.

use dp_lab::link;
use dp_lab::sim::scenario::validate::bounds::LINK_START_COST_MAX;

#[test]
fn a_costly_start_up_opens_the_link_at_t_zero_saying_why() {
    // Every value is within its bound; 10⁵ steps of 1000 sinusoids each is 32 times paper1's cost.
    let heavy = "preset=jonswap&wave.components=1000&dt=0.01&estimator.h=4&wave.noise_hold=0.1&t=1000";
    let o = link::open(heavy);
    assert_eq!(o.t_s, None, "no start-up");
    assert_eq!(o.config.wave.components, 1000, "the link's own configuration: {}", o.notice);
    assert_eq!(o.config.dt, 0.01);
    for n in ["t:", "1000", "paper1", "cannot hang the page"] {
        assert!(o.notice.contains(n), "`{n}` in {}", o.notice);
    }
    assert!(o.notice.chars().count() < 400, "{}", o.notice);
    // The cost, not the steps: paper1 may start-up 32 times further than this sea.
    assert!(link::start_cost(&o.config, 1000.0) > LINK_START_COST_MAX);
    assert!(link::parse("preset=paper1&t=5000").is_ok_and(|l| l.t_s == Some(5000.0)));
}

#[test]
fn a_start_up_within_the_cost_is_kept() {
    let l = link::parse("preset=jonswap&wave.components=1000&dt=0.01&estimator.h=4&wave.noise_hold=0.1&t=30")
        .expect("within the cost");
    assert_eq!(l.t_s, Some(30.0));
    assert!(link::start_cost(&l.config, 30.0) <= LINK_START_COST_MAX);
    // The largest t of a link is where the cost reaches the cap, for any sea.
    for components in [1u32, 100, 1000] {
        let c = dp_lab::sim::ScenarioConfig::jonswap().with_set("wave.components", &components.to_string());
        let c = c.expect("valid");
        let max_t = LINK_START_COST_MAX / c.step_cost() * c.dt;
        assert!(link::start_cost(&c, 0.99 * max_t) <= LINK_START_COST_MAX);
        assert!(link::start_cost(&c, 1.01 * max_t) > LINK_START_COST_MAX);
    }
}

#[test]
fn a_link_refuses_a_key_twice_as_the_command_line_does() {
    let o = link::open("preset=paper1&wave.noise=0.1&wave.noise=0.2");
    assert!(o.notice.contains("wave.noise: given twice"), "{}", o.notice);
    // A pasted second line in a value is refused naming the key, not cut.
    let o = link::open("preset=paper1&wave.schedule=%5B%5B0%2C0.3%5D%5D%0Ax%3D1");
    assert!(o.notice.contains("wave.schedule") && o.notice.contains("one line"), "{}", o.notice);
}
