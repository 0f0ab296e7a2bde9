//! The block structure of a robot's constraints, as the controllers see it: rows per wheel
//! (by wheel kind), groups of coupled branches, posture joints, rate and position limits,
//! which joints are actuated, and the
//! controller families that apply. A borrowed view over slices, so generated modules return
//! `static` data and nothing is rebuilt per call.

use crate::Family;

/// How a wheel touches the ground, as far as the constraint rows are concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum WheelKind {
    /// A conventional disk: no slip along `c_x`, `c_y` (and `c_z` for spatial robots).
    Conventional,
    /// A Swedish wheel (mecanum, omni): only the velocity along the roller axis `a` is
    /// constrained (and `c_z` for spatial robots).
    Swedish,
}

impl WheelKind {
    /// Constraint rows of one wheel of this kind.
    #[must_use]
    pub const fn rows(self, planar: bool) -> usize {
        match (self, planar) {
            (WheelKind::Conventional, true) => 2,
            (WheelKind::Conventional, false) => 3,
            (WheelKind::Swedish, true) => 1,
            (WheelKind::Swedish, false) => 2,
        }
    }
    /// Lower-case name (`conventional`, `swedish`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            WheelKind::Conventional => "conventional",
            WheelKind::Swedish => "swedish",
        }
    }
}

/// One group of coupled branches (a rocker side, or a single branch): its constraint rows
/// and the joint columns they touch, both ascending. `Q` is zero outside `rows × cols`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Group<'a> {
    /// Constraint rows (ascending).
    pub rows: &'a [usize],
    /// Joint columns (ascending).
    pub cols: &'a [usize],
}

/// One wheel of a steering joint: a joint of a centred steerable wheel (or caster module)
/// that turns its wheels about the vertical through their contacts without moving them
/// along their lateral direction — the joint the steered family aims. A joint that turns
/// several wheels (a caster module with two) has one entry per wheel, consecutive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steering {
    /// The joint (column).
    pub joint: usize,
    /// `±1`: a rate `sign · k` of this joint turns the wheel's rolling direction towards a
    /// positive angle error `Δ = atan2(t_y, t_x)` (read in the wheel's rows) at `k`.
    pub sign: f64,
    /// The wheel's `[x row, y row]`.
    pub rows: [usize; 2],
}

/// What the controllers need beyond the matrices. Groups are stored compressed: group `g`
/// has rows `group_rows[row_ends[g-1]..row_ends[g]]` (and likewise columns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Structure<'a> {
    /// Kind of each wheel, wheel order.
    pub wheel_kinds: &'a [WheelKind],
    /// Constraint rows of each wheel, wheel order (their sum is the row count).
    pub wheel_rows: &'a [usize],
    /// All groups' rows, concatenated.
    pub group_rows: &'a [usize],
    /// End of each group's rows in `group_rows`.
    pub group_row_ends: &'a [usize],
    /// All groups' columns, concatenated.
    pub group_cols: &'a [usize],
    /// End of each group's columns in `group_cols`.
    pub group_col_ends: &'a [usize],
    /// Posture joints (columns), description order.
    pub posture: &'a [usize],
    /// Joint-rate limit per column (`f64::INFINITY` where none).
    pub rate_limits: &'a [f64],
    /// Lower position limit per column (`f64::NEG_INFINITY` where none).
    pub lower_limits: &'a [f64],
    /// Upper position limit per column (`f64::INFINITY` where none).
    pub upper_limits: &'a [f64],
    /// Whether each column is driven by an actuator; the controllers never command a
    /// passive column (its rate is left to the constraints).
    pub actuated: &'a [bool],
    /// The controller families that apply to this robot.
    pub families: &'a [Family],
    /// Steering joints and the wheels they turn (planar robots with centred steerable
    /// wheels), ascending by joint.
    pub steering: &'a [Steering],
}

impl<'a> Structure<'a> {
    /// Number of groups.
    #[must_use]
    pub fn num_groups(&self) -> usize {
        self.group_row_ends.len()
    }
    /// Group `g` (`None` past the end or on inconsistent ends).
    #[must_use]
    pub fn group(&self, g: usize) -> Option<Group<'a>> {
        let r0 = if g == 0 {
            0
        } else {
            *self.group_row_ends.get(g - 1)?
        };
        let c0 = if g == 0 {
            0
        } else {
            *self.group_col_ends.get(g - 1)?
        };
        let (r1, c1) = (*self.group_row_ends.get(g)?, *self.group_col_ends.get(g)?);
        Some(Group {
            rows: self.group_rows.get(r0..r1)?,
            cols: self.group_cols.get(c0..c1)?,
        })
    }
    /// The groups, in order.
    pub fn groups(&self) -> impl Iterator<Item = Group<'a>> + '_ {
        (0..self.num_groups()).filter_map(|g| self.group(g))
    }
    /// Whether column `c` is a posture joint.
    #[must_use]
    pub fn is_posture(&self, c: usize) -> bool {
        self.posture.contains(&c)
    }
    /// Whether column `c` is a steering joint.
    #[must_use]
    pub fn is_steering(&self, c: usize) -> bool {
        self.steering.iter().any(|s| s.joint == c)
    }
    /// Whether column `c` is driven by an actuator (a column past the end is not).
    #[must_use]
    pub fn is_actuated(&self, c: usize) -> bool {
        self.actuated.get(c).copied().unwrap_or(false)
    }
    /// Whether a controller family applies.
    #[must_use]
    pub fn supports(&self, family: Family) -> bool {
        self.families.contains(&family)
    }
}
