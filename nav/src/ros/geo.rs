//! GNSS fixes as metres east and north of the first fix, on the local
//! tangent plane there (equirectangular with WGS-84's radii of curvature at
//! the first fix's latitude).
//!
//! Why that is enough: over a drive of a few hundred metres the plane's
//! error is the change of the east scale with latitude, about
//! d_east · tan(lat) · d_north / R: under 3 cm for 400 m by 400 m at 45°,
//! while a consumer fix is good to 1-3 m. Beyond a few kilometres a proper
//! projection (UTM) would be needed.

/// WGS-84 semi-major axis, m.
const A_M: f64 = 6_378_137.0;
/// WGS-84 first eccentricity squared.
const E2: f64 = 6.694_379_990_14e-3;

/// The tangent plane at the first fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalPlane {
    lat0_rad: f64,
    lon0_rad: f64,
    /// Metres per radian of latitude (meridian radius).
    north_m_per_rad: f64,
    /// Metres per radian of longitude (prime-vertical radius · cos lat).
    east_m_per_rad: f64,
}

impl LocalPlane {
    /// The plane at (`lat_deg`, `lon_deg`).
    pub fn at(lat_deg: f64, lon_deg: f64) -> LocalPlane {
        let lat = lat_deg.to_radians();
        let w = (1.0 - E2 * lat.sin().powi(2)).sqrt();
        LocalPlane {
            lat0_rad: lat,
            lon0_rad: lon_deg.to_radians(),
            north_m_per_rad: A_M * (1.0 - E2) / w.powi(3),
            east_m_per_rad: A_M / w * lat.cos(),
        }
    }

    /// (east, north) of a fix, m.
    pub fn east_north(&self, lat_deg: f64, lon_deg: f64) -> [f64; 2] {
        let mut dlon = lon_deg.to_radians() - self.lon0_rad;
        // Across the antimeridian the short way round.
        if dlon > std::f64::consts::PI {
            dlon -= std::f64::consts::TAU;
        } else if dlon < -std::f64::consts::PI {
            dlon += std::f64::consts::TAU;
        }
        [
            dlon * self.east_m_per_rad,
            (lat_deg.to_radians() - self.lat0_rad) * self.north_m_per_rad,
        ]
    }
}
