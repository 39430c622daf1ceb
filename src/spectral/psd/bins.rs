//! A road PSD's bins written once as the service's JSON: k / (N dx) depends only on the segment
//! and the spacing, so the answers after the first copy the bins' kept text ([`Kept`]).

use crate::spectral::kept::{self, Kept};
use crate::spectral::recent::Recent;
use serde::{Serialize, Serializer};
use std::sync::Arc;

/// Road PSDs whose bins' JSON text is kept ([`serialize_bins`]): the service's spacings and
/// segments in use.
pub const KEPT_BIN_GRIDS: usize = 4;

/// The bins of the last [`KEPT_BIN_GRIDS`] road PSDs written as the service's JSON.
static KEPT_BINS: Recent<Kept<Vec<f64>>> = Recent::new(KEPT_BIN_GRIDS);

/// A road PSD's bins, k / (N dx), depend only on the segment and the spacing, so a service
/// writes the same ones answer after answer. As the service's JSON ([`kept::json_text`]) they
/// are written as a kept value of the same bits (compared bit for bit: a microsecond for 513
/// bins, against formatting them), whose text the first answer writes and the next ones copy
/// (and their codings, `http::compress`); to any other serializer as themselves. At most
/// [`MAX_SEGMENT_SAMPLES`](super::MAX_SEGMENT_SAMPLES) / 2 + 1 bins a grid, so the kept texts
/// and their codings hold a few MB at most.
// serde's `serialize_with` passes the field as it is, `&Vec<f64>`.
#[allow(clippy::ptr_arg)]
pub(super) fn serialize_bins<S: Serializer>(
    bins: &Vec<f64>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    if !kept::writing_text() {
        return bins.serialize(serializer);
    }
    (*kept_bins_in(&KEPT_BINS, bins)).serialize(serializer)
}

/// The kept value of `bins`' bits in `kept` (the tests' own, apart from the service's), or a new
/// one, then kept.
fn kept_bins_in(kept: &Recent<Kept<Vec<f64>>>, bins: &[f64]) -> Arc<Kept<Vec<f64>>> {
    let same = |k: &Kept<Vec<f64>>| {
        k.len() == bins.len() && k.iter().zip(bins).all(|(a, b)| a.to_bits() == b.to_bits())
    };
    kept.get_or_make(same, || Kept::new(bins.to_vec()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectral::psd::{PsdOptions, RoadPsd};

    /// As the service's JSON, a PSD's bins are written as a kept text of their own bytes (the
    /// bytes serde_json writes outside it); two PSDs of one spacing and segment share one kept
    /// value, other bins get their own.
    #[test]
    fn a_road_psd_s_bins_are_written_as_a_kept_text_of_their_own_bytes() {
        let z: Vec<f64> = (0..4096).map(|i| 1e-3 * (i as f64 * 0.37).sin()).collect();
        let psd = |z: &[f64], dx: f64| {
            let opts = PsdOptions {
                segment_length_m: Some(128.0 * dx),
            };
            crate::spectral::psd::road_psd(z, dx, &opts).unwrap()
        };
        // Two profiles, the same bins; then another spacing, other bins.
        let (a, b, c) = (psd(&z, 0.25), psd(&z[..3000], 0.25), psd(&z, 0.1));
        assert_eq!(a.spatial_frequency_cpm, b.spatial_frequency_cpm);
        let text = |p: &RoadPsd| {
            let (json, written) = kept::json_text(|| serde_json::to_vec(p).unwrap());
            assert_eq!(
                json,
                serde_json::to_vec(p).unwrap(),
                "the bytes of the bins"
            );
            let bins = serde_json::to_vec(&p.spatial_frequency_cpm).unwrap();
            let found = written.iter().filter(|t| t.as_bytes() == &bins[..]).count();
            assert_eq!(found, 1, "the bins written as a kept text");
        };
        for p in [&a, &b, &c] {
            text(p);
        }
        // In a cache of the tests' own: one kept value for the same bits, another for others.
        let kept = Recent::new(KEPT_BIN_GRIDS);
        let ka = kept_bins_in(&kept, &a.spatial_frequency_cpm);
        assert!(Arc::ptr_eq(
            &ka,
            &kept_bins_in(&kept, &b.spatial_frequency_cpm)
        ));
        assert!(!Arc::ptr_eq(
            &ka,
            &kept_bins_in(&kept, &c.spatial_frequency_cpm)
        ));
        assert_eq!(**ka, a.spatial_frequency_cpm);
    }
}
