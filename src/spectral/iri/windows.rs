//! Continuous IRI and localized roughness (SPEC §1.10): sliding means of r_i = |x_1 - x_3| over a
//! base length, fed block by block from the same Golden-Car run as the segment IRIs.
//!
//! A window of K steps starting at step s has c_s = 1000 mean(r_s .. r_{s+K-1}) m/km; it spans
//! stations x_0 + s h to x_0 + (s + K) h and is reported at its centre x_0 + (s + K/2) h. A rough
//! area is a maximal run of window starts with c_s above the threshold; it runs from the centre of
//! its first window to the centre of its last window plus h.
//!
//! The window sums are differences of prefix sums taken over each block (at most [`BLOCK_STEPS`]
//! plus K values), so the work is O(N) whatever K, and the rounding of a sum never grows with the
//! length of the profile.

use super::InvalidInput;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Default base length of the continuous IRI and of localized roughness: 25 ft (m).
pub const DEFAULT_ROUGHNESS_BASE_M: f64 = 7.62;
/// Default localized-roughness threshold (m/km), about 160 in/mi.
pub const DEFAULT_ROUGHNESS_THRESHOLD_M_PER_KM: f64 = 2.5;
/// Default step of the decimated continuous-IRI series (m).
pub const DEFAULT_CONTINUOUS_STEP_M: f64 = 1.0;
/// Most rough areas listed in one track's `areas` (the count, total length and percent still
/// cover every area; a warning says when the list is cut). Bounds the response.
pub const MAX_ROUGH_AREAS: usize = 100_000;
/// Most values in one decimated continuous-IRI series; bounds the response.
pub const MAX_CONTINUOUS_POINTS: usize = 1_000_000;
/// Steps the Golden Car runs between two window updates.
pub const BLOCK_STEPS: usize = 4096;

/// Localized roughness: the base length of the continuous IRI and the threshold it is held to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct RoughnessOptions {
    /// Base length (m): at least one spacing, at most the profile.
    pub base_length_m: f64,
    /// Threshold (m/km): finite, at least 0.
    pub threshold_m_per_km: f64,
}

impl Default for RoughnessOptions {
    fn default() -> Self {
        Self {
            base_length_m: DEFAULT_ROUGHNESS_BASE_M,
            threshold_m_per_km: DEFAULT_ROUGHNESS_THRESHOLD_M_PER_KM,
        }
    }
}

/// The continuous-IRI series asked for: its base length and the step it is decimated to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ContinuousOptions {
    /// Base length (m): at least one spacing, at most the profile.
    pub base_length_m: f64,
    /// One value every `step_m` (m): at least one spacing.
    pub step_m: f64,
}

impl Default for ContinuousOptions {
    fn default() -> Self {
        Self {
            base_length_m: DEFAULT_ROUGHNESS_BASE_M,
            step_m: DEFAULT_CONTINUOUS_STEP_M,
        }
    }
}

/// One rough area: a maximal stretch where the continuous IRI is above the threshold.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct RoughArea {
    pub start_m: f64,
    pub end_m: f64,
    pub length_m: f64,
    /// The highest continuous IRI in the area (m/km).
    pub max_m_per_km: f64,
    /// `max_m_per_km` in in/mi, when asked (`iri_units=in_per_mi`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_in_per_mi: Option<f64>,
}

/// Localized roughness of one track (or of the profile).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct LocalizedRoughness {
    pub base_length_m: f64,
    pub threshold_m_per_km: f64,
    /// `threshold_m_per_km` in in/mi, when asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub threshold_in_per_mi: Option<f64>,
    /// Rough areas, all of them (`areas` lists at most [`MAX_ROUGH_AREAS`]).
    pub count: usize,
    /// Their total length (m).
    pub total_length_m: f64,
    /// Their total length in percent of the profile's length.
    pub percent: f64,
    pub areas: Vec<RoughArea>,
}

/// The continuous IRI, decimated to one value every `step_m`.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct ContinuousIri {
    pub base_length_m: f64,
    pub step_m: f64,
    /// Window centres (m).
    pub station_m: Vec<f64>,
    pub m_per_km: Vec<f64>,
    /// `m_per_km` in in/mi, when asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub in_per_mi: Option<Vec<f64>>,
}

/// A base length as a count of steps of `grid_m`, checked against the profile (`spacing_m`,
/// `steps` of it).
///
/// # Errors
/// When the length is not finite, below one spacing, or longer than the profile's steps.
pub(crate) fn base_steps(
    field: &str,
    base_length_m: f64,
    spacing_m: f64,
    steps: usize,
    grid_m: f64,
) -> Result<usize, InvalidInput> {
    if !base_length_m.is_finite() {
        return Err(InvalidInput::new(
            field,
            base_length_m,
            "must be a finite number",
        ));
    }
    // One part in 1e9 of slack, so that a length written as the spacing itself is accepted.
    if base_length_m < spacing_m * (1.0 - 1e-9) {
        return Err(InvalidInput::new(
            field,
            base_length_m,
            format!("must be at least the spacing ({spacing_m} m)"),
        ));
    }
    let longest = steps as f64 * spacing_m;
    if (base_length_m / spacing_m).round() > steps as f64 {
        return Err(InvalidInput::new(
            field,
            base_length_m,
            format!("must be at most the profile's IRI length ({longest} m)"),
        ));
    }
    Ok(((base_length_m / grid_m).round() as usize).max(1))
}

/// A threshold: finite and at least 0.
///
/// # Errors
/// When it is NaN, infinite or negative.
pub(crate) fn check_threshold(field: &str, t: f64) -> Result<f64, InvalidInput> {
    if !t.is_finite() {
        Err(InvalidInput::new(field, t, "must be a finite number"))
    } else if t < 0.0 {
        Err(InvalidInput::new(field, t, "must be at least 0"))
    } else {
        Ok(t)
    }
}

/// Rough-area finder over the window means, in window-start units.
#[derive(Debug, Clone)]
struct Areas {
    threshold: f64,
    /// The open area: first and last window start, highest mean.
    open: Option<(usize, usize, f64)>,
    found: Vec<(usize, usize, f64)>,
    count: usize,
    total_windows: usize,
}

impl Areas {
    fn close(&mut self) {
        if let Some((first, last, max)) = self.open.take() {
            self.count += 1;
            self.total_windows += last - first + 1;
            if self.found.len() < MAX_ROUGH_AREAS {
                self.found.push((first, last, max));
            }
        }
    }
}

/// A series' decimation, the next window start it takes, and its values (start, mean).
type Series = (usize, usize, Vec<(usize, f64)>);

/// Sliding window means of r, fed block by block; each mean goes to the area finder and (every
/// `every` window starts) to the series.
#[derive(Debug, Clone)]
pub(crate) struct Windows {
    k: usize,
    buf: Vec<f64>,
    prefix: Vec<f64>,
    /// Global step index of `buf[0]`.
    base: usize,
    areas: Option<Areas>,
    /// Decimation of the series, the next window start it takes, and its values (start, mean).
    series: Option<Series>,
}

impl Windows {
    pub(crate) fn new(k: usize, threshold: Option<f64>, every: Option<usize>) -> Self {
        Self {
            k,
            buf: Vec::with_capacity(BLOCK_STEPS + k),
            prefix: Vec::with_capacity(BLOCK_STEPS + k + 1),
            base: 0,
            areas: threshold.map(|threshold| Areas {
                threshold,
                open: None,
                found: Vec::new(),
                count: 0,
                total_windows: 0,
            }),
            series: every.map(|e| (e.max(1), 0, Vec::new())),
        }
    }

    /// Take the next r values (steps in order).
    pub(crate) fn push(&mut self, r: &[f64]) {
        let (held, k) = (self.buf.len(), self.k);
        let n = held + r.len();
        if n < k {
            self.buf.extend_from_slice(r);
            return;
        }
        // The prefix sums of the values held (the last k - 1 of the blocks before) then `r`, in
        // that order, written in place: `r` itself is not copied into `buf`, only the k - 1 values
        // the next block's windows start in (a block is 4096 values, a window a few dozen).
        // Two plain loops with the sum in a local: as the state of an `extend` closure it lived in
        // memory (a load, an add and a store on one chain a value, 4 % of a request in perf).
        // (Grown, never cleared: a block's sums overwrite the last block's, with no zeroing.)
        if self.prefix.len() < n + 1 {
            self.prefix.resize(n + 1, 0.0);
        }
        let (held_sums, r_sums) = self.prefix[1..=n].split_at_mut(held);
        let mut acc = 0.0;
        for (p, &v) in held_sums.iter_mut().zip(&self.buf) {
            acc += v;
            *p = acc;
        }
        for (p, &v) in r_sums.iter_mut().zip(r) {
            acc += v;
            *p = acc;
        }
        let scale = 1000.0 / k as f64;
        let windows = n - k + 1;
        let prefix = &self.prefix[..=n];
        // The mean of a window from the prefix sums at its two ends.
        let between = |start: f64, end: f64| (end - start) * scale;
        let mean = |j: usize| between(prefix[j], prefix[j + k]);
        if let Some(a) = &mut self.areas {
            // The open area in locals over the block: kept in `a` it went through memory at
            // every window start (a load and a store on one chain).
            let mut open = a.open.take();
            // Window j's mean from prefix[j] and prefix[j + k], taken side by side.
            let ends = prefix[..windows].iter().zip(&prefix[k..]);
            for (j, (&start, &end)) in ends.enumerate() {
                let (c, s) = (between(start, end), self.base + j);
                if c > a.threshold {
                    match &mut open {
                        Some((_, last, max)) => {
                            *last = s;
                            *max = max.max(c);
                        }
                        None => open = Some((s, s, c)),
                    }
                } else if open.is_some() {
                    a.open = open.take();
                    a.close();
                }
            }
            a.open = open;
        }
        if let Some((every, next, values)) = &mut self.series {
            // Only the window starts the series takes.
            while *next < self.base + windows {
                values.push((*next, mean(*next - self.base)));
                *next += *every;
            }
        }
        // Keep the values from `windows` on (k - 1 of them) of the values held then `r`.
        if windows >= held {
            self.buf.clear();
            self.buf.extend_from_slice(&r[windows - held..]);
        } else {
            self.buf.drain(..windows);
            self.buf.extend_from_slice(r);
        }
        self.base += windows;
    }

    /// The localized roughness found, with stations from `start_m` at `grid_m` a step, and the
    /// percent of `length_m`.
    pub(crate) fn roughness(
        &mut self,
        options: &RoughnessOptions,
        start_m: f64,
        grid_m: f64,
        length_m: f64,
    ) -> LocalizedRoughness {
        let half = self.k as f64 / 2.0;
        let mut a = self
            .areas
            .take()
            .expect("a roughness window has a threshold");
        a.close();
        let total_length_m = a.total_windows as f64 * grid_m;
        LocalizedRoughness {
            base_length_m: options.base_length_m,
            threshold_m_per_km: options.threshold_m_per_km,
            threshold_in_per_mi: None,
            count: a.count,
            total_length_m,
            percent: 100.0 * total_length_m / length_m,
            areas: a
                .found
                .iter()
                .map(|&(first, last, max)| {
                    let start = start_m + (first as f64 + half) * grid_m;
                    RoughArea {
                        start_m: start,
                        end_m: start_m + (last as f64 + half) * grid_m + grid_m,
                        length_m: (last - first + 1) as f64 * grid_m,
                        max_m_per_km: max,
                        max_in_per_mi: None,
                    }
                })
                .collect(),
        }
    }

    /// The decimated series, stations from `start_m` at `grid_m` a step.
    pub(crate) fn series(
        &mut self,
        options: &ContinuousOptions,
        start_m: f64,
        grid_m: f64,
    ) -> ContinuousIri {
        let half = self.k as f64 / 2.0;
        let (_, _, values) = self.series.take().expect("a series window decimates");
        ContinuousIri {
            base_length_m: options.base_length_m,
            step_m: options.step_m,
            station_m: values
                .iter()
                .map(|&(s, _)| start_m + (s as f64 + half) * grid_m)
                .collect(),
            m_per_km: values.iter().map(|&(_, c)| c).collect(),
            in_per_mi: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectral::synthetic::SplitMix64;

    /// Every window's mean summed directly, the areas found by a scan over them, and the series.
    fn direct(
        r: &[f64],
        k: usize,
        threshold: f64,
        every: usize,
    ) -> (Vec<f64>, Vec<(usize, usize)>, Vec<usize>) {
        let means: Vec<f64> = (0..=r.len() - k)
            .map(|s| r[s..s + k].iter().sum::<f64>() * 1000.0 / k as f64)
            .collect();
        let mut areas = Vec::new();
        let mut open: Option<(usize, usize)> = None;
        for (s, &c) in means.iter().enumerate() {
            match (c > threshold, &mut open) {
                (true, Some((_, last))) => *last = s,
                (true, None) => open = Some((s, s)),
                (false, _) => areas.extend(open.take()),
            }
        }
        areas.extend(open);
        let series = (0..means.len()).step_by(every).collect();
        (means, areas, series)
    }

    #[test]
    fn blocks_of_any_size_give_every_window_as_a_direct_sum_does() {
        let mut rng = SplitMix64::new(1926);
        // Window lengths below, at and above a block, fed in blocks shorter and longer than
        // the window, so that the values kept between blocks come from `r` alone, from the
        // values held and `r`, or are all of them (a block shorter than the window).
        for (k, len) in [
            (1, 500),
            (7, 3000),
            (76, 9000),
            (4096, 9000),
            (6000, 20_000),
        ] {
            // Continuous values, so that no mean lies within a rounding of the threshold.
            let r: Vec<f64> = (0..len).map(|_| rng.next_f64() * 0.01).collect();
            let threshold = 5.000_123;
            let (means, areas, series) = direct(&r, k, threshold, 3);
            for sizes in [vec![BLOCK_STEPS], vec![1, 5, 4096, 2, 333], vec![k + 1, 1]] {
                let mut w = Windows::new(k, Some(threshold), Some(3));
                let mut at = 0;
                for size in sizes.iter().cycle() {
                    if at == len {
                        break;
                    }
                    let end = (at + size).min(len);
                    w.push(&r[at..end]);
                    at = end;
                }
                let found = w.areas.as_mut().unwrap();
                found.close();
                let got: Vec<(usize, usize)> = found.found.iter().map(|a| (a.0, a.1)).collect();
                assert_eq!(got, areas, "k {k}, blocks {sizes:?}");
                for &(first, last, max) in &found.found {
                    let want = means[first..=last].iter().copied().fold(f64::MIN, f64::max);
                    assert!((max - want).abs() <= 1e-9 * want, "k {k}: {max} vs {want}");
                }
                let (_, _, values) = w.series.as_ref().unwrap();
                let starts: Vec<usize> = values.iter().map(|v| v.0).collect();
                assert_eq!(starts, series, "k {k}, blocks {sizes:?}");
                for &(s, c) in values {
                    assert!(
                        (c - means[s]).abs() <= 1e-9 * means[s].max(1.0),
                        "k {k}, start {s}"
                    );
                }
            }
        }
    }
}
