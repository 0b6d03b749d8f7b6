//! Unit tests of the geometry and the conventions on values worked out by hand.

use super::convert::offset;
use super::*;
use crate::scene::input::signal_state;

#[test]
fn offset_moves_left_and_keeps_corners_at_the_distance() {
    // An L: east 10 m then north 10 m; 1 m to the left is inside the corner, at (9, 1).
    let line = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [10.0, 10.0, 0.0]];
    let left = offset(&line, 1.0);
    let expect = [[0.0, 1.0], [9.0, 1.0], [9.0, 10.0]];
    for (p, e) in left.iter().zip(expect) {
        assert!(
            (p[0] - e[0]).abs() < 1e-12 && (p[1] - e[1]).abs() < 1e-12,
            "{p:?}"
        );
    }
    let right = offset(&line, -1.0);
    assert!((right[1][0] - 11.0).abs() < 1e-12 && (right[1][1] + 1.0).abs() < 1e-12);
}

#[test]
fn angles_become_headings() {
    use std::f64::consts::{FRAC_PI_2, PI};
    for (angle, heading) in [
        (0.0, FRAC_PI_2),
        (90.0, 0.0),
        (180.0, -FRAC_PI_2),
        (270.0, PI),
        (45.0, PI / 4.0),
        (360.0, FRAC_PI_2),
        (-90.0, PI),
    ] {
        assert!((heading_of_angle(angle) - heading).abs() < 1e-12, "{angle}");
    }
}

#[test]
fn state_characters() {
    let s: Vec<Option<i32>> = "GgyrusoOx".chars().map(signal_state_of).collect();
    use signal_state::*;
    assert_eq!(
        s,
        [
            Some(GO),
            Some(GO),
            Some(CAUTION),
            Some(STOP),
            Some(STOP),
            Some(FLASHING_STOP),
            Some(FLASHING_CAUTION),
            Some(UNKNOWN),
            None
        ]
    );
}
