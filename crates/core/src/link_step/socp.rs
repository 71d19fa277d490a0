//! The reference solve of a link step: a sequential second-order cone program (clarabel).
//!
//! Each round linearises every nearby obstacle's gauge at the current direction `u_k`
//! (`g` is convex, so the half-space `g(x_k) + grad g(x_k).(x - x_k) >= 1` lies outside the
//! obstacle) and solves
//!
//! ```text
//! maximise d.u   subject to  |u| <= 1,  |u - u_k| <= r_k,  l grad g_j.(u - u_k) >= 1 - g_j(x_k)
//! ```
//!
//! then projects `u` back onto the unit sphere. The trust radius `r_k` halves whenever a round
//! does not improve on the best clear direction. It is slow (tens of microseconds a round) and
//! local, which is why it is the fallback and the cross-check, not the hot path.

use crate::math::{Point, Real, Vector, DIM};
use crate::obstacle::Obstacle;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Solves one link step with clarabel, starting from direction `initial`; returns the clear
/// point nearest the free direction `start` that the rounds reach, or `None` if no round
/// produced a clear point.
///
/// ```
/// # use hypersnake2d::{Obstacle, Point, Superquadric, Vector, reference::solve_link_step_socp};
/// let disc: Obstacle = Superquadric::superellipse(Point::new(0.0, -1.0), 0.0, [0.5, 0.5], 1.0).unwrap().into();
/// let start = Vector::new(0.3, -1.0).normalize();
/// let x = solve_link_step_socp(&[disc.clone()], &[0], &Point::origin(), 1.0, &start, &start).unwrap();
/// assert!(disc.gauge(&x) >= 1.0 - 1e-9 && (x.coords.norm() - 1.0).abs() < 1e-12);
/// ```
pub fn solve_link_step_socp(
    obstacles: &[Obstacle],
    candidates: &[u32],
    anchor: &Point,
    length: Real,
    start: &Vector,
    initial: &Vector,
) -> Option<Point> {
    let mut direction = initial.normalize();
    let mut best: Option<(Real, Vector)> = None;
    let is_clear = |u: &Vector| {
        let x = anchor + u * length;
        candidates
            .iter()
            .all(|&j| obstacles[j as usize].gauge(&x) >= 1.0)
    };
    if is_clear(&direction) {
        best = Some((direction.dot(start), direction));
    }
    let mut trust = 0.5;
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(100)
        .build()
        .ok()?;
    for _round in 0..60 {
        let x = anchor + direction * length;
        // Rows: half-spaces (one per obstacle), then the unit-ball cone, then the trust cone.
        let rows = candidates.len() + 2 * (DIM + 1);
        let mut dense = vec![vec![0.0; DIM]; rows];
        let mut b = vec![0.0; rows];
        for (row, &j) in candidates.iter().enumerate() {
            let (gauge, gradient) = obstacles[j as usize].gauge_and_gradient(&x);
            // l grad.(u - u_k) >= 1 - g  <=>  -l grad.u + s = -l grad.u_k - (1 - g) ... s >= 0
            let scaled = gradient * length;
            for c in 0..DIM {
                dense[row][c] = -scaled[c];
            }
            b[row] = -(scaled.dot(&direction)) - (1.0 - gauge) * 1.000_000_1;
        }
        let ball = candidates.len();
        b[ball] = 1.0;
        for c in 0..DIM {
            dense[ball + 1 + c][c] = -1.0;
        }
        let trust_row = ball + DIM + 1;
        b[trust_row] = trust;
        for c in 0..DIM {
            dense[trust_row + 1 + c][c] = -1.0;
            b[trust_row + 1 + c] = -direction[c];
        }
        let a = CscMatrix::from(&dense);
        let p = CscMatrix::zeros((DIM, DIM));
        let q: Vec<Real> = start.iter().map(|v| -v).collect();
        let cones = [
            SupportedConeT::NonnegativeConeT(candidates.len()),
            SupportedConeT::SecondOrderConeT(DIM + 1),
            SupportedConeT::SecondOrderConeT(DIM + 1),
        ];
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings.clone()).ok()?;
        solver.solve();
        let solved = matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        );
        if !solved {
            trust *= 0.5;
            if trust < 1e-10 {
                break;
            }
            continue;
        }
        let raw = Vector::from_iterator(solver.solution.x.iter().copied());
        let norm = raw.norm();
        if norm.is_nan() || norm <= 1e-12 {
            break;
        }
        let candidate = raw / norm;
        let step = (candidate - direction).norm();
        if is_clear(&candidate) {
            let score = candidate.dot(start);
            if best.is_none_or(|b| score > b.0 + 1e-15) {
                best = Some((score, candidate));
            } else {
                trust *= 0.5;
            }
        } else {
            trust *= 0.5;
        }
        direction = candidate;
        if step < 1e-10 || trust < 1e-10 {
            break;
        }
    }
    best.map(|(_, u)| anchor + u * length)
}
