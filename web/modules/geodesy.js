// Geodetic ↔ local tangent plane (north, east) at the mission origin on WGS84: the same
// transform as missions/geodesy.py, so points placed here land where the server puts them.

const A = 6378137.0;
const F = 1.0 / 298.257223563;
const E2 = F * (2.0 - F);
const RAD = Math.PI / 180;

function ecef(latDeg, lonDeg) {
  const lat = latDeg * RAD;
  const lon = lonDeg * RAD;
  const s = Math.sin(lat);
  const c = Math.cos(lat);
  const n = A / Math.sqrt(1.0 - E2 * s * s);
  return [n * c * Math.cos(lon), n * c * Math.sin(lon), n * (1 - E2) * s];
}

export class LocalFrame {
  constructor(latDeg, lonDeg) {
    this.latDeg = latDeg;
    this.lonDeg = lonDeg;
    this.o = ecef(latDeg, lonDeg);
    const sl = Math.sin(latDeg * RAD);
    const cl = Math.cos(latDeg * RAD);
    const so = Math.sin(lonDeg * RAD);
    const co = Math.cos(lonDeg * RAD);
    this.north = [-sl * co, -sl * so, cl];
    this.east = [-so, co, 0.0];
  }

  toLocal(latDeg, lonDeg) {
    const p = ecef(latDeg, lonDeg);
    const d = [p[0] - this.o[0], p[1] - this.o[1], p[2] - this.o[2]];
    const dot = (r) => r[0] * d[0] + r[1] * d[1] + r[2] * d[2];
    return [dot(this.north), dot(this.east)];
  }

  toGeodetic(northM, eastM) {
    let lat = this.latDeg;
    let lon = this.lonDeg;
    for (let i = 0; i < 6; i++) {
      const [n, e] = this.toLocal(lat, lon);
      const dn = northM - n;
      const de = eastM - e;
      if (Math.abs(dn) < 1e-6 && Math.abs(de) < 1e-6) break;
      lat += dn / A / RAD;
      lon += de / (A * Math.cos(lat * RAD)) / RAD;
    }
    return [lat, lon];
  }
}
