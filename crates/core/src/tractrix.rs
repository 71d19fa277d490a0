//! The exact tractrix step: where a follower ends up when its anchor moves in a straight line.
//!
//! A link of length `l` whose anchor `a` moves along a line with unit direction `e` drags its
//! follower `q` along the link: the follower's velocity is the anchor's velocity projected on
//! the link. With `theta` the angle between `e` and the link direction `u = (a - q)/l`, that
//! gives `d(theta)/ds = -sin(theta)/l` over the anchor's arc length `s`, whose solution is
//!
//! ```text
//! tan(theta_1 / 2) = tan(theta_0 / 2) * exp(-s / l),
//! ```
//!
//! and the link stays in the plane of `e` and `u_0` (in 2D, the plane). The follower ends at
//! `a_1 - l u_1`. `theta = 0` (follower straight behind) and `theta = pi` (straight ahead,
//! pushed back) are fixed points, and `s = 0` leaves the follower where it was.

use crate::error::Error;
use crate::math::Point;

/// How each follower point moves in a chain step (see [`Chain::with_follow`](crate::Chain::with_follow)).
///
/// ```
/// # use hypersnake2d::{Chain, Point, Vector, kinematics::Follow};
/// let chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 4).unwrap();
/// assert_eq!(chain.follow(), Follow::Projection);
/// assert_eq!(chain.with_follow(Follow::ExactTractrix).follow(), Follow::ExactTractrix);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Follow {
    /// The paper's rule: the follower moves to the clear point of its sphere of reach nearest
    /// its old position (the discrete tractrix in free space, first-order accurate in the
    /// step).
    #[default]
    Projection,
    /// The follower's target is the end point of the analytic tractrix of its anchor's
    /// straight motion over the step ([`tractrix_end`]); the link step then projects that
    /// target as it would the old position. Exact in free space for the first link (the head
    /// moves straight between path samples); for the others it assumes each anchor moves
    /// straight over a step, which joints do not do exactly.
    ExactTractrix,
}

/// The follower's position after its anchor moves in a straight line from `anchor_from` to
/// `anchor_to`, when it started at `follower` (the link length is `|follower - anchor_from|`).
///
/// Fails with [`Error::NonFinite`] for a non-finite coordinate and
/// [`Error::InvalidLinkLength`] when the follower coincides with the anchor.
///
/// ```
/// # use hypersnake2d::{Point, kinematics::tractrix_end};
/// // The classical tractrix: anchor dragged along +x from the origin, follower at (0, 1).
/// let s: f64 = 2.0;
/// let end = tractrix_end(&Point::origin(), &Point::new(s, 0.0), &Point::new(0.0, 1.0)).unwrap();
/// // The follower is at (s - tanh s, sech s) when the anchor has gone s.
/// assert!((end.y - 1.0 / s.cosh()).abs() < 1e-12);
/// assert!((end.x - (s - s.tanh())).abs() < 1e-12);
/// assert!(((end - Point::new(s, 0.0)).norm() - 1.0).abs() < 1e-12);
/// ```
pub fn tractrix_end(
    anchor_from: &Point,
    anchor_to: &Point,
    follower: &Point,
) -> Result<Point, Error> {
    for (field, point) in [
        ("anchor_from", anchor_from),
        ("anchor_to", anchor_to),
        ("follower", follower),
    ] {
        if let Some(value) = point.coords.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                field,
                index: 0,
                value: *value,
            });
        }
    }
    let length = (follower - anchor_from).norm();
    if !(length > 0.0 && length.is_finite()) {
        return Err(Error::InvalidLinkLength {
            link: 0,
            value: length,
        });
    }
    Ok(tractrix_end_unchecked(anchor_from, anchor_to, follower))
}

/// [`tractrix_end`] for finite points with the follower off the anchor.
pub(crate) fn tractrix_end_unchecked(
    anchor_from: &Point,
    anchor_to: &Point,
    follower: &Point,
) -> Point {
    let motion = anchor_to - anchor_from;
    let s = motion.norm();
    let link = anchor_from - follower;
    let length = link.norm();
    if s == 0.0 || length == 0.0 {
        return *follower;
    }
    let e = motion / s;
    let u = link / length;
    let cos0 = u.dot(&e);
    let perp = u - e * cos0;
    let sin0 = perp.norm();
    if sin0 == 0.0 {
        // On the line of motion: both ends are fixed points of the tractrix.
        return anchor_to - u * length;
    }
    let w = perp / sin0;
    // tan(theta/2) = sin/(1 + cos) = (1 - cos)/sin: the second form keeps its digits near pi.
    let half0 = if cos0 >= 0.0 {
        sin0 / (1.0 + cos0)
    } else {
        (1.0 - cos0) / sin0
    };
    let decay = (-s / length).exp();
    // t = tan(theta_1 / 2). Above 1 (near pi) the half-angle is written through its cotangent
    // k = 1/t < 1, so that neither square overflows: a follower behind a long move (t tiny
    // from a large tangent, k = 1/t beyond 1e154) once gave NaN. `inf * 0` (a follower a
    // subnormal off the line of a move that decays completely) is the decay's: t = 0.
    let t = half0 * decay;
    let t = if t.is_nan() { 0.0 } else { t };
    let (cos1, sin1) = if t <= 1.0 {
        let d = 1.0 + t * t;
        ((1.0 - t * t) / d, 2.0 * t / d)
    } else {
        let k = 1.0 / t;
        let d = 1.0 + k * k;
        ((k * k - 1.0) / d, 2.0 * k / d)
    };
    anchor_to - (e * cos1 + w * sin1) * length
}
