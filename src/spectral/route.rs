//! Where a profile lies on the Earth (SPEC §1.16): latitude and longitude (WGS 84 degrees) at
//! the profile's own stations, as an upload's `lat` / `lon` columns give them. The positions are
//! interpolated linearly in degrees along the stations (the stations are metres along the road,
//! a few metres apart, so the chord between two fixes is the road there), and a stretch of the
//! road is its two interpolated ends with the fixes between them, thinned to at most one every
//! `step_m`.

use super::InvalidInput;

/// Default spacing of the positions kept inside a stretch (m).
pub const DEFAULT_GEO_STEP_M: f64 = 10.0;
/// Finest spacing of the positions kept inside a stretch (m): bounds a GeoJSON's size.
pub const MIN_GEO_STEP_M: f64 = 0.01;
/// Coarsest spacing of the positions kept inside a stretch (m).
pub const MAX_GEO_STEP_M: f64 = 1e6;

/// The profile's positions: station (m), longitude and latitude (degrees, WGS 84) per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    stations_m: Vec<f64>,
    lon: Vec<f64>,
    lat: Vec<f64>,
}

impl Route {
    /// Positions at `stations_m` (strictly increasing, as the profile's): latitudes in
    /// [-90, 90], longitudes in [-180, 180]. `line_of(i)` names the upload's line of row `i` in
    /// a refusal.
    ///
    /// # Errors
    /// A latitude or longitude not finite or out of range (`line N, column C` via `line_of`),
    /// stations not strictly increasing (`profile.stations_m[i]`), lengths that differ, or
    /// fewer than two positions.
    pub fn new(
        stations_m: Vec<f64>,
        lat: Vec<f64>,
        lon: Vec<f64>,
        line_of: impl Fn(usize, bool) -> String,
    ) -> Result<Self, InvalidInput> {
        if stations_m.len() != lat.len() || lat.len() != lon.len() || lat.len() < 2 {
            return Err(InvalidInput::new(
                "lat",
                format!("{} positions", lat.len().min(lon.len())),
                "needs one latitude and one longitude per station, at least two",
            ));
        }
        for (i, (&y, &x)) in lat.iter().zip(&lon).enumerate() {
            if !(y.is_finite() && (-90.0..=90.0).contains(&y)) {
                return Err(InvalidInput::new(
                    line_of(i, true),
                    y,
                    "is not a latitude: WGS 84 degrees from -90 to 90",
                ));
            }
            if !(x.is_finite() && (-180.0..=180.0).contains(&x)) {
                return Err(InvalidInput::new(
                    line_of(i, false),
                    x,
                    "is not a longitude: WGS 84 degrees from -180 to 180",
                ));
            }
        }
        let increasing = |w: &[f64]| w[1].partial_cmp(&w[0]) == Some(std::cmp::Ordering::Greater);
        if let Some(i) = stations_m.windows(2).position(|w| !increasing(w)) {
            return Err(InvalidInput::new(
                format!("profile.stations_m[{}]", i + 1),
                stations_m[i + 1],
                "stations with coordinates must increase strictly",
            ));
        }
        Ok(Self {
            stations_m,
            lon,
            lat,
        })
    }

    /// Stations (m) of the positions.
    pub fn stations_m(&self) -> &[f64] {
        &self.stations_m
    }

    /// `[lon, lat]` at `station_m`, linear between the two positions around it (held at the
    /// first or last position outside them).
    pub fn at(&self, station_m: f64) -> [f64; 2] {
        let x = &self.stations_m;
        let j = x.partition_point(|s| *s <= station_m);
        if j == 0 {
            return [self.lon[0], self.lat[0]];
        }
        if j == x.len() {
            return [self.lon[j - 1], self.lat[j - 1]];
        }
        let f = (station_m - x[j - 1]) / (x[j] - x[j - 1]);
        let mix = |v: &[f64]| v[j - 1] + f * (v[j] - v[j - 1]);
        [mix(&self.lon), mix(&self.lat)]
    }

    /// The road from `start_m` to `end_m` as `[lon, lat]` positions: its two ends interpolated,
    /// and between them the positions strictly inside, each kept when it is at least `step_m`
    /// past the last one kept (the start first): at most one position every `step_m`, the end
    /// always kept.
    pub fn path(&self, start_m: f64, end_m: f64, step_m: f64) -> Vec<[f64; 2]> {
        let x = &self.stations_m;
        let first = x.partition_point(|s| *s <= start_m);
        // `first <= last` when `start_m < end_m`; held so for any pair (an empty stretch inside).
        let last = x.partition_point(|s| *s < end_m).max(first);
        let mut out = vec![self.at(start_m)];
        let mut kept = start_m;
        let inside = x[first..last]
            .iter()
            .zip(&self.lon[first..last])
            .zip(&self.lat[first..last]);
        for ((&s, &lon), &lat) in inside {
            if s - kept >= step_m {
                out.push([lon, lat]);
                kept = s;
            }
        }
        out.push(self.at(end_m));
        out
    }
}

/// `step_m` of a GeoJSON, checked.
///
/// # Errors
/// Not finite, or outside [[`MIN_GEO_STEP_M`], [`MAX_GEO_STEP_M`]], naming `geo_step_m`.
pub fn check_geo_step(step_m: f64) -> Result<f64, InvalidInput> {
    if step_m.is_finite() && (MIN_GEO_STEP_M..=MAX_GEO_STEP_M).contains(&step_m) {
        Ok(step_m)
    } else {
        Err(InvalidInput::new(
            "geo_step_m",
            step_m,
            format!("must be from {MIN_GEO_STEP_M} to {MAX_GEO_STEP_M} m"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(i: usize, lat: bool) -> String {
        format!("row {i} {}", if lat { "lat" } else { "lon" })
    }

    #[test]
    fn interpolates_between_fixes() {
        let r = Route::new(
            vec![0.0, 10.0, 30.0],
            vec![45.0, 45.001, 45.003],
            vec![7.0, 7.002, 7.002],
            line,
        )
        .unwrap();
        let [x, y] = r.at(5.0);
        assert!((x - 7.001).abs() < 1e-12 && (y - 45.0005).abs() < 1e-12);
        let [x, y] = r.at(20.0);
        assert!((x - 7.002).abs() < 1e-12 && (y - 45.002).abs() < 1e-12);
        assert_eq!(r.at(-1.0), [7.0, 45.0]);
        assert_eq!(r.at(99.0), [7.002, 45.003]);
        // Ends, and the fix at 10 m inside; thinning at 15 m drops it.
        assert_eq!(r.path(5.0, 20.0, 1.0).len(), 3);
        assert_eq!(r.path(5.0, 20.0, 1.0)[1], [7.002, 45.001]);
        assert_eq!(r.path(5.0, 20.0, 15.0).len(), 2);
        // A fix on an end is not repeated.
        assert_eq!(r.path(10.0, 30.0, 1.0).len(), 2);
    }

    #[test]
    fn refuses_out_of_range_naming_the_row() {
        let e = Route::new(vec![0.0, 1.0], vec![45.0, 91.0], vec![7.0, 7.0], line).unwrap_err();
        assert_eq!(e.field, "row 1 lat");
        let e = Route::new(vec![0.0, 1.0], vec![45.0, 45.0], vec![-180.5, 7.0], line).unwrap_err();
        assert_eq!(e.field, "row 0 lon");
        assert!(Route::new(vec![0.0, 1.0], vec![-90.0, 90.0], vec![-180.0, 180.0], line).is_ok());
        assert!(check_geo_step(0.0).is_err());
        assert!(check_geo_step(10.0).is_ok());
    }
}
