//! Joint angles: a chain's joints as the head position, a base frame and relative angles, and
//! back (forward kinematics).
//!
//! Link `i` (from 1 at the head) points from joint `i - 1` to joint `i`; its frame `F_i` is a
//! rotation whose first axis is that direction, and `F_0` is the base frame given by the
//! caller (the identity for world axes). Each link carries `DIM - 1` angles relative to the
//! frame in front of it, `F_i = F_{i-1} R(angles of link i)`:
//!
//! - **2D**: one signed angle `alpha_i` in `(-pi, pi]`, `R = rotation by alpha_i`. With the
//!   identity base, `alpha_1` is the absolute heading of link 1 and `alpha_i` (i > 1) the
//!   relative angle of link `i` to link `i - 1` (counter-clockwise positive).
//! - **3D**: a bend `theta_i` in `[0, pi]` and a bend-plane angle `phi_i` in `(-pi, pi]`: in
//!   the frame `F_{i-1}` the link direction is `(cos theta, sin theta cos phi,
//!   sin theta sin phi)`, and `R` is the minimal rotation taking the first axis there (about
//!   the axis `(0, -sin phi, cos phi)` by `theta`), so the frames are parallel-transported
//!   along the chain (no twist). `phi` is 0 when `theta` is 0 or `pi`.
//!
//! Stored as `[alpha_1, ..., alpha_n]` (2D) or `[theta_1, phi_1, ..., theta_n, phi_n]` (3D).

use crate::chain::Chain;
use crate::error::Error;
use crate::math::{Point, Real, Rotation, Vector, DIM};
use std::f64::consts::PI;

/// How many angles each link has relative to the frame in front of it: `DIM - 1`.
///
/// ```
/// # use hypersnake2d::kinematics::ANGLES_PER_LINK;
/// assert_eq!(ANGLES_PER_LINK, 1);
/// ```
pub const ANGLES_PER_LINK: usize = DIM - 1;

/// A chain as joint angles: the head position, the base frame, the link lengths and
/// [`ANGLES_PER_LINK`] angles per link (the convention is stated at the top of `joint_angles.rs`).
///
/// ```
/// # use hypersnake2d::{Point, Rotation, kinematics::JointAngles};
/// let joints = vec![Point::new(0.0, 0.0), Point::new(-1.0, 0.0), Point::new(-1.0, -2.0)];
/// let angles = JointAngles::from_positions(&joints, &Rotation::identity()).unwrap();
/// // Link 1 heads along -x (angle pi); link 2 turns a quarter turn counter-clockwise from it.
/// assert!((angles.angles()[0] - std::f64::consts::PI).abs() < 1e-15);
/// assert!((angles.angles()[1] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// let back = angles.positions();
/// assert!(back.iter().zip(&joints).all(|(a, b)| (a - b).norm() < 1e-15));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct JointAngles {
    head: Point,
    base: Rotation,
    lengths: Vec<Real>,
    angles: Vec<Real>,
}

fn check_finite(field: &'static str, values: &[Real]) -> Result<(), Error> {
    match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, value)) => Err(Error::NonFinite {
            field,
            index,
            value: *value,
        }),
        None => Ok(()),
    }
}

fn check_base(base: &Rotation) -> Result<(), Error> {
    check_finite("base", base.to_rotation_matrix().matrix().as_slice())
}

/// atan2 gives -pi for a negative zero sine; the convention's interval is (-pi, pi].
fn half_open(angle: Real) -> Real {
    if angle <= -PI {
        PI
    } else {
        angle
    }
}

/// The rotation of one link relative to the frame in front of it.
#[cfg(feature = "dim2")]
fn local_rotation(angles: &[Real]) -> Rotation {
    Rotation::new(angles[0])
}

/// The rotation of one link relative to the frame in front of it.
#[cfg(feature = "dim3")]
fn local_rotation(angles: &[Real]) -> Rotation {
    let (theta, phi) = (angles[0], angles[1]);
    let axis = nalgebra::Unit::new_unchecked(Vector::new(0.0, -phi.sin(), phi.cos()));
    Rotation::from_axis_angle(&axis, theta)
}

/// The angles of a unit direction given in the frame in front of it.
#[cfg(feature = "dim2")]
fn local_angles(direction: &Vector, out: &mut Vec<Real>) {
    out.push(half_open(direction.y.atan2(direction.x)));
}

/// The angles of a unit direction given in the frame in front of it.
#[cfg(feature = "dim3")]
fn local_angles(direction: &Vector, out: &mut Vec<Real>) {
    let (y, z) = (direction.y, direction.z);
    let off_axis = y.hypot(z);
    out.push(off_axis.atan2(direction.x));
    out.push(if off_axis == 0.0 {
        0.0
    } else {
        half_open(z.atan2(y))
    });
}

impl JointAngles {
    /// Joint angles from their parts, after checking them: finite values, at least one link,
    /// positive lengths and [`ANGLES_PER_LINK`] angles per link (any finite angles are
    /// accepted; [`from_positions`](Self::from_positions) gives them in the ranges of the
    /// convention).
    ///
    /// ```
    /// # use hypersnake2d::{Point, Rotation, kinematics::JointAngles};
    /// let arm = JointAngles::new(Point::origin(), Rotation::identity(), vec![1.0, 1.0], vec![0.0, 0.5]).unwrap();
    /// assert_eq!(arm.positions()[1], Point::new(1.0, 0.0));
    /// assert!(JointAngles::new(Point::origin(), Rotation::identity(), vec![1.0], vec![]).is_err());
    /// ```
    pub fn new(
        head: Point,
        base: Rotation,
        lengths: Vec<Real>,
        angles: Vec<Real>,
    ) -> Result<Self, Error> {
        check_finite("head", head.coords.as_slice())?;
        check_base(&base)?;
        check_finite("angles", &angles)?;
        if lengths.is_empty() || angles.len() != lengths.len() * ANGLES_PER_LINK {
            return Err(Error::InvalidSize {
                field: "angles",
                reason: format!(
                    "need at least one link and {ANGLES_PER_LINK} angle(s) per link, got {} lengths and {} angles",
                    lengths.len(),
                    angles.len()
                ),
            });
        }
        for (link, &value) in lengths.iter().enumerate() {
            if !(value > 0.0 && value.is_finite()) {
                return Err(Error::InvalidLinkLength { link, value });
            }
        }
        Ok(Self {
            head,
            base,
            lengths,
            angles,
        })
    }

    /// The joint angles of the joints `positions` (head first), relative to the base frame
    /// `base`; the lengths are the joints' distances, which must be positive.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Rotation, kinematics::JointAngles};
    /// let err = JointAngles::from_positions(&[Point::origin(), Point::origin()], &Rotation::identity());
    /// assert!(err.is_err());
    /// ```
    pub fn from_positions(positions: &[Point], base: &Rotation) -> Result<Self, Error> {
        for (index, point) in positions.iter().enumerate() {
            if let Some(value) = point.coords.iter().find(|v| !v.is_finite()) {
                return Err(Error::NonFinite {
                    field: "positions",
                    index,
                    value: *value,
                });
            }
        }
        if positions.len() < 2 {
            return Err(Error::InvalidSize {
                field: "positions",
                reason: format!("a chain needs at least 2 joints, got {}", positions.len()),
            });
        }
        let lengths = positions.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
        Self::from_parts(positions, lengths, base)
    }

    /// The joint angles of a chain, keeping its exact link lengths.
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Point, Rotation, Vector, kinematics::JointAngles};
    /// let chain = Chain::straight(Point::origin(), Vector::y(), 3.0, 3).unwrap();
    /// let angles = JointAngles::from_chain(&chain, &Rotation::identity()).unwrap();
    /// assert!((angles.angles()[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// assert!(angles.angles()[1..].iter().all(|a| a.abs() < 1e-15));
    /// assert_eq!(angles.lengths(), chain.lengths());
    /// ```
    pub fn from_chain(chain: &Chain, base: &Rotation) -> Result<Self, Error> {
        Self::from_parts(chain.positions(), chain.lengths().to_vec(), base)
    }

    fn from_parts(positions: &[Point], lengths: Vec<Real>, base: &Rotation) -> Result<Self, Error> {
        check_base(base)?;
        let mut angles = Vec::with_capacity(lengths.len() * ANGLES_PER_LINK);
        let mut frame = *base;
        for (link, pair) in positions.windows(2).enumerate() {
            let offset = pair[1] - pair[0];
            let distance = offset.norm();
            if !(distance > 0.0 && lengths[link] > 0.0) {
                return Err(Error::InvalidLinkLength {
                    link,
                    value: distance,
                });
            }
            let start = angles.len();
            local_angles(&(frame.inverse() * (offset / distance)), &mut angles);
            frame *= local_rotation(&angles[start..]);
        }
        Self::new(positions[0], *base, lengths, angles)
    }

    /// The head position (joint 0).
    pub fn head(&self) -> &Point {
        &self.head
    }

    /// The base frame `F_0`, in front of link 1.
    pub fn base(&self) -> &Rotation {
        &self.base
    }

    /// The link lengths, from the head.
    pub fn lengths(&self) -> &[Real] {
        &self.lengths
    }

    /// The angles, [`ANGLES_PER_LINK`] per link from the head.
    pub fn angles(&self) -> &[Real] {
        &self.angles
    }

    /// The frames `F_1 ... F_n` of the links: the first axis of `F_i` is link `i`'s direction.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Rotation, Vector, kinematics::JointAngles};
    /// let arm = JointAngles::new(Point::origin(), Rotation::identity(), vec![1.0], vec![0.25]).unwrap();
    /// assert!((arm.frames()[0].angle() - 0.25).abs() < 1e-15);
    /// ```
    pub fn frames(&self) -> Vec<Rotation> {
        let mut frame = self.base;
        self.angles
            .chunks_exact(ANGLES_PER_LINK)
            .map(|angles| {
                frame *= local_rotation(angles);
                frame
            })
            .collect()
    }

    /// Forward kinematics: the joints, head first.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Rotation, kinematics::JointAngles};
    /// let arm = JointAngles::new(Point::origin(), Rotation::identity(), vec![1.0, 1.0], vec![0.0, std::f64::consts::FRAC_PI_2]).unwrap();
    /// assert!((arm.positions()[2] - Point::new(1.0, 1.0)).norm() < 1e-15);
    /// ```
    pub fn positions(&self) -> Vec<Point> {
        let mut joint = self.head;
        let mut joints = Vec::with_capacity(self.lengths.len() + 1);
        joints.push(joint);
        for (frame, length) in self.frames().iter().zip(&self.lengths) {
            joint += frame * (Vector::x() * *length);
            joints.push(joint);
        }
        joints
    }

    /// The chain with these joints and exactly these lengths.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Rotation, kinematics::JointAngles};
    /// let arm = JointAngles::new(Point::origin(), Rotation::identity(), vec![0.5; 4], vec![0.1; 4]).unwrap();
    /// assert_eq!(arm.to_chain().unwrap().lengths(), &[0.5; 4]);
    /// ```
    pub fn to_chain(&self) -> Result<Chain, Error> {
        Chain::from_points_and_lengths(self.positions(), self.lengths.clone())
    }
}
