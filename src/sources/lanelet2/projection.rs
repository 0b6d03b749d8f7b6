//! Lat/lon → local metres as Lanelet2's `UtmProjector` computes them: the UTM coordinates of a
//! point in the zone of the origin (and the origin's hemisphere), minus the UTM coordinates of
//! the origin.
//!
//! The Transverse Mercator forward map is Krüger's series in the third flattening n, to order
//! n⁶ (C. F. F. Karney, "Transverse Mercator with an accuracy of a few nanometers", J. Geodesy
//! 85 (2011), eqs. 7, 9, 11, 35 with the α coefficients of its eq. 35), on the WGS84 ellipsoid
//! with the UTM scale k₀ = 0.9996. Within the zone its error is far below a millimetre.

use crate::error::{Error, Result};

/// WGS84 semi-major axis (m).
const A: f64 = 6_378_137.0;
/// WGS84 flattening.
const F: f64 = 1.0 / 298.257_223_563;
/// UTM central scale factor.
const K0: f64 = 0.9996;
/// UTM false easting (m).
const FALSE_EASTING: f64 = 500_000.0;
/// UTM false northing in the southern hemisphere (m).
const FALSE_NORTHING_SOUTH: f64 = 10_000_000.0;

/// A geographic origin (degrees, WGS84), as Lanelet2's `Origin(lat, lon)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeoOrigin {
    /// Latitude (degrees north).
    pub lat: f64,
    /// Longitude (degrees east).
    pub lon: f64,
}

impl GeoOrigin {
    /// Parses `"LAT,LON"` (degrees), as the `--origin` option takes it.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = || Error::Invalid(format!("origin `{text}`: expected LAT,LON in degrees"));
        let (lat, lon) = text.split_once(',').ok_or_else(bad)?;
        let lat: f64 = lat.trim().parse().map_err(|_| bad())?;
        let lon: f64 = lon.trim().parse().map_err(|_| bad())?;
        Ok(GeoOrigin { lat, lon })
    }
}

/// The UTM projector of one origin.
#[derive(Clone, Copy, Debug)]
pub struct UtmProjector {
    zone: u32,
    north: bool,
    origin_easting: f64,
    origin_northing: f64,
}

/// The standard UTM zone of a point (1..=60), with the Norway and Svalbard exceptions.
pub fn utm_zone(lat: f64, lon: f64) -> u32 {
    let lon = (lon + 180.0).rem_euclid(360.0) - 180.0;
    let mut zone = ((lon + 180.0) / 6.0).floor() as i64 + 1;
    if (56.0..64.0).contains(&lat) && (3.0..12.0).contains(&lon) {
        zone = 32;
    }
    if (72.0..84.0).contains(&lat) && (0.0..42.0).contains(&lon) {
        zone = if lon < 9.0 {
            31
        } else if lon < 21.0 {
            33
        } else if lon < 33.0 {
            35
        } else {
            37
        };
    }
    zone.clamp(1, 60) as u32
}

/// Easting and northing (m, without the false easting/northing) of (lat, lon) in degrees,
/// for the central meridian `lon0` (degrees).
fn transverse_mercator(lat: f64, lon: f64, lon0: f64) -> (f64, f64) {
    let n = F / (2.0 - F);
    let n2 = n * n;
    let n3 = n2 * n;
    let n4 = n3 * n;
    let n5 = n4 * n;
    let n6 = n5 * n;
    // Rectifying radius (Karney eq. 14).
    let big_a = A / (1.0 + n) * (1.0 + n2 / 4.0 + n4 / 64.0 + n6 / 256.0);
    // Krüger's α coefficients (Karney eq. 35).
    let alpha = [
        n / 2.0 - 2.0 / 3.0 * n2 + 5.0 / 16.0 * n3 + 41.0 / 180.0 * n4 - 127.0 / 288.0 * n5
            + 7891.0 / 37800.0 * n6,
        13.0 / 48.0 * n2 - 3.0 / 5.0 * n3 + 557.0 / 1440.0 * n4 + 281.0 / 630.0 * n5
            - 1983433.0 / 1935360.0 * n6,
        61.0 / 240.0 * n3 - 103.0 / 140.0 * n4 + 15061.0 / 26880.0 * n5 + 167603.0 / 181440.0 * n6,
        49561.0 / 161280.0 * n4 - 179.0 / 168.0 * n5 + 6601661.0 / 7257600.0 * n6,
        34729.0 / 80640.0 * n5 - 3418889.0 / 1995840.0 * n6,
        212378941.0 / 319334400.0 * n6,
    ];
    let e = 2.0 * n.sqrt() / (1.0 + n); // first eccentricity
    let phi = lat.to_radians();
    let lambda = (lon - lon0).to_radians();
    // Conformal latitude (Karney eqs. 7–9): t = tan χ.
    let sin_phi = phi.sin();
    let t = (sin_phi.atanh() - e * (e * sin_phi).atanh()).sinh();
    let xi_p = t.atan2(lambda.cos());
    let eta_p = (lambda.sin() / (t * t + lambda.cos().powi(2)).sqrt()).asinh();
    let mut xi = xi_p;
    let mut eta = eta_p;
    for (j, a) in alpha.iter().enumerate() {
        let k = 2.0 * (j as f64 + 1.0);
        xi += a * (k * xi_p).sin() * (k * eta_p).cosh();
        eta += a * (k * xi_p).cos() * (k * eta_p).sinh();
    }
    (K0 * big_a * eta, K0 * big_a * xi)
}

impl UtmProjector {
    /// The projector about `origin`: UTM in the origin's zone and hemisphere. An origin that is
    /// not finite or outside UTM's latitudes (80° S to 84° N) is an error.
    pub fn new(origin: GeoOrigin) -> Result<Self> {
        let usable = origin.lat.is_finite()
            && origin.lon.is_finite()
            && (-80.0..=84.0).contains(&origin.lat)
            && (-180.0..=360.0).contains(&origin.lon);
        if !usable {
            return Err(Error::Invalid(format!(
                "origin ({}, {}) is outside UTM's latitudes (-80..=84) or not a longitude",
                origin.lat, origin.lon
            )));
        }
        let zone = utm_zone(origin.lat, origin.lon);
        let north = origin.lat >= 0.0;
        let mut p = UtmProjector {
            zone,
            north,
            origin_easting: 0.0,
            origin_northing: 0.0,
        };
        let (e, n) = p.utm(origin.lat, origin.lon);
        p.origin_easting = e;
        p.origin_northing = n;
        Ok(p)
    }

    /// The zone (1..=60).
    pub fn zone(&self) -> u32 {
        self.zone
    }

    /// UTM easting and northing (m, with the false easting and northing) of (lat, lon) in
    /// degrees, in this projector's zone and hemisphere.
    pub fn utm(&self, lat: f64, lon: f64) -> (f64, f64) {
        let lon0 = self.zone as f64 * 6.0 - 183.0;
        let mut dlon = lon - lon0;
        dlon = (dlon + 180.0).rem_euclid(360.0) - 180.0;
        let (x, y) = transverse_mercator(lat, lon0 + dlon, lon0);
        let northing = if self.north {
            y
        } else {
            y + FALSE_NORTHING_SOUTH
        };
        (x + FALSE_EASTING, northing)
    }

    /// Local metres of (lat, lon): UTM minus the origin's UTM, as Lanelet2's `UtmProjector`.
    pub fn forward(&self, lat: f64, lon: f64) -> (f64, f64) {
        let (e, n) = self.utm(lat, lon);
        (e - self.origin_easting, n - self.origin_northing)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values from pyproj 3.7.2 (PROJ 9.5.1's `+proj=utm`, an independent implementation of
    /// the Poder/Engsager series): `Proj(proj="utm", zone=z, ellps="WGS84")(lon, lat)`.
    #[test]
    fn utm_matches_proj_within_a_centimetre() {
        let cases = [
            // (lat, lon, zone, south, easting, northing)
            (
                49.0,
                8.4,
                32,
                false,
                456_114.595_862_260_5,
                5_427_629.203_924_716,
            ),
            (
                49.003_456_543_51,
                8.424_275_907_07,
                32,
                false,
                457_893.098_208_080_2,
                5_427_999.699_296_07,
            ),
            (0.0, 0.001, 31, false, 166_132.871_731_301_36, 0.0),
            (
                -33.9,
                151.2,
                56,
                true,
                333_568.941_011_552_1,
                6_247_473.336_844_02,
            ),
            (
                60.0,
                5.0,
                32,
                false,
                276_979.926_401_006_35,
                6_658_157.202_407_252,
            ),
        ];
        for (lat, lon, zone, south, e, n) in cases {
            assert_eq!(utm_zone(lat, lon), zone, "zone of ({lat}, {lon})");
            let p = UtmProjector {
                zone,
                north: !south,
                origin_easting: 0.0,
                origin_northing: 0.0,
            };
            let (x, y) = p.utm(lat, lon);
            assert!(
                (x - e).abs() < 0.01 && (y - n).abs() < 0.01,
                "({lat}, {lon}): ({x}, {y}) vs ({e}, {n})"
            );
        }
    }

    #[test]
    fn origin_maps_to_zero_and_bad_origins_are_refused() {
        let p = UtmProjector::new(GeoOrigin {
            lat: 49.0,
            lon: 8.4,
        })
        .unwrap();
        assert_eq!(p.forward(49.0, 8.4), (0.0, 0.0));
        assert!(
            UtmProjector::new(GeoOrigin {
                lat: 85.0,
                lon: 0.0
            })
            .is_err()
        );
        assert!(
            UtmProjector::new(GeoOrigin {
                lat: f64::NAN,
                lon: 0.0
            })
            .is_err()
        );
        assert_eq!(
            GeoOrigin::parse("49, 8.4").unwrap(),
            GeoOrigin {
                lat: 49.0,
                lon: 8.4
            }
        );
        assert!(GeoOrigin::parse("49").is_err());
    }
}
