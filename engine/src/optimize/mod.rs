//! Design optimisation (issue 13): the Complex method of Box (1965) with the
//! Complex-RF refinements (a random factor and a forgetting factor; Krus and
//! Andersson, "Optimizing optimization for design optimization", 2003), as
//! used for hydraulic systems in seed 000 paper III §5.2. See [`complex_rf`].

pub mod complex_rf;

pub use complex_rf::{minimize, ComplexRf, Evaluation, Outcome};
