//! The names nearest to a misspelt one, for error messages.

/// Up to `count` of `candidates`, nearest to `name` first (edit distance,
/// then a shared prefix or substring, then the order given).
pub fn nearest_names<'a>(
    name: &str,
    candidates: impl Iterator<Item = &'a str>,
    count: usize,
) -> Vec<String> {
    let mut scored: Vec<(usize, usize, &str)> = candidates
        .enumerate()
        .map(|(i, c)| {
            let distance = edit_distance(name, c);
            let related = c.contains(name) || name.contains(c);
            (if related { distance.min(1) } else { distance }, i, c)
        })
        .collect();
    scored.sort_unstable();
    scored
        .into_iter()
        .take(count)
        .map(|(_, _, c)| c.to_owned())
        .collect()
}

/// Levenshtein distance over characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_first() {
        let names = ["panda_link7", "panda_link8", "panda_hand", "tip"];
        let found = nearest_names("panda_lnk8", names.iter().copied(), 2);
        assert_eq!(found, ["panda_link8", "panda_link7"]);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(
            nearest_names("hand", names.iter().copied(), 1),
            ["panda_hand"]
        );
    }
}
