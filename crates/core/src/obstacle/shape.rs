//! What the link step asks of a shape ([`Shape`]), the frame an obstacle puts it in
//! ([`Frame`]), and every shape behind one enum ([`AnyShape`], dispatched by `dispatch!`).
//!
//! A shape answers in its obstacle's frame (centred on the obstacle's centre, unrotated); the
//! queries that take a world point or direction are handed the [`Frame`] too, so that a shape
//! with its own pose (the superquadric) can answer in the world frame directly.

use super::ObstacleKind;
use crate::math::{Aabb, Isometry, Point, Real, Vector, DIM};
use nalgebra::SMatrix;

/// The frame of an obstacle and the one length every stand-in gauge needs: what its shape's
/// queries read beside the shape itself.
#[derive(Clone, Debug)]
pub(crate) struct Frame {
    pub(super) pose: Isometry,
    pub(super) rotation_matrix: SMatrix<Real, DIM, DIM>,
    pub(super) inradius: Real,
}

impl Frame {
    pub(super) fn new(pose: Isometry, inradius: Real) -> Self {
        Frame {
            pose,
            rotation_matrix: pose.rotation.to_rotation_matrix().into_inner(),
            inradius,
        }
    }

    /// A world direction in the frame.
    #[inline]
    pub(super) fn local_vector(&self, world: &Vector) -> Vector {
        self.rotation_matrix.tr_mul(world)
    }

    /// A world point in the frame.
    #[inline]
    pub(super) fn local_point(&self, point: &Point) -> Vector {
        self.local_vector(&(point.coords - self.pose.translation.vector))
    }
}

/// The questions the link step asks of every shape (module docs of `obstacle`): one
/// implementation per shape, each in the shape's own file. The provided methods serve a convex
/// shape with a closed-form Minkowski gauge ([`local_gauge`](Self::local_gauge)); a shape that
/// has its own world-frame forms (the superquadric) or no Minkowski gauge (the mesh, the
/// polygon) overrides them.
pub(crate) trait Shape {
    /// Which kind of shape this is.
    fn kind(&self) -> ObstacleKind;

    /// Whether the shape is convex, which the link step's guarantee of the nearest clear
    /// direction rests on, and [`displacement_gauge`](Self::displacement_gauge) with it.
    fn is_convex(&self) -> bool {
        true
    }

    /// An axis-aligned box holding the shape placed at `pose`.
    fn aabb(&self, pose: &Isometry) -> Aabb;

    /// The gauge and its gradient at a point of the frame, the gradient in the frame: for a
    /// convex shape its Minkowski gauge about the centre, for the others their stand-in.
    fn local_gauge(&self, local: &Vector) -> (Real, Vector);

    /// The gauge and its gradient at a world point, the gradient in the world frame.
    #[inline]
    fn gauge_and_gradient(&self, frame: &Frame, point: &Point) -> (Real, Vector) {
        let (gauge, local_gradient) = self.local_gauge(&frame.local_point(point));
        (gauge, frame.rotation_matrix * local_gradient)
    }

    /// The gauge at a world point.
    #[inline]
    fn gauge(&self, frame: &Frame, point: &Point) -> Real {
        self.gauge_and_gradient(frame, point).0
    }

    /// The gauge of the point `centre + direction` (`direction` in the world frame), exactly
    /// as the gauge scales about the centre; `None` for a shape that is not convex, whose
    /// stand-in gauge does not scale so.
    #[inline]
    fn displacement_gauge(&self, frame: &Frame, direction: &Vector) -> Option<Real> {
        self.is_convex()
            .then(|| self.local_gauge(&frame.local_vector(direction)).0)
    }

    /// A bound on how much a displacement can raise the gauge, whichever way it points
    /// (`Obstacle::gauge_of_direction`): the displacement's own gauge for a shape symmetric
    /// about its centre, infinite for a shape that is not convex.
    #[inline]
    fn gauge_of_direction(&self, frame: &Frame, direction: &Vector) -> Real {
        self.displacement_gauge(frame, direction)
            .unwrap_or(Real::INFINITY)
    }

    /// An upper bound on [`gauge_of_direction`](Self::gauge_of_direction), cheaper where the
    /// shape has one.
    #[inline]
    fn gauge_of_direction_bound(&self, frame: &Frame, direction: &Vector) -> Real {
        self.gauge_of_direction(frame, direction)
    }

    /// The shape's furthest point along `direction`, in the frame (of a shape that is not
    /// convex, the furthest point of its convex hull).
    fn support_point(&self, direction: &Vector) -> Point;

    /// The support function `max { n . x }` over the shape, in the frame.
    #[inline]
    fn support_value(&self, direction: &Vector) -> Real {
        direction.dot(&self.support_point(direction).coords)
    }

    /// Whether the support point moves smoothly with the direction, and
    /// [`smooth_support`](Self::smooth_support) and [`smooth_gauge`](Self::smooth_gauge)
    /// answer.
    #[inline]
    fn has_smooth_support(&self) -> bool {
        false
    }

    /// The support function and support point together, in the frame, for a shape of
    /// [`has_smooth_support`](Self::has_smooth_support); NaN for the others.
    #[inline]
    fn smooth_support(&self, _direction: &Vector) -> (Real, Vector) {
        (Real::NAN, Vector::repeat(Real::NAN))
    }

    /// The gauge and its gradient at a point of the frame, for a shape of
    /// [`has_smooth_support`](Self::has_smooth_support); NaN for the others.
    #[inline]
    fn smooth_gauge(&self, _local: &Vector) -> (Real, Vector) {
        (Real::NAN, Vector::repeat(Real::NAN))
    }

    /// Whether `other` is this same shape (same kind, same parameters).
    fn same_as(&self, other: &AnyShape) -> bool;
}

/// Every shape: the variants of [`ObstacleKind`], each implemented in its own file.
#[derive(Clone, Debug)]
pub(crate) enum AnyShape {
    Superquadric(crate::superquadric::Superquadric),
    Ball(crate::math::parry::shape::Ball),
    Cuboid(crate::math::parry::shape::Cuboid),
    Capsule(crate::math::parry::shape::Capsule),
    #[cfg(feature = "dim3")]
    Cylinder(crate::math::parry::shape::Cylinder),
    ConvexPolytope(Box<super::convex_polytope::ConvexPolytope>),
    #[cfg(feature = "dim3")]
    TriangleMesh(Box<super::triangle_mesh::TriangleMesh>),
    #[cfg(feature = "dim2")]
    Polygon(Box<super::polygon::Polygon>),
}

/// `dispatch!(shape, s => body)`: `body` with `s` bound to the shape inside an [`AnyShape`]
/// (call [`Shape`] methods by path, `Shape::gauge(s, ...)`, as a shape's own methods of the
/// same name would shadow them).
macro_rules! dispatch {
    ($shape:expr, $s:ident => $body:expr) => {
        match $shape {
            AnyShape::Superquadric($s) => $body,
            AnyShape::Ball($s) => $body,
            AnyShape::Cuboid($s) => $body,
            AnyShape::Capsule($s) => $body,
            #[cfg(feature = "dim3")]
            AnyShape::Cylinder($s) => $body,
            AnyShape::ConvexPolytope(boxed) => {
                let $s = &**boxed;
                $body
            }
            #[cfg(feature = "dim3")]
            AnyShape::TriangleMesh(boxed) => {
                let $s = &**boxed;
                $body
            }
            #[cfg(feature = "dim2")]
            AnyShape::Polygon(boxed) => {
                let $s = &**boxed;
                $body
            }
        }
    };
}
pub(super) use dispatch;

impl PartialEq for AnyShape {
    fn eq(&self, other: &Self) -> bool {
        dispatch!(self, s => Shape::same_as(s, other))
    }
}

/// The hot queries for every shape but the superquadric, out of line: `Obstacle` answers the
/// superquadric's inline and calls these for the others, so that the other shapes' gauges do
/// not crowd the paper's out of the link step's inner loops.
impl AnyShape {
    #[inline(never)]
    pub(super) fn gauge(&self, frame: &Frame, point: &Point) -> Real {
        dispatch!(self, s => Shape::gauge(s, frame, point))
    }

    #[inline(never)]
    pub(super) fn gauge_and_gradient(&self, frame: &Frame, point: &Point) -> (Real, Vector) {
        dispatch!(self, s => Shape::gauge_and_gradient(s, frame, point))
    }

    #[inline(never)]
    pub(super) fn gauge_of_direction(&self, frame: &Frame, direction: &Vector) -> Real {
        dispatch!(self, s => Shape::gauge_of_direction(s, frame, direction))
    }

    #[inline(never)]
    pub(super) fn gauge_of_direction_bound(&self, frame: &Frame, direction: &Vector) -> Real {
        dispatch!(self, s => Shape::gauge_of_direction_bound(s, frame, direction))
    }
}
