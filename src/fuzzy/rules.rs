//! The rule base (Table I) as data, and rule sets (any subset of it, or a user's own rules).

use serde::{Deserialize, Serialize};

use super::terms::{Accel, Direction, Distance, Speed, term_index};
use crate::ron_file::RonFile;

/// The IF part of a rule: one term per input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Antecedent {
    /// Left obstacle distance.
    pub d_l: Distance,
    /// Front obstacle distance.
    pub d_f: Distance,
    /// Right obstacle distance.
    pub d_r: Distance,
    /// Target direction.
    pub theta_d: Direction,
    /// Robot speed.
    pub r_s: Speed,
}

/// The THEN part of a rule: one acceleration term per wheel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Consequent {
    /// Left wheel's acceleration.
    pub a_l: Accel,
    /// Right wheel's acceleration.
    pub a_r: Accel,
}

/// One rule. `id` is its number in Table I (1..=48) for the paper's rules; user rules may use
/// any distinct numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rule {
    /// The rule's number.
    pub id: u16,
    #[serde(rename = "if")]
    /// The IF part.
    pub when: Antecedent,
    #[serde(rename = "then")]
    /// The THEN part.
    pub then: Consequent,
}

impl Rule {
    /// Indices into the 11 input terms (eq 7's order) of this rule's five antecedent terms.
    pub fn term_indices(&self) -> [usize; 5] {
        let w = &self.when;
        [
            term_index(0, w.d_l.offset()),
            term_index(1, w.d_f.offset()),
            term_index(2, w.d_r.offset()),
            term_index(3, w.theta_d.offset()),
            term_index(4, w.r_s.offset()),
        ]
    }

    /// The rule seen in a mirror: left and right swapped (d_l ↔ d_r, LEFT ↔ RIGHT, a_l ↔ a_r).
    pub fn mirrored(&self) -> Rule {
        let w = self.when;
        Rule {
            id: self.id,
            when: Antecedent {
                d_l: w.d_r,
                d_f: w.d_f,
                d_r: w.d_l,
                theta_d: w.theta_d.mirrored(),
                r_s: w.r_s,
            },
            then: Consequent { a_l: self.then.a_r, a_r: self.then.a_l },
        }
    }
}

/// Why a rule base is unusable.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RuleError {
    #[error("a rule base needs at least one rule")]
    /// No rules at all.
    Empty,
    #[error("rule number {0} appears more than once")]
    /// Two rules with the same number.
    DuplicateId(u16),
    #[error("rule number {0} is not in Table I (1..=48)")]
    /// A number that is not a rule of Table I.
    UnknownId(u16),
}

/// An ordered set of rules. The controller's firing strengths follow this order.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "RuleBaseFile", into = "RuleBaseFile")]
pub struct RuleBase {
    rules: Vec<Rule>,
}

#[derive(Serialize, Deserialize)]
#[serde(rename = "RuleBase", deny_unknown_fields)]
struct RuleBaseFile {
    rules: Vec<Rule>,
}

impl TryFrom<RuleBaseFile> for RuleBase {
    type Error = RuleError;
    fn try_from(f: RuleBaseFile) -> Result<Self, RuleError> {
        RuleBase::new(f.rules)
    }
}

impl From<RuleBase> for RuleBaseFile {
    fn from(r: RuleBase) -> Self {
        RuleBaseFile { rules: r.rules }
    }
}

use Accel::*;
use Direction::{Center as C, Left as L, Right as R};
use Distance::{Far as F, Near as N};
use Speed::{Fast as FS, Slow as SL};

/// Table I: (d_l, d_f, d_r, θ_d, r_s, a_l, a_r), rule k at index k − 1.
#[rustfmt::skip]
const TABLE_I: [(Distance, Distance, Distance, Direction, Speed, Accel, Accel); 48] = [
    (F, F, F, L, SL, PS, PB), (F, F, F, L, FS, NS, Z),  (F, F, F, C, SL, PB, PB),
    (F, F, F, C, FS, Z, Z),   (F, F, F, R, SL, PB, PS), (F, F, F, R, FS, Z, NS),
    (F, F, N, L, SL, Z, PS),  (F, F, N, L, FS, NS, Z),  (F, F, N, C, SL, Z, PS),
    (F, F, N, C, FS, NS, Z),  (F, F, N, R, SL, NS, Z),  (F, F, N, R, FS, NB, NS),
    (F, N, N, L, SL, NS, Z),  (F, N, N, L, FS, NB, NS), (F, N, N, C, SL, NS, Z),
    (F, N, N, C, FS, NB, NS), (F, N, N, R, SL, NS, Z),  (F, N, N, R, FS, NB, NS),
    (N, N, N, L, SL, NS, Z),  (N, N, N, L, FS, NB, NS), (N, N, N, C, SL, NS, Z),
    (N, N, N, C, FS, NB, NS), (N, N, N, R, SL, Z, NS),  (N, N, N, R, FS, NS, NB),
    (N, F, N, L, SL, Z, Z),   (N, F, N, L, FS, NS, NS), (N, F, N, C, SL, PS, PS),
    (N, F, N, C, FS, NS, NS), (N, F, N, R, SL, Z, Z),   (N, F, N, R, FS, NS, NS),
    (N, F, F, L, SL, Z, NS),  (N, F, F, L, FS, NS, NB), (N, F, F, C, SL, PS, Z),
    (N, F, F, C, FS, Z, NS),  (N, F, F, R, SL, PS, Z),  (N, F, F, R, FS, Z, NS),
    (N, N, F, L, SL, Z, NS),  (N, N, F, L, FS, NS, NB), (N, N, F, C, SL, Z, NB),
    (N, N, F, C, FS, NS, NB), (N, N, F, R, SL, Z, NS),  (N, N, F, R, FS, NS, NB),
    (F, N, F, L, SL, NS, Z),  (F, N, F, L, FS, NB, NS), (F, N, F, C, SL, NS, Z),
    (F, N, F, C, FS, NB, NS), (F, N, F, R, SL, Z, NS),  (F, N, F, R, FS, NS, NB),
];

/// The rules the paper calls redundant (marked `*` in Table I, suppressed at δ = 0.005).
pub const PAPER_REDUNDANT: [u16; 10] = [12, 14, 16, 18, 20, 22, 34, 40, 44, 46];

/// The mandatory-turn rules that break symmetric indecision (Section II-F).
pub const MANDATORY_TURNS: [u16; 4] = [21, 22, 45, 46];

impl RuleBase {
    /// A rule base from any rules with distinct numbers.
    pub fn new(rules: Vec<Rule>) -> Result<Self, RuleError> {
        if rules.is_empty() {
            return Err(RuleError::Empty);
        }
        let mut seen = std::collections::HashSet::new();
        for r in &rules {
            if !seen.insert(r.id) {
                return Err(RuleError::DuplicateId(r.id));
            }
        }
        Ok(RuleBase { rules })
    }

    /// All 48 rules of Table I.
    pub fn paper_all() -> Self {
        let rules = TABLE_I
            .iter()
            .zip(1u16..)
            .map(|(&(d_l, d_f, d_r, theta_d, r_s, a_l, a_r), id)| Rule {
                id,
                when: Antecedent { d_l, d_f, d_r, theta_d, r_s },
                then: Consequent { a_l, a_r },
            })
            .collect();
        RuleBase { rules }
    }

    /// The paper's 38 rules: Table I without the ten starred ones.
    pub fn paper38() -> Self {
        Self::paper_all().without(&PAPER_REDUNDANT).expect("38 rules remain")
    }

    /// The rules of Table I with the given numbers, in Table I's order.
    pub fn paper_subset(ids: &[u16]) -> Result<Self, RuleError> {
        if let Some(&bad) = ids.iter().find(|&&id| !(1..=48).contains(&id)) {
            return Err(RuleError::UnknownId(bad));
        }
        let all = Self::paper_all();
        RuleBase::new(all.rules.into_iter().filter(|r| ids.contains(&r.id)).collect())
    }

    /// This rule base without the rules with the given numbers.
    pub fn without(&self, ids: &[u16]) -> Result<Self, RuleError> {
        RuleBase::new(self.rules.iter().copied().filter(|r| !ids.contains(&r.id)).collect())
    }

    /// The rules, in order.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// Number of rules.
    pub fn len(&self) -> usize {
        self.rules.len()
    }

    /// Whether there are no rules (never, for a built rule base).
    pub fn is_empty(&self) -> bool {
        self.rules.is_empty()
    }

    /// The rule with Table I number `id`, if present.
    pub fn get(&self, id: u16) -> Option<&Rule> {
        self.rules.iter().find(|r| r.id == id)
    }
}

/// Rule bases are RON files (`RuleBase(rules: [...])`).
impl RonFile for RuleBase {}

impl Default for RuleBase {
    fn default() -> Self {
        RuleBase::paper_all()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn table_i_covers_every_antecedent_once() {
        let all = RuleBase::paper_all();
        assert_eq!(all.len(), 48);
        let set: std::collections::HashSet<_> = all.rules().iter().map(|r| r.when).collect();
        assert_eq!(set.len(), 48, "2 × 2 × 2 × 3 × 2 combinations, each exactly once");
    }

    #[test]
    fn legible_rows_of_table_i() {
        // Spot checks against the legible part of the printed Table I.
        let all = RuleBase::paper_all();
        let r39 = all.get(39).unwrap();
        assert_eq!((r39.when.d_l, r39.when.d_f, r39.when.d_r), (N, N, F));
        assert_eq!((r39.when.theta_d, r39.when.r_s), (C, SL));
        assert_eq!((r39.then.a_l, r39.then.a_r), (Z, NB));
        let r27 = all.get(27).unwrap();
        assert_eq!((r27.then.a_l, r27.then.a_r), (PS, PS));
        let r1 = all.get(1).unwrap();
        assert_eq!((r1.then.a_l, r1.then.a_r), (PS, PB));
    }

    #[test]
    fn paper38_drops_exactly_the_starred_rules() {
        let r = RuleBase::paper38();
        assert_eq!(r.len(), 38);
        for id in PAPER_REDUNDANT {
            assert!(r.get(id).is_none());
        }
    }

    #[test]
    fn mirror_symmetry_except_the_documented_rules() {
        let all = RuleBase::paper_all();
        let asymmetric: Vec<u16> = all
            .rules()
            .iter()
            .filter(|r| {
                let m = r.mirrored();
                let image = all.rules().iter().find(|o| o.when == m.when).unwrap();
                image.then != m.then
            })
            .map(|r| r.id)
            .collect();
        assert_eq!(asymmetric, vec![15, 21, 22, 39, 45, 46]);
    }

    #[test]
    fn ron_round_trip_and_errors() {
        let r = RuleBase::paper38();
        let back = RuleBase::from_ron(&r.to_ron().unwrap(), Path::new("r.ron")).unwrap();
        assert_eq!(back, r);
        let bad = r.to_ron().unwrap().replacen("Slow", "Sluggish", 1);
        let e = RuleBase::from_ron(&bad, Path::new("r.ron")).unwrap_err();
        assert!(e.line > 0 && e.message.contains("Sluggish"), "{e}");
        assert_eq!(RuleBase::new(vec![]), Err(RuleError::Empty));
        let dup = vec![RuleBase::paper_all().rules()[0]; 2];
        assert_eq!(RuleBase::new(dup), Err(RuleError::DuplicateId(1)));
        assert_eq!(RuleBase::paper_subset(&[1, 49]), Err(RuleError::UnknownId(49)));
    }
}
