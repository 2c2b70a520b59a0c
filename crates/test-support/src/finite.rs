//! The scan of issue 24: no file or text the program writes holds `NaN`, `inf` or `Infinity`.

use std::path::Path;

/// `NaN`, `inf`, `Infinity` (any case, signed or not) as a token, each with 30 characters of
/// context: not inside a longer word (`infeasible`, `info` and `infinite` are words).
pub fn non_finite_tokens(text: &str) -> Vec<String> {
    let bytes = text.as_bytes();
    let is_letter = |b: u8| b.is_ascii_alphabetic();
    let mut found = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if !is_letter(bytes[i]) {
            i += 1;
            continue;
        }
        let end = (i..bytes.len())
            .find(|&j| !is_letter(bytes[j]))
            .unwrap_or(bytes.len());
        let word = text[i..end].to_ascii_lowercase();
        if matches!(word.as_str(), "nan" | "inf" | "infinity") {
            let from = floor_char(text, i.saturating_sub(30));
            let to = ceil_char(text, (end + 30).min(text.len()));
            found.push(text[from..to].to_string());
        }
        i = end;
    }
    found
}

fn floor_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn ceil_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i += 1;
    }
    i
}

/// Every file under `dir` (recursively) scanned: one line per token found, naming the file.
pub fn non_finite_in_files(dir: &Path) -> Vec<String> {
    let mut bad = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return bad;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            bad.extend(non_finite_in_files(&p));
        } else if let Ok(bytes) = std::fs::read(&p) {
            for t in non_finite_tokens(&String::from_utf8_lossy(&bytes)) {
                bad.push(format!("{}: …{t}…", p.display()));
            }
        }
    }
    bad
}

#[cfg(test)]
mod tests {
    use super::non_finite_tokens;

    #[test]
    fn the_scan_finds_values_and_not_words() {
        assert!(non_finite_tokens("infeasible info infinite Infinite naneous").is_empty());
        for bad in [
            "soc,NaN,0",
            "-inf <= T_mt",
            "< inf N·m",
            "x: Infinity",
            "1,nan",
            "é inf é",
        ] {
            assert_eq!(non_finite_tokens(bad).len(), 1, "{bad}");
        }
    }
}
