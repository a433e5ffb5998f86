//! The linguistic terms of the controller's five inputs and two outputs (Fig 3), and where each
//! term's parameters sit in the paper's flat parameter vectors `m_ij`, `σ_ij` (11 each) and `n_ls`.

use serde::{Deserialize, Serialize};

use super::membership::Shape;

/// Number of input terms (the first layer of Fig 2): 2 + 2 + 2 + 3 + 2.
pub const INPUT_TERMS: usize = 11;
/// Number of output terms per output: PB, PS, Z, NS, NB.
pub const OUTPUT_TERMS: usize = 5;
/// Number of controller inputs: d_l, d_f, d_r, θ_d, r_s.
pub const INPUTS: usize = 5;

/// Term of an obstacle distance (d_l, d_f, d_r).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Distance {
    Far,
    Near,
}

/// Term of the target direction θ_d.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Direction {
    Left,
    Center,
    Right,
}

/// Term of the robot speed r_s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Speed {
    Slow,
    Fast,
}

/// Term of a wheel acceleration (the output singletons).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Accel {
    /// Positive big.
    PB,
    /// Positive small.
    PS,
    /// Zero.
    Z,
    /// Negative small.
    NS,
    /// Negative big.
    NB,
}

impl Accel {
    pub const ALL: [Accel; OUTPUT_TERMS] = [Accel::PB, Accel::PS, Accel::Z, Accel::NS, Accel::NB];

    /// Index `s − 1` of this term in `n_l1..n_l5`.
    pub const fn index(self) -> usize {
        self as usize
    }

    pub const fn name(self) -> &'static str {
        match self {
            Accel::PB => "PB",
            Accel::PS => "PS",
            Accel::Z => "Z",
            Accel::NS => "NS",
            Accel::NB => "NB",
        }
    }

    /// The same magnitude with the opposite sign (PB ↔ NB, PS ↔ NS, Z ↔ Z).
    pub const fn negated(self) -> Accel {
        match self {
            Accel::PB => Accel::NB,
            Accel::PS => Accel::NS,
            Accel::Z => Accel::Z,
            Accel::NS => Accel::PS,
            Accel::NB => Accel::PB,
        }
    }
}

impl Distance {
    /// Index of this term within one distance input (FAR = j 1, NEAR = j 2).
    pub const fn offset(self) -> usize {
        self as usize
    }
    pub const fn name(self) -> &'static str {
        match self {
            Distance::Far => "FAR",
            Distance::Near => "NEAR",
        }
    }
}

impl Direction {
    pub const fn offset(self) -> usize {
        self as usize
    }
    pub const fn name(self) -> &'static str {
        match self {
            Direction::Left => "LEFT",
            Direction::Center => "CENTER",
            Direction::Right => "RIGHT",
        }
    }
    /// The mirror image (LEFT ↔ RIGHT).
    pub const fn mirrored(self) -> Direction {
        match self {
            Direction::Left => Direction::Right,
            Direction::Center => Direction::Center,
            Direction::Right => Direction::Left,
        }
    }
}

impl Speed {
    pub const fn offset(self) -> usize {
        self as usize
    }
    pub const fn name(self) -> &'static str {
        match self {
            Speed::Slow => "SLOW",
            Speed::Fast => "FAST",
        }
    }
}

/// One input term's place in the flat vectors: which input it reads, its index in `m`/`σ`
/// (0-based, i.e. the paper's `m_11` is 0 and `m_52` is 10) and its shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InputTerm {
    pub input: usize,
    pub shape: Shape,
    pub name: &'static str,
}

/// The 11 input terms in the paper's order `m_11, m_12, m_21, …, m_52` (eq 7).
pub const INPUT_TERM_TABLE: [InputTerm; INPUT_TERMS] = [
    InputTerm { input: 0, shape: Shape::S, name: "FAR" },
    InputTerm { input: 0, shape: Shape::Z, name: "NEAR" },
    InputTerm { input: 1, shape: Shape::S, name: "FAR" },
    InputTerm { input: 1, shape: Shape::Z, name: "NEAR" },
    InputTerm { input: 2, shape: Shape::S, name: "FAR" },
    InputTerm { input: 2, shape: Shape::Z, name: "NEAR" },
    InputTerm { input: 3, shape: Shape::Z, name: "LEFT" },
    InputTerm { input: 3, shape: Shape::Triangle, name: "CENTER" },
    InputTerm { input: 3, shape: Shape::S, name: "RIGHT" },
    InputTerm { input: 4, shape: Shape::Z, name: "SLOW" },
    InputTerm { input: 4, shape: Shape::S, name: "FAST" },
];

/// Index of the first term of each input in [`INPUT_TERM_TABLE`].
pub const INPUT_FIRST_TERM: [usize; INPUTS] = [0, 2, 4, 6, 9];

/// Short names of the inputs and outputs, as in the paper and the FLL export.
pub const INPUT_NAMES: [&str; INPUTS] = ["d_l", "d_f", "d_r", "theta_d", "r_s"];
pub const OUTPUT_NAMES: [&str; 2] = ["a_l", "a_r"];
