//! Equations of motion: the right-hand side the integrators advance.
//!
//! `PointMass3Dof` is the translational point-mass model (gravity of the central body, drag in a
//! co-rotating atmosphere). The state vector layout is `[x, y, z, vx, vy, vz]` in the integration
//! frame (m, m/s), so Gauss–Jackson can integrate it in second-order form. The module does not
//! sequence phases or decide when to stop.

mod forces;
mod point_mass;
pub mod rigid_body;
pub mod six_dof;
pub mod variational;

pub use forces::{build_forces, CentralGravity, DynamicsError, Forces, RunContext, ThirdBody};
pub use point_mass::{PointMass3Dof, Propulsion, ABLATED_INDEX, FULL_DIM, MASS_INDEX, QUAT_INDEX};
pub use six_dof::{Flight, RigidBody};
