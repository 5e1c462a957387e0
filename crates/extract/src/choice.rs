//! The arbitrary choices an extraction makes, kept as data and worded only when shown.

use crate::XRule;
use dhx_geom::Relation;

/// One choice that geometry left open, and the rule that settled it. Rows are 0-based.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Choice {
    /// Frame 1 sits at the foot of the world origin on axis 1; its X is the world X projected
    /// onto the plane normal to axis 1, or `world Y × axis 1` when axis 1 is within 45° of
    /// world X.
    FirstFrame {
        /// Whether the `world Y × axis 1` branch was taken.
        x_from_world_y: bool,
    },
    /// How frame `row + 2` was placed from the pair (axis `row+1`, axis `row+2`).
    Pair {
        /// The 0-based row.
        row: usize,
        /// The pair's relation.
        relation: Relation,
        /// Whether a parallel or collinear pair is antiparallel (α = π).
        antiparallel: bool,
        /// The X sense rule applied.
        rule: XRule,
    },
    /// A nearly parallel pair given a Hayati row.
    Hayati {
        /// The 0-based row.
        row: usize,
        /// Its angle from parallel (rad).
        off_parallel: f64,
    },
    /// Frame n+1 at the tool point, X along the normal from axis n to it.
    ToolOffAxis {
        /// The X sense rule applied.
        rule: XRule,
    },
    /// The tool point lies on axis n: X(n+1) from the tool frame, or kept from frame n.
    ToolOnAxis {
        /// Whether a tool frame gave X.
        from_tool_frame: bool,
    },
    /// No tool given: frame n+1 is frame n.
    NoTool,
}

fn rule_text(rule: XRule) -> &'static str {
    match rule {
        XRule::HomeZero => "X sense puts theta in (-90, 90] deg",
        XRule::APositive => "X sense from axis i to axis i+1 (a >= 0)",
    }
}

impl Choice {
    /// The choice in words, with the joints' `names` (base to tip).
    pub fn describe(&self, names: &[&str]) -> String {
        let n = names.len();
        let name = |i: usize| names.get(i).copied().unwrap_or("?");
        match *self {
            Choice::FirstFrame { x_from_world_y } => format!(
                "frame 1 ({}): origin at the foot of the world origin on axis 1, X = {}",
                name(0),
                if x_from_world_y {
                    "world Y x axis 1 (axis 1 is within 45 deg of world X)"
                } else {
                    "world X projected onto the plane normal to axis 1"
                }
            ),
            Choice::Pair {
                row,
                relation,
                antiparallel,
                rule,
            } => {
                let how = match relation {
                    Relation::Skew => format!("X along the common normal; {}", rule_text(rule)),
                    Relation::Intersecting => match rule {
                        XRule::APositive => "X = z_i x z_i+1 (paper eq. 17)".into(),
                        XRule::HomeZero => format!("X = +-(z_i x z_i+1); {}", rule_text(rule)),
                    },
                    Relation::Parallel => format!(
                        "common normal through O{} (d = 0){}; {}",
                        row + 1,
                        if antiparallel {
                            ", antiparallel (alpha = pi)"
                        } else {
                            ""
                        },
                        rule_text(rule)
                    ),
                    Relation::Collinear => format!(
                        "X{} = X{}, origin at axis {}'s given point projected on the axis{}",
                        row + 2,
                        row + 1,
                        row + 2,
                        if antiparallel {
                            ", antiparallel (alpha = pi)"
                        } else {
                            ""
                        },
                    ),
                };
                format!(
                    "{}->{}: {}: {how}",
                    name(row),
                    name(row + 1),
                    relation.as_str()
                )
            }
            Choice::Hayati { row, off_parallel } => format!(
                "{}->{}: nearly parallel ({off_parallel:.3e} rad): Hayati row, frame {} where axis {} meets the plane through O{} normal to axis {}",
                name(row),
                name(row + 1),
                row + 2,
                row + 2,
                row + 1,
                row + 1
            ),
            Choice::ToolOffAxis { rule } => format!(
                "{}->tool: frame {} at the tool point, Z{} = Z{}, X along the normal from axis {n} to the tool point; {}",
                name(n - 1),
                n + 1,
                n + 1,
                n,
                rule_text(rule)
            ),
            Choice::ToolOnAxis { from_tool_frame } => format!(
                "{}->tool: tool point on axis {n}: X{} {}",
                name(n - 1),
                n + 1,
                if from_tool_frame {
                    "is the tool frame's X (its Z if X lies along the axis) projected normal to the axis"
                } else {
                    "is kept from frame n"
                }
            ),
            Choice::NoTool => format!(
                "{}->tool: no tool given: frame {} = frame {n}",
                name(n - 1),
                n + 1
            ),
        }
    }
}
