//! The largest peaks of a weighted record (SPEC §1.15): what `time_domain.*.peaks` lists.

use super::drive::PEAKS;
use std::collections::VecDeque;

/// The largest peaks of a record fed one sample at a time: a sample is a peak when its |a| is
/// above every earlier one and at least every later one within `half` samples.
///
/// Once [`PEAKS`] peaks are known, a sample whose |a| is at most the least of them, `floor`, can
/// neither be one of the largest (it would not displace the least) nor keep a sample above the
/// floor from being a peak (it is below it): such samples, nearly all of a long record, are
/// passed over at the cost of one comparison. The others are kept while they are within a window
/// of one still to be judged, and each is judged once its window has passed.
#[derive(Debug, Clone)]
pub(crate) struct Peaks {
    half: usize,
    /// |a| of the least of the best once there are [`PEAKS`] of them, else 0.
    floor: f64,
    /// (index, |a|, a) of the samples above the floor in the last 2 half + 1, in order.
    recent: VecDeque<(usize, f64, f64)>,
    /// The first of `recent` not yet judged.
    unjudged: usize,
    pushed: usize,
    /// (index, a), largest |a| first, at most [`PEAKS`].
    best: Vec<(usize, f64)>,
}

impl Peaks {
    pub(crate) fn new(half: usize) -> Self {
        Self {
            half,
            floor: 0.0,
            recent: VecDeque::new(),
            unjudged: 0,
            pushed: 0,
            best: Vec::with_capacity(PEAKS + 1),
        }
    }

    #[inline]
    pub(crate) fn push(&mut self, a: f64) {
        let k = self.pushed;
        self.pushed += 1;
        let m = a.abs();
        if m > self.floor {
            self.recent.push_back((k, m, a));
        }
        // The next to judge is due when its window has passed.
        if let Some(&(i, _, _)) = self.recent.get(self.unjudged) {
            if k >= i + self.half {
                self.judge_due(k);
            }
        }
    }

    /// Judge every kept sample whose window ends at or before `last`, then forget those no
    /// sample still to be judged can see.
    fn judge_due(&mut self, last: usize) {
        while let Some(&(i, m, a)) = self.recent.get(self.unjudged) {
            if i + self.half > last {
                break;
            }
            let lo = i.saturating_sub(self.half);
            let peak = m > self.floor
                && self.recent.iter().all(|&(j, n, _)| {
                    j < lo || j > i + self.half || j == i || (j < i && n < m) || (j > i && n <= m)
                });
            if peak {
                self.offer(i, a);
            }
            self.unjudged += 1;
        }
        let horizon = match self.recent.get(self.unjudged) {
            Some(&(i, _, _)) => i.saturating_sub(self.half),
            None => last.saturating_sub(self.half),
        };
        while self.recent.front().is_some_and(|&(j, _, _)| j < horizon) {
            self.recent.pop_front();
            self.unjudged -= 1;
        }
    }

    fn offer(&mut self, i: usize, a: f64) {
        let m = a.abs();
        if self.best.len() == PEAKS && self.best[PEAKS - 1].1.abs() >= m {
            return;
        }
        let at = self.best.partition_point(|&(_, b)| b.abs() >= m);
        self.best.insert(at, (i, a));
        self.best.truncate(PEAKS);
        if self.best.len() == PEAKS {
            self.floor = self.best[PEAKS - 1].1.abs();
        }
    }

    /// The peaks, once every sample is pushed: the last ones judged on the window that the
    /// record's end cuts short.
    pub(crate) fn finish(mut self) -> Vec<(usize, f64)> {
        if self.pushed > 0 {
            self.judge_due(self.pushed - 1 + self.half);
        }
        self.best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectral::synthetic::SplitMix64 as Rng;

    /// The definition, sample by sample: above every earlier and at least every later |a|
    /// within `half` either side; the largest first, the earlier on ties.
    fn peaks_by_definition(a: &[f64], half: usize) -> Vec<(usize, f64)> {
        let m: Vec<f64> = a.iter().map(|v| v.abs()).collect();
        let mut found: Vec<usize> = (0..a.len())
            .filter(|&i| {
                let lo = i.saturating_sub(half);
                let hi = (i + half + 1).min(a.len());
                m[i] > 0.0
                    && m[lo..i].iter().all(|&x| x < m[i])
                    && m[i + 1..hi].iter().all(|&x| x <= m[i])
            })
            .collect();
        found.sort_by(|&i, &j| m[j].total_cmp(&m[i]).then(i.cmp(&j)));
        found.into_iter().take(PEAKS).map(|i| (i, a[i])).collect()
    }

    #[test]
    fn the_streamed_peaks_are_those_of_the_definition() {
        let mut rng = Rng::new(4);
        for (len, half, levels) in [
            (2000, 25, 0),
            (3000, 1, 0),
            (500, 60, 4),
            (50, 80, 3),
            (1, 5, 0),
        ] {
            // With few levels, ties are many: the first of equal samples must win.
            let a: Vec<f64> = (0..len)
                .map(|_| {
                    let x = rng.next_f64() * 2.0 - 1.0;
                    if levels > 0 {
                        (x * levels as f64).round()
                    } else {
                        x
                    }
                })
                .collect();
            let mut p = Peaks::new(half);
            a.iter().for_each(|&v| p.push(v));
            assert_eq!(
                p.finish(),
                peaks_by_definition(&a, half),
                "{len} samples, half {half}"
            );
        }
    }
}
