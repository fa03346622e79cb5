//! [`CaseError`], the one error type of setup, and how it finds the line of a key in the
//! case text.

/// A case-file error: file, key, line and what was expected.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{file}{}: {key}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct CaseError {
    pub file: String,
    pub key: String,
    pub line: Option<usize>,
    pub message: String,
}

/// The key a deserialisation error names (`... in `a.b``), if any.
pub(crate) fn key_in_message(message: &str) -> Option<&str> {
    let start = message.rfind("in `")? + 4;
    let len = message[start..].find('`')?;
    Some(&message[start..start + len]).filter(|k| !k.is_empty())
}

/// Best-effort line of a key like `regions[2].rho` or `time.end` in the source text.
pub(crate) fn locate(text: &str, key: &str) -> Option<usize> {
    let mut parts: Vec<(String, Option<usize>)> = Vec::new();
    for p in key.split('.') {
        if let Some((n, rest)) = p.split_once('[') {
            parts.push((n.to_string(), rest.trim_end_matches(']').parse().ok()));
        } else {
            parts.push((p.to_string(), None));
        }
    }
    let lines: Vec<&str> = text.lines().collect();
    let (first, idx) = parts.first()?.clone();
    let start;
    let mut rest = &parts[1..];
    if let Some(i) = idx {
        let hdr = format!("[[{first}]]");
        let pos = lines
            .iter()
            .enumerate()
            .filter(|(_, l)| l.trim() == hdr)
            .nth(i)?
            .0;
        start = pos;
    } else if rest.is_empty() {
        return lines
            .iter()
            .position(|l| key_of(l) == Some(first.as_str()))
            .map(|p| p + 1);
    } else {
        let hdr = format!("[{first}]");
        match lines.iter().position(|l| l.trim() == hdr) {
            Some(p) => start = p,
            None => {
                // inline `first = {...}` or dotted key
                return lines
                    .iter()
                    .position(|l| key_of(l) == Some(first.as_str()))
                    .map(|p| p + 1);
            }
        }
    }
    if rest.is_empty() {
        return Some(start + 1);
    }
    let want = rest[0].0.clone();
    rest = &rest[1..];
    let _ = rest;
    for (k, l) in lines.iter().enumerate().skip(start + 1) {
        let t = l.trim();
        if t.starts_with('[')
            && !t.starts_with(&format!("[{first}."))
            && !t.starts_with(&format!("[[{first}."))
        {
            break;
        }
        if key_of(l) == Some(want.as_str()) || t.starts_with(&format!("[{first}.{want}")) {
            return Some(k + 1);
        }
    }
    Some(start + 1)
}

fn key_of(line: &str) -> Option<&str> {
    let t = line.trim();
    let (k, _) = t.split_once('=')?;
    Some(k.trim().split('.').next().unwrap_or("").trim())
}
