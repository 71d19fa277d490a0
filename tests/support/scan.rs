//! The two-sided scan of a link's circle: the reference for a 2D link step under any rule
//! (the obstacles alone, the whole body, a joint limit), which says only which directions are
//! clear.

use std::f64::consts::PI;

/// The nearest clear direction to the free one: the smallest angle `t` in `[0, pi]` (either
/// way round, `side` 1 or -1) at which `clear(t, side)` holds. Each way is scanned in steps
/// of `step` (and at `pi`), the first clear sample bisected against the blocked one before it
/// to the last bit; the second way stops once past the first way's answer. `None` when no
/// sample is clear. A clear window narrower than `step` between two samples is missed: `step`
/// is the reference's resolution.
pub fn first_clear_angle(step: f64, clear: impl Fn(f64, f64) -> bool) -> Option<f64> {
    let samples = (PI / step).ceil() as usize;
    let mut best: Option<f64> = None;
    for side in [1.0, -1.0] {
        for k in 0..=samples {
            let t = (k as f64 * step).min(PI);
            if best.is_some_and(|b| t > b + step) {
                break;
            }
            if !clear(t, side) {
                continue;
            }
            let mut blocked = if k == 0 { t } else { (k - 1) as f64 * step };
            let mut free = t;
            loop {
                let middle = 0.5 * (blocked + free);
                if middle <= blocked || middle >= free {
                    break;
                }
                if clear(middle, side) {
                    free = middle;
                } else {
                    blocked = middle;
                }
            }
            best = Some(best.map_or(free, |b| b.min(free)));
            break;
        }
    }
    best
}

/// `|x - q|` for the end `x` of a link of `length` at `angle` from the direction of `q`, which
/// lies at `distance` from the anchor (the law of cosines).
pub fn displacement(length: f64, distance: f64, angle: f64) -> f64 {
    (length * length + distance * distance - 2.0 * length * distance * angle.cos())
        .max(0.0)
        .sqrt()
}
