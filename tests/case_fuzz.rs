//! The case reader under hostile input: thousands of generated and mutated case files and
//! `--set` overrides (random values at every key of every built-in case: NaN, infinities,
//! huge and tiny numbers, zero, negatives, wrong types; truncated and spliced texts). The
//! reader must never panic, and each input is either a valid case or an error that names
//! a key (or, for a file that is not TOML, a line).

use blastsph::setup::builtin::BUILTIN;
use blastsph::setup::case::CaseSource;
use blastsph::setup::error::CaseError;
use proptest::prelude::*;

/// Every leaf of a TOML tree as a `--set` path (`regions.0.rho`), arrays of scalars
/// counted as leaves.
fn leaves(v: &toml::Value, path: String, out: &mut Vec<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                leaves(x, p, out);
            }
        }
        toml::Value::Array(a) if a.iter().any(|x| x.is_table()) => {
            for (i, x) in a.iter().enumerate() {
                leaves(x, format!("{path}.{i}"), out);
            }
        }
        _ => out.push(path),
    }
}

/// Every `(case index, key path)` of the built-in cases.
fn all_keys() -> Vec<(usize, String)> {
    let mut keys = Vec::new();
    for (k, (_, text)) in BUILTIN.iter().enumerate() {
        let v: toml::Value = toml::from_str(text).unwrap();
        let mut l = Vec::new();
        leaves(&v, String::new(), &mut l);
        keys.extend(l.into_iter().map(|p| (k, p)));
    }
    keys
}

/// Hostile values, written as on the command line.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1e-308".to_string()),
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("0.0".to_string()),
        Just("9223372036854775807".to_string()),
        Just("-9223372036854775808".to_string()),
        Just("true".to_string()),
        Just("\"text\"".to_string()),
        Just("[]".to_string()),
        Just("[nan, 1]".to_string()),
        Just("{}".to_string()),
        Just("".to_string()),
        any::<f64>().prop_map(|x| format!("{x:e}")),
        any::<i64>().prop_map(|x| x.to_string()),
        (-3.0f64..3.0).prop_map(|x| format!("{}", 10f64.powf(x * 10.0))),
    ]
}

/// The error names a key, or a line of a text that is not a case.
fn names_a_key(e: &CaseError) -> bool {
    !e.key.is_empty() && (e.key != "-" || e.line.is_some() || e.message.contains('`'))
}

/// Parses without panicking; the result is a case or an error naming a key.
fn read(src: &CaseSource, set: &[String]) -> Result<(), TestCaseError> {
    let r = std::panic::catch_unwind(|| src.parse(set));
    match r {
        Err(_) => Err(TestCaseError::fail(format!(
            "{}: panicked with --set {set:?}",
            src.file
        ))),
        Ok(Ok(_)) => Ok(()),
        Ok(Err(e)) => {
            prop_assert!(names_a_key(&e), "{}: {set:?}: {e}", src.file);
            Ok(())
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// One or two hostile `--set` values at keys of a built-in case.
    #[test]
    fn overrides_never_panic_and_name_their_key(
        picks in proptest::collection::vec((any::<prop::sample::Index>(), value()), 1..3)
    ) {
        let keys = all_keys();
        let case = keys[picks[0].0.index(keys.len())].0;
        let of_case: Vec<&String> = keys.iter().filter(|k| k.0 == case).map(|k| &k.1).collect();
        let set: Vec<String> = picks
            .iter()
            .map(|(i, v)| format!("{}={v}", of_case[i.index(of_case.len())]))
            .collect();
        let src = CaseSource::resolve(BUILTIN[case].0).unwrap();
        read(&src, &set)?;
    }

    /// The same values written into the case text itself (the line of the key replaced).
    #[test]
    fn edited_files_never_panic_and_name_their_key(
        k in any::<prop::sample::Index>(), v in value()
    ) {
        let keys = all_keys();
        let (case, path) = &keys[k.index(keys.len())];
        let text = BUILTIN[*case].1;
        let leaf = path.rsplit('.').next().unwrap();
        // the first line that sets this leaf (a table line or an inline table)
        let edited: String = match text
            .lines()
            .position(|l| l.trim_start().starts_with(&format!("{leaf} =")))
        {
            Some(n) => text
                .lines()
                .enumerate()
                .map(|(i, l)| if i == n { format!("{leaf} = {v}") } else { l.to_string() })
                .collect::<Vec<_>>()
                .join("\n"),
            None => return Ok(()),
        };
        let src = CaseSource { file: format!("fuzz:{}", BUILTIN[*case].0), text: edited };
        read(&src, &[])?;
    }

    /// Truncated and spliced case texts.
    #[test]
    fn truncated_and_spliced_files_never_panic(
        a in any::<prop::sample::Index>(),
        b in any::<prop::sample::Index>(),
        cut in any::<prop::sample::Index>(),
        cut2 in any::<prop::sample::Index>(),
    ) {
        let ta = BUILTIN[a.index(BUILTIN.len())].1;
        let tb = BUILTIN[b.index(BUILTIN.len())].1;
        let at = |t: &str, i: &prop::sample::Index| {
            let mut n = i.index(t.len() + 1);
            while !t.is_char_boundary(n) {
                n -= 1;
            }
            n
        };
        let (ca, cb) = (at(ta, &cut), at(tb, &cut2));
        for text in [ta[..ca].to_string(), format!("{}{}", &ta[..ca], &tb[cb..])] {
            let src = CaseSource { file: "fuzz".into(), text };
            read(&src, &[])?;
        }
    }
}
