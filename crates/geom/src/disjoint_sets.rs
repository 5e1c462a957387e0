//! Disjoint sets (union-find): items joined pairwise into groups, such as the faces of one
//! smooth region or the circles of one coaxial family.

/// A partition of `0..n` into groups, built by joining pairs.
///
/// The groups come out in a fixed order (by their smallest member, each group's members
/// ascending), never in the order of a hash map: what a caller keeps of them (the best
/// eight, the first) is then the same on every run.
///
/// ```
/// let mut sets = dhx_geom::DisjointSets::new(5);
/// sets.join(3, 1);
/// sets.join(4, 0);
/// sets.join(1, 4);
/// assert_eq!(sets.groups(), vec![vec![0, 1, 3, 4], vec![2]]);
/// ```
#[derive(Debug, Clone)]
pub struct DisjointSets {
    up: Vec<usize>,
}

impl DisjointSets {
    /// `n` items, each its own group.
    pub fn new(n: usize) -> Self {
        Self {
            up: (0..n).collect(),
        }
    }

    /// The representative of `i`'s group (path halving keeps later lookups short).
    pub fn find(&mut self, mut i: usize) -> usize {
        while self.up[i] != i {
            self.up[i] = self.up[self.up[i]];
            i = self.up[i];
        }
        i
    }

    /// Puts `a` and `b` in one group.
    pub fn join(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        // the smaller index represents: the same groups whatever the order of joining
        let (lo, hi) = (ra.min(rb), ra.max(rb));
        self.up[hi] = lo;
    }

    /// Every group, ordered by its smallest member, members ascending.
    pub fn groups(&mut self) -> Vec<Vec<usize>> {
        let n = self.up.len();
        let mut slot = vec![usize::MAX; n];
        let mut out: Vec<Vec<usize>> = Vec::new();
        for i in 0..n {
            let r = self.find(i);
            if slot[r] == usize::MAX {
                slot[r] = out.len();
                out.push(Vec::new());
            }
            out[slot[r]].push(i);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Groups are the connected components of the joined pairs, whatever their order.
        #[test]
        fn groups_are_the_components(pairs in proptest::collection::vec((0usize..30, 0usize..30), 0..40)) {
            let mut sets = DisjointSets::new(30);
            for &(a, b) in &pairs {
                sets.join(a, b);
            }
            let mut reversed = DisjointSets::new(30);
            for &(a, b) in pairs.iter().rev() {
                reversed.join(b, a);
            }
            let groups = sets.groups();
            prop_assert_eq!(&groups, &reversed.groups());
            // an independent route: flood fill over the pairs
            let mut label = vec![usize::MAX; 30];
            for start in 0..30 {
                if label[start] != usize::MAX {
                    continue;
                }
                let mut stack = vec![start];
                label[start] = start;
                while let Some(v) = stack.pop() {
                    for &(a, b) in &pairs {
                        for (x, y) in [(a, b), (b, a)] {
                            if x == v && label[y] == usize::MAX {
                                label[y] = start;
                                stack.push(y);
                            }
                        }
                    }
                }
            }
            for g in &groups {
                prop_assert!(g.windows(2).all(|w| w[0] < w[1]));
                prop_assert!(g.iter().all(|&i| label[i] == label[g[0]]));
            }
            let distinct: std::collections::BTreeSet<usize> = label.iter().copied().collect();
            prop_assert_eq!(groups.len(), distinct.len());
        }
    }
}
