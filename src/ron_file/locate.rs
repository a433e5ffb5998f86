//! Finding where in a RON file (a world, a noise profile) a field or a list element is written, so
//! errors found after parsing (a robot inside an obstacle…) can still name a line and column.

/// A significant character of RON text: comments dropped, each string collapsed to one `"`.
struct Tok {
    c: char,
    line: usize,
    col: usize,
}

fn tokens(text: &str) -> Vec<Tok> {
    let mut out = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let (mut i, mut line, mut col) = (0, 1, 1);
    let advance = |i: &mut usize, line: &mut usize, col: &mut usize| {
        if chars[*i] == '\n' {
            *line += 1;
            *col = 1;
        } else {
            *col += 1;
        }
        *i += 1;
    };
    while i < chars.len() {
        let c = chars[i];
        if c == '/' && chars.get(i + 1) == Some(&'/') {
            while i < chars.len() && chars[i] != '\n' {
                advance(&mut i, &mut line, &mut col);
            }
        } else if c == '/' && chars.get(i + 1) == Some(&'*') {
            while i < chars.len() && !(chars[i] == '*' && chars.get(i + 1) == Some(&'/')) {
                advance(&mut i, &mut line, &mut col);
            }
            for _ in 0..2 {
                if i < chars.len() {
                    advance(&mut i, &mut line, &mut col);
                }
            }
        } else if c == '"' {
            out.push(Tok { c, line, col });
            advance(&mut i, &mut line, &mut col);
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' {
                    advance(&mut i, &mut line, &mut col);
                }
                if i < chars.len() {
                    advance(&mut i, &mut line, &mut col);
                }
            }
            if i < chars.len() {
                advance(&mut i, &mut line, &mut col);
            }
        } else {
            if !c.is_whitespace() {
                out.push(Tok { c, line, col });
            }
            advance(&mut i, &mut line, &mut col);
        }
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Line and column of the top-level field `key` of the outermost struct, and, with `index`, of the
/// `index`-th element of the list that field holds. Falls back to the field, then to (1, 1).
pub fn locate(text: &str, key: &str, index: Option<usize>) -> (usize, usize) {
    let t = tokens(text);
    let mut depth = 0usize;
    let mut i = 0;
    while i < t.len() {
        match t[i].c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth = depth.saturating_sub(1),
            c if depth == 1 && is_ident(c) && (i == 0 || !is_ident(t[i - 1].c)) => {
                let start = i;
                let mut j = i;
                let mut word = String::new();
                while j < t.len() && is_ident(t[j].c) && (j == start || t[j].col == t[j - 1].col + 1) {
                    word.push(t[j].c);
                    j += 1;
                }
                if word == key && t.get(j).is_some_and(|x| x.c == ':') {
                    let field = (t[start].line, t[start].col);
                    return match index {
                        None => field,
                        Some(n) => element(&t, j + 1, n).unwrap_or(field),
                    };
                }
                i = j;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    (1, 1)
}

/// Position of the `n`-th element of the list opening at or after token `from`.
fn element(t: &[Tok], from: usize, n: usize) -> Option<(usize, usize)> {
    let open = from + t[from..].iter().position(|x| x.c == '[')?;
    let (mut depth, mut count, mut at_start) = (0usize, 0usize, true);
    for x in &t[open + 1..] {
        match x.c {
            ']' | ')' | '}' if depth == 0 => return None,
            ',' if depth == 0 => {
                count += 1;
                at_start = true;
                continue;
            }
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            _ => {}
        }
        if at_start && count == n {
            return Some((x.line, x.col));
        }
        at_start = false;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "// a world\nWorld(\n    name: \"robot: not this\",\n    robot: (position: (1.0, 2.0)),\n    obstacles: [\n        Circle(center: (0.0, 0.0), radius: 1.0), /* c, ( */\n        Rect(center: (5.0, 5.0), size: (1.0, 1.0)),\n    ],\n)\n";

    #[test]
    fn finds_fields_and_list_elements() {
        assert_eq!(locate(TEXT, "robot", None), (4, 5));
        assert_eq!(locate(TEXT, "obstacles", Some(0)), (6, 9));
        assert_eq!(locate(TEXT, "obstacles", Some(1)), (7, 9));
        assert_eq!(locate(TEXT, "obstacles", Some(5)), (5, 5));
        assert_eq!(locate(TEXT, "position", None), (1, 1), "only top-level fields");
    }
}
