//! A scene, a chain and a head path written as a scene file (`Scene.to_json`), by the core's
//! serde `SceneFile`: what `load_scene_file` / `parse_scene_file` read back.
//!
//! Every number is written as serde_json writes a double (the shortest text that reads back
//! to the same bits), each obstacle as the core's spec of it (`Obstacle::spec`: the
//! parameters it was made from, a rotation in the form that rebuilds it bit for bit), every
//! setting explicitly.

use pyo3::prelude::*;

use crate::dims;
use crate::errors::invalid;
use crate::kinds::ChainKind;
use crate::scene::Scene;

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
            let obstacles: Vec<hs::obstacle::ShapeSpec> =
                s.obstacles().iter().map(|o| o.spec().clone()).collect();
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
                hs::scene_file::ChainSpec::Straight(hs::scene_file::StraightChainSpec {
                    head: p[0].coords.iter().copied().collect(),
                    direction: (p[1] - p[0]).iter().copied().collect(),
                    length: lengths[0] * n as f64,
                    links: n,
                })
            } else {
                hs::scene_file::ChainSpec::Points(
                    p.iter()
                        .map(|q| q.coords.iter().copied().collect())
                        .collect(),
                )
            };
            hs::scene_file::SceneFile {
                dim: hs::DIM,
                name,
                obstacles,
                chain: chain_spec,
                path: hs::scene_file::PathSpec::Points(rows(&path)),
                settings: Some(hs::scene_file::SettingsSpec {
                    link_step: *c.settings(),
                    follow: Some(match c.follow() {
                        hs::kinematics::Follow::ExactTractrix => {
                            hs::scene_file::FollowSpec::ExactTractrix
                        }
                        _ => hs::scene_file::FollowSpec::Projection,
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
