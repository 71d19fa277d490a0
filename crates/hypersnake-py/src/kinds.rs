//! The core types of either dimension, each as a [`Dim`], and [`FromCore`] to put a core value
//! into its [`Dim`].

use crate::Dim;

/// The core superquadric of either dimension.
pub type ObstacleKind = Dim<hypersnake2d::Superquadric, hypersnake3d::Superquadric>;
/// The core scene of either dimension.
pub type SceneKind = Dim<hypersnake2d::Scene, hypersnake3d::Scene>;
/// The core chain of either dimension.
pub type ChainKind = Dim<hypersnake2d::Chain, hypersnake3d::Chain>;

/// The core obstacle of either dimension.
pub type CoreObstacle = Dim<hypersnake2d::Obstacle, hypersnake3d::Obstacle>;

/// Puts a core value of either crate into its [`Dim`].
pub trait FromCore<T> {
    fn from_core(value: T) -> Self;
}

macro_rules! impl_from_core {
    ($kind:ty, $two:ty, $three:ty) => {
        impl FromCore<$two> for $kind {
            fn from_core(value: $two) -> Self {
                Dim::D2(value)
            }
        }
        impl FromCore<$three> for $kind {
            fn from_core(value: $three) -> Self {
                Dim::D3(value)
            }
        }
    };
}
impl_from_core!(
    ObstacleKind,
    hypersnake2d::Superquadric,
    hypersnake3d::Superquadric
);
impl_from_core!(SceneKind, hypersnake2d::Scene, hypersnake3d::Scene);
impl_from_core!(ChainKind, hypersnake2d::Chain, hypersnake3d::Chain);
