//! Motion control: reference generation, feedforward and feedback
//! (seed 000 paper III §3.3 and §4.3).

pub mod feedback;
pub mod feedforward;
pub mod trapezoid;

pub use feedback::PiController;
pub use feedforward::Feedforward;
pub use trapezoid::{Move, TrapezoidalProfile};
