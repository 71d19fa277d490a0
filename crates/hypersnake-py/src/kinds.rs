//! The core types of either dimension, each as a [`Dim`](crate::Dim) (see [`dim!`](crate::dim)).

use crate::dim;

/// The core superquadric of either dimension.
pub type ObstacleKind = dim!(type Superquadric);
/// The core scene of either dimension.
pub type SceneKind = dim!(type Scene);
/// The core chain of either dimension.
pub type ChainKind = dim!(type Chain);
/// The core obstacle of either dimension.
pub type CoreObstacle = dim!(type Obstacle);
/// The core joint angles of either dimension.
pub type AnglesKind = dim!(type kinematics::JointAngles);
/// The core fixed-base arm of either dimension.
pub type ArmKind = dim!(type kinematics::FixedBaseChain);
