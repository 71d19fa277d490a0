//! Superellipses (2D) and superellipsoids (3D): the obstacles of the paper's eq. (8), evaluated
//! through their gauge.
//!
//! In the obstacle's own frame, with semi-axes `a_i` and exponents `eps_i` in (0, 1], the gauge
//! (Minkowski functional) is
//!
//! ```text
//! 2D:  g(y) = || (y1/a1, y2/a2) ||_p1                      p1 = 2/eps
//! 3D:  g(y) = || ( ||(y1/a1, y2/a2)||_p1 , y3/a3 ) ||_p2    p1 = 2/eps1, p2 = 2/eps2
//! ```
//!
//! It equals `F^(eps2/2)` for the paper's inside-outside function `F`, so the surface is
//! `g = 1`, the inside `g < 1`; unlike `F` it is positively homogeneous (`g(λy) = λ g(y)`),
//! convex, and grows like distance, which keeps every solver step well scaled. Every p-norm is
//! evaluated scaled by its largest component, so that `|v|^p` with `p = 20` neither overflows
//! nor underflows.

use crate::error::Error;
use crate::math::{Aabb, Exponents, Isometry, Point, Real, Vector, DIM};
use nalgebra::SMatrix;

/// A superellipse (2D) or superellipsoid (3D) obstacle with a pose.
///
/// ```
/// # use hypersnake2d::{Point, Superquadric};
/// // A rounded square of half-width 1 centred at (3, 0), turned by 30 degrees.
/// let block = Superquadric::superellipse(
///     Point::new(3.0, 0.0), 30f64.to_radians(), [1.0, 1.0], 0.2).unwrap();
/// assert!(block.contains(&Point::new(3.0, 0.5)));
/// assert!((block.gauge(&Point::new(5.0, 0.0)) - 2.0 * block.gauge(&Point::new(4.0, 0.0))).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Superquadric {
    pose: Isometry,
    semi_axes: Vector,
    exponents: Exponents,
    // Derived once at construction: the hot path reads these, never the pose.
    inverse_axes: Vector,
    powers: Exponents,
    // The dual exponents q = p/(p-1) of the support function (the dual nested norm).
    dual_powers: Exponents,
    // 2^(1/p) per level: `||(u, v)||_p <= 2^(1/p) max(|u|, |v|)`, for the cheap gauge bound
    // (and, over sqrt 2 and into it, the cheap gauge floor's and support ceiling's factors).
    max_norm_factors: Exponents,
    rotation_matrix: SMatrix<Real, DIM, DIM>,
    inradius: Real,
}

/// `||(u, v)||_p` and its two partial derivatives, scaled so that no power over- or
/// underflows, defined (as zero) where the norm is not differentiable at the origin.
#[inline]
fn scaled_p_norm(u: Real, v: Real, p: Real) -> (Real, Real, Real) {
    let (abs_u, abs_v) = (u.abs(), v.abs());
    let largest = abs_u.max(abs_v);
    if largest == 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let smallest = abs_u.min(abs_v);
    let ratio = if largest.is_infinite() {
        if smallest.is_infinite() {
            1.0
        } else {
            0.0
        }
    } else {
        smallest / largest
    };
    if p == 2.0 {
        // The Euclidean norm without `hypot` (ratio <= 1: nothing over- or underflows).
        let norm = largest * (1.0 + ratio * ratio).sqrt();
        return (norm, u / norm, v / norm);
    }
    let ratio_p = ratio.powf(p);
    // Below half an ulp of 1 the sum rounds to 1, whose every power is 1: no second `powf`.
    let scale = if ratio_p <= 0.5 * Real::EPSILON {
        1.0
    } else {
        (1.0 + ratio_p).powf(1.0 / p)
    };
    let norm = largest * scale;
    // d norm / d largest = (largest / norm)^(p-1) = scale / (1 + ratio^p);
    // d norm / d smallest = ratio^(p-1) times that.
    let weight_largest = scale / (1.0 + ratio_p);
    let weight_smallest = if ratio > 0.0 {
        ratio_p / ratio * weight_largest
    } else {
        0.0
    };
    let (du, dv) = signed_derivatives(u, v, weight_largest, weight_smallest);
    (norm, du, dv)
}

/// The partial derivatives of `||(u, v)||_p` in `u` and `v` from those with respect to the
/// larger and the smaller magnitude.
#[inline]
fn signed_derivatives(
    u: Real,
    v: Real,
    weight_largest: Real,
    weight_smallest: Real,
) -> (Real, Real) {
    let (du, dv) = if u.abs() >= v.abs() {
        (weight_largest, weight_smallest)
    } else {
        (weight_smallest, weight_largest)
    };
    (du.copysign(u), dv.copysign(v))
}

fn check_exponent(value: Real, field: &'static str) -> Result<(), Error> {
    if value > 0.0 && value <= 1.0 {
        Ok(())
    } else {
        Err(Error::InvalidObstacle {
            obstacle: None,
            field,
            value,
            expected: "a number in (0, 1]",
        })
    }
}

impl Superquadric {
    /// An obstacle from its pose, its semi-axes and its exponents (`[eps]` in 2D,
    /// `[eps1, eps2]` in 3D).
    ///
    /// Semi-axes must be positive and finite, exponents in (0, 1] (eps > 1 would not be
    /// convex), the pose finite; otherwise [`Error::InvalidObstacle`] names the field.
    ///
    /// ```
    /// # use hypersnake2d::{Isometry, Superquadric, Vector, math::Exponents};
    /// let ellipse = Superquadric::new(Isometry::translation(1.0, 2.0), Vector::new(2.0, 1.0), [1.0]);
    /// assert!(ellipse.is_ok());
    /// ```
    pub fn new(pose: Isometry, semi_axes: Vector, exponents: Exponents) -> Result<Self, Error> {
        for value in pose.translation.vector.iter() {
            if !value.is_finite() {
                return Err(Error::InvalidObstacle {
                    obstacle: None,
                    field: "centre",
                    value: *value,
                    expected: "a finite number",
                });
            }
        }
        let rotation_matrix = pose.rotation.to_rotation_matrix().into_inner();
        for value in rotation_matrix.iter() {
            if !value.is_finite() {
                return Err(Error::InvalidObstacle {
                    obstacle: None,
                    field: "rotation",
                    value: *value,
                    expected: "a finite rotation",
                });
            }
        }
        for value in semi_axes.iter() {
            if !(value.is_finite() && *value > 0.0) {
                return Err(Error::InvalidObstacle {
                    obstacle: None,
                    field: "semi_axes",
                    value: *value,
                    expected: "a positive finite number",
                });
            }
        }
        for value in exponents.iter() {
            check_exponent(*value, "exponents")?;
        }
        let mut powers = exponents;
        for power in powers.iter_mut() {
            *power = 2.0 / *power;
        }
        let mut dual_powers = powers;
        for power in dual_powers.iter_mut() {
            *power = *power / (*power - 1.0);
        }
        let mut max_norm_factors = powers;
        for factor in max_norm_factors.iter_mut() {
            *factor = Real::powf(2.0, 1.0 / *factor);
        }
        Ok(Self {
            pose,
            semi_axes,
            exponents,
            inverse_axes: semi_axes.map(|a| 1.0 / a),
            powers,
            dual_powers,
            max_norm_factors,
            rotation_matrix,
            // With every exponent <= 1 the body contains the ellipsoid of the same semi-axes,
            // so it contains the ball of the smallest semi-axis: 1/inradius bounds |grad g|.
            inradius: semi_axes.min(),
        })
    }

    /// The obstacle's pose (rotation, then translation to its centre).
    pub fn pose(&self) -> &Isometry {
        &self.pose
    }

    /// The obstacle's centre.
    pub fn centre(&self) -> Point {
        self.pose.translation.vector.into()
    }

    /// The semi-axes `a_i` in the obstacle's own frame.
    pub fn semi_axes(&self) -> &Vector {
        &self.semi_axes
    }

    /// The exponents: `[eps]` in 2D, `[eps1, eps2]` in 3D.
    pub fn exponents(&self) -> &Exponents {
        &self.exponents
    }

    /// The radius of a ball about the centre that lies inside the obstacle (the smallest
    /// semi-axis). Its inverse bounds the gauge's gradient.
    pub fn inradius(&self) -> Real {
        self.inradius
    }

    /// An axis-aligned box that contains the obstacle (the rotated box of the semi-axes).
    ///
    /// ```
    /// # use hypersnake2d::{Point, Superquadric};
    /// let disc = Superquadric::superellipse(Point::new(1.0, 0.0), 0.0, [2.0, 1.0], 1.0).unwrap();
    /// let aabb = disc.aabb();
    /// assert_eq!(aabb.mins, Point::new(-1.0, -1.0));
    /// ```
    pub fn aabb(&self) -> Aabb {
        let half_extents = self.rotation_matrix.abs() * self.semi_axes;
        Aabb::from_half_extents(self.centre(), half_extents)
    }

    #[inline]
    fn local_point(&self, point: &Point) -> Vector {
        self.rotation_matrix
            .tr_mul(&(point.coords - self.pose.translation.vector))
    }

    /// The gauge `g` at a point: < 1 inside, 1 on the surface, > 1 outside; homogeneous of
    /// degree one about the centre.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Superquadric};
    /// let unit_circle = Superquadric::superellipse(Point::origin(), 0.0, [1.0, 1.0], 1.0).unwrap();
    /// assert!((unit_circle.gauge(&Point::new(3.0, 4.0)) - 5.0).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn gauge(&self, point: &Point) -> Real {
        self.gauge_and_gradient(point).0
    }

    /// The gauge of a displacement from the centre (the obstacle's norm of `direction`): how
    /// many obstacle "radii" long it is in that direction. A norm: subadditive and symmetric.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Superquadric, Vector};
    /// let ellipse = Superquadric::superellipse(Point::new(5.0, 5.0), 0.0, [2.0, 1.0], 1.0).unwrap();
    /// assert!((ellipse.gauge_of_direction(&Vector::new(1.0, 0.0)) - 0.5).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn gauge_of_direction(&self, direction: &Vector) -> Real {
        let scaled = self
            .rotation_matrix
            .tr_mul(direction)
            .component_mul(&self.inverse_axes);
        self.scaled_gauge(&scaled).0
    }

    /// The gauge and its gradient at a point given in the superquadric's own frame (centred,
    /// unrotated), the gradient in that frame.
    #[inline]
    pub(crate) fn local_gauge_and_gradient(&self, local: &Vector) -> (Real, Vector) {
        let (gauge, gradient) = self.scaled_gauge(&local.component_mul(&self.inverse_axes));
        (gauge, gradient.component_mul(&self.inverse_axes))
    }

    /// An upper bound on [`gauge_of_direction`](Self::gauge_of_direction) without `powf`, at
    /// most `2^(1/2 - 1/p)` above it per level of the nested norm (exact along the axes). Every
    /// `p = 2/eps >= 2`, so `||(u, v)||_p` is at most both `||(u, v)||_2` and
    /// `2^(1/p) max(|u|, |v|)`; both bounds grow with `|u|` and `|v|`, so they compose through
    /// the nesting. The arc walk's certified reaches only need an upper bound, and take two
    /// directions' gauges an iteration: the exact ones were most of a walk's `powf` calls.
    #[inline]
    pub(crate) fn gauge_of_direction_bound(&self, direction: &Vector) -> Real {
        let scaled = self
            .rotation_matrix
            .tr_mul(direction)
            .component_mul(&self.inverse_axes);
        let bound = |u: Real, v: Real, factor: Real| {
            let (u, v) = (u.abs(), v.abs());
            let largest = u.max(v);
            if largest == 0.0 {
                return 0.0;
            }
            let ratio = u.min(v) / largest;
            largest * (1.0 + ratio * ratio).sqrt().min(factor)
        };
        through_nesting(&scaled, &self.max_norm_factors, bound)
    }

    /// A floor of [`gauge`](Self::gauge) without `powf`: every `p = 2/eps >= 2`, so
    /// `||(u, v)||_p` is at least both `max(|u|, |v|)` and `2^(1/p - 1/2) ||(u, v)||_2`; both
    /// floors grow with `|u|` and `|v|`, so they compose through the nesting. Exact for an
    /// ellipse or ellipsoid (`p = 2`) up to rounding (a few ulps, with the factor's), which the
    /// last factor takes off.
    #[inline]
    pub(crate) fn gauge_floor(&self, point: &Point) -> Real {
        use std::f64::consts::FRAC_1_SQRT_2;
        let scaled = self.local_point(point).component_mul(&self.inverse_axes);
        // 2^(1/p - 1/2) = 2^(1/p) / sqrt 2.
        let floor = |u: Real, v: Real, factor: Real| {
            let (u, v) = (u.abs(), v.abs());
            (factor * FRAC_1_SQRT_2 * (u * u + v * v).sqrt()).max(u.max(v))
        };
        through_nesting(&scaled, &self.max_norm_factors, floor) * (1.0 - 16.0 * Real::EPSILON)
    }

    /// A ceiling of [`support_function`](Self::support_function) without `powf`: the dual
    /// norm's exponents are `q = p/(p-1)` in `(1, 2]`, so `||(u, v)||_q` is at most both
    /// `|u| + |v|` and `2^(1/q - 1/2) ||(u, v)||_2`, which compose through the nesting as the
    /// gauge's floors do. Any unit `n` then certifies that a segment `a`-`b` keeps at least
    /// `min(n . a, n . b) - support_ceiling(n)` from the obstacle.
    #[inline]
    pub(crate) fn support_ceiling(&self, direction: &Vector) -> Real {
        use std::f64::consts::SQRT_2;
        let weighted = self
            .rotation_matrix
            .tr_mul(direction)
            .component_mul(&self.semi_axes);
        // 2^(1/q - 1/2) = 2^(1/2 - 1/p) = sqrt 2 / 2^(1/p).
        let ceiling = |u: Real, v: Real, factor: Real| {
            let (u, v) = (u.abs(), v.abs());
            (SQRT_2 / factor * (u * u + v * v).sqrt()).min(u + v)
        };
        let value = through_nesting(&weighted, &self.max_norm_factors, ceiling);
        let offset = direction.dot(&self.pose.translation.vector);
        // Rounding: a few ulps of the terms' sizes, added.
        offset + value * (1.0 + 16.0 * Real::EPSILON) + 16.0 * Real::EPSILON * offset.abs()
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

    /// The gauge and its gradient with respect to the point, in world coordinates. At the
    /// centre, where the gauge is not differentiable, the gradient is zero (never NaN).
    ///
    /// ```
    /// # use hypersnake2d::{Point, Superquadric};
    /// let block = Superquadric::superellipse(Point::origin(), 0.0, [2.0, 1.0], 0.1).unwrap();
    /// let (gauge, gradient) = block.gauge_and_gradient(&Point::new(4.0, 0.0));
    /// assert!((gauge - 2.0).abs() < 1e-12 && (gradient.x - 0.5).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn gauge_and_gradient(&self, point: &Point) -> (Real, Vector) {
        let scaled = self.local_point(point).component_mul(&self.inverse_axes);
        let (gauge, local_gradient) = self.scaled_gauge(&scaled);
        let gradient = self.rotation_matrix * local_gradient.component_mul(&self.inverse_axes);
        (gauge, gradient)
    }

    #[inline]
    fn scaled_gauge(&self, scaled: &Vector) -> (Real, Vector) {
        nested_norm(scaled, &self.powers)
    }

    /// The support function `h(n) = max { n . x : x in the obstacle }` in world coordinates,
    /// for any direction `n` (not necessarily unit): `n . centre` plus the dual nested norm of
    /// `n` (exponents `q = p/(p-1)`) in the obstacle's frame, scaled by the semi-axes.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Superquadric, Vector};
    /// let ellipse = Superquadric::superellipse(Point::new(1.0, 0.0), 0.0, [2.0, 1.0], 1.0).unwrap();
    /// assert!((ellipse.support_function(&Vector::new(1.0, 0.0)) - 3.0).abs() < 1e-15);
    /// assert!((ellipse.support_function(&Vector::new(0.0, -1.0)) - 1.0).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn support_function(&self, direction: &Vector) -> Real {
        let local = self.rotation_matrix.tr_mul(direction);
        direction.dot(&self.pose.translation.vector) + self.local_support(&local).0
    }

    /// The support function and support point in the obstacle's own frame:
    /// `h(d) = N*(a o d)` with `N*` the dual nested norm, and the support point is its gradient
    /// `a o grad N*(a o d)` (on the surface: its gauge is 1). The centre for `d = 0`.
    #[inline]
    pub(crate) fn local_support(&self, direction: &Vector) -> (Real, Vector) {
        let weighted = direction.component_mul(&self.semi_axes);
        let (value, gradient) = nested_norm(&weighted, &self.dual_powers);
        (value, gradient.component_mul(&self.semi_axes))
    }
}

/// parry's support map: the obstacle's furthest point in a direction, in its own frame, so that
/// parry's GJK gives exact Euclidean distances to segments and capsules (the body).
///
/// ```
/// # use hypersnake2d::{Point, Superquadric, Vector};
/// use hypersnake2d::math::parry::shape::SupportMap;
/// let square = Superquadric::superellipse(Point::origin(), 0.0, [1.0, 1.0], 0.1).unwrap();
/// let corner = square.local_support_point(&Vector::new(1.0, 1.0));
/// assert!((square.gauge(&corner) - 1.0).abs() < 1e-12);
/// assert!(corner.x > 0.9 && corner.y > 0.9);
/// ```
impl crate::math::parry::shape::SupportMap for Superquadric {
    #[inline]
    fn local_support_point(&self, direction: &Vector) -> Point {
        Point::from(self.local_support(direction).1)
    }
}

/// A bound `level(u, v, factor)` of one level's p-norm (monotone in `|u|` and `|v|`), applied
/// through the nesting of the gauge's norm with each level's factor: 2D one level, 3D the
/// outer level of the inner one's bound and the third component.
#[inline]
fn through_nesting(
    v: &Vector,
    factors: &Exponents,
    level: impl Fn(Real, Real, Real) -> Real,
) -> Real {
    #[cfg(feature = "dim2")]
    {
        level(v.x, v.y, factors[0])
    }
    #[cfg(feature = "dim3")]
    {
        level(level(v.x, v.y, factors[0]), v.z, factors[1])
    }
}

/// [`scaled_p_norm`] worked from `log2 |u|` and `log2 |v|` as well: `ratio^p` as
/// `exp2(p (log2 small - log2 large))` rather than a division and then a logarithm, and
/// `log2` of the norm handed back with it (the next level's logarithm, free). Returns the norm,
/// its `log2` and its two partial derivatives.
///
/// A gauge is evaluated at every probe of a walk, and each probe waits for the one before: the
/// latency of the chain of dependent steps is what counts. From the three components'
/// logarithms (side by side) the 3D gauge is seven transcendental steps in a row instead of
/// eight and two divisions (3D blocked steps took 0.90-0.93x the time). Accuracy: each logarithm is off by about an ulp of itself, so the
/// exponent `p (log2 small - log2 large)` by about `p |log2 large|` ulps, which shifts
/// `1 + ratio^p` by at most that over `e` ulps: a few ulps of the gauge for components within
/// many orders of magnitude of 1 (`the_p_norm_matches_the_powf_formula`).
#[inline]
fn p_norm_from_logs(
    u: Real,
    v: Real,
    log_u: Real,
    log_v: Real,
    p: Real,
) -> (Real, Real, Real, Real) {
    let (abs_u, abs_v) = (u.abs(), v.abs());
    let largest = abs_u.max(abs_v);
    // The Euclidean case needs no power; zero and infinite sizes take the scaled form's care.
    if p == 2.0 || !(largest > 0.0 && largest < Real::INFINITY) {
        let (norm, du, dv) = scaled_p_norm(u, v, p);
        return (norm, norm.log2(), du, dv);
    }
    let smallest = abs_u.min(abs_v);
    let (log_largest, log_smallest) = if abs_u >= abs_v {
        (log_u, log_v)
    } else {
        (log_v, log_u)
    };
    let ratio_p = (p * (log_smallest - log_largest)).exp2();
    // `1 / p` is worked out alongside, off the chain.
    let inverse_p = 1.0 / p;
    // Below half an ulp of 1 the sum rounds to 1, whose every power is 1.
    let log_scale = if ratio_p <= 0.5 * Real::EPSILON {
        0.0
    } else {
        (1.0 + ratio_p).log2() * inverse_p
    };
    let scale = log_scale.exp2();
    let norm = largest * scale;
    // As in `scaled_p_norm`: d norm / d largest = scale / (1 + ratio^p), and the smallest's
    // derivative is ratio^(p-1) = ratio^p (largest / smallest) times that.
    let weight_largest = scale / (1.0 + ratio_p);
    // Far apart in size (a subnormal beside 1), ratio^p underflows (or keeps only a few bits,
    // subnormal) and largest / smallest overflows: ratio^(p-1) from the logarithms then, which
    // stays finite and exact and, for p near 1 (a box-like dual norm), far from 0.
    let weight_smallest = if smallest > 0.0 {
        let direct = ratio_p * (largest / smallest);
        if ratio_p >= Real::MIN_POSITIVE && direct.is_finite() {
            direct * weight_largest
        } else {
            ((p - 1.0) * (log_smallest - log_largest)).exp2() * weight_largest
        }
    } else {
        0.0
    };
    let (du, dv) = signed_derivatives(u, v, weight_largest, weight_smallest);
    (norm, log_largest + log_scale, du, dv)
}

/// The nested p-norm of the superquadric's gauge (2D: one p-norm; 3D: a p2-norm of a p1-norm
/// and the third component) and its gradient, by [`p_norm_from_logs`].
#[cfg(feature = "dim2")]
#[inline]
fn nested_norm(v: &Vector, powers: &Exponents) -> (Real, Vector) {
    let (log_x, log_y) = (v.x.abs().log2(), v.y.abs().log2());
    let (norm, _, d1, d2) = p_norm_from_logs(v.x, v.y, log_x, log_y, powers[0]);
    (norm, Vector::new(d1, d2))
}

#[cfg(feature = "dim3")]
#[inline]
fn nested_norm(v: &Vector, powers: &Exponents) -> (Real, Vector) {
    let (log_x, log_y, log_z) = (v.x.abs().log2(), v.y.abs().log2(), v.z.abs().log2());
    let (inner, log_inner, d1, d2) = p_norm_from_logs(v.x, v.y, log_x, log_y, powers[0]);
    let (norm, _, d_inner, d3) = p_norm_from_logs(inner, v.z, log_inner, log_z, powers[1]);
    (norm, Vector::new(d_inner * d1, d_inner * d2, d3))
}

#[cfg(feature = "dim2")]
impl Superquadric {
    /// A superellipse: centre, rotation angle (radians), semi-axes `[a1, a2]`, exponent eps.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Superquadric};
    /// let squircle = Superquadric::superellipse(Point::new(0.0, 2.0), 0.0, [1.0, 0.5], 0.25).unwrap();
    /// assert!(!squircle.contains(&Point::origin()));
    /// ```
    pub fn superellipse(
        centre: Point,
        angle: Real,
        semi_axes: [Real; 2],
        exponent: Real,
    ) -> Result<Self, Error> {
        if !angle.is_finite() {
            return Err(Error::InvalidObstacle {
                obstacle: None,
                field: "angle",
                value: angle,
                expected: "a finite number",
            });
        }
        Self::new(
            Isometry::new(centre.coords, angle),
            Vector::from(semi_axes),
            [exponent],
        )
    }
}

#[cfg(feature = "dim3")]
impl Superquadric {
    /// A superellipsoid: centre, rotation, semi-axes `[a1, a2, a3]`, exponents `[eps1, eps2]`
    /// (eps1 shapes the cross-section in the local x-y plane, eps2 the profile along z).
    ///
    /// ```
    /// # use hypersnake3d::{Point, Rotation, Superquadric};
    /// let cylinder_like = Superquadric::superellipsoid(
    ///     Point::new(0.0, 0.0, 5.0), Rotation::identity(), [1.0, 1.0, 3.0], [1.0, 0.1]).unwrap();
    /// assert!(cylinder_like.contains(&Point::new(0.0, 0.9, 7.5)));
    /// ```
    pub fn superellipsoid(
        centre: Point,
        rotation: crate::math::Rotation,
        semi_axes: [Real; 3],
        exponents: [Real; 2],
    ) -> Result<Self, Error> {
        Self::new(
            Isometry::from_parts(centre.coords.into(), rotation),
            Vector::from(semi_axes),
            exponents,
        )
    }
}

#[cfg(test)]
mod tests;
