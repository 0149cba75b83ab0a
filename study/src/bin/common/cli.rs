//! What the study's two commands (`montecarlo`, `worlds`) parse the same way: the budget
//! flags and the population size ([`BudgetArgs`]), and the `LO-HI` pairs of `worlds`. Every
//! value is checked against its documented range (`node_runtime::ranges::tools`).

use std::time::Duration;

use node_runtime::ranges::{Flag, int, real, tools as range};
use planner::optim::Budget;

/// The budget of every plan and the population size: `montecarlo` and `worlds` flatten it.
#[derive(Debug, Clone, clap::Args)]
pub struct BudgetArgs {
    /// Wall-time budget per plan (ms); NOT reproducible. 10000 = the paper. `worlds`: a
    /// comma-separated list, one row per budget.
    #[arg(
        long,
        visible_alias = "budgets-ms",
        value_delimiter = ',',
        group = "budget",
        value_parser = real(&range::STUDY_BUDGET_MS),
        allow_hyphen_values = true
    )]
    pub budget_ms: Vec<f64>,
    /// Evaluation budget per plan (reproducible). `worlds`: a comma-separated list.
    /// `montecarlo` default: 100000 static, 10000 dynamic.
    #[arg(long, value_delimiter = ',', group = "budget", value_parser = int::<u64>(&range::MAX_EVALS))]
    pub max_evals: Vec<u64>,
    /// Population size N.
    #[arg(long, default_value_t = 100, value_parser = int::<usize>(&range::AGENTS))]
    pub agents: usize,
}

impl BudgetArgs {
    /// Every budget given: the wall-time ones, then the evaluation ones.
    pub fn budgets(&self) -> Vec<Budget> {
        let time = self.budget_ms.iter().map(|&ms| time_budget(ms));
        let evals = self.max_evals.iter().map(|&n| Budget::Evaluations(n));
        time.chain(evals).collect()
    }

    /// The one budget given (`montecarlo`), `None` without one; a list is bad input.
    pub fn one(&self) -> Result<Option<Budget>, String> {
        let budgets = self.budgets();
        match budgets.as_slice() {
            [] => Ok(None),
            [b] => Ok(Some(*b)),
            _ => Err(format!(
                "--budget-ms/--max-evals: montecarlo takes one budget, got {}",
                budgets.len()
            )),
        }
    }
}

/// `ms` milliseconds of wall time.
pub fn time_budget(ms: f64) -> Budget {
    Budget::Time(Duration::from_secs_f64(ms / 1e3))
}

/// `LO-HI` with both ends in `flag`'s range and `LO <= HI`.
fn pair<T: Copy + PartialOrd>(
    flag: &'static Flag,
    s: &str,
    end: impl Fn(&str) -> Result<T, String>,
) -> Result<[T; 2], String> {
    let bad = || flag.range.outside(&format!("'{s}'"));
    let (a, b) = s.split_once('-').ok_or_else(bad)?;
    match (end(a.trim()), end(b.trim())) {
        (Ok(a), Ok(b)) if a <= b => Ok([a, b]),
        _ => Err(bad()),
    }
}

/// `worlds --discs LO-HI`: disc counts in the documented range, `LO <= HI`.
pub fn parse_discs(s: &str) -> Result<[usize; 2], String> {
    pair(&range::DISCS, s, int::<usize>(&range::DISCS))
}

/// `worlds --radius LO-HI`: radii (m) in the documented range, `LO <= HI`.
pub fn parse_radius(s: &str) -> Result<[f64; 2], String> {
    pair(&range::RADIUS, s, real(&range::RADIUS))
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::*;

    #[derive(Debug, Parser)]
    struct Args {
        #[command(flatten)]
        budget: BudgetArgs,
    }

    fn parse(args: &[&str]) -> Result<BudgetArgs, String> {
        let argv = std::iter::once("x").chain(args.iter().copied());
        Args::try_parse_from(argv)
            .map(|a| a.budget)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn the_budget_flags_parse_lists_and_keep_their_ranges() {
        let b = parse(&["--budgets-ms", "5,20"]).expect("alias");
        assert_eq!(b.budgets(), vec![time_budget(5.0), time_budget(20.0)]);
        assert!(b.one().unwrap_err().contains("one budget, got 2"));
        let b = parse(&["--max-evals", "4000"]).expect("evals");
        assert_eq!(b.one(), Ok(Some(Budget::Evaluations(4000))));
        assert_eq!(b.agents, 100);
        assert_eq!(parse(&[]).expect("none").one(), Ok(None));
        for (bad, needle) in [
            (&["--budget-ms", "0"][..], "[0.1, 3600000] ms"),
            (&["--budget-ms", "5,-1"], "-1"),
            (&["--max-evals", "0"], "[1, 1000000000000]"),
            (&["--agents", "3"], "[4, 10000]"),
            (&["--agents", "100000000"], "100000000"),
        ] {
            let e = parse(bad).unwrap_err();
            assert!(e.contains(bad[0]) && e.contains(needle), "{bad:?}: {e}");
        }
        assert!(parse(&["--budget-ms", "5", "--max-evals", "9"]).is_err());
    }

    #[test]
    fn pairs_are_lo_hi_in_range() {
        assert_eq!(parse_discs("8-20"), Ok([8, 20]));
        assert_eq!(parse_discs("256-256"), Ok([256, 256]));
        assert_eq!(parse_radius("0.4-1.4"), Ok([0.4, 1.4]));
        for bad in ["20-8", "0-257", "8", "a-b", "8-20-3"] {
            let e = parse_discs(bad).unwrap_err();
            assert!(
                e.contains(&format!("'{bad}'")) && e.contains("[0, 256]"),
                "{e}"
            );
        }
        for bad in ["0-1", "1.4-0.4", "1-20000", "nan-1"] {
            let e = parse_radius(bad).unwrap_err();
            assert!(
                e.contains(&format!("'{bad}'")) && e.contains("(0, 10000]"),
                "{e}"
            );
        }
    }
}
