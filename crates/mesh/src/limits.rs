//! How much a scene may expand to: the bounds that keep a hostile file (a node listed twice
//! as a child, 40 levels deep, is 2^40 placements) from running until memory is gone, and
//! that a genuinely huge model may raise.
//!
//! The readers sit under every mesh source (part folders, glTF assemblies, URDF and MJCF
//! visuals, `dhx check`), so the limits are one process-wide setting, read where a scene is
//! expanded, rather than a parameter threaded through each of those paths (dhx's `--limit`
//! sets them). Nesting depth is
//! not among them: it bounds the readers' recursion, which a larger value would let
//! overflow the stack.

use std::sync::atomic::{AtomicUsize, Ordering};

/// The expansion limits of a scene.
///
/// ```
/// let big = dhx_mesh::Limits { node_instances: 5_000_000, ..dhx_mesh::Limits::default() };
/// dhx_mesh::set_limits(big);
/// assert_eq!(dhx_mesh::limits().node_instances, 5_000_000);
/// dhx_mesh::set_limits(dhx_mesh::Limits::default());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Most node instances a glTF or COLLADA scene may place (a node shared by several
    /// parents is placed once per path to it).
    pub node_instances: usize,
    /// Most vertices a glTF or COLLADA scene's placed meshes may hold (24 bytes each once
    /// placed; a mesh instanced many times counts each time).
    pub placed_vertices: usize,
}

impl Default for Limits {
    /// A million node instances and 50 million vertices (1.2 GB placed): far above any
    /// robot or CAD assembly seen, far below what exhausts a machine.
    fn default() -> Self {
        Self {
            node_instances: 1_000_000,
            placed_vertices: 50_000_000,
        }
    }
}

static NODE_INSTANCES: AtomicUsize = AtomicUsize::new(1_000_000);
static PLACED_VERTICES: AtomicUsize = AtomicUsize::new(50_000_000);

/// Sets the limits for every scene read from now on.
pub fn set_limits(limits: Limits) {
    NODE_INSTANCES.store(limits.node_instances, Ordering::Relaxed);
    PLACED_VERTICES.store(limits.placed_vertices, Ordering::Relaxed);
}

/// The limits in force.
pub fn limits() -> Limits {
    Limits {
        node_instances: NODE_INSTANCES.load(Ordering::Relaxed),
        placed_vertices: PLACED_VERTICES.load(Ordering::Relaxed),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_statics_start_at_the_defaults() {
        // (no test in this crate changes them)
        assert_eq!(limits(), Limits::default());
    }
}
