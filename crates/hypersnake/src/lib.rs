pub use hypersnake2d as dim2; pub use hypersnake3d as dim3;
