//! Mutations of a valid input file, as proptest values (so a failure shrinks to the fewest,
//! smallest mutations): extreme numbers, deleted or duplicated spans, inserted junk,
//! truncation, trailing content, flipped bytes, dropped JSON keys.

use proptest::prelude::*;

/// Values a hostile or careless user puts where a number belongs.
const EXTREMES: [&str; 26] = [
    "1e308",
    "-1e308",
    "1.8e308",
    "1e300",
    "-1e300",
    "1e19",
    "1e13",
    "-1e6",
    "4294967296",
    "18446744073709551616",
    "1e-320",
    "-0",
    "0",
    "-1",
    "0.5",
    "2",
    "1000000",
    "NaN",
    "Infinity",
    "\"text\"",
    "null",
    "[]",
    "{}",
    "true",
    "1e154",
    "99999999999999999999",
];

/// Factors for [`Mutation::Scale`].
const FACTORS: [f64; 10] = [0.0, -1.0, 0.1, 0.5, 0.9, 1.1, 2.0, 10.0, 1000.0, 1e-3];

/// Junk inserted anywhere.
const JUNK: [&str; 10] = [
    ",",
    "]",
    "}",
    "{",
    "\"",
    ",,",
    "\n",
    "#",
    ";",
    "{\"extra\": 1}",
];

/// One change to the text.
#[derive(Debug, Clone)]
pub enum Mutation {
    /// The `which`-th number literal (modulo their count) becomes `EXTREMES[value]`.
    Number { which: usize, value: usize },
    /// The `which`-th number literal is multiplied by `FACTORS[factor]`: odd but often
    /// plausible values, which get past the loader and test what comes after it.
    Scale { which: usize, factor: usize },
    /// Bytes `at..at+len` (clamped) are removed.
    Delete { at: usize, len: usize },
    /// Bytes `at..at+len` are repeated in place.
    Duplicate { at: usize, len: usize },
    /// `JUNK[junk]` goes in at `at`.
    Insert { at: usize, junk: usize },
    /// The text ends at `at`.
    Truncate { at: usize },
    /// The text is repeated after itself, or junk appended.
    Trailing { junk: Option<usize> },
    /// A byte is replaced.
    Flip { at: usize, byte: u8 },
    /// The `which`-th `"key":` of the text is renamed (unknown field or missing field).
    Rename { which: usize },
}

/// One mutation.
pub fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => (any::<usize>(), 0..EXTREMES.len()).prop_map(|(which, value)| Mutation::Number { which, value }),
        6 => (any::<usize>(), 0..FACTORS.len()).prop_map(|(which, factor)| Mutation::Scale { which, factor }),
        1 => (any::<usize>(), 1usize..40).prop_map(|(at, len)| Mutation::Delete { at, len }),
        1 => (any::<usize>(), 1usize..200).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
        1 => (any::<usize>(), 0..JUNK.len()).prop_map(|(at, junk)| Mutation::Insert { at, junk }),
        1 => any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        1 => proptest::option::of(0..JUNK.len()).prop_map(|junk| Mutation::Trailing { junk }),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::Flip { at, byte }),
        2 => any::<usize>().prop_map(|which| Mutation::Rename { which }),
    ]
}

/// Byte spans of the number literals in `text`.
fn numbers(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts =
            b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let inside_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !inside_word {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'E' | b'+' | b'-'))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// Byte offsets of the `"key":` openings in `text`.
fn keys(b: &[u8]) -> Vec<usize> {
    b.windows(2)
        .enumerate()
        .filter(|(_, w)| *w == b"\":")
        .map(|(i, _)| i)
        .collect()
}

/// Applies `m` to `text` (bytes, so a flip may leave invalid UTF-8, which loaders must refuse).
pub fn apply(bytes: &mut Vec<u8>, m: &Mutation) {
    let n = bytes.len();
    let clamp = |at: usize| if n == 0 { 0 } else { at % (n + 1) };
    match *m {
        Mutation::Number { which, value } => {
            let spans = numbers(bytes);
            if let Some(&(s, e)) = spans.get(which % spans.len().max(1)) {
                bytes.splice(s..e, EXTREMES[value].bytes());
            }
        }
        Mutation::Scale { which, factor } => {
            let spans = numbers(bytes);
            if let Some(&(s, e)) = spans.get(which % spans.len().max(1)) {
                let literal = std::str::from_utf8(&bytes[s..e]).unwrap_or("");
                if let Ok(x) = literal.parse::<f64>() {
                    let y = format!("{:?}", x * FACTORS[factor]);
                    bytes.splice(s..e, y.bytes());
                }
            }
        }
        Mutation::Delete { at, len } => {
            let s = clamp(at);
            let e = (s + len).min(n);
            bytes.drain(s..e);
        }
        Mutation::Duplicate { at, len } => {
            let s = clamp(at);
            let e = (s + len).min(n);
            let copy: Vec<u8> = bytes[s..e].to_vec();
            bytes.splice(e..e, copy);
        }
        Mutation::Insert { at, junk } => {
            let s = clamp(at);
            bytes.splice(s..s, JUNK[junk].bytes());
        }
        Mutation::Truncate { at } => bytes.truncate(clamp(at)),
        Mutation::Trailing { junk } => match junk {
            Some(j) => bytes.extend_from_slice(JUNK[j].as_bytes()),
            None => {
                let copy = bytes.clone();
                bytes.extend_from_slice(&copy);
            }
        },
        Mutation::Flip { at, byte } => {
            if n > 0 {
                bytes[at % n] = byte;
            }
        }
        Mutation::Rename { which } => {
            let ks = keys(bytes);
            if !ks.is_empty() {
                let at = ks[which % ks.len()];
                bytes.splice(at..at, b"_x".iter().copied());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_keys_are_found() {
        let t = r#"{"a_1": [1.5, -2e3], "b": 0}"#;
        let spans: Vec<&str> = numbers(t.as_bytes())
            .iter()
            .map(|&(s, e)| &t[s..e])
            .collect();
        assert_eq!(spans, ["1.5", "-2e3", "0"]);
        assert_eq!(keys(t.as_bytes()).len(), 2);
        let mut b = t.as_bytes().to_vec();
        apply(&mut b, &Mutation::Number { which: 1, value: 0 });
        assert_eq!(
            String::from_utf8(b).unwrap(),
            r#"{"a_1": [1.5, 1e308], "b": 0}"#
        );
    }
}
