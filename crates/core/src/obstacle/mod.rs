//! Obstacles of every shape behind one type: the paper's superquadrics, and parry's ball,
//! cuboid, capsule, cylinder (3D), convex polygon / polyhedron, a closed triangle mesh taken as
//! a solid (3D) and a simple polygon taken as an area (2D).
//!
//! The link step asks every obstacle the same questions (DESIGN §2):
//! - a **gauge** `g` (< 1 inside, 1 on the surface, > 1 outside) and its gradient. For a convex
//!   shape `K` about its centre `c` this is the Minkowski gauge `g(x) = min { t >= 0 : x in c +
//!   t (K - c) }`, in closed form per shape; it is sublinear (subadditive, positively
//!   homogeneous), which is what the link step's certified walk needs. A mesh or a polygon is not
//!   convex and has no gauge: there `g = 1 + sd / s`, with `sd` the signed Euclidean distance
//!   to the boundary (negative inside) and `s` its [`Obstacle::inradius`].
//! - an **inradius** `r`: `1 / r` bounds `|grad g|`, so a point of gauge `g < 1` lies at least
//!   `(1 - g) r` inside;
//! - a **support map** for parry's GJK (the whole-body rule);
//! - a bounding box for the broad phase.

use crate::error::Error;
use crate::math::parry::shape::{Ball, Capsule, Cuboid, Shape as _, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Rotation, Vector, DIM};
use crate::superquadric::Superquadric;
use nalgebra::SMatrix;

#[cfg(feature = "dim2")]
use crate::math::parry::shape::{ConvexPolygon as ParryPolytope, Polyline};
#[cfg(feature = "dim3")]
use crate::math::parry::shape::{
    ConvexPolyhedron as ParryPolytope, Cylinder, TriMesh, TriMeshFlags,
};

/// Which kind of shape an [`Obstacle`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ObstacleKind {
    /// A superellipse (2D) or superellipsoid (3D), the paper's obstacles.
    Superquadric,
    /// A disc (2D) or ball (3D).
    Ball,
    /// A rectangle (2D) or box (3D).
    Cuboid,
    /// The points within a radius of a segment (a stadium in 2D).
    Capsule,
    /// A solid circular cylinder (3D only).
    Cylinder,
    /// The convex hull of a set of points: a convex polygon (2D) or polyhedron (3D).
    ConvexPolytope,
    /// A closed, consistently oriented triangle mesh, taken as the solid it bounds (3D only).
    TriangleMesh,
    /// A simple polygon, not necessarily convex, taken as the area it bounds (2D only).
    Polygon,
}

impl ObstacleKind {
    /// The kind's name as the scene files and the Python package spell it.
    ///
    /// ```
    /// # use hypersnake2d::ObstacleKind;
    /// assert_eq!(ObstacleKind::ConvexPolytope.name(), "convex_polytope");
    /// ```
    pub fn name(&self) -> &'static str {
        match self {
            ObstacleKind::Superquadric => "superquadric",
            ObstacleKind::Ball => "ball",
            ObstacleKind::Cuboid => "cuboid",
            ObstacleKind::Capsule => "capsule",
            ObstacleKind::Cylinder => "cylinder",
            ObstacleKind::ConvexPolytope => "convex_polytope",
            ObstacleKind::TriangleMesh => "triangle_mesh",
            ObstacleKind::Polygon => "polygon",
        }
    }
}

/// A convex polytope about its centre (the mean of its hull's vertices): parry's hull in the
/// obstacle's frame and its facets as planes `n . x = d` with `d > 0`.
#[derive(Clone, Debug)]
struct Polytope {
    hull: ParryPolytope,
    // (unit outward normal / offset): the gauge is the largest `n . x / d`.
    scaled_normals: Vec<Vector>,
}

/// A closed triangle mesh as a solid, in the obstacle's frame (which is the world frame
/// translated to the mesh's bounding-box centre).
#[cfg(feature = "dim3")]
#[derive(Clone, Debug)]
struct Mesh {
    mesh: TriMesh,
}

/// A simple polygon as an area, in the obstacle's frame (the world frame translated to the
/// polygon's bounding-box centre): its boundary as a closed, counter-clockwise polyline.
#[cfg(feature = "dim2")]
#[derive(Clone, Debug)]
struct Polygon {
    boundary: Polyline,
}

#[derive(Clone, Debug)]
enum Shape {
    Superquadric(Superquadric),
    Ball(Ball),
    Cuboid(Cuboid),
    Capsule(Capsule),
    #[cfg(feature = "dim3")]
    Cylinder(Cylinder),
    Polytope(Box<Polytope>),
    #[cfg(feature = "dim3")]
    Mesh(Box<Mesh>),
    #[cfg(feature = "dim2")]
    Polygon(Box<Polygon>),
}

/// An obstacle: any of the shapes of [`ObstacleKind`] with a pose. What a [`Scene`](crate::Scene)
/// holds; a [`Superquadric`] converts into one with `into()`.
///
/// ```
/// # use hypersnake2d::{Obstacle, Point};
/// let post = Obstacle::ball(Point::new(2.0, 0.0), 0.5).unwrap();
/// assert!(post.contains(&Point::new(2.2, 0.0)));
/// // The gauge: 1 on the surface, homogeneous about the centre.
/// assert!((post.gauge(&Point::new(3.0, 0.0)) - 2.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug)]
pub struct Obstacle {
    pose: Isometry,
    rotation_matrix: SMatrix<Real, DIM, DIM>,
    shape: Shape,
    inradius: Real,
    aabb: Aabb,
}

impl From<Superquadric> for Obstacle {
    fn from(superquadric: Superquadric) -> Self {
        Obstacle {
            pose: *superquadric.pose(),
            rotation_matrix: superquadric
                .pose()
                .rotation
                .to_rotation_matrix()
                .into_inner(),
            inradius: superquadric.inradius(),
            aabb: superquadric.aabb(),
            shape: Shape::Superquadric(superquadric),
        }
    }
}

impl PartialEq for Obstacle {
    fn eq(&self, other: &Self) -> bool {
        if self.pose != other.pose {
            return false;
        }
        match (&self.shape, &other.shape) {
            (Shape::Superquadric(a), Shape::Superquadric(b)) => a == b,
            (Shape::Ball(a), Shape::Ball(b)) => a.radius == b.radius,
            (Shape::Cuboid(a), Shape::Cuboid(b)) => a.half_extents == b.half_extents,
            (Shape::Capsule(a), Shape::Capsule(b)) => {
                a.segment.a == b.segment.a && a.segment.b == b.segment.b && a.radius == b.radius
            }
            #[cfg(feature = "dim3")]
            (Shape::Cylinder(a), Shape::Cylinder(b)) => {
                a.half_height == b.half_height && a.radius == b.radius
            }
            (Shape::Polytope(a), Shape::Polytope(b)) => a.hull.points() == b.hull.points(),
            #[cfg(feature = "dim2")]
            (Shape::Polygon(a), Shape::Polygon(b)) => {
                a.boundary.vertices() == b.boundary.vertices()
            }
            #[cfg(feature = "dim3")]
            (Shape::Mesh(a), Shape::Mesh(b)) => {
                a.mesh.vertices() == b.mesh.vertices() && a.mesh.indices() == b.mesh.indices()
            }
            _ => false,
        }
    }
}

fn invalid(field: &'static str, value: Real, expected: &'static str) -> Error {
    Error::InvalidObstacle {
        obstacle: None,
        field,
        value,
        expected,
    }
}

fn check_point(point: &Point, field: &'static str) -> Result<(), Error> {
    match point.iter().find(|value| !value.is_finite()) {
        Some(value) => Err(invalid(field, *value, "a finite number")),
        None => Ok(()),
    }
}

fn check_positive(value: Real, field: &'static str) -> Result<(), Error> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, value, "a positive finite number"))
    }
}

fn check_pose(pose: &Isometry) -> Result<(), Error> {
    check_point(&pose.translation.vector.into(), "centre")?;
    let matrix = pose.rotation.to_rotation_matrix().into_inner();
    match matrix.iter().find(|value| !value.is_finite()) {
        Some(value) => Err(invalid("rotation", *value, "a finite rotation")),
        None => Ok(()),
    }
}

/// The frame of a mesh or polygon: the centre of its vertices' bounding box, the vertices
/// relative to it, and the box's largest extent (the scale of its tolerances).
fn box_frame(vertices: &[Point]) -> (Point, Vec<Point>, Real) {
    let lower = vertices.iter().fold(vertices[0], |m, v| m.inf(v));
    let upper = vertices.iter().fold(vertices[0], |m, v| m.sup(v));
    let centre = nalgebra::center(&lower, &upper);
    let local = vertices.iter().map(|v| Point::from(v - centre)).collect();
    (centre, local, (upper - lower).max())
}

/// The rotation that turns the local y axis (a capsule's or cylinder's axis) onto `axis`.
fn rotation_onto_y(axis: &Vector) -> Rotation {
    #[cfg(feature = "dim2")]
    {
        Rotation::new((-axis.x).atan2(axis.y))
    }
    #[cfg(feature = "dim3")]
    {
        Rotation::rotation_between(&Vector::y(), axis)
            .unwrap_or_else(|| Rotation::from_axis_angle(&Vector::x_axis(), std::f64::consts::PI))
    }
}

/// The distance from the local y axis and the unit vector away from it (zero on the axis).
#[inline]
fn radial(local: &Vector) -> (Real, Vector) {
    let mut off_axis = *local;
    off_axis[1] = 0.0;
    let distance = off_axis.norm();
    if distance > 0.0 {
        (distance, off_axis / distance)
    } else {
        (0.0, Vector::zeros())
    }
}

impl Obstacle {
    fn from_shape(pose: Isometry, shape: Shape, inradius: Real) -> Self {
        let aabb = match &shape {
            Shape::Superquadric(s) => s.aabb(),
            Shape::Ball(s) => s.compute_aabb(&pose),
            Shape::Cuboid(s) => s.compute_aabb(&pose),
            Shape::Capsule(s) => s.compute_aabb(&pose),
            #[cfg(feature = "dim3")]
            Shape::Cylinder(s) => s.compute_aabb(&pose),
            Shape::Polytope(s) => s.hull.compute_aabb(&pose),
            #[cfg(feature = "dim3")]
            Shape::Mesh(s) => s.mesh.compute_aabb(&pose),
            #[cfg(feature = "dim2")]
            Shape::Polygon(s) => s.boundary.aabb(&pose),
        };
        Obstacle {
            pose,
            rotation_matrix: pose.rotation.to_rotation_matrix().into_inner(),
            shape,
            inradius,
            aabb,
        }
    }

    /// A disc (2D) or ball (3D) of `radius` about `centre`.
    ///
    /// ```
    /// # use hypersnake2d::{Error, Obstacle, Point};
    /// assert!(Obstacle::ball(Point::origin(), 1.0).is_ok());
    /// let err = Obstacle::ball(Point::origin(), -1.0).unwrap_err();
    /// assert!(matches!(err, Error::InvalidObstacle { field: "radius", .. }));
    /// ```
    pub fn ball(centre: Point, radius: Real) -> Result<Self, Error> {
        check_point(&centre, "centre")?;
        check_positive(radius, "radius")?;
        Ok(Self::from_shape(
            Isometry::from(centre.coords),
            Shape::Ball(Ball::new(radius)),
            radius,
        ))
    }

    /// A rectangle (2D) or box (3D): its pose (centre and rotation) and half-extents along
    /// its own axes.
    ///
    /// ```
    /// # use hypersnake2d::{Isometry, Obstacle, Point, Vector};
    /// let wall = Obstacle::cuboid(Isometry::translation(0.0, 2.0), Vector::new(3.0, 0.1)).unwrap();
    /// assert!(wall.contains(&Point::new(2.9, 2.05)));
    /// assert!(!wall.contains(&Point::new(0.0, 2.2)));
    /// ```
    pub fn cuboid(pose: Isometry, half_extents: Vector) -> Result<Self, Error> {
        check_pose(&pose)?;
        for value in half_extents.iter() {
            check_positive(*value, "half_extents")?;
        }
        Ok(Self::from_shape(
            pose,
            Shape::Cuboid(Cuboid::new(half_extents)),
            half_extents.min(),
        ))
    }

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
            Shape::Capsule(Capsule::new_y(half_height, radius)),
            radius,
        ))
    }

    /// The convex hull of `points` (at least `DIM + 1` of them, not all on one line or
    /// plane), about the mean of the hull's vertices.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point};
    /// let triangle = Obstacle::convex_hull(&[
    ///     Point::new(0.0, 0.0), Point::new(3.0, 0.0), Point::new(0.0, 3.0), Point::new(0.5, 0.5),
    /// ]).unwrap();
    /// assert!(triangle.contains(&Point::new(1.0, 1.0)));
    /// assert!(!triangle.contains(&Point::new(2.0, 2.0)));
    /// ```
    pub fn convex_hull(points: &[Point]) -> Result<Self, Error> {
        if points.len() <= DIM {
            return Err(invalid(
                "points",
                points.len() as Real,
                "at least DIM + 1 points",
            ));
        }
        for point in points {
            check_point(point, "points")?;
        }
        let world_hull = ParryPolytope::from_convex_hull(points)
            .ok_or_else(|| invalid("points", points.len() as Real, "points spanning a solid"))?;
        let vertices = world_hull.points();
        let centre = Point::from(
            vertices
                .iter()
                .fold(Vector::zeros(), |sum, vertex| sum + vertex.coords)
                / vertices.len() as Real,
        );
        let local: Vec<Point> = vertices.iter().map(|v| Point::from(v - centre)).collect();
        let hull = ParryPolytope::from_convex_hull(&local)
            .ok_or_else(|| invalid("points", points.len() as Real, "points spanning a solid"))?;
        let planes = facet_planes(&hull);
        let extent = local.iter().map(|v| v.coords.norm()).fold(0.0, Real::max);
        let inradius = planes
            .iter()
            .map(|(_, offset)| *offset)
            .fold(Real::INFINITY, Real::min);
        if inradius.is_nan() || inradius <= 1e-9 * extent {
            return Err(invalid("points", inradius, "points spanning a solid"));
        }
        let scaled_normals = planes
            .iter()
            .map(|(normal, offset)| normal / *offset)
            .collect();
        Ok(Self::from_shape(
            Isometry::from(centre.coords),
            Shape::Polytope(Box::new(Polytope {
                hull,
                scaled_normals,
            })),
            inradius,
        ))
    }

    /// Which shape this is.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, ObstacleKind, Point};
    /// let rod = Obstacle::capsule(Point::origin(), Point::new(1.0, 0.0), 0.1).unwrap();
    /// assert_eq!(rod.kind(), ObstacleKind::Capsule);
    /// assert!(rod.is_convex());
    /// ```
    pub fn kind(&self) -> ObstacleKind {
        match &self.shape {
            Shape::Superquadric(_) => ObstacleKind::Superquadric,
            Shape::Ball(_) => ObstacleKind::Ball,
            Shape::Cuboid(_) => ObstacleKind::Cuboid,
            Shape::Capsule(_) => ObstacleKind::Capsule,
            #[cfg(feature = "dim3")]
            Shape::Cylinder(_) => ObstacleKind::Cylinder,
            Shape::Polytope(_) => ObstacleKind::ConvexPolytope,
            #[cfg(feature = "dim3")]
            Shape::Mesh(_) => ObstacleKind::TriangleMesh,
            #[cfg(feature = "dim2")]
            Shape::Polygon(_) => ObstacleKind::Polygon,
        }
    }

    /// The superquadric, if this obstacle is one.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, Superquadric};
    /// let disc = Superquadric::superellipse(Point::origin(), 0.0, [1.0, 1.0], 1.0).unwrap();
    /// let obstacle: Obstacle = disc.into();
    /// assert_eq!(obstacle.as_superquadric(), Some(&disc));
    /// ```
    pub fn as_superquadric(&self) -> Option<&Superquadric> {
        match &self.shape {
            Shape::Superquadric(superquadric) => Some(superquadric),
            _ => None,
        }
    }

    /// Whether the shape is convex (every kind but the triangle mesh). The link step's
    /// guarantees of the nearest clear direction rest on convexity; on a mesh the direction
    /// found is clear, but may not be the nearest one.
    pub fn is_convex(&self) -> bool {
        #[cfg(feature = "dim3")]
        if let Shape::Mesh(_) = self.shape {
            return false;
        }
        #[cfg(feature = "dim2")]
        if let Shape::Polygon(_) = self.shape {
            return false;
        }
        true
    }

    /// The obstacle's pose: its frame's rotation, then the translation to its centre.
    pub fn pose(&self) -> &Isometry {
        &self.pose
    }

    /// The obstacle's centre (the origin of its frame).
    pub fn centre(&self) -> Point {
        self.pose.translation.vector.into()
    }

    /// A length `r` such that `1 / r` bounds the gauge's gradient: for a convex shape the
    /// radius of a ball about the centre that lies inside; for a mesh the half-thickness of
    /// its thinnest wall, as ray casts inward from every vertex and facet centre find it.
    ///
    /// ```
    /// # use hypersnake2d::{Isometry, Obstacle, Vector};
    /// let plank = Obstacle::cuboid(Isometry::identity(), Vector::new(2.0, 0.25)).unwrap();
    /// assert_eq!(plank.inradius(), 0.25);
    /// assert_eq!(plank.aabb().maxs.x, 2.0);
    /// ```
    pub fn inradius(&self) -> Real {
        self.inradius
    }

    /// An axis-aligned box that contains the obstacle.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    #[inline]
    fn local_vector(&self, world: &Vector) -> Vector {
        self.rotation_matrix.tr_mul(world)
    }

    #[inline]
    fn local_point(&self, point: &Point) -> Vector {
        self.local_vector(&(point.coords - self.pose.translation.vector))
    }

    /// The gauge `g` at a point: < 1 inside, 1 on the surface, > 1 outside (module docs).
    #[inline]
    pub fn gauge(&self, point: &Point) -> Real {
        match &self.shape {
            Shape::Superquadric(s) => s.gauge(point),
            _ => self.gauge_and_gradient(point).0,
        }
    }

    /// The clearance `g - 1` of a point: negative inside, zero on the surface.
    #[inline]
    pub fn clearance(&self, point: &Point) -> Real {
        self.gauge(point) - 1.0
    }

    /// Whether the point lies strictly inside the obstacle (`g < 1`).
    #[inline]
    pub fn contains(&self, point: &Point) -> bool {
        self.gauge(point) < 1.0
    }

    /// The gauge and its gradient with respect to the point, in world coordinates (zero,
    /// never NaN, where the gauge is not differentiable at the centre).
    ///
    /// ```
    /// # use hypersnake2d::{Isometry, Obstacle, Point, Vector};
    /// let block = Obstacle::cuboid(Isometry::identity(), Vector::new(2.0, 1.0)).unwrap();
    /// let (gauge, gradient) = block.gauge_and_gradient(&Point::new(4.0, 1.0));
    /// assert_eq!(gauge, 2.0);
    /// assert_eq!(gradient, Vector::new(0.5, 0.0));
    /// ```
    #[inline]
    pub fn gauge_and_gradient(&self, point: &Point) -> (Real, Vector) {
        if let Shape::Superquadric(s) = &self.shape {
            return s.gauge_and_gradient(point);
        }
        #[cfg(feature = "dim3")]
        if let Shape::Mesh(mesh) = &self.shape {
            return self.mesh_gauge(mesh, point);
        }
        #[cfg(feature = "dim2")]
        if let Shape::Polygon(polygon) = &self.shape {
            return self.polygon_gauge(polygon, point);
        }
        let (gauge, local_gradient) = self.local_gauge(&self.local_point(point));
        (gauge, self.rotation_matrix * local_gradient)
    }

    /// A bound on how much a displacement can raise the gauge: for a convex shape the larger
    /// of the gauges of `c + direction` and `c - direction` (the shape's norm of `direction`
    /// when it is symmetric), so that `g(x + d) <= g(x) + gauge_of_direction(d)` whichever way
    /// `d` points. Infinite for a mesh, which has no such bound.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, Vector};
    /// let post = Obstacle::ball(Point::new(5.0, 5.0), 2.0).unwrap();
    /// assert_eq!(post.gauge_of_direction(&Vector::new(1.0, 0.0)), 0.5);
    /// ```
    #[inline]
    pub fn gauge_of_direction(&self, direction: &Vector) -> Real {
        match &self.shape {
            Shape::Superquadric(s) => s.gauge_of_direction(direction),
            #[cfg(feature = "dim3")]
            Shape::Mesh(_) => Real::INFINITY,
            #[cfg(feature = "dim2")]
            Shape::Polygon(_) => Real::INFINITY,
            Shape::Polytope(_) => {
                let local = self.local_vector(direction);
                self.local_gauge(&local).0.max(self.local_gauge(&-local).0)
            }
            _ => self.local_gauge(&self.local_vector(direction)).0,
        }
    }

    /// An upper bound on [`gauge_of_direction`](Self::gauge_of_direction), cheaper for a
    /// superquadric (no `powf`, see `Superquadric::gauge_of_direction_bound`); the gauge itself
    /// for the other shapes, whose gauges are cheap already.
    #[inline]
    pub(crate) fn gauge_of_direction_bound(&self, direction: &Vector) -> Real {
        match &self.shape {
            Shape::Superquadric(s) => s.gauge_of_direction_bound(direction),
            _ => self.gauge_of_direction(direction),
        }
    }

    /// Where the ray from the centre along `direction` leaves a convex obstacle (its surface
    /// point in that direction); `None` for a mesh or a zero direction. For drawing.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, Vector};
    /// let post = Obstacle::ball(Point::new(1.0, 0.0), 2.0).unwrap();
    /// let point = post.surface_point(&Vector::new(0.0, 5.0)).unwrap();
    /// assert!((point - Point::new(1.0, 2.0)).norm() < 1e-15);
    /// ```
    pub fn surface_point(&self, direction: &Vector) -> Option<Point> {
        if !self.is_convex() {
            return None;
        }
        let gauge = match &self.shape {
            Shape::Superquadric(s) => s.gauge_of_direction(direction),
            _ => self.local_gauge(&self.local_vector(direction)).0,
        };
        (gauge > 0.0 && gauge.is_finite()).then(|| self.centre() + direction / gauge)
    }

    /// The Minkowski gauge of a convex, non-superquadric shape at a point in its frame, and
    /// its gradient in that frame.
    #[inline]
    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        match &self.shape {
            Shape::Ball(ball) => {
                let norm = local.norm();
                if norm > 0.0 {
                    (norm / ball.radius, local / (norm * ball.radius))
                } else {
                    (0.0, Vector::zeros())
                }
            }
            Shape::Cuboid(cuboid) => {
                let mut best = (0.0, Vector::zeros());
                for i in 0..DIM {
                    let value = local[i].abs() / cuboid.half_extents[i];
                    if value > best.0 {
                        let mut gradient = Vector::zeros();
                        gradient[i] = (1.0 / cuboid.half_extents[i]).copysign(local[i]);
                        best = (value, gradient);
                    }
                }
                best
            }
            Shape::Capsule(capsule) => capsule_gauge(local, capsule.half_height(), capsule.radius),
            #[cfg(feature = "dim3")]
            Shape::Cylinder(cylinder) => {
                let (distance, away) = radial(local);
                let across = distance / cylinder.radius;
                let along = local.y.abs() / cylinder.half_height;
                if across >= along {
                    (across, away / cylinder.radius)
                } else {
                    (
                        along,
                        Vector::y() * (1.0 / cylinder.half_height).copysign(local.y),
                    )
                }
            }
            Shape::Polytope(polytope) => {
                let mut best = (Real::NEG_INFINITY, Vector::zeros());
                for scaled_normal in &polytope.scaled_normals {
                    let value = scaled_normal.dot(local);
                    if value > best.0 {
                        best = (value, *scaled_normal);
                    }
                }
                if best.0 <= 0.0 {
                    (0.0, Vector::zeros())
                } else {
                    best
                }
            }
            Shape::Superquadric(_) => unreachable!("superquadrics have their own gauge"),
            #[cfg(feature = "dim3")]
            Shape::Mesh(_) => unreachable!("a mesh has no Minkowski gauge"),
            #[cfg(feature = "dim2")]
            Shape::Polygon(_) => unreachable!("a polygon has no Minkowski gauge"),
        }
    }

    /// The support function `h(n) = max { n . x : x in the obstacle }` in world coordinates.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, Vector};
    /// let rod = Obstacle::capsule(Point::new(0.0, 0.0), Point::new(4.0, 0.0), 0.5).unwrap();
    /// assert!((rod.support_function(&Vector::new(1.0, 0.0)) - 4.5).abs() < 1e-12);
    /// ```
    pub fn support_function(&self, direction: &Vector) -> Real {
        direction.dot(&self.pose.translation.vector)
            + self.local_support_value(&self.local_vector(direction))
    }

    /// The support function in the obstacle's frame.
    #[inline]
    pub(crate) fn local_support_value(&self, direction: &Vector) -> Real {
        match &self.shape {
            Shape::Superquadric(s) => s.local_support(direction).0,
            // `|n| r`: parry's support point divides by `|n|`, NaN for n = 0, and 0 where `|n|`
            // overflows.
            Shape::Ball(_) => self.local_smooth_support(direction).0,
            _ => direction.dot(&self.local_support_point(direction).coords),
        }
    }

    /// The support function and support point together, in the obstacle's frame, for the
    /// shapes whose support point moves smoothly with the direction (superquadrics and balls,
    /// [`has_smooth_support`](Self::has_smooth_support)); NaN for the others.
    #[inline]
    pub(crate) fn local_smooth_support(&self, direction: &Vector) -> (Real, Vector) {
        match &self.shape {
            Shape::Superquadric(s) => s.local_support(direction),
            Shape::Ball(ball) => {
                let mut norm = direction.norm();
                if !(norm.is_finite() && norm > 0.0) {
                    // Squared, the components over- or underflowed: scaled by the largest.
                    let largest = direction.amax();
                    if largest > 0.0 && largest.is_finite() {
                        norm = largest * (direction / largest).norm();
                    }
                }
                let point = if norm > 0.0 {
                    direction * (ball.radius / norm)
                } else {
                    Vector::zeros()
                };
                (norm * ball.radius, point)
            }
            _ => (Real::NAN, Vector::repeat(Real::NAN)),
        }
    }

    /// The gauge and its gradient at a point in the obstacle's frame, for the shapes of
    /// [`local_smooth_support`](Self::local_smooth_support) (NaN for the others).
    #[inline]
    pub(crate) fn local_smooth_gauge(&self, local: &Vector) -> (Real, Vector) {
        match &self.shape {
            Shape::Superquadric(s) => s.local_gauge_and_gradient(local),
            Shape::Ball(ball) => {
                let norm = local.norm();
                let gradient = if norm > 0.0 {
                    local / (norm * ball.radius)
                } else {
                    Vector::zeros()
                };
                (norm / ball.radius, gradient)
            }
            _ => (Real::NAN, Vector::repeat(Real::NAN)),
        }
    }

    /// Whether [`local_smooth_support`](Self::local_smooth_support) and
    /// [`local_smooth_gauge`](Self::local_smooth_gauge) answer for this obstacle.
    #[inline]
    pub(crate) fn has_smooth_support(&self) -> bool {
        matches!(self.shape, Shape::Superquadric(_) | Shape::Ball(_))
    }

    /// The polygon's boundary, in the obstacle's frame, if this obstacle is one.
    #[cfg(feature = "dim2")]
    pub(crate) fn as_polygon(&self) -> Option<&Polyline> {
        match &self.shape {
            Shape::Polygon(polygon) => Some(&polygon.boundary),
            _ => None,
        }
    }

    /// The mesh, in the obstacle's frame, if this obstacle is one.
    #[cfg(feature = "dim3")]
    pub(crate) fn as_mesh(&self) -> Option<&TriMesh> {
        match &self.shape {
            Shape::Mesh(mesh) => Some(&mesh.mesh),
            _ => None,
        }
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
    let gauge = c / (b + (b * b - a * c).max(0.0).sqrt());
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

/// Each facet of a hull about the origin as (unit outward normal, offset > 0).
#[cfg(feature = "dim2")]
fn facet_planes(hull: &ParryPolytope) -> Vec<(Vector, Real)> {
    hull.points()
        .iter()
        .zip(hull.normals())
        .map(|(point, normal)| (normal.into_inner(), normal.dot(&point.coords)))
        .collect()
}

#[cfg(feature = "dim3")]
fn facet_planes(hull: &ParryPolytope) -> Vec<(Vector, Real)> {
    let adjacent = hull.vertices_adj_to_face();
    hull.faces()
        .iter()
        .map(|face| {
            let vertex = hull.points()[adjacent[face.first_vertex_or_edge as usize] as usize];
            let normal = face.normal.into_inner();
            (normal, normal.dot(&vertex.coords))
        })
        .collect()
}

/// parry's support map: the obstacle's furthest point in a direction, in its own frame (for a
/// mesh, of its convex hull: GJK on a mesh goes triangle by triangle instead).
impl SupportMap for Obstacle {
    #[inline]
    fn local_support_point(&self, direction: &Vector) -> Point {
        match &self.shape {
            Shape::Superquadric(s) => s.local_support_point(direction),
            Shape::Ball(s) => s.local_support_point(direction),
            Shape::Cuboid(s) => s.local_support_point(direction),
            Shape::Capsule(s) => s.local_support_point(direction),
            #[cfg(feature = "dim3")]
            Shape::Cylinder(s) => s.local_support_point(direction),
            Shape::Polytope(s) => s.hull.local_support_point(direction),
            #[cfg(feature = "dim2")]
            Shape::Polygon(s) => s
                .boundary
                .vertices()
                .iter()
                .copied()
                .max_by(|a, b| {
                    direction
                        .dot(&a.coords)
                        .total_cmp(&direction.dot(&b.coords))
                })
                .unwrap_or_else(Point::origin),
            #[cfg(feature = "dim3")]
            Shape::Mesh(s) => s
                .mesh
                .vertices()
                .iter()
                .copied()
                .max_by(|a, b| {
                    direction
                        .dot(&a.coords)
                        .total_cmp(&direction.dot(&b.coords))
                })
                .unwrap_or_else(Point::origin),
        }
    }
}

#[cfg(feature = "dim2")]
impl Obstacle {
    /// The area bounded by a simple polygon: its `vertices` in order (either way round; the
    /// closing edge from the last back to the first is implied). At least three vertices, no
    /// two equal, no two edges crossing or touching except neighbours at their shared vertex
    /// (checked pairwise: quadratic in the number of edges). Not convex in general: see
    /// [`Obstacle::is_convex`].
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point};
    /// // An L: the notch at the top right is outside.
    /// let l = Obstacle::polygon(vec![
    ///     Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 1.0),
    ///     Point::new(1.0, 1.0), Point::new(1.0, 2.0), Point::new(0.0, 2.0),
    /// ]).unwrap();
    /// assert!(l.contains(&Point::new(0.5, 1.5)) && l.contains(&Point::new(1.5, 0.5)));
    /// assert!(!l.contains(&Point::new(1.5, 1.5)));
    /// ```
    pub fn polygon(vertices: Vec<Point>) -> Result<Self, Error> {
        if vertices.len() < 3 {
            return Err(invalid(
                "vertices",
                vertices.len() as Real,
                "at least 3 vertices",
            ));
        }
        for vertex in &vertices {
            check_point(vertex, "vertices")?;
        }
        let n = vertices.len();
        let edge = |i: usize| (vertices[i], vertices[(i + 1) % n]);
        for i in 0..n {
            for j in i + 1..n {
                if vertices[i] == vertices[j] {
                    return Err(invalid("vertices", j as Real, "distinct vertices"));
                }
                let neighbours = j == i + 1 || (i == 0 && j == n - 1);
                if !neighbours && segments_meet(edge(i), edge(j)) {
                    return Err(invalid(
                        "vertices",
                        j as Real,
                        "a simple polygon (this edge meets an earlier one)",
                    ));
                }
            }
        }
        let (centre, mut local, scale) = box_frame(&vertices);
        let area: Real = (0..n)
            .map(|i| {
                let (a, b) = (local[i], local[(i + 1) % n]);
                a.x * b.y - a.y * b.x
            })
            .sum::<Real>()
            / 2.0;
        if area.is_nan() || area.abs() <= 1e-12 * scale * scale {
            return Err(invalid("vertices", area, "a polygon enclosing an area"));
        }
        if area < 0.0 {
            local.reverse();
        }
        let indices = (0..n as u32).map(|i| [i, (i + 1) % n as u32]).collect();
        let boundary = Polyline::new(local, Some(indices));
        let inradius = polygon_half_thickness(&boundary, scale);
        Ok(Self::from_shape(
            Isometry::from(centre.coords),
            Shape::Polygon(Box::new(Polygon { boundary })),
            inradius,
        ))
    }

    /// The polygon's stand-in gauge `1 + sd / s` (see [`Obstacle::distance_gauge`]).
    fn polygon_gauge(&self, polygon: &Polygon, point: &Point) -> (Real, Vector) {
        let boundary = &polygon.boundary;
        self.distance_gauge(
            point,
            &boundary.local_aabb(),
            |local| boundary.project_local_point_assuming_solid_interior_ccw(local),
            |(segment, _)| boundary.segment(segment).normal(),
        )
    }
}

/// Whether two closed segments share a point (orientation tests, collinear overlaps included).
#[cfg(feature = "dim2")]
fn segments_meet((a, b): (Point, Point), (c, d): (Point, Point)) -> bool {
    let cross =
        |o: &Point, p: &Point, q: &Point| (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x);
    let within = |o: &Point, p: &Point, q: &Point| {
        q.x >= o.x.min(p.x) && q.x <= o.x.max(p.x) && q.y >= o.y.min(p.y) && q.y <= o.y.max(p.y)
    };
    let (d1, d2) = (cross(&c, &d, &a), cross(&c, &d, &b));
    let (d3, d4) = (cross(&a, &b, &c), cross(&a, &b, &d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && within(&c, &d, &a))
        || (d2 == 0.0 && within(&c, &d, &b))
        || (d3 == 0.0 && within(&a, &b, &c))
        || (d4 == 0.0 && within(&a, &b, &d))
}

/// Half the thinnest part of a polygon: ray casts inward from every edge's middle (along its
/// normal) and every vertex (along the bisector).
#[cfg(feature = "dim2")]
fn polygon_half_thickness(boundary: &Polyline, scale: Real) -> Real {
    let count = boundary.num_segments() as u32;
    let casts = (0..count)
        .filter_map(|index| {
            let segment = boundary.segment(index);
            let next = boundary.segment((index + 1) % count);
            let (normal, next_normal) = (segment.normal()?, next.normal()?);
            Some([
                (
                    nalgebra::center(&segment.a, &segment.b),
                    normal.into_inner(),
                ),
                (segment.b, normal.into_inner() + next_normal.into_inner()),
            ])
        })
        .flatten();
    half_thinnest_wall(boundary, casts, scale)
}

#[cfg(feature = "dim3")]
impl Obstacle {
    /// A solid circular cylinder whose axis runs from `start` to `end` (the centres of its
    /// flat ends), of `radius`.
    ///
    /// ```
    /// # use hypersnake3d::{Obstacle, Point};
    /// let pillar = Obstacle::cylinder(Point::new(0.0, 0.0, 0.0), Point::new(0.0, 0.0, 3.0), 0.5).unwrap();
    /// assert!(pillar.contains(&Point::new(0.4, 0.0, 2.9)));
    /// assert!(!pillar.contains(&Point::new(0.4, 0.0, 3.1)));
    /// ```
    pub fn cylinder(start: Point, end: Point, radius: Real) -> Result<Self, Error> {
        check_point(&start, "start")?;
        check_point(&end, "end")?;
        check_positive(radius, "radius")?;
        let axis = end - start;
        let half_height = 0.5 * axis.norm();
        check_positive(half_height, "end")
            .map_err(|_| invalid("end", half_height * 2.0, "a point apart from start"))?;
        let pose = Isometry::from_parts(
            nalgebra::center(&start, &end).coords.into(),
            rotation_onto_y(&axis),
        );
        Ok(Self::from_shape(
            pose,
            Shape::Cylinder(Cylinder::new(half_height, radius)),
            half_height.min(radius),
        ))
    }

    /// The solid bounded by a closed triangle mesh: `vertices` and `triangles` (indices into
    /// `vertices`). Every edge must be shared by exactly two triangles that run it in opposite
    /// directions (a closed, consistently wound surface); a mesh wound inward is turned
    /// outward. Not convex: see [`Obstacle::is_convex`].
    ///
    /// ```
    /// # use hypersnake3d::{Obstacle, Point};
    /// // A tetrahedron.
    /// let vertices = vec![
    ///     Point::new(0.0, 0.0, 0.0), Point::new(1.0, 0.0, 0.0),
    ///     Point::new(0.0, 1.0, 0.0), Point::new(0.0, 0.0, 1.0),
    /// ];
    /// let triangles = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    /// let solid = Obstacle::triangle_mesh(vertices, triangles).unwrap();
    /// assert!(solid.contains(&Point::new(0.1, 0.1, 0.1)));
    /// assert!(!solid.contains(&Point::new(0.5, 0.5, 0.5)));
    /// ```
    pub fn triangle_mesh(vertices: Vec<Point>, triangles: Vec<[u32; 3]>) -> Result<Self, Error> {
        if vertices.len() < 4 || triangles.len() < 4 {
            return Err(invalid(
                "triangles",
                triangles.len() as Real,
                "a closed mesh (at least 4 vertices and 4 triangles)",
            ));
        }
        for vertex in &vertices {
            check_point(vertex, "vertices")?;
        }
        let mut triangles = triangles;
        let count = vertices.len() as u32;
        for triangle in &triangles {
            for &index in triangle {
                if index >= count {
                    return Err(invalid(
                        "triangles",
                        index as Real,
                        "vertex indices below the number of vertices",
                    ));
                }
            }
            if triangle[0] == triangle[1]
                || triangle[1] == triangle[2]
                || triangle[0] == triangle[2]
            {
                return Err(invalid(
                    "triangles",
                    triangle[0] as Real,
                    "three distinct vertices per triangle",
                ));
            }
        }
        // Closed and consistently wound: every directed edge once, and its reverse once.
        let mut edges: Vec<(u32, u32)> = triangles
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .collect();
        edges.sort_unstable();
        let repeated = edges.windows(2).any(|pair| pair[0] == pair[1]);
        let unmatched = edges
            .iter()
            .filter(|(a, b)| edges.binary_search(&(*b, *a)).is_err())
            .count();
        if repeated || unmatched > 0 {
            return Err(invalid(
                "triangles",
                unmatched as Real,
                "a closed, consistently wound surface (edges without an opposite twin counted)",
            ));
        }
        let (centre, local, scale) = box_frame(&vertices);
        let volume: Real = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| local[i as usize].coords);
                a.dot(&b.cross(&c))
            })
            .sum::<Real>()
            / 6.0;
        if volume.is_nan() || volume.abs() <= 1e-12 * scale * scale * scale {
            return Err(invalid("vertices", volume, "a mesh enclosing a volume"));
        }
        if volume < 0.0 {
            for triangle in &mut triangles {
                triangle.swap(1, 2);
            }
        }
        let mesh = TriMesh::with_flags(local, triangles, TriMeshFlags::ORIENTED)
            .map_err(|_| invalid("triangles", 0.0, "a valid triangle mesh"))?;
        let inradius = mesh_half_thickness(&mesh, scale);
        Ok(Self::from_shape(
            Isometry::from(centre.coords),
            Shape::Mesh(Box::new(Mesh { mesh })),
            inradius,
        ))
    }

    /// The mesh's stand-in gauge `1 + sd / s` (see [`Obstacle::distance_gauge`]), inside
    /// and outside told by parry's pseudo-normals.
    fn mesh_gauge(&self, mesh: &Mesh, point: &Point) -> (Real, Vector) {
        use crate::math::parry::query::PointQueryWithLocation;
        let mesh = &mesh.mesh;
        self.distance_gauge(
            point,
            &mesh.local_aabb(),
            |local| mesh.project_local_point_and_get_location(&local, false),
            |(triangle, _)| mesh.triangle(triangle).normal(),
        )
    }
}

/// Half the thinnest wall of a mesh: ray casts inward from every facet centre (along its
/// normal) and every vertex (along its pseudo-normal).
#[cfg(feature = "dim3")]
fn mesh_half_thickness(mesh: &TriMesh, scale: Real) -> Real {
    let facets = (0..mesh.indices().len() as u32).filter_map(|index| {
        let triangle = mesh.triangle(index);
        triangle
            .normal()
            .map(|normal| (triangle.center(), normal.into_inner()))
    });
    let vertices = mesh
        .pseudo_normals()
        .into_iter()
        .flat_map(|pseudo_normals| {
            mesh.vertices()
                .iter()
                .copied()
                .zip(pseudo_normals.vertices_pseudo_normal.iter().copied())
        });
    half_thinnest_wall(mesh, facets.chain(vertices), scale)
}

/// Half the shortest of the inward ray casts from boundary points `(origin, outward)` to the
/// far side of a closed boundary (half of `scale`, the boundary's extent, if none hits): the
/// stand-in inradius of a mesh or polygon. A sample, not a bound: a wall thinner between the
/// samples goes unseen.
fn half_thinnest_wall(
    boundary: &impl crate::math::parry::query::RayCast,
    casts: impl Iterator<Item = (Point, Vector)>,
    scale: Real,
) -> Real {
    use crate::math::parry::query::Ray;
    // Start just inside, so that the cast does not stop at its own boundary point.
    let nudge = 1e-9 * scale;
    let thinnest = casts
        .filter_map(|(origin, outward)| {
            let inward = nalgebra::Unit::try_new(-outward, 1e-300)?.into_inner();
            let ray = Ray::new(origin + inward * nudge, inward);
            boundary
                .cast_local_ray(&ray, 2.0 * scale, false)
                .map(|toi| toi + nudge)
        })
        .fold(Real::INFINITY, Real::min);
    if thinnest.is_finite() {
        0.5 * thinnest
    } else {
        0.5 * scale
    }
}

/// Beyond ~1.3e154 (a coordinate in the obstacle's frame) a point's squared distance to a mesh
/// or polygon overflows in parry's projection, which then panics: points beyond this, a
/// margin below that, take [`Obstacle::far_gauge`].
const FAR_COORDINATE: Real = 1e150;

impl Obstacle {
    /// The stand-in gauge `1 + sd / s` of a point so far out (a coordinate beyond
    /// `FAR_COORDINATE`) that the obstacle is a point beside its distance: `sd = |local|`,
    /// off by the obstacle's size, ~1e-140 relative at most for a sane obstacle. None nearer.
    fn far_gauge(&self, local: &Point) -> Option<(Real, Vector)> {
        let largest = local.coords.amax();
        if largest <= FAR_COORDINATE || largest.is_nan() {
            return None;
        }
        if largest.is_infinite() {
            return Some((Real::INFINITY, Vector::zeros()));
        }
        // The norm of the scaled vector: the plain norm squares past the largest double.
        let scaled = local.coords / largest;
        let scaled_norm = scaled.norm();
        Some((
            1.0 + largest * scaled_norm / self.inradius,
            self.rotation_matrix * (scaled / scaled_norm) / self.inradius,
        ))
    }

    /// The stand-in gauge of a mesh or polygon, `1 + sd / s`, from `project` (parry's
    /// projection of a point in the obstacle's frame onto the boundary, with the feature it
    /// lands on); its gradient is the unit vector from the nearest boundary point, outward
    /// (`facet_normal` of that feature on the boundary itself), over `s`. `bounds` is the
    /// boundary's box in the obstacle's frame.
    ///
    /// Far out, parry's answer needs two corrections: the features tie in distance to rounding
    /// and the side the kept one's normal tells may be the far one (a point 1e20 from a unit
    /// cube mesh came out inside), so a point outside the box is outside; and beyond
    /// `FAR_COORDINATE` the projection squares past the largest double and panics, so
    /// [`far_gauge`](Self::far_gauge) answers instead.
    fn distance_gauge<Feature>(
        &self,
        point: &Point,
        bounds: &Aabb,
        project: impl FnOnce(Point) -> (crate::math::parry::query::PointProjection, Feature),
        facet_normal: impl FnOnce(Feature) -> Option<nalgebra::Unit<Vector>>,
    ) -> (Real, Vector) {
        let local = Point::from(self.local_point(point));
        if let Some(far) = self.far_gauge(&local) {
            return far;
        }
        let (mut projection, feature) = project(local);
        projection.is_inside &= bounds.contains_local_point(&local);
        let offset = local - projection.point;
        let distance = offset.norm();
        let sign = if projection.is_inside { -1.0 } else { 1.0 };
        let local_gradient = if distance > 1e-14 * self.inradius {
            offset * (sign / distance)
        } else {
            facet_normal(feature).map_or(Vector::zeros(), |n| n.into_inner())
        };
        (
            1.0 + sign * distance / self.inradius,
            self.rotation_matrix * local_gradient / self.inradius,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn finite_difference_gradient(obstacle: &Obstacle, point: &Point) -> Vector {
        let step = 1e-6;
        Vector::from_fn(|i, _| {
            let mut plus = *point;
            let mut minus = *point;
            plus[i] += step;
            minus[i] -= step;
            (obstacle.gauge(&plus) - obstacle.gauge(&minus)) / (2.0 * step)
        })
    }

    #[cfg(feature = "dim2")]
    fn shapes() -> Vec<Obstacle> {
        let pose = Isometry::new(Vector::new(0.3, -0.2), 0.7);
        vec![
            Obstacle::ball(Point::new(0.3, -0.2), 0.8).unwrap(),
            Obstacle::cuboid(pose, Vector::new(1.2, 0.4)).unwrap(),
            Obstacle::capsule(Point::new(-0.5, 0.1), Point::new(0.9, 0.6), 0.3).unwrap(),
            Obstacle::convex_hull(&[
                Point::new(-1.0, -0.5),
                Point::new(1.5, -0.4),
                Point::new(0.8, 1.1),
                Point::new(-0.7, 0.9),
            ])
            .unwrap(),
        ]
    }

    #[cfg(feature = "dim3")]
    fn shapes() -> Vec<Obstacle> {
        let rotation = Rotation::from_euler_angles(0.3, -0.5, 0.9);
        let pose = Isometry::from_parts(Vector::new(0.3, -0.2, 0.1).into(), rotation);
        let cube = |s: Real| {
            let v: Vec<Point> = (0..8)
                .map(|i| {
                    Point::new(
                        if i & 1 == 0 { -s } else { s },
                        if i & 2 == 0 { -s } else { s },
                        if i & 4 == 0 { -s } else { s },
                    )
                })
                .collect();
            v
        };
        let hull_points: Vec<Point> = cube(1.0)
            .into_iter()
            .enumerate()
            .map(|(i, p)| p + Vector::new(0.1 * i as Real, 0.0, 0.05))
            .collect();
        vec![
            Obstacle::ball(Point::new(0.3, -0.2, 0.1), 0.8).unwrap(),
            Obstacle::cuboid(pose, Vector::new(1.2, 0.4, 0.7)).unwrap(),
            Obstacle::capsule(Point::new(-0.5, 0.1, 0.2), Point::new(0.9, 0.6, -0.3), 0.3).unwrap(),
            Obstacle::cylinder(Point::new(-0.5, 0.1, 0.2), Point::new(0.9, 0.6, -0.3), 0.3)
                .unwrap(),
            Obstacle::convex_hull(&hull_points).unwrap(),
        ]
    }

    /// A sample of points around each shape, from a fixed lattice.
    fn sample_points() -> Vec<Point> {
        let mut points = Vec::new();
        let steps = [-2.1, -1.3, -0.55, -0.05, 0.4, 0.95, 1.7];
        #[cfg(feature = "dim2")]
        for x in steps {
            for y in steps {
                points.push(Point::new(x, y));
            }
        }
        #[cfg(feature = "dim3")]
        for x in steps {
            for y in steps {
                for z in [-1.4, 0.15, 1.2] {
                    points.push(Point::new(x, y, z));
                }
            }
        }
        points
    }

    /// Reference gauge: bisection on `t` for the containment test of parry's own point query
    /// on the shape scaled about its centre (independent of our closed forms).
    fn reference_gauge(obstacle: &Obstacle, point: &Point) -> Real {
        use crate::math::parry::query::PointQuery;
        let local = Point::from(obstacle.local_point(point));
        let inside = |t: Real| -> bool {
            let scaled = Point::from(local.coords / t);
            match &obstacle.shape {
                Shape::Ball(s) => s.contains_local_point(&scaled),
                Shape::Cuboid(s) => s.contains_local_point(&scaled),
                Shape::Capsule(s) => s.contains_local_point(&scaled),
                #[cfg(feature = "dim3")]
                Shape::Cylinder(s) => s.contains_local_point(&scaled),
                Shape::Polytope(s) => s.hull.contains_local_point(&scaled),
                _ => unreachable!(),
            }
        };
        let (mut low, mut high) = (1e-6, 1e3);
        for _ in 0..200 {
            let middle = 0.5 * (low + high);
            if inside(middle) {
                high = middle;
            } else {
                low = middle;
            }
        }
        high
    }

    #[test]
    fn gauges_match_parrys_containment_and_gradients_match_finite_differences() {
        for obstacle in shapes() {
            for point in sample_points() {
                let (gauge, gradient) = obstacle.gauge_and_gradient(&point);
                let reference = reference_gauge(&obstacle, &point);
                assert!(
                    (gauge - reference).abs() <= 1e-9 * reference.max(1.0),
                    "{:?} at {point}: {gauge} vs {reference}",
                    obstacle.kind()
                );
                // Away from the creases (facet or cap junctions) the gauge is smooth.
                let numeric = finite_difference_gradient(&obstacle, &point);
                if (numeric - gradient).norm() > 1e-5 * gradient.norm().max(1.0) {
                    let step = 1e-4;
                    let nearby_gradients = (0..DIM).all(|i| {
                        let mut moved = point;
                        moved[i] += step;
                        (obstacle.gauge_and_gradient(&moved).1 - gradient).norm() < 1e-9
                    });
                    assert!(
                        !nearby_gradients,
                        "{:?} at {point}: gradient {gradient} vs {numeric}",
                        obstacle.kind()
                    );
                }
                // Euler's relation for a degree-one function: grad g . (x - c) = g.
                let euler = gradient.dot(&(point - obstacle.centre()));
                assert!((euler - gauge).abs() <= 1e-9 * gauge.max(1.0));
            }
        }
    }

    #[test]
    fn far_points_and_extreme_directions_give_numbers_not_panics() {
        #[cfg(feature = "dim2")]
        let boundary =
            Obstacle::polygon(L_OUTLINE.iter().map(|&(x, y)| Point::new(x, y)).collect()).unwrap();
        #[cfg(feature = "dim3")]
        let boundary = {
            let (vertices, triangles) = cube_mesh(0.5);
            Obstacle::triangle_mesh(vertices, triangles).unwrap()
        };
        for obstacle in shapes().into_iter().chain([boundary]) {
            for scale in [1e20, 1e149, 1e151, 1e155, 1e200, 1e300, 1.7e308] {
                for k in 0..DIM {
                    let mut point = Point::origin();
                    point[k] = if k % 2 == 0 { scale } else { -scale };
                    let (gauge, gradient) = obstacle.gauge_and_gradient(&point);
                    assert!(
                        gauge > 1.0 && !gradient.iter().any(|g| g.is_nan()),
                        "{:?} at {point}: {gauge}",
                        obstacle.kind()
                    );
                    // A polygon's or mesh's stand-in gauge is `1 + distance / s`.
                    if matches!(
                        obstacle.kind(),
                        ObstacleKind::Polygon | ObstacleKind::TriangleMesh
                    ) {
                        let expected = 1.0 + scale / obstacle.inradius();
                        assert!(
                            gauge == expected || (gauge - expected).abs() <= 1e-9 * expected,
                            "{:?}: {gauge} vs {expected}",
                            obstacle.kind()
                        );
                    }
                }
            }
            // The support function at the zero direction is 0 (n . x for any x), at a huge
            // direction the huge number it is (homogeneous), and never NaN.
            assert_eq!(
                obstacle.support_function(&Vector::zeros()),
                0.0,
                "{:?}",
                obstacle.kind()
            );
            let value = obstacle.support_function(&Vector::repeat(1e150));
            let reference = 1e150 * obstacle.support_function(&Vector::repeat(1.0));
            assert!(
                (value - reference).abs() <= 1e-9 * reference.abs(),
                "{:?}: {value} vs {reference}",
                obstacle.kind()
            );
            assert!(!obstacle.support_function(&Vector::repeat(1e308)).is_nan());
            // A ball's support is `|n| r`, also where parry's normalisation of `n` overflows.
            if obstacle.kind() == ObstacleKind::Ball {
                let value = obstacle.local_support_value(&Vector::repeat(1e200));
                let reference = 1e200 * obstacle.local_support_value(&Vector::repeat(1.0));
                assert!(
                    (value - reference).abs() <= 1e-12 * reference,
                    "{value} vs {reference}"
                );
            }
        }
    }

    #[test]
    fn inradius_ball_is_inside_and_support_is_on_the_surface() {
        for obstacle in shapes() {
            for point in sample_points() {
                let direction = point.coords;
                if direction.norm() == 0.0 {
                    continue;
                }
                let unit = direction.normalize();
                let inner = obstacle.centre() + unit * (obstacle.inradius() * (1.0 - 1e-12));
                assert!(obstacle.contains(&inner), "{:?}", obstacle.kind());
                let support =
                    obstacle.pose() * obstacle.local_support_point(&obstacle.local_vector(&unit));
                assert!(
                    (obstacle.gauge(&support) - 1.0).abs() < 1e-9,
                    "{:?}",
                    obstacle.kind()
                );
                // The support function bounds n . x over surface points in every direction.
                let surface = obstacle.surface_point(&direction).unwrap();
                assert!(unit.dot(&surface.coords) <= obstacle.support_function(&unit) + 1e-12);
                assert!((obstacle.gauge(&surface) - 1.0).abs() < 1e-12);
                let bound = obstacle.gauge_of_direction(&direction);
                for side in [direction, -direction] {
                    let gauge = obstacle.gauge(&(obstacle.centre() + side));
                    assert!(
                        gauge <= bound * (1.0 + 1e-12),
                        "{:?}: {gauge} > {bound}",
                        obstacle.kind()
                    );
                }
            }
            let aabb = obstacle.aabb();
            for point in sample_points() {
                if obstacle.contains(&point) {
                    assert!(aabb.contains_local_point(&point));
                }
            }
        }
    }

    #[test]
    fn bad_shapes_name_their_field() {
        let field = |result: Result<Obstacle, Error>| match result {
            Err(Error::InvalidObstacle { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(Obstacle::ball(Point::origin(), 0.0)), "radius");
        assert_eq!(field(Obstacle::ball(Point::origin(), Real::NAN)), "radius");
        let mut bad = Point::origin();
        bad[0] = Real::INFINITY;
        assert_eq!(field(Obstacle::ball(bad, 1.0)), "centre");
        assert_eq!(
            field(Obstacle::cuboid(Isometry::identity(), Vector::repeat(-1.0))),
            "half_extents"
        );
        assert_eq!(field(Obstacle::capsule(Point::origin(), bad, 1.0)), "end");
        let flat: Vec<Point> = (0..6)
            .map(|i| {
                let mut p = Point::origin();
                p[0] = i as Real;
                p
            })
            .collect();
        assert_eq!(field(Obstacle::convex_hull(&flat)), "points");
        assert_eq!(field(Obstacle::convex_hull(&flat[..2])), "points");
    }

    /// An L: the union of the boxes [0, 2] x [0, 1] and [0, 1] x [0, 2], counter-clockwise.
    #[cfg(feature = "dim2")]
    const L_OUTLINE: [(Real, Real); 6] = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ];

    #[cfg(feature = "dim2")]
    #[test]
    fn an_l_polygon_matches_its_two_boxes() {
        let vertices: Vec<Point> = L_OUTLINE
            .iter()
            .map(|&(x, y)| Point::new(x - 0.7, y - 0.4))
            .collect();
        let polygon = Obstacle::polygon(vertices.clone()).unwrap();
        let clockwise = Obstacle::polygon(vertices.iter().rev().copied().collect()).unwrap();
        let boxes = [
            Obstacle::cuboid(Isometry::translation(0.3, 0.1), Vector::new(1.0, 0.5)).unwrap(),
            Obstacle::cuboid(Isometry::translation(-0.2, 1.1), Vector::new(0.5, 0.5)).unwrap(),
        ];
        assert!(!polygon.is_convex());
        assert!(
            (polygon.inradius() - 0.5).abs() < 1e-6,
            "{}",
            polygon.inradius()
        );
        for point in sample_points() {
            let inside = boxes.iter().any(|b| b.gauge(&point) < 1.0);
            assert_eq!(polygon.contains(&point), inside, "{point}");
            assert_eq!(clockwise.contains(&point), inside, "{point}");
            if !inside {
                // Outside, the stand-in gauge is 1 + distance / s.
                let distance = boxes
                    .iter()
                    .map(|b| {
                        let q = b.local_point(&point);
                        let h = match &b.shape {
                            Shape::Cuboid(c) => c.half_extents,
                            _ => unreachable!(),
                        };
                        (q.abs() - h).map(|v| v.max(0.0)).norm()
                    })
                    .fold(Real::INFINITY, Real::min);
                let expected = 1.0 + distance / polygon.inradius();
                assert!((polygon.gauge(&point) - expected).abs() < 1e-9, "{point}");
            }
        }
        let field = |result: Result<Obstacle, Error>| match result {
            Err(Error::InvalidObstacle { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let bowtie = vec![
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        assert_eq!(field(Obstacle::polygon(bowtie)), "vertices");
        let mut repeated = vertices.clone();
        repeated.push(vertices[2]);
        assert_eq!(field(Obstacle::polygon(repeated)), "vertices");
        let line = vec![
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(2.0, 0.0),
        ];
        assert_eq!(field(Obstacle::polygon(line)), "vertices");
        assert_eq!(field(Obstacle::polygon(vertices[..2].to_vec())), "vertices");
    }

    #[cfg(feature = "dim3")]
    fn cube_mesh(half: Real) -> (Vec<Point>, Vec<[u32; 3]>) {
        let vertices: Vec<Point> = (0..8)
            .map(|i| {
                Point::new(
                    if i & 1 == 0 { -half } else { half },
                    if i & 2 == 0 { -half } else { half },
                    if i & 4 == 0 { -half } else { half },
                )
            })
            .collect();
        // Outward-wound faces of the cube with vertex bits (x, y, z).
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let triangles = quads
            .iter()
            .flat_map(|q: &[u32; 4]| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        (vertices, triangles)
    }

    #[cfg(feature = "dim3")]
    #[test]
    fn a_cube_mesh_matches_the_cuboid() {
        let (vertices, triangles) = cube_mesh(0.5);
        let mesh = Obstacle::triangle_mesh(vertices.clone(), triangles.clone()).unwrap();
        let inward: Vec<[u32; 3]> = triangles.iter().map(|t| [t[0], t[2], t[1]]).collect();
        let flipped = Obstacle::triangle_mesh(vertices.clone(), inward).unwrap();
        let cuboid = Obstacle::cuboid(Isometry::identity(), Vector::repeat(0.5)).unwrap();
        assert!((mesh.inradius() - 0.5).abs() < 1e-6);
        assert!(!mesh.is_convex());
        for point in sample_points() {
            let point = Point::from(point.coords * 0.5);
            assert_eq!(mesh.contains(&point), cuboid.contains(&point), "{point}");
            assert_eq!(flipped.contains(&point), cuboid.contains(&point), "{point}");
            // Outside, the stand-in gauge is 1 + distance / s.
            if !cuboid.contains(&point) {
                let distance = (point.coords - point.coords.map(|v| v.clamp(-0.5, 0.5))).norm();
                let expected = 1.0 + distance / mesh.inradius();
                assert!((mesh.gauge(&point) - expected).abs() < 1e-9);
            }
            let numeric = finite_difference_gradient(&mesh, &point);
            let (_, gradient) = mesh.gauge_and_gradient(&point);
            assert!(gradient.norm() <= 1.0 / mesh.inradius() + 1e-9);
            let _ = numeric;
        }
        let mut open = triangles.clone();
        open.pop();
        assert!(matches!(
            Obstacle::triangle_mesh(vertices.clone(), open),
            Err(Error::InvalidObstacle {
                field: "triangles",
                ..
            })
        ));
        let mut out_of_range = triangles;
        out_of_range[0][0] = 99;
        assert!(matches!(
            Obstacle::triangle_mesh(vertices, out_of_range),
            Err(Error::InvalidObstacle {
                field: "triangles",
                ..
            })
        ));
    }
}
