//! The names nearest to a misspelt one, for error messages.

/// The candidates nearest to a misspelt `name`: up to `count` of those
/// within an edit distance of a third of its length (at least 2; a
/// candidate that contains `name`, or is contained in it, counts as 1),
/// nearest first; when none is that near, every candidate in the order
/// given, so that an error message still lists what there is.
///
/// ```
/// let names = ["panda_link7", "panda_link8", "panda_hand", "tip"];
/// let nearest = manip_kinematics::nearest_names("panda_lnk8", names.into_iter(), 2);
/// assert_eq!(nearest, ["panda_link8", "panda_link7"]);
/// assert_eq!(manip_kinematics::nearest_names("flange", names.into_iter(), 2).len(), 4);
/// ```
pub fn nearest_names<'a>(
    name: &str,
    candidates: impl Iterator<Item = &'a str>,
    count: usize,
) -> Vec<String> {
    let near = (name.chars().count() / 3).max(2);
    let all: Vec<&str> = candidates.collect();
    let mut scored: Vec<(usize, usize, &str)> = all
        .iter()
        .copied()
        .enumerate()
        .map(|(i, c)| {
            let distance = edit_distance(name, c);
            let related = c.contains(name) || name.contains(c);
            (if related { distance.min(1) } else { distance }, i, c)
        })
        .filter(|(d, _, _)| *d <= near)
        .collect();
    if scored.is_empty() {
        return all.into_iter().map(str::to_owned).collect();
    }
    scored.sort_unstable();
    scored
        .into_iter()
        .take(count)
        .map(|(_, _, c)| c.to_owned())
        .collect()
}

/// The Levenshtein distance between `a` and `b`, over characters: the
/// fewest insertions, deletions and substitutions that turn one into the
/// other.
pub fn edit_distance(a: &str, b: &str) -> usize {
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
