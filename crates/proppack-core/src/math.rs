//! The one vocabulary for maths in proppack.
//!
//! Points and vectors are glam `DVec3`s, the type parry3d-f64 0.31 uses, so
//! the contact queries of [`crate::geometry::contact`] take them without a
//! conversion. This module is the only place that names parry's math types.

/// The scalar type of every length, coordinate and volume.
pub type Real = f64;

/// A displacement in 3D (glam `DVec3`, shared with parry).
pub type Vector = parry3d_f64::math::Vector;

/// A position in 3D. The same type as [`Vector`]; the name says what a value means.
pub type Point = Vector;

/// A rigid transform, used only to talk to parry's contact queries.
pub(crate) type Pose = parry3d_f64::math::Pose;

/// Builds a point from its coordinates.
#[inline]
pub const fn point(x: Real, y: Real, z: Real) -> Point {
    Point::new(x, y, z)
}

/// Index of the x, y and z axes, for code that treats axes generically.
pub(crate) const X: usize = 0;
pub(crate) const Y: usize = 1;
pub(crate) const Z: usize = 2;
