//! Real-world URDF text made parseable before the XML parser sees it.

use super::super::pads::GAITLAB_NS;

/// Make real-world text parseable: drop a byte-order mark, whitespace before the
/// XML declaration and trailing NUL bytes; normalise CRLF; bind undeclared namespace
/// prefixes (`gaitlab:` to [`GAITLAB_NS`], others to a placeholder, with a warning).
pub fn sanitize(text: &str) -> (String, Vec<String>) {
    let mut warnings = Vec::new();
    let t = text.trim_start_matches('\u{feff}');
    let t = t.trim_end_matches(|c: char| c == '\0' || c.is_whitespace());
    let t = t.trim_start();
    let mut s = t.replace("\r\n", "\n").replace('\r', "\n");
    let prefixes = used_prefixes(&s);
    let mut binds = String::new();
    for p in prefixes {
        if p == "xmlns" || p == "xml" || s.contains(&format!("xmlns:{p}=")) {
            continue;
        }
        let uri = if p == "gaitlab" { GAITLAB_NS.to_string() } else { format!("urn:undeclared:{p}") };
        if p != "gaitlab" {
            warnings.push(format!("namespace prefix '{p}:' is used but not declared; bound to {uri}"));
        }
        binds.push_str(&format!(" xmlns:{p}=\"{uri}\""));
    }
    if !binds.is_empty()
        && let Some(pos) = find_root_tag(&s)
    {
        s.insert_str(pos + "<robot".len(), &binds);
    }
    (s, warnings)
}

/// Prefixes used in tag names and attribute names (outside comments, roughly).
fn used_prefixes(s: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let b = s.as_bytes();
    let mut i = 0;
    let mut in_tag = false;
    let mut in_quote: Option<u8> = None;
    while i < b.len() {
        let c = b[i];
        if let Some(q) = in_quote {
            if c == q {
                in_quote = None;
            }
            i += 1;
            continue;
        }
        if !in_tag {
            // Byte-wise: `i` need not be a char boundary inside multi-byte text.
            if b[i..].starts_with(b"<!--") {
                i = b[i..].windows(3).position(|w| w == b"-->").map(|k| i + k + 3).unwrap_or(b.len());
                continue;
            }
            if c == b'<' {
                in_tag = true;
                i += 1;
                if i < b.len() && (b[i] == b'/' || b[i] == b'?' || b[i] == b'!') {
                    i += 1;
                }
                let start = i;
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'-' || b[i] == b'.') {
                    i += 1;
                }
                if i < b.len() && b[i] == b':' && i > start {
                    push_unique(&mut out, &s[start..i]);
                }
                continue;
            }
            i += 1;
            continue;
        }
        match c {
            b'>' => in_tag = false,
            b'"' | b'\'' => in_quote = Some(c),
            c if c.is_ascii_whitespace() => {
                let start = i + 1;
                let mut j = start;
                while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_' || b[j] == b'-' || b[j] == b'.') {
                    j += 1;
                }
                if j < b.len() && b[j] == b':' && j > start {
                    push_unique(&mut out, &s[start..j]);
                }
            }
            _ => {}
        }
        i += 1;
    }
    out
}

fn push_unique(v: &mut Vec<String>, p: &str) {
    if !v.iter().any(|x| x == p) {
        v.push(p.to_string());
    }
}

fn find_root_tag(s: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(k) = s[from..].find("<robot") {
        let pos = from + k;
        let next = s.as_bytes().get(pos + 6).copied().unwrap_or(b'>');
        if next.is_ascii_whitespace() || next == b'>' || next == b'/' {
            return Some(pos);
        }
        from = pos + 6;
    }
    None
}

/// The line at which elements first nest deeper than `limit`, if they do: a linear scan
/// before the XML parser, whose recursion a deep enough file would overflow.
pub fn too_deep(s: &str, limit: usize) -> Option<usize> {
    let b = s.as_bytes();
    let skip_to = |from: usize, end: &[u8]| b[from..].windows(end.len()).position(|w| w == end).map_or(b.len(), |k| from + k + end.len());
    let (mut i, mut depth) = (0, 0usize);
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // An opening tag: to its `>`, quotes respected; `/>` opens nothing.
            let mut j = i + 1;
            let mut quote = None;
            while j < b.len() {
                match (quote, b[j]) {
                    (Some(q), c) if c == q => quote = None,
                    (None, c @ (b'"' | b'\'')) => quote = Some(c),
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if j > 0 && j < b.len() && b[j - 1] != b'/' {
                depth += 1;
                if depth > limit {
                    return Some(1 + b[..i].iter().filter(|&&c| c == b'\n').count());
                }
            }
            i = j + 1;
        }
    }
    None
}
