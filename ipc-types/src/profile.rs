//! The dynamic safety profiles: one name for the settings that the planner daemon and the
//! robot's safety layer change together.
//!
//! A profile has two halves, each defined once, in the crate that owns the setting:
//!
//! | profile | planner (`planner::replan::ReplanConfig::with_profile`, `planner::plan::RefinedOptions::with_profile`) | robot (`robot_sim::Caution::from`) |
//! |---|---|---|
//! | `cautious` (the default) | time-aware cost at full weight, motion margins fill gaps, no detour check | a moving obstacle's region grown over the safety layer's look-ahead (`Caution::Ahead`) |
//! | `lean` | time-aware cost weighs 0.3, margins leave half of an open gap open, detour check | the region now only (`Caution::Now`) |
//!
//! The lean profile drives shorter trips and has more contacts
//! (`docs/dynamic-tuning/README.md`), so it is an option. Every binary that plans or follows
//! in a moving world takes `--profile cautious|lean` (`--lean` is short for `--profile
//! lean`); `launch` and `soak` pass it to both daemons, so the two halves cannot be mixed by
//! accident.

use std::fmt;
use std::str::FromStr;

/// A dynamic safety profile (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Profile {
    /// The default: the planner and the robot keep the wide berth of the safety logic.
    #[default]
    Cautious,
    /// Shorter trips, more contacts: the planner passes closer and the robot's safety layer
    /// looks at where obstacles are now.
    Lean,
}

impl Profile {
    /// Every profile, the default first.
    pub const ALL: [Profile; 2] = [Profile::Cautious, Profile::Lean];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Cautious => "cautious",
            Profile::Lean => "lean",
        }
    }
}

impl fmt::Display for Profile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Profile {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Profile::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("unknown profile '{s}' (expected cautious or lean)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_a_bad_name_is_named() {
        for p in Profile::ALL {
            assert_eq!(p.name().parse::<Profile>(), Ok(p));
            assert_eq!(p.to_string(), p.name());
        }
        assert_eq!(Profile::default(), Profile::Cautious);
        let e = "Lean".parse::<Profile>().unwrap_err();
        assert!(
            e.contains("'Lean'") && e.contains("cautious or lean"),
            "{e}"
        );
    }
}
