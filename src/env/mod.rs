//! The environment: gravity fields, atmospheres ephemerides and solar radiation pressure. Each model is behind a trait and documents its source and valid range.

pub mod atmosphere;
pub mod ephemeris;
pub mod gravity;
pub mod radiation;
