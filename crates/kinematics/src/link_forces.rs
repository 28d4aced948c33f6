//! Grouping point forces by link for the O(n) generalised-force sums.

/// Visits the forces acting on each link, from the last link down: a merge
/// when the forces are ordered by link (the usual case), a scan otherwise.
pub(crate) struct LinkForces<'a, const D: usize> {
    forces: &'a [crate::PointForce<D>],
    sorted: bool,
    end: usize,
}

impl<'a, const D: usize> LinkForces<'a, D> {
    pub(crate) fn new(forces: &'a [crate::PointForce<D>], links: usize) -> LinkForces<'a, D> {
        // One pass: whether the links ascend, and the largest.
        let mut sorted = true;
        let mut largest = 0;
        let mut previous = 0;
        for f in forces {
            sorted &= f.link >= previous;
            largest = largest.max(f.link);
            previous = f.link;
        }
        assert!(
            forces.is_empty() || largest < links,
            "a force's link is out of range"
        );
        LinkForces {
            sorted,
            end: forces.len(),
            forces,
        }
    }

    /// `Σ term(f)` over the forces on `link`; call for links in decreasing order.
    pub(crate) fn sum<F, M>(
        &mut self,
        link: usize,
        zero_f: F,
        zero_m: M,
        term: impl Fn(&crate::PointForce<D>) -> (F, M),
    ) -> (F, M)
    where
        F: std::ops::AddAssign,
        M: std::ops::AddAssign,
    {
        let (mut total_f, mut total_m) = (zero_f, zero_m);
        if self.sorted {
            while self.end > 0 && self.forces[self.end - 1].link == link {
                self.end -= 1;
                let (f, m) = term(&self.forces[self.end]);
                total_f += f;
                total_m += m;
            }
        } else {
            for f in self.forces.iter().filter(|f| f.link == link) {
                let (a, b) = term(f);
                total_f += a;
                total_m += b;
            }
        }
        (total_f, total_m)
    }
}
