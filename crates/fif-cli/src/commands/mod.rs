//! One file per subcommand.

pub mod build;
pub mod demo;
pub mod eval;
pub mod fit_gp;
pub mod gp_params;
pub mod info;
pub mod render;
pub mod simulate;
pub mod threshold;

/// What every subcommand gets besides its arguments.
#[derive(Debug, Clone, Copy)]
pub struct Ctx {
    /// The memory budget (bytes) for allocations that arguments control.
    pub budget: usize,
}
