//! Breakout replays against hand-computed pixels: the frame-skip rule, paddle bounces, the
//! lost ball, the bullet, observation indices and the sensed bricks.

use bolt::env::breakout::Breakout;
use bolt::env::{ActionId, EnvOptions, Environment, make_env};

const STAY: ActionId = ActionId(0);
const LEFT: ActionId = ActionId(1);
const FIRE: ActionId = ActionId(3);

#[test]
fn observation_counts_match_the_original_tables() {
    // (width/20 + 1)² · 49 · 10 from environments.md: 4×5 → 237,160; 4×6 → 331,240.
    assert_eq!(Breakout::new(4, 5, false).info().num_observations, 237_160);
    assert_eq!(Breakout::new(4, 6, true).info().num_observations, 331_240);
    assert_eq!(Breakout::new(4, 6, true).info().num_actions, 4);
    assert_eq!(Breakout::new(4, 5, false).info().num_actions, 3);
}

#[test]
fn the_start_and_the_first_decision() {
    let mut b = Breakout::new(4, 5, false);
    // Width 420; ball (210, 370) moving (+2, +5): bx 10, by 37, direction 5 + 4 = 9,
    // paddle 210/20 = 10; index 10 + 22·(37 + 49·(9 + 10·10)) = 118,326.
    assert_eq!(b.reset(0).0, 118_326);
    // Frame 1 puts the ball at (212, 375), still cell (10, 37); frame 2 at (214, 380): by 38.
    let r = b.step(STAY);
    assert_eq!(b.ball(), ((214, 380), (2, 5)));
    assert_eq!(r.observation.0, 118_326 + 22);
    assert_eq!((r.reward, r.terminated, r.truncated), (0.0, false, false));
}

#[test]
fn the_paddle_bounce_sets_vx_by_the_zone() {
    let mut b = Breakout::new(4, 5, false);
    b.reset(0);
    // The ball's bottom reaches the paddle (y 460) at y = 450 after 16 frames, at x = 242:
    // 32 px right of the centre 210, in the right 20 px zone: vx = +5, vy = −5. The direction
    // changes, so the decision ends on that very frame.
    while b.ball().1.1 > 0 {
        b.step(STAY);
    }
    assert_eq!(b.ball(), ((242, 450), (5, -5)));
}

#[test]
fn a_missed_ball_is_lost_with_minus_one() {
    let mut b = Breakout::new(4, 5, false);
    b.reset(0);
    // Moving left 10 px per frame, the paddle is at 210 − 160 = 50 (covering 10..90) when the
    // ball passes y = 450 at x = 242, so it misses; the ball is below 470 at y = 475.
    let mut last = None;
    for _ in 0..100 {
        let r = b.step(LEFT);
        if r.terminated {
            last = Some(r);
            break;
        }
    }
    let r = last.expect("the episode ends");
    assert_eq!(r.reward, -1.0);
    assert_eq!(b.ball().0, (210 + 2 * 21, 475));
    assert_eq!(b.paddle(), 40, "clamped at half its width");
    assert!(
        b.step(LEFT).terminated,
        "stepping after the end stays ended"
    );
}

#[test]
fn a_bullet_removes_the_lowest_brick_of_its_column() {
    let mut b = Breakout::new(4, 5, true);
    b.reset(0);
    b.step(FIRE);
    assert!(b.bullet().is_some());
    b.step(FIRE); // a second bullet waits for the first
    let mut n = 0;
    while b.bullet().is_some() && n < 100 {
        b.step(STAY);
        n += 1;
    }
    // From x = 210 the bullet flies up column 3 (x 180..240) and meets row 4 (y 130..142).
    let mut f = vec![false; 20];
    b.sense(&mut f);
    let removed: Vec<&String> = b
        .info()
        .fluents
        .iter()
        .zip(&f)
        .filter(|p| *p.1)
        .map(|p| p.0)
        .collect();
    assert_eq!(removed, ["brick_4_3"]);
    assert_eq!(b.bricks_left(), 19);
}

#[test]
fn options_and_fluent_names() {
    let mut o = EnvOptions::new();
    o.insert("rows".into(), "2".into());
    o.insert("cols".into(), "3".into());
    o.insert("fire".into(), "1".into());
    let env = make_env("breakout", &o).expect("builds");
    assert_eq!(
        env.info().fluents,
        [
            "brick_1_1",
            "brick_1_2",
            "brick_1_3",
            "brick_2_1",
            "brick_2_2",
            "brick_2_3"
        ]
    );
    assert_eq!(env.info().num_actions, 4);
    o.insert("cols".into(), "1".into());
    assert!(
        make_env("breakout", &o).is_err(),
        "the spec needs two columns"
    );
}

#[test]
fn episodes_are_truncated_after_500_c_actions_at_the_latest() {
    let mut b = Breakout::new(1, 2, false);
    b.reset(0);
    let mut steps = 0;
    loop {
        steps += 1;
        let r = b.step(ActionId(steps % 3));
        if r.terminated || r.truncated {
            assert!(r.terminated || steps == 1000);
            break;
        }
        assert!(steps < 1000);
    }
}
