//! 3D: the certificate that no clear direction lies nearer the free direction than an answer.
//!
//! An answer at angle `theta*` from the free direction `d` is the nearest clear direction when
//! the cap of directions within `theta* - tolerance` of `d` is blocked throughout. The cap is
//! covered by patches in polar coordinates about `d`, `theta` in `[theta_a, theta_b]` and `psi`
//! in `[psi_a, psi_b]`, whose outer edges follow the cap's rim exactly. A patch is certified
//! blocked by one constraint from its four corners alone:
//!
//! - the paper's rule: the gauge `g_j` is convex, so on the bilinear interpolant of the corner
//!   points (a convex combination of them) it is at most the largest corner value; the patch
//!   point differs from its interpolant by `e = alpha l u + beta l sin(theta) w` with
//!   `alpha <= dtheta^2 / 8`, `beta <= dpsi^2 / 8`, `u` a mean radial and `w` a mean horizontal
//!   direction of the patch (the Peano kernel of linear interpolation is positive), and
//!   `g(x + e) <= g(x) + G(e)` with `G` the obstacle's norm. So `g < 1` on the whole patch when
//!   `max g(corner) + l/8 (dtheta^2 G(u) + sin(theta) dpsi^2 G(w)) < 1`; `G(u)` and `G(w)` are
//!   bounded from the patch's central directions and the obstacle's inradius;
//! - an obstacle that is not convex (a mesh): its stand-in gauge is `1/inradius`-Lipschitz, so
//!   the largest corner value plus the distance to the nearest corner over the inradius; where
//!   that first-order bound does not do (next to a contact), the hull of the corners kept
//!   further than the bulge from the mesh's surface (GJK against the facets near it; in the
//!   whole-body rule, one facet within reach of the corners pulled in along their segments);
//! - a joint limit: `u . axis` is linear, so the same bulge bound with `G = 1`.
//!
//! A patch that no single constraint covers is split (the rim band thin, as the contact is
//! there); a corner that is clear of every constraint is a clear direction nearer than the
//! answer, handed back to the search to start from. Patches smaller than `FLOOR` (radians) are
//! taken as blocked: only where two obstacle surfaces meet within that can a certificate need
//! them, and no clear pocket narrower than that is looked for.

use super::arc::Arc;
use super::mesh_patch::mesh_holds_patch;
use super::one_cover::{DirectionCap, OneCover};
use crate::math::{Point, Real, Vector};
use crate::obstacle::Obstacle;
use std::collections::HashMap;

/// Gauges within this of 1 count as on the surface (clear), as in the walks.
pub(super) const CLEAR_MARGIN: Real = 1e-12;

/// Patches narrower than this (radians, both ways) are taken as blocked.
pub(super) const FLOOR: Real = 1e-9;

/// Where the rim band of a rim patch is split off when the corner values do not say: that
/// share of the patch's `theta` width lies inside. The contact is on the rim; the inner part
/// is deeper and certifies at once.
const RIM_SPLIT: Real = 0.93;

/// How much of the margin a part split off next to a corner may spend on its bulge.
const MARGIN_SHARE: Real = 0.6;

/// A patch is split both ways when neither bulge term exceeds the other this many times.
const BOTH_WAYS: Real = 4.0;

/// `a < b`, false where either is NaN (a margin or bulge that is not a number never certifies
/// or steers a split).
#[inline]
fn below(a: Real, b: Real) -> bool {
    a < b
}

/// The split of a patch in `theta`, as the share of its width that goes to the inner part:
/// a rim patch whose rim corners are much shallower than its inner ones has the rim band
/// split off as wide as the rim corners' margin allows (the bulge grows as the square of the
/// width); otherwise the middle, or `RIM_SPLIT` at the rim.
fn theta_share(patch: &Patch, advice: &SplitAdvice, angle: Real, budget: Real) -> Real {
    if patch.outer.theta != angle {
        return 0.5;
    }
    let Some([inner_left, inner_right, outer_left, outer_right]) = advice.values else {
        return RIM_SPLIT;
    };
    let outer = -(outer_left.max(outer_right));
    let inner = -(inner_left.max(inner_right));
    if !below(outer, 0.25 * inner) || !below(0.0, advice.radial) {
        return RIM_SPLIT;
    }
    let room = if budget < 1.0 {
        budget * MARGIN_SHARE * outer
    } else {
        MARGIN_SHARE * outer - advice.horizontal
    };
    if !below(0.0, room) {
        return RIM_SPLIT;
    }
    // The radial term scales as the square of the width.
    let width = (room / advice.radial).sqrt();
    (1.0 - width).clamp(0.5, 1.0 - 1.0 / 64.0)
}

/// The split of a patch in `psi`, as the share of its width that goes to the left part; None
/// to split at the answer's azimuth (a rim patch that holds the contact: it becomes a corner,
/// whose neighbours are then split off as wide as its margin allows). A patch with one much
/// shallower side has that side's part split off as wide as its margin allows; otherwise the
/// middle.
fn psi_share(
    patch: &Patch,
    advice: &SplitAdvice,
    angle: Real,
    contact: Real,
    budget: Real,
) -> Option<Real> {
    let at_rim = patch.outer.theta == angle;
    if at_rim && patch.left.psi < contact && contact < patch.right.psi {
        return None;
    }
    let Some([inner_left, inner_right, outer_left, outer_right]) = advice.values else {
        return Some(0.5);
    };
    let left = -(inner_left.max(outer_left));
    let right = -(inner_right.max(outer_right));
    if !below(0.0, advice.horizontal) {
        return Some(0.5);
    }
    let part = |margin: Real| {
        let room = if budget < 1.0 {
            budget * MARGIN_SHARE * margin
        } else {
            MARGIN_SHARE * margin - advice.radial
        };
        (room > 0.0).then(|| (room / advice.horizontal).sqrt().clamp(1.0 / 64.0, 0.5))
    };
    if left < 0.25 * right {
        Some(part(left).unwrap_or(0.5))
    } else if right < 0.25 * left {
        Some(1.0 - part(right).unwrap_or(0.5))
    } else {
        Some(0.5)
    }
}

/// Initial sectors of the cap (in `psi`).
const SECTORS: usize = 4;

/// Directions about the free direction: `u(theta, psi) = cos(theta) d + sin(theta) (cos(psi)
/// first + sin(psi) second)`, points `anchor + length u`.
#[derive(Clone, Copy, Debug)]
pub(super) struct PolarFrame {
    pub(super) anchor: Point,
    pub(super) length: Real,
    pub(super) axis: Vector,
    pub(super) first: Vector,
    pub(super) second: Vector,
}

impl PolarFrame {
    /// A frame about the unit direction `axis`.
    pub(super) fn new(anchor: Point, length: Real, axis: Vector) -> Self {
        let least = axis.iamin();
        let first = axis.cross(&Vector::ith(least, 1.0)).normalize();
        let second = axis.cross(&first);
        Self {
            anchor,
            length,
            axis,
            first,
            second,
        }
    }

    /// The horizontal unit direction at azimuth `psi`.
    #[inline]
    pub(super) fn horizontal(&self, psi: Real) -> Vector {
        let (sin, cos) = psi.sin_cos();
        self.first * cos + self.second * sin
    }

    /// The arc from the axis towards azimuth `psi`.
    #[inline]
    pub(super) fn arc(&self, psi: Real) -> Arc {
        Arc::new(self.anchor, self.length, self.axis, self.horizontal(psi))
    }

    /// The derivative of [`horizontal`](Self::horizontal) in `psi`: the way the arc at `psi`
    /// turns as `psi` grows.
    #[inline]
    pub(super) fn turn(&self, psi: Real) -> Vector {
        let (sin, cos) = psi.sin_cos();
        self.second * cos - self.first * sin
    }

    /// The azimuth of a direction (0 for the axis itself).
    pub(super) fn azimuth(&self, direction: &Vector) -> Real {
        let (x, y) = (direction.dot(&self.first), direction.dot(&self.second));
        if x == 0.0 && y == 0.0 {
            0.0
        } else {
            y.atan2(x)
        }
    }

    /// The angle of a unit direction from the axis.
    pub(super) fn polar_angle(&self, direction: &Vector) -> Real {
        let along = direction.dot(&self.axis);
        let across = (direction - self.axis * along).norm();
        across.atan2(along)
    }
}

/// An edge value of a patch: an angle with what the corners there need of it, so that new
/// corners cost no trigonometry (a split in `psi` is at the bisector of its horizontals).
#[derive(Clone, Copy, Debug)]
struct Polar {
    theta: Real,
    sin: Real,
    cos: Real,
}

#[derive(Clone, Copy, Debug)]
struct Azimuth {
    psi: Real,
    horizontal: Vector,
}

/// A patch: `theta` from `inner` to `outer`, `psi` from `left` to `right`, and the corners'
/// indices in the certificate's table (inner-left, inner-right, outer-left, outer-right).
#[derive(Clone, Copy, Debug)]
pub(super) struct Patch {
    inner: Polar,
    outer: Polar,
    left: Azimuth,
    right: Azimuth,
    corners: [u32; 4],
    /// The constraint to try first: the one that covered the parent or came nearest.
    hint: u32,
}

/// The bulge of a patch beyond the bilinear interpolant of its corners, independent of the
/// constraint: `e = alpha l u + beta l s w` (module docs).
#[derive(Clone, Copy, Debug)]
pub(super) struct PatchShape {
    /// The link length.
    pub(super) length: Real,
    /// `l dtheta^2 / 8`, the radial term's length.
    pub(super) radial: Real,
    /// `l max sin(theta) dpsi^2 / 8`, the horizontal term's length.
    pub(super) horizontal: Real,
    /// The patch's central horizontal direction.
    centre_horizontal: Vector,
    /// How far (length) any patch point lies from its nearest corner, at most.
    pub(super) to_corner: Real,
    /// The corner points (inner-left, inner-right, outer-left, outer-right).
    pub(super) corners: [Point; 4],
    axis: Vector,
    inner: Polar,
    outer: Polar,
    half_psi: Real,
}

impl PatchShape {
    fn of(frame: &PolarFrame, patch: &Patch, corners: [Point; 4]) -> Self {
        use std::f64::consts::FRAC_PI_2;
        let (inner, outer) = (patch.inner, patch.outer);
        let d_theta = outer.theta - inner.theta;
        let d_psi = patch.right.psi - patch.left.psi;
        let edge_sine = inner.sin.max(outer.sin);
        let largest_sine = if inner.theta <= FRAC_PI_2 && outer.theta >= FRAC_PI_2 {
            1.0
        } else {
            edge_sine
        };
        // The bisectors: psi's of the two horizontals, theta's of the two edge directions there.
        let centre_horizontal = (patch.left.horizontal + patch.right.horizontal).normalize();
        let length = frame.length;
        let across = largest_sine * d_psi;
        Self {
            length,
            radial: length * d_theta * d_theta / 8.0,
            // Only the edges' sines enter the horizontal term (the interpolation in psi is at
            // the two theta edges).
            horizontal: length * edge_sine * d_psi * d_psi / 8.0,
            centre_horizontal,
            to_corner: 0.5 * length * (d_theta * d_theta + across * across).sqrt(),
            corners,
            axis: frame.axis,
            inner,
            outer,
            half_psi: 0.5 * d_psi,
        }
    }

    /// The direction where the great circles tangent to the patch's bulging `theta` edge at
    /// its two corners meet: the patch lies in the geodesic hull of its corners and this
    /// point. The outer edge bulges out of the hull while the patch lies within a hemisphere
    /// of the axis, the inner edge beyond it; None when the patch spans the equator (neither
    /// edge bulges out).
    pub(super) fn apex(&self) -> Option<Vector> {
        use std::f64::consts::FRAC_PI_2;
        // tan(apex) = tan(edge) / cos(half the psi width), about the axis or its opposite.
        let stretch = 1.0 / self.half_psi.cos();
        let (sin, cos) = if self.outer.theta < FRAC_PI_2 {
            (self.outer.sin * stretch, self.outer.cos)
        } else if self.inner.theta > FRAC_PI_2 {
            (self.inner.sin * stretch, self.inner.cos)
        } else {
            return None;
        };
        Some((self.axis * cos + self.centre_horizontal * sin).normalize())
    }
}

/// What a rule says of a patch.
pub(super) enum Cover {
    /// A constraint blocks the whole patch.
    Covered,
    /// No constraint covers it (as far as these bounds tell): split it.
    Split(SplitAdvice),
}

/// How to split a patch that no constraint covered.
#[derive(Clone, Copy, Debug)]
pub(super) struct SplitAdvice {
    /// The `theta` way (else the `psi` way).
    theta_first: bool,
    /// The constraint that came nearest to covering, to try first in the parts.
    nearest: u32,
    /// Its corner values (inner-left, inner-right, outer-left, outer-right; all below zero),
    /// and its radial and horizontal bulge terms, when one constraint held every corner.
    values: Option<[Real; 4]>,
    radial: Real,
    horizontal: Real,
}

/// A clearance rule as the certificate sees it: constraint values at corners (cached by the
/// certificate) and whether one constraint covers a patch from its corner values.
pub(super) trait CapRule {
    /// How many constraints (indices `0..count`).
    fn constraint_count(&self) -> usize;
    /// The constraint that stands for obstacle `obstacle` (an index into the scene), to try
    /// first.
    fn constraint_of(&self, obstacle: u32) -> u32;
    /// The obstacle (an index into the scene, or the joint limit's) constraint `k` stands for.
    fn obstacle_of(&self, k: u32) -> u32;
    /// Whether constraint `k` can block the point at all (a cheap test: false means clear of
    /// it there).
    fn may_block(&self, k: u32, point: &Point) -> bool;
    /// Constraint `k`'s value at a corner: below `-CLEAR_MARGIN` blocked, else clear of it
    /// (joints: `g - 1`).
    fn value(&self, k: u32, direction: &Vector, point: &Point) -> Real;
    /// Whether constraint `k`, whose corner values are all blocked and at most `worst`, blocks
    /// the whole patch; otherwise the two bulge terms' shares of the shortfall (radial,
    /// horizontal), to choose the split.
    fn covers(&self, k: u32, shape: &PatchShape, worst: Real) -> Result<(), (Real, Real)>;
    /// How much nearer than the answer a clear direction may lie unseen (radians): the cap
    /// certified is the answer's angle less this.
    fn cap_tolerance(&self) -> Real;
    /// What constraint `k`'s blocked set offers [`certify_by_one`](super::one_cover::certify_by_one):
    /// see [`OneCover`].
    fn one_cover(&self, k: u32) -> OneCover;
    /// For [`OneCover::ConeAndHull`]: below `-CLEAR_MARGIN` where `point` (any point, not
    /// only on the sphere of reach) lies inside the constraint's obstacle.
    fn hull_value(&self, k: u32, point: &Point) -> Real;
    /// Constraint `k`'s blocked directions from `anchor` (links of `length`), where they form a
    /// spherical cap exactly (a ball obstacle); None otherwise.
    fn blocked_cap(&self, _k: u32, _anchor: &Point, _length: Real) -> Option<DirectionCap> {
        None
    }
}

/// How a certificate ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum CapVerdict {
    /// Every direction within the angle is blocked.
    Blocked,
    /// This direction, within the angle, is clear of every constraint.
    ClearAt(Vector),
    /// The patch budget ran out.
    Exhausted,
}

/// A corner of the table: its direction and point, and whether some constraint is known to
/// block it.
#[derive(Clone, Copy, Debug)]
struct Corner {
    direction: Vector,
    point: Point,
    blocked: bool,
}

/// A cheap hash of a corner's two angles (the default hasher cost as much as a gauge).
#[derive(Clone, Copy, Debug, Default)]
struct AngleHasher(u64);

impl std::hash::Hasher for AngleHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &byte in bytes {
            self.write_u64(byte as u64);
        }
    }

    fn write_u64(&mut self, value: u64) {
        self.0 = (self.0.rotate_left(29) ^ value).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

type AngleMap = HashMap<(u64, u64), u32, std::hash::BuildHasherDefault<AngleHasher>>;

/// Reusable storage of a certificate (so that one allocates nothing once grown).
#[derive(Clone, Debug, Default)]
pub(crate) struct CapScratch {
    corners: Vec<Corner>,
    values: Vec<Real>,
    index: AngleMap,
    stack: Vec<Patch>,
    pub(super) tangents: Vec<(Real, Real)>,
    /// Patches judged in the last certificate (for the benches' counters and tests).
    pub(crate) patches: usize,
    /// Constraint values worked out in the last certificate.
    pub(crate) evaluations: usize,
}

impl CapScratch {
    /// Storage for certificates of a few hundred patches, so that steps allocate nothing once
    /// a solver is made (a larger certificate grows it once).
    pub(crate) fn reserved() -> Self {
        Self {
            corners: Vec::with_capacity(512),
            values: Vec::with_capacity(2048),
            index: AngleMap::with_capacity_and_hasher(512, Default::default()),
            stack: Vec::with_capacity(128),
            tangents: Vec::with_capacity(128),
            patches: 0,
            evaluations: 0,
        }
    }

    fn corner(
        &mut self,
        frame: &PolarFrame,
        constraints: usize,
        polar: Polar,
        azimuth: &Azimuth,
    ) -> u32 {
        // The axis itself is one corner whatever psi says.
        let key = if polar.theta == 0.0 {
            (0, 0)
        } else {
            (polar.theta.to_bits(), azimuth.psi.to_bits())
        };
        if let Some(&index) = self.index.get(&key) {
            return index;
        }
        let direction = frame.axis * polar.cos + azimuth.horizontal * polar.sin;
        let index = self.corners.len() as u32;
        self.corners.push(Corner {
            direction,
            point: frame.anchor + direction * frame.length,
            blocked: false,
        });
        self.values
            .extend(std::iter::repeat_n(Real::NAN, constraints));
        self.index.insert(key, index);
        index
    }

    fn value(&mut self, rule: &impl CapRule, constraints: usize, corner: u32, k: u32) -> Real {
        let slot = corner as usize * constraints + k as usize;
        let cached = self.values[slot];
        if !cached.is_nan() {
            return cached;
        }
        let Corner {
            direction, point, ..
        } = self.corners[corner as usize];
        let value = if rule.may_block(k, &point) {
            self.evaluations += 1;
            rule.value(k, &direction, &point)
        } else {
            Real::INFINITY
        };
        self.values[slot] = value;
        if value < -CLEAR_MARGIN {
            self.corners[corner as usize].blocked = true;
        }
        value
    }
}

fn polar(theta: Real) -> Polar {
    let (sin, cos) = theta.sin_cos();
    Polar { theta, sin, cos }
}

/// Certifies that every direction within `angle` of the frame's axis is blocked, with at most
/// `budget` patches; `hint` is the constraint to try first (the answer's), `start_psi` the
/// answer's azimuth.
pub(super) fn certify_cap(
    rule: &impl CapRule,
    frame: &PolarFrame,
    angle: Real,
    start_psi: Real,
    hint: u32,
    budget: usize,
    scratch: &mut CapScratch,
) -> CapVerdict {
    let constraints = rule.constraint_count();
    scratch.corners.clear();
    scratch.values.clear();
    scratch.index.clear();
    scratch.stack.clear();
    scratch.patches = 0;
    scratch.evaluations = 0;
    if angle <= 0.0 {
        return CapVerdict::Blocked;
    }
    if constraints == 0 {
        return CapVerdict::ClearAt(frame.axis);
    }
    let angle = angle.min(std::f64::consts::PI);
    let sector = std::f64::consts::TAU / SECTORS as Real;
    // The answer's contact is the rim's hardest spot: a corner there would need every patch
    // about it to shrink to the margin of the cap's tolerance. A third of the way into a
    // sector, no bisection of it ever lands there.
    let first_psi = start_psi - sector / 3.0;
    let azimuths: [Azimuth; SECTORS + 1] = std::array::from_fn(|k| {
        let psi = first_psi + sector * k as Real;
        Azimuth {
            psi,
            horizontal: frame.horizontal(psi),
        }
    });
    let (axis, rim) = (polar(0.0), polar(angle));
    let axis_corner = scratch.corner(frame, constraints, axis, &azimuths[0]);
    let mut rim_corners = [0u32; SECTORS + 1];
    for k in 0..SECTORS {
        rim_corners[k] = scratch.corner(frame, constraints, rim, &azimuths[k]);
    }
    rim_corners[SECTORS] = rim_corners[0];
    for k in 0..SECTORS {
        scratch.stack.push(Patch {
            inner: axis,
            outer: rim,
            left: azimuths[k],
            right: azimuths[k + 1],
            corners: [axis_corner, axis_corner, rim_corners[k], rim_corners[k + 1]],
            hint,
        });
    }
    while let Some(patch) = scratch.stack.pop() {
        scratch.patches += 1;
        if scratch.patches > budget {
            return CapVerdict::Exhausted;
        }
        let points = patch
            .corners
            .map(|corner| scratch.corners[corner as usize].point);
        let shape = PatchShape::of(frame, &patch, points);
        let (cover, clear_corner) = judge(rule, constraints, &patch, &shape, scratch);
        if let Some(corner) = clear_corner {
            return CapVerdict::ClearAt(scratch.corners[corner as usize].direction);
        }
        let advice = match cover {
            Cover::Covered => continue,
            Cover::Split(advice) => advice,
        };
        let narrow_theta = patch.outer.theta - patch.inner.theta <= FLOOR;
        let narrow_psi =
            (patch.right.psi - patch.left.psi) * patch.inner.sin.max(patch.outer.sin) <= FLOOR;
        if narrow_theta && narrow_psi {
            continue;
        }
        // Both ways when neither bulge term dominates: near a contact the patches that
        // certify are about as wide as they are deep.
        let both = !narrow_theta
            && !narrow_psi
            && advice.values.is_some()
            && advice.radial < BOTH_WAYS * advice.horizontal
            && advice.horizontal < BOTH_WAYS * advice.radial;
        let split_theta = both || (advice.theta_first && !narrow_theta) || narrow_psi;
        let split_psi = both || !split_theta;
        let budget = if both { 0.5 } else { 1.0 };
        let middle_polar = split_theta.then(|| {
            let share = theta_share(&patch, &advice, angle, budget);
            polar(patch.inner.theta + share * (patch.outer.theta - patch.inner.theta))
        });
        let middle_azimuth =
            split_psi.then(
                || match psi_share(&patch, &advice, angle, start_psi, budget) {
                    None => Azimuth {
                        psi: start_psi,
                        horizontal: frame.horizontal(start_psi),
                    },
                    Some(0.5) => Azimuth {
                        psi: 0.5 * (patch.left.psi + patch.right.psi),
                        horizontal: (patch.left.horizontal + patch.right.horizontal).normalize(),
                    },
                    Some(share) => {
                        let psi = patch.left.psi + share * (patch.right.psi - patch.left.psi);
                        Azimuth {
                            psi,
                            horizontal: frame.horizontal(psi),
                        }
                    }
                },
            );
        let parts = split_patch(
            frame,
            constraints,
            &patch,
            middle_polar,
            middle_azimuth,
            scratch,
        );
        for part in parts.into_iter().flatten() {
            scratch.stack.push(Patch {
                hint: advice.nearest,
                ..part
            });
        }
    }
    CapVerdict::Blocked
}

/// The parts of `patch` split at `theta` and (or) at `psi`: two or four.
fn split_patch(
    frame: &PolarFrame,
    constraints: usize,
    patch: &Patch,
    theta: Option<Polar>,
    psi: Option<Azimuth>,
    scratch: &mut CapScratch,
) -> [Option<Patch>; 4] {
    let [inner_left, inner_right, outer_left, outer_right] = patch.corners;
    let mut corner = |polar: Polar, azimuth: &Azimuth, fallback: u32| {
        if polar.theta == 0.0 {
            fallback
        } else {
            scratch.corner(frame, constraints, polar, azimuth)
        }
    };
    match (theta, psi) {
        (Some(middle), None) => {
            let middle_left = corner(middle, &patch.left, inner_left);
            let middle_right = corner(middle, &patch.right, inner_right);
            [
                Some(Patch {
                    outer: middle,
                    corners: [inner_left, inner_right, middle_left, middle_right],
                    ..*patch
                }),
                Some(Patch {
                    inner: middle,
                    corners: [middle_left, middle_right, outer_left, outer_right],
                    ..*patch
                }),
                None,
                None,
            ]
        }
        (None, Some(middle)) => {
            let inner_middle = corner(patch.inner, &middle, inner_left);
            let outer_middle = corner(patch.outer, &middle, outer_left);
            [
                Some(Patch {
                    right: middle,
                    corners: [inner_left, inner_middle, outer_left, outer_middle],
                    ..*patch
                }),
                Some(Patch {
                    left: middle,
                    corners: [inner_middle, inner_right, outer_middle, outer_right],
                    ..*patch
                }),
                None,
                None,
            ]
        }
        (Some(middle), Some(across)) => {
            let middle_left = corner(middle, &patch.left, inner_left);
            let middle_right = corner(middle, &patch.right, inner_right);
            let inner_middle = corner(patch.inner, &across, inner_left);
            let outer_middle = corner(patch.outer, &across, outer_left);
            let centre = corner(middle, &across, inner_left);
            [
                Some(Patch {
                    outer: middle,
                    right: across,
                    corners: [inner_left, inner_middle, middle_left, centre],
                    ..*patch
                }),
                Some(Patch {
                    outer: middle,
                    left: across,
                    corners: [inner_middle, inner_right, centre, middle_right],
                    ..*patch
                }),
                Some(Patch {
                    inner: middle,
                    right: across,
                    corners: [middle_left, centre, outer_left, outer_middle],
                    ..*patch
                }),
                Some(Patch {
                    inner: middle,
                    left: across,
                    corners: [centre, middle_right, outer_middle, outer_right],
                    ..*patch
                }),
            ]
        }
        (None, None) => [None; 4],
    }
}

/// One patch: covered by a constraint, or the split advice; and a corner clear of every
/// constraint, if one is.
fn judge(
    rule: &impl CapRule,
    constraints: usize,
    patch: &Patch,
    shape: &PatchShape,
    scratch: &mut CapScratch,
) -> (Cover, Option<u32>) {
    let mut nearest: Option<(Real, u32, Real, Real, [Real; 4])> = None;
    let order = std::iter::once(patch.hint)
        .chain((0..constraints as u32).filter(|&k| k != patch.hint))
        .filter(|&k| (k as usize) < constraints);
    for k in order {
        let mut worst = Real::NEG_INFINITY;
        let mut inside = true;
        let mut values = [0.0; 4];
        for (slot, &corner) in values.iter_mut().zip(&patch.corners) {
            let value = scratch.value(rule, constraints, corner, k);
            *slot = value;
            worst = worst.max(value);
            if value >= -CLEAR_MARGIN {
                inside = false;
                break;
            }
        }
        if !inside {
            continue;
        }
        match rule.covers(k, shape, worst) {
            Ok(()) => return (Cover::Covered, None),
            Err((radial, horizontal)) => {
                let shortfall = radial + horizontal + worst;
                if nearest.is_none_or(|n| shortfall < n.0) {
                    nearest = Some((shortfall, k, radial, horizontal, values));
                }
            }
        }
    }
    // Not covered: a corner clear of everything is a nearer clear direction.
    for &corner in &patch.corners {
        if scratch.corners[corner as usize].blocked {
            continue;
        }
        let clear = (0..constraints as u32)
            .all(|k| scratch.value(rule, constraints, corner, k) >= -CLEAR_MARGIN);
        if clear {
            return (Cover::Covered, Some(corner));
        }
    }
    let advice = match nearest {
        Some((_, k, radial, horizontal, values)) => SplitAdvice {
            theta_first: radial >= horizontal,
            nearest: k,
            values: Some(values),
            radial,
            horizontal,
        },
        None => {
            // Corners in different constraints: split the longer side.
            let d_theta = patch.outer.theta - patch.inner.theta;
            let d_psi = (patch.right.psi - patch.left.psi) * patch.inner.sin.max(patch.outer.sin);
            SplitAdvice {
                theta_first: d_theta >= d_psi,
                nearest: patch.hint,
                values: None,
                radial: 0.0,
                horizontal: 0.0,
            }
        }
    };
    (Cover::Split(advice), None)
}

/// Whether `obstacle`, whose gauge at the patch's corners is at most `1 + worst < 1`, keeps
/// the whole patch inside (the paper's rule, module docs); otherwise the radial and horizontal
/// bulge terms (in gauge units), to choose the split.
#[inline]
pub(super) fn joint_cover(
    obstacle: &Obstacle,
    shape: &PatchShape,
    worst: Real,
) -> Result<(), (Real, Real)> {
    let (radial, horizontal) = if obstacle.is_convex() {
        let lipschitz = 1.0 / obstacle.inradius();
        let radial_gauge = lipschitz;
        let horizontal_gauge = lipschitz;
        (
            shape.radial * radial_gauge,
            shape.horizontal * horizontal_gauge,
        )
    } else {
        // A mesh's stand-in gauge is only Lipschitz: the nearest corner's value bounds it.
        let reach = shape.to_corner / obstacle.inradius();
        if worst + reach >= -CLEAR_MARGIN && mesh_holds_patch(obstacle, shape) {
            return Ok(());
        }
        let share = shape.radial / (shape.radial + shape.horizontal).max(Real::MIN_POSITIVE);
        (reach * share, reach * (1.0 - share))
    };
    if worst + radial + horizontal < -CLEAR_MARGIN {
        Ok(())
    } else {
        Err((radial, horizontal))
    }
}
