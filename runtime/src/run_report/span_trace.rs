//! A plot's points kept as a run streams, in bounded memory: one point per
//! span of ticks, the span doubling (neighbouring points merged) whenever
//! the points would exceed their bound, so they stay evenly spaced in time.
//! How a span's ticks become its point is the caller's: keep the first
//! (a sample of every 2^k-th tick) or the largest (peaks survive).

/// Points of a plot, thinned by doubling spans.
#[derive(Debug, Clone)]
pub struct SpanTrace {
    points: Vec<(f64, f64)>,
    max_points: usize,
    span: u64,
    in_span: u64,
    merge: fn(&mut (f64, f64), (f64, f64)),
}

impl SpanTrace {
    /// At most `max_points` points (even, so that merging pairs leaves
    /// only complete spans); `merge` folds a later tick (or a later
    /// point, when spans double) into the point it joins.
    pub fn new(max_points: usize, merge: fn(&mut (f64, f64), (f64, f64))) -> Self {
        assert!(max_points >= 2 && max_points % 2 == 0, "an even bound of at least 2 points");
        Self { points: Vec::new(), max_points, span: 1, in_span: 0, merge }
    }

    /// Offer the next tick's point.
    pub fn push(&mut self, p: (f64, f64)) {
        if self.in_span > 0 {
            (self.merge)(self.points.last_mut().expect("a span in progress has a point"), p);
            self.in_span += 1;
        } else {
            if self.points.len() == self.max_points {
                // Every point is complete: merge neighbours, double the span.
                let merge = self.merge;
                self.points = self
                    .points
                    .chunks(2)
                    .map(|c| {
                        let mut a = c[0];
                        merge(&mut a, c[1]);
                        a
                    })
                    .collect();
                self.span *= 2;
            }
            self.points.push(p);
            self.in_span = 1;
        }
        if self.in_span >= self.span {
            self.in_span = 0;
        }
    }

    /// The kept points.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// Ticks per point.
    pub fn span(&self) -> u64 {
        self.span
    }
}

/// Keep a span's first point (its earliest tick).
pub fn keep_first(_: &mut (f64, f64), _: (f64, f64)) {}

/// Keep the span's first x and its largest y (`f64::max`: a NaN only when all are).
pub fn keep_largest_y(a: &mut (f64, f64), b: (f64, f64)) {
    a.1 = a.1.max(b.1);
}
