//! The linguistic terms of the controller's five inputs and two outputs (Fig 3), and eq 7's
//! layout: where each term's parameters sit in the flat vectors `m_ij`, `σ_ij` (11 each), `n_ls`
//! and the tunable vector `Z`. [`INPUT_TERM_TABLE`] is the one statement of that layout; the
//! parameters, the controller, the LMS training and the CLI derive their indices from it.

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
    /// FAR (S-type).
    Far,
    /// NEAR (Z-type).
    Near,
}

/// Term of the target direction θ_d.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Direction {
    /// LEFT (Z-type).
    Left,
    /// CENTER (triangle).
    Center,
    /// RIGHT (S-type).
    Right,
}

/// Term of the robot speed r_s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Speed {
    /// SLOW (Z-type).
    Slow,
    /// FAST (S-type).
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
    /// The five terms in the order of the output centres `n_l1..n_l5`.
    pub const ALL: [Accel; OUTPUT_TERMS] = [Accel::PB, Accel::PS, Accel::Z, Accel::NS, Accel::NB];

    /// Index `s − 1` of this term in `n_l1..n_l5`.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The term's name as printed in the paper.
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
    /// The term's name as printed in the paper.
    pub const fn name(self) -> &'static str {
        match self {
            Distance::Far => "FAR",
            Distance::Near => "NEAR",
        }
    }
}

impl Direction {
    /// Index of this term within the input (LEFT = j 1, CENTER = j 2, RIGHT = j 3).
    pub const fn offset(self) -> usize {
        self as usize
    }
    /// The term's name as printed in the paper.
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
    /// Index of this term within the input (SLOW = j 1, FAST = j 2).
    pub const fn offset(self) -> usize {
        self as usize
    }
    /// The term's name as printed in the paper.
    pub const fn name(self) -> &'static str {
        match self {
            Speed::Slow => "SLOW",
            Speed::Fast => "FAST",
        }
    }
}

/// One input term: which input it reads, its shape, its name, and its rank among its input's
/// terms from the smallest centre up (NEAR < FAR, LEFT < CENTER < RIGHT, SLOW < FAST).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InputTerm {
    /// The input it reads (0 d_l, 1 d_f, 2 d_r, 3 θ_d, 4 r_s).
    pub input: usize,
    /// Its membership function's shape.
    pub shape: Shape,
    /// Its name as printed in the paper.
    pub name: &'static str,
    /// Its rank among its input's terms, from the smallest centre.
    pub rank: usize,
}

/// The 11 input terms in the paper's order `m_11, m_12, m_21, …, m_52` (eq 7): the term at
/// position `j` has its centre at `m[j]` (the paper's `m_11` is 0 and `m_52` is 10).
pub const INPUT_TERM_TABLE: [InputTerm; INPUT_TERMS] = [
    InputTerm { input: 0, shape: Shape::S, name: "FAR", rank: 1 },
    InputTerm { input: 0, shape: Shape::Z, name: "NEAR", rank: 0 },
    InputTerm { input: 1, shape: Shape::S, name: "FAR", rank: 1 },
    InputTerm { input: 1, shape: Shape::Z, name: "NEAR", rank: 0 },
    InputTerm { input: 2, shape: Shape::S, name: "FAR", rank: 1 },
    InputTerm { input: 2, shape: Shape::Z, name: "NEAR", rank: 0 },
    InputTerm { input: 3, shape: Shape::Z, name: "LEFT", rank: 0 },
    InputTerm { input: 3, shape: Shape::Triangle, name: "CENTER", rank: 1 },
    InputTerm { input: 3, shape: Shape::S, name: "RIGHT", rank: 2 },
    InputTerm { input: 4, shape: Shape::Z, name: "SLOW", rank: 0 },
    InputTerm { input: 4, shape: Shape::S, name: "FAST", rank: 1 },
];

/// Index of the first term of each input in [`INPUT_TERM_TABLE`].
pub const INPUT_FIRST_TERM: [usize; INPUTS] = {
    let mut first = [0; INPUTS];
    let mut j = INPUT_TERMS;
    while j > 0 {
        j -= 1;
        first[INPUT_TERM_TABLE[j].input] = j;
    }
    first
};

/// The position in eq 7's order of term `offset` (0-based within its input) of input `input`.
pub const fn term_index(input: usize, offset: usize) -> usize {
    INPUT_FIRST_TERM[input] + offset
}

/// Input `input`'s terms from the smallest centre up, as positions in eq 7's order.
pub fn ascending_terms(input: usize) -> Vec<usize> {
    let mut terms: Vec<usize> = (0..INPUT_TERMS).filter(|&j| INPUT_TERM_TABLE[j].input == input).collect();
    terms.sort_by_key(|&j| INPUT_TERM_TABLE[j].rank);
    terms
}

/// Number of tunable parameters (eq 7): the 11 input centres, then each wheel's 5 output centres.
pub const TUNABLE: usize = INPUT_TERMS + 2 * OUTPUT_TERMS;

/// The position in the tunable vector `Z` of wheel `wheel`'s (0 left, 1 right) output centre `s`.
pub const fn output_index(wheel: usize, s: usize) -> usize {
    INPUT_TERMS + wheel * OUTPUT_TERMS + s
}

/// The paper's name of each tunable centre with its input or output and term, e.g.
/// `m12 d_l NEAR` or `n25 a_r NB`.
pub fn tunable_names() -> [String; TUNABLE] {
    std::array::from_fn(|z| {
        if z < INPUT_TERMS {
            let t = &INPUT_TERM_TABLE[z];
            format!(
                "m{}{} {} {}",
                t.input + 1,
                z - INPUT_FIRST_TERM[t.input] + 1,
                INPUT_NAMES[t.input],
                t.name
            )
        } else {
            let (wheel, s) = ((z - INPUT_TERMS) / OUTPUT_TERMS, (z - INPUT_TERMS) % OUTPUT_TERMS);
            format!("n{}{} {} {}", wheel + 1, s + 1, OUTPUT_NAMES[wheel], Accel::ALL[s].name())
        }
    })
}

/// What each input measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// An obstacle distance, cm.
    Distance,
    /// The target direction, degrees.
    Direction,
    /// The robot's speed, cm/s.
    Speed,
}

/// The quantity of each input: d_l, d_f, d_r are distances, θ_d a direction, r_s a speed.
pub const INPUT_QUANTITY: [Quantity; INPUTS] =
    [Quantity::Distance, Quantity::Distance, Quantity::Distance, Quantity::Direction, Quantity::Speed];

/// Short names of the inputs and outputs, as in the paper and the FLL export.
pub const INPUT_NAMES: [&str; INPUTS] = ["d_l", "d_f", "d_r", "theta_d", "r_s"];
/// Short names of the outputs.
pub const OUTPUT_NAMES: [&str; 2] = ["a_l", "a_r"];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_7_layout_follows_from_the_table() {
        assert_eq!(INPUT_FIRST_TERM, [0, 2, 4, 6, 9]);
        assert_eq!(term_index(3, Direction::Right.offset()), 8);
        assert_eq!(ascending_terms(0), [1, 0], "NEAR below FAR");
        assert_eq!(ascending_terms(3), [6, 7, 8]);
        assert_eq!(output_index(1, Accel::NB.index()), 20);
        let names = tunable_names();
        assert_eq!(names[1], "m12 d_l NEAR");
        assert_eq!(names[7], "m42 theta_d CENTER");
        assert_eq!(names[10], "m52 r_s FAST");
        assert_eq!(names[11], "n11 a_l PB");
        assert_eq!(names[20], "n25 a_r NB");
    }
}
