//! The points within a radius of a segment (a stadium in 2D).

use super::axis::{radial, rotation_onto_y, AxisSpec};
use super::checks::{check_point, check_positive, invalid};
use super::shape::{AnyShape, Shape};
use super::{Obstacle, ObstacleKind, ShapeSpec};
use crate::error::Error;
use crate::math::parry::shape::{Capsule, Shape as _, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Vector};

impl Obstacle {
    /// The points within `radius` of the segment from `start` to `end` (a stadium in 2D).
    /// `start == end` gives a ball.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point};
    /// let rod = Obstacle::capsule(Point::new(0.0, 0.0), Point::new(4.0, 0.0), 0.5).unwrap();
    /// assert!(rod.contains(&Point::new(4.4, 0.0)));
    /// assert!((rod.gauge(&Point::new(2.0, 1.0)) - 2.0).abs() < 1e-12);
    /// ```
    pub fn capsule(start: Point, end: Point, radius: Real) -> Result<Self, Error> {
        check_point(&start, "start")?;
        check_point(&end, "end")?;
        check_positive(radius, "radius")?;
        let axis = end - start;
        let half_height = 0.5 * axis.norm();
        if !half_height.is_finite() {
            return Err(invalid("end", half_height, "a finite distance from start"));
        }
        let pose = Isometry::from_parts(
            nalgebra::center(&start, &end).coords.into(),
            rotation_onto_y(&axis),
        );
        Ok(Self::from_shape(
            pose,
            AnyShape::Capsule(Capsule::new_y(half_height, radius)),
            radius,
            ShapeSpec::Capsule(AxisSpec { start, end, radius }),
        ))
    }
}

/// The Minkowski gauge of a capsule of half-height `h` (along y) and radius `r` about its
/// centre: the smallest `t` with `dist(x, [-t h, t h] e_y) <= t r`. On the cylindrical part
/// `t = rho / r`; on a cap the root of `(h^2 - r^2) t^2 - 2 |y| h t + |x|^2 = 0` below
/// `|y| / h`, in the cancellation-free form. The gradient is `g n / (n . x)` with `n` the unit
/// normal of the scaled capsule at `x` (Euler's relation for a degree-one function).
#[inline]
fn capsule_gauge(local: &Vector, half_height: Real, radius: Real) -> (Real, Vector) {
    let (distance, away) = radial(local);
    let cylindrical = distance / radius;
    let along = local.y.abs();
    if along <= cylindrical * half_height {
        return (cylindrical, away / radius);
    }
    let a = half_height * half_height - radius * radius;
    let b = along * half_height;
    let c = local.norm_squared();
    let discriminant = b * b - a * c;
    if !(c.is_finite() && discriminant.is_finite()) {
        return far_capsule_gauge(local, half_height, radius);
    }
    let gauge = c / (b + discriminant.max(0.0).sqrt());
    let mut cap_centre = Vector::zeros();
    cap_centre.y = (gauge * half_height).copysign(local.y);
    let offset = local - cap_centre;
    let norm = offset.norm();
    if norm == 0.0 || gauge == 0.0 {
        return (gauge, Vector::zeros());
    }
    let normal = offset / norm;
    let projection = normal.dot(local);
    if projection > 0.0 {
        (gauge, normal * (gauge / projection))
    } else {
        (gauge, Vector::zeros())
    }
}

/// [`capsule_gauge`] where `|x|^2 (r^2 - h^2)` overflows (far from the capsule, or a huge
/// capsule), which would give NaN or 0: the same root with the point scaled by its largest
/// coordinate `u` and the capsule by its size `s`, `t = (u / s) tau` with `tau` the root of
/// `(h'^2 - r'^2) tau^2 - 2 |y'| h' tau + |x'|^2 = 0` (`x' = x / u`, `h' = h / s`, `r' = r / s`).
#[cold]
fn far_capsule_gauge(local: &Vector, half_height: Real, radius: Real) -> (Real, Vector) {
    let u = local.amax();
    let size = half_height.max(radius);
    if !(u.is_finite() && u > 0.0 && size > 0.0) {
        return (Real::INFINITY, Vector::zeros());
    }
    let (x, h, r) = (local / u, half_height / size, radius / size);
    let (b, c) = (x.y.abs() * h, x.norm_squared());
    let tau = c / (b + (b * b - (h * h - r * r) * c).max(0.0).sqrt());
    let gauge = (u / size) * tau;
    let mut cap_centre = Vector::zeros();
    cap_centre.y = (tau * h).copysign(x.y);
    let offset = x - cap_centre;
    let norm = offset.norm();
    let projection = if norm > 0.0 {
        offset.dot(&x) / norm
    } else {
        0.0
    };
    if projection > 0.0 && tau > 0.0 {
        (gauge, offset / norm * (tau / (size * projection)))
    } else {
        (gauge, Vector::zeros())
    }
}

impl Shape for Capsule {
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Capsule
    }

    fn aabb(&self, pose: &Isometry) -> Aabb {
        self.compute_aabb(pose)
    }

    #[inline]
    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        capsule_gauge(local, self.half_height(), self.radius)
    }

    #[inline]
    fn support_point(&self, direction: &Vector) -> Point {
        self.local_support_point(direction)
    }

    fn same_as(&self, other: &AnyShape) -> bool {
        matches!(other, AnyShape::Capsule(other)
            if other.segment.a == self.segment.a
                && other.segment.b == self.segment.b
                && other.radius == self.radius)
    }
}
