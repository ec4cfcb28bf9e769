//! The coupled stepping: a stiff-safe integrator for the hydraulic states,
//! the recorder of named channels, and the model interface every crane
//! implements.
//!
//! Stepping scheme (used by every crane model; DESIGN.md Numerics):
//! 1. read the cylinder strokes and stroke rates from the rapier bodies at t_n;
//! 2. integrate the hydraulic states over [t_n, t_n + dt] in `substeps`
//!    linearly implicit Euler steps ([`implicit`]; the boom, by default
//!    (numerics.scheme = 2), takes the second-order [`Rosenbrock2`], its
//!    inputs moving within each substep), the strokes moving linearly at
//!    the rate of step 1;
//! 3. apply the cylinder forces from the new pressures and step rapier.
//!
//! Steps 2–3 form a symplectic-Euler-like partitioned scheme for the
//! hydraulic spring (pressure from the old velocity, velocity from the new
//! pressure): no artificial damping and stable for omega dt < 2. The
//! hydraulic sub-problem is stiff (check valves that open over 1 bar into
//! litre volumes at 1e9 Pa give eigenvalues ~ -1e5 1/s), which is why it is
//! integrated implicitly: L-stable at any substep, accurate when the substep
//! resolves the valve and spool dynamics.

pub mod guard;
pub mod implicit;
pub mod model;
pub mod recorder;
pub mod stream;

pub use guard::{PhysicsGuard, Violation, ENERGY_TOLERANCE, OVERRIDE_ALLOWANCE};
pub use implicit::{LinearlyImplicitEuler, Rosenbrock2, StiffScheme};
pub use model::{
    describe_undefined, preset_overrides, CycleOutput, Metric, Model, ModelError, PlausibleRange, Preset,
    ReplayChannels, ReplayInput, RunOptions, DEFAULT_MAX_RECORDED_VALUES, NO_VALUE_REASON,
};
pub use recorder::{ChannelInfo, Recorder, Recording};
pub use stream::ModelStream;
