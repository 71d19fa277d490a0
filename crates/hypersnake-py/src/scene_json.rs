//! A scene, a chain and a head path written as a scene file (`Scene.to_json`), by the core's
//! serde `SceneFile`: what `load_scene_file` / `parse_scene_file` read back.
//!
//! Every number is written as serde_json writes a double (the shortest text that reads back
//! to the same bits), the obstacles from the parameters they were made from (`shapes::Spec`),
//! every setting explicitly. What cannot come back bit for bit: a rotation that no angle
//! (2D) reproduces exactly, and a 3D quaternion whose norm is not exactly 1.0 in floating
//! point (the reader normalises it); both to rounding.

use pyo3::prelude::*;

use crate::dims;
use crate::errors::invalid;
use crate::objects::{ChainKind, RawRotation, Scene};
use crate::shapes::Spec;

/// The angle whose `(cos, sin)` are `(re, im)` bit for bit, if one lies within a few units in
/// the last place of `atan2(im, re)`, else `atan2(im, re)` itself (a rotation made from an
/// angle comes back exactly; any other to rounding).
fn exact_angle(re: f64, im: f64) -> f64 {
    /// The neighbouring double towards +infinity (`up`) or -infinity (finite `x`).
    fn neighbour(x: f64, up: bool) -> f64 {
        if x == 0.0 {
            let tiny = f64::from_bits(1);
            return if up { tiny } else { -tiny };
        }
        let bits = x.to_bits();
        f64::from_bits(if (x > 0.0) == up { bits + 1 } else { bits - 1 })
    }
    let angle = im.atan2(re);
    let exact = |a: f64| a.cos() == re && a.sin() == im;
    for up in [true, false] {
        let mut candidate = angle;
        for _ in 0..4 {
            if exact(candidate) {
                return candidate;
            }
            candidate = neighbour(candidate, up);
        }
    }
    angle
}

/// The scene-file text of a scene, chain and head path (`path`: row-major, `dim` columns).
pub fn scene_file_json(
    py: Python<'_>,
    scene: &Scene,
    chain: &ChainKind,
    path: Vec<f64>,
    name: Option<String>,
) -> PyResult<String> {
    macro_rules! write {
        ($c:expr, $s:expr) => {{
            let (c, s): (&hs::Chain, &hs::Scene) = ($c, $s);
            let rows = |values: &[f64]| -> Vec<Vec<f64>> {
                values.chunks_exact(hs::DIM).map(<[f64]>::to_vec).collect()
            };
            let rotation = |r: &hs::Rotation, spec: &mut hs::ObstacleSpec| {
                let raw = r.raw();
                if hs::DIM == 2 {
                    spec.angle = Some(exact_angle(raw[0], raw[1]));
                } else {
                    spec.quaternion = Some([raw[0], raw[1], raw[2], raw[3]]);
                }
            };
            let mut obstacles = Vec::with_capacity(s.obstacles().len());
            for (core, spec) in s.obstacles().iter().zip(scene.specs.iter()) {
                let mut out = hs::ObstacleSpec::default();
                match &**spec {
                    Spec::Superquadric => {
                        let q = core.as_superquadric().ok_or_else(|| {
                            invalid(py, "inconsistent obstacle: not a superquadric")
                        })?;
                        out.centre = Some(q.centre().coords.iter().copied().collect());
                        out.semi_axes = Some(q.semi_axes().iter().copied().collect());
                        out.exponents = Some(q.exponents().to_vec());
                        rotation(&q.pose().rotation, &mut out);
                    }
                    Spec::Ball { centre, radius } => {
                        out.shape = Some("ball".into());
                        out.centre = Some(centre.clone());
                        out.radius = Some(*radius);
                    }
                    Spec::Cuboid {
                        centre,
                        half_extents,
                        rotation: raw,
                    } => {
                        out.shape = Some("cuboid".into());
                        out.centre = Some(centre.clone());
                        out.half_extents = Some(half_extents.clone());
                        rotation(&<hs::Rotation as RawRotation>::from_raw(raw), &mut out);
                    }
                    Spec::Capsule { start, end, radius } => {
                        out.shape = Some("capsule".into());
                        (out.start, out.end, out.radius) =
                            (Some(start.clone()), Some(end.clone()), Some(*radius));
                    }
                    Spec::Cylinder { start, end, radius } => {
                        out.shape = Some("cylinder".into());
                        (out.start, out.end, out.radius) =
                            (Some(start.clone()), Some(end.clone()), Some(*radius));
                    }
                    Spec::ConvexPolytope { points } => {
                        out.shape = Some("convex_hull".into());
                        out.points = Some(rows(points));
                    }
                    Spec::TriangleMesh {
                        vertices,
                        triangles,
                    } => {
                        out.shape = Some("triangle_mesh".into());
                        out.vertices = Some(rows(vertices));
                        out.triangles = Some(
                            triangles
                                .chunks_exact(3)
                                .map(|t| [t[0], t[1], t[2]])
                                .collect(),
                        );
                    }
                    Spec::Polygon { vertices } => {
                        out.shape = Some("polygon".into());
                        out.vertices = Some(rows(vertices));
                    }
                }
                obstacles.push(out);
            }
            let (p, lengths) = (c.positions(), c.lengths());
            let n = lengths.len();
            // A straight chain is written as one where `Chain::straight` (what the reader
            // calls) rebuilds it bit for bit; any other as its joints, whose distances are
            // then its lengths (to rounding, for a chain that has moved).
            let straight = n >= 1
                && lengths.iter().all(|l| *l == lengths[0])
                && hs::Chain::straight(p[0], p[1] - p[0], lengths[0] * n as f64, n)
                    .is_ok_and(|again| again.positions() == p && again.lengths() == lengths);
            let chain_spec = if straight {
                hs::ChainSpec::Straight(hs::StraightChainSpec {
                    head: p[0].coords.iter().copied().collect(),
                    direction: (p[1] - p[0]).iter().copied().collect(),
                    length: lengths[0] * n as f64,
                    links: n,
                })
            } else {
                hs::ChainSpec::Points(
                    p.iter()
                        .map(|q| q.coords.iter().copied().collect())
                        .collect(),
                )
            };
            let settings = c.settings();
            hs::SceneFile {
                dim: hs::DIM,
                name,
                obstacles,
                chain: chain_spec,
                path: hs::PathSpec::Points(rows(&path)),
                settings: Some(hs::SettingsSpec {
                    angle_tolerance: Some(settings.angle_tolerance),
                    max_iterations: Some(settings.max_iterations),
                    search_directions: Some(settings.search_directions),
                    contact_tolerance: Some(settings.contact_tolerance),
                    fallback: Some(settings.fallback),
                    clearance: Some(match settings.clearance {
                        hs::Clearance::Joints => hs::ClearanceSpec::Joints,
                        _ => hs::ClearanceSpec::Body,
                    }),
                    body_radius: Some(settings.body_radius),
                    follow: Some(match c.follow() {
                        hs::Follow::ExactTractrix => hs::FollowSpec::ExactTractrix,
                        _ => hs::FollowSpec::Projection,
                    }),
                    max_bend: Some(c.max_bend()),
                    max_substeps: Some(c.max_substeps()),
                }),
            }
            .to_json()
        }};
    }
    dims!((chain, &*scene.inner), (c, s) => Ok(write!(c, s)), _ => Err(invalid(
        py,
        format!("chain: is {}D, the scene is {}D", chain.dim(), scene.inner.dim()),
    )))
}
