//! Property-based and bounded fuzz tests of the study files (issue 7,
//! issue 38 item 8): the scenario parser (`run`, `sensitivity`), plan
//! validation, sampling and distributions, and the optimisation file
//! (`optimize`), must never panic, and whatever they accept must behave
//! (every sample finite and inside its parameter's declared range; every
//! weight, limit, bound and budget of an optimisation usable); whatever
//! they refuse is a one-line message.
//!
//! The case counts are CI's fixed budget (a few seconds); `PROPTEST_CASES=100000
//! cargo test --release -p scenarios --test fuzz_scenario` fuzzes longer.

use proptest::prelude::*;
use scenarios::distribution::Distribution;
use scenarios::limits::{shard_bounds, MAX_OPTIMIZATION_SIMULATIONS};
use scenarios::rng::cycle_stream;
use scenarios::scenario::{parse, Plan};

/// The seed scenarios the mutations start from: the built-ins and the test file.
fn seeds() -> Vec<String> {
    let mut v: Vec<String> = scenarios::builtin::BUILTIN
        .iter()
        .map(|(_, t)| t.to_string())
        .collect();
    v.push(
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/short.toml")).unwrap(),
    );
    v
}

/// Numbers that broke or could break arithmetic at the boundary.
const EXTREMES: &[&str] = &[
    "0",
    "-1",
    "1",
    "0.0",
    "-0.0",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "5e-324",
    "nan",
    "inf",
    "-inf",
    "18446744073709551615",
    "18446744073709551616",
    "9223372036854775808",
    "9007199254740993",
    "1e12",
    "1000000000000",
    "4294967296",
    "-9223372036854775808",
    "\"3\"",
    "[]",
    "[1.0]",
    "{}",
    "true",
];

/// Checks `text`: parse and plan never panic; an error is one line; an
/// accepted plan samples finite values inside the declared ranges.
fn check_text(text: &str) -> Result<(), TestCaseError> {
    let sc = match parse(text, "fuzz.toml") {
        Ok(sc) => sc,
        Err(e) => {
            prop_assert!(!e.contains('\n'), "multi-line error: {e}");
            return Ok(());
        }
    };
    let models = match sc.model_names() {
        Ok(names) => scenarios::models::find_all(&names),
        Err(e) => {
            prop_assert!(!e.contains('\n'), "multi-line error: {e}");
            return Ok(());
        }
    };
    let Ok(models) = models else {
        return Ok(());
    };
    match Plan::new(sc, text.to_string(), &models) {
        Err(e) => prop_assert!(!e.contains('\n'), "multi-line error: {e}"),
        Ok(plan) => {
            prop_assert!(plan.cycles >= 1 && plan.grid_size >= 1);
            let last = plan.cycles - 1;
            for c in [0, 1.min(last), last / 2, last] {
                let values = plan.sample(c);
                for ((path, _, e), v) in plan.varied.iter().zip(&values) {
                    prop_assert!(
                        v.is_finite() && *v >= e.info.min && *v <= e.info.max,
                        "cycle {c}: {path} = {v} outside [{}, {}]",
                        e.info.min,
                        e.info.max
                    );
                }
            }
            let _ = plan.deadline();
        }
    }
    Ok(())
}

/// The optimisation files the mutations start from: the built-ins.
fn optimization_seeds() -> Vec<String> {
    ["paper3-dcv.toml", "paper3-cbv-dcv.toml"]
        .iter()
        .map(|f| std::fs::read_to_string(format!("{}/builtin/{f}", env!("CARGO_MANIFEST_DIR"))).unwrap())
        .collect()
}

/// Checks an optimisation file's `text`: parsing never panics; an error is
/// one line; an accepted file has what the search needs: finite non-zero
/// weights, finite ordered limits with positive penalties, variables with
/// finite ordered bounds (or finite values) inside the parameter's range,
/// fixed values inside theirs, and a budget from 1 to the limit with the
/// complex's points between n + 1 and it.
fn check_optimization_text(text: &str) -> Result<(), TestCaseError> {
    let one_line = |e: &str| -> Result<(), TestCaseError> {
        prop_assert!(!e.contains('\n'), "multi-line error: {e}");
        Ok(())
    };
    let model = match scenarios::optimize::model_name(text, "fuzz.toml")
        .and_then(|name| scenarios::models::find(&name))
    {
        Ok(m) => m,
        Err(e) => return one_line(&e),
    };
    let f = match scenarios::optimize::parse(text, "fuzz.toml", model) {
        Ok(f) => f,
        Err(e) => return one_line(&e),
    };
    let params = model.parameters();
    let range = |path: &str| {
        params
            .iter()
            .find(|e| e.path == path)
            .map(|e| (e.info.min, e.info.max))
    };
    for v in &f.variable {
        let (lo, hi) = range(&v.path).expect("a variable is a parameter");
        match (&v.values, v.min, v.max) {
            (Some(values), _, _) => {
                prop_assert!(values.iter().all(|x| x.is_finite() && *x >= lo && *x <= hi))
            }
            (None, Some(a), Some(b)) => {
                prop_assert!(a.is_finite() && b.is_finite() && lo <= a && a < b && b <= hi)
            }
            _ => prop_assert!(false, "variable {} accepted without bounds or values", v.path),
        }
    }
    let sets = f.set.iter().chain(f.load_case.iter().flat_map(|c| c.set.iter()));
    for (path, value) in sets {
        let (lo, hi) = range(path).expect("a fixed value is a parameter");
        prop_assert!(
            value.is_finite() && *value >= lo && *value <= hi,
            "{path} = {value}"
        );
    }
    for t in &f.objective {
        prop_assert!(t.weight.is_finite() && t.weight != 0.0, "weight {}", t.weight);
    }
    for c in &f.constraint {
        prop_assert!(c.min.is_some() || c.max.is_some());
        prop_assert!(c.min.into_iter().chain(c.max).all(f64::is_finite));
        prop_assert!(c.min.zip(c.max).is_none_or(|(a, b)| a <= b));
        prop_assert!(c.penalty.is_finite() && c.penalty > 0.0, "penalty {}", c.penalty);
    }
    if let Some(ls) = &f.load_search {
        prop_assert!(ls.step.is_finite() && ls.step > 0.0 && ls.to <= ls.from && ls.from.is_finite());
    }
    let n = f.variable.len();
    prop_assert!(f.max_evaluations >= 1);
    prop_assert!(f.points.is_none_or(|p| p > n && p <= f.max_evaluations));
    prop_assert!(
        (f.max_evaluations as u64).saturating_mul(f.load_case.len() as u64) <= MAX_OPTIMIZATION_SIMULATIONS
    );
    Ok(())
}

/// One mutation of a scenario text.
#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the value of line `i % lines` by an extreme.
    Value(usize, usize),
    /// Delete line `i % lines`.
    Delete(usize),
    /// Duplicate line `i % lines`.
    Duplicate(usize),
    /// Insert byte `b` at `at % len`.
    Byte(usize, u8),
    /// Append a vary table of distribution `d` with extreme fields.
    Vary(usize, usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 0..EXTREMES.len()).prop_map(|(i, k)| Mutation::Value(i, k)),
        any::<usize>().prop_map(Mutation::Delete),
        any::<usize>().prop_map(Mutation::Duplicate),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Byte(i, b)),
        (0..7usize, 0..EXTREMES.len(), 0..EXTREMES.len()).prop_map(|(d, a, b)| Mutation::Vary(d, a, b)),
    ]
}

/// Seed file `seed` (modulo their number) with the mutations `ms` applied in turn.
fn mutated(seeds: &[String], seed: usize, ms: &[Mutation]) -> String {
    ms.iter()
        .fold(seeds[seed % seeds.len()].clone(), |text, m| apply(&text, m))
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let n = lines.len().max(1);
    match m {
        Mutation::Value(i, k) => {
            if let Some(l) = lines.get_mut(i % n) {
                if let Some((key, _)) = l.split_once('=') {
                    *l = format!("{key}= {}", EXTREMES[*k]);
                }
            }
        }
        Mutation::Delete(i) => {
            if !lines.is_empty() {
                lines.remove(i % n);
            }
        }
        Mutation::Duplicate(i) => {
            if let Some(l) = lines.get(i % n).cloned() {
                lines.insert(i % n, l);
            }
        }
        Mutation::Byte(at, b) => {
            let mut bytes = lines.join("\n").into_bytes();
            let at = at % (bytes.len() + 1);
            bytes.insert(at, *b);
            return String::from_utf8_lossy(&bytes).into_owned();
        }
        Mutation::Vary(d, a, b) => {
            let (x, y) = (EXTREMES[*a], EXTREMES[*b]);
            let body = match d {
                0 => format!("dist = \"uniform\"\nmin = {x}\nmax = {y}"),
                1 => format!("dist = \"normal\"\nmean = {x}\nsd = {y}"),
                2 => format!("dist = \"lognormal\"\nmedian = {x}\nsigma = {y}"),
                3 => format!("dist = \"triangular\"\nmin = 1.0\nmode = {x}\nmax = {y}"),
                4 => format!("dist = \"choice\"\nvalues = [1.0, 2.0]\nweights = [{x}, {y}]"),
                5 => format!("dist = \"grid\"\nmin = 1.0\nmax = {x}\nsteps = {y}"),
                _ => format!("dist = \"fixed\"\nvalue = {x}"),
            };
            lines.push(format!("[vary.\"cbv.psi\"]\n{body}"));
        }
    }
    lines.join("\n")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, failure_persistence: None, ..ProptestConfig::default() })]

    /// Mutated real scenario files: never a panic, never an out-of-range sample.
    #[test]
    fn mutated_scenarios_never_panic(seed in 0..3usize, ms in proptest::collection::vec(mutation(), 1..5)) {
        check_text(&mutated(&seeds(), seed, &ms))?;
    }

    /// Mutated built-in optimisation files: never a panic, never a
    /// design the search cannot use.
    #[test]
    fn mutated_optimization_files_never_panic(seed in 0..2usize, ms in proptest::collection::vec(mutation(), 1..5)) {
        check_optimization_text(&mutated(&optimization_seeds(), seed, &ms))?;
    }

    /// Arbitrary text and arbitrary TOML-looking lines.
    #[test]
    fn arbitrary_text_never_panics(text in "(\\PC{0,40}\n){0,8}", kv in "[a-z_.\"]{1,12} = [-+0-9.e]{1,24}") {
        check_text(&text)?;
        check_text(&format!("name = \"x\"\nmodel = \"boom\"\n{kv}\n"))?;
    }
}

/// Any finite or non-finite f64, weighted towards the extremes.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(0.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        -10.0..10.0f64,
    ]
}

/// A finite f64, extremes included.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(0.0),
        Just(f64::MIN_POSITIVE),
        -1e300..1e300f64,
        -10.0..10.0f64
    ]
}

fn distribution() -> impl Strategy<Value = Distribution> {
    let opt = || proptest::option::of(number());
    prop_oneof![
        number().prop_map(|value| Distribution::Fixed { value }),
        (number(), number()).prop_map(|(min, max)| Distribution::Uniform { min, max }),
        (number(), number(), opt(), opt()).prop_map(|(mean, sd, min, max)| Distribution::Normal {
            mean,
            sd,
            min,
            max
        }),
        (number(), number(), opt(), opt()).prop_map(|(median, sigma, min, max)| Distribution::Lognormal {
            median,
            sigma,
            min,
            max
        }),
        (number(), number(), number()).prop_map(|(min, mode, max)| Distribution::Triangular {
            min,
            mode,
            max
        }),
        (
            proptest::collection::vec(number(), 0..5),
            proptest::option::of(proptest::collection::vec(number(), 0..5))
        )
            .prop_map(|(values, weights)| Distribution::Choice { values, weights }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, failure_persistence: None, ..ProptestConfig::default() })]

    /// A distribution that validates against a range samples inside it.
    #[test]
    fn validated_distributions_sample_inside_the_range(d in distribution(), lo in finite(), width in finite(), seed in any::<u64>()) {
        let (lo, hi) = (lo, (lo + width.abs()).min(f64::MAX));
        if d.validate(lo, hi).is_ok() {
            for c in 0..20 {
                let x = d.sample(&mut cycle_stream(seed, c), lo, hi);
                prop_assert!(x.is_finite() && x >= lo && x <= hi, "{d:?} drew {x} outside [{lo}, {hi}]");
            }
        }
    }

    /// Shards of any range tile it exactly (no overflow for u64 inputs).
    #[test]
    fn shards_tile_any_range(cycles in 1..u64::MAX, n in 1..64u64) {
        prop_assume!(n <= cycles);
        let mut next = 0;
        for k in 1..=n {
            let (a, b) = shard_bounds(k, n, cycles);
            prop_assert_eq!(a, next);
            prop_assert!(b >= a);
            next = b;
        }
        prop_assert_eq!(next, cycles);
    }
}
