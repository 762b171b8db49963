//! Shared layer machinery: a molecular-scale temperature TM that is piecewise linear in
//! geopotential altitude H (the lower parts of US 1962, US 1976 and ARDC 1959), or piecewise
//! linear in geometric altitude Z with inverse-square gravity (US 1962 above 90 km). Base
//! temperatures and pressures are chained from the sea-level values once, at construction.

/// TM piecewise linear in geopotential altitude, hydrostatic pressure with constant g0′.
#[derive(Debug, Clone)]
pub(crate) struct GeopotentialLayers<const N: usize> {
    hb_m: [f64; N],
    lapse_k_m: [f64; N],
    tmb_k: [f64; N],
    pb_pa: [f64; N],
    /// g0′·M0/R*, K per geopotential metre.
    gmr_k_m: f64,
}

impl<const N: usize> GeopotentialLayers<N> {
    /// Layers with bases `hb_m` (m′, increasing, `hb_m[0]` = 0) and gradients `lapse_k_m`
    /// (K/m′), starting from `t0_k` and `p0_pa` at `hb_m[0]`. `gmr_k_m` = g0′·M0/R*.
    /// The last layer extends upward without limit and the first downward; the caller bounds
    /// the altitude.
    pub(crate) fn new(hb_m: [f64; N], lapse_k_m: [f64; N], t0_k: f64, p0_pa: f64, gmr_k_m: f64) -> Self {
        let mut tmb_k = [t0_k; N];
        let mut pb_pa = [p0_pa; N];
        for i in 1..N {
            let (t, p) = layer(hb_m[i - 1], tmb_k[i - 1], lapse_k_m[i - 1], pb_pa[i - 1], gmr_k_m, hb_m[i]);
            tmb_k[i] = t;
            pb_pa[i] = p;
        }
        Self { hb_m, lapse_k_m, tmb_k, pb_pa, gmr_k_m }
    }

    /// (TM in K, p in Pa) at geopotential altitude `h_m` (m′).
    #[inline]
    pub(crate) fn eval(&self, h_m: f64) -> (f64, f64) {
        let mut i = N - 1;
        while i > 0 && h_m < self.hb_m[i] {
            i -= 1;
        }
        layer(self.hb_m[i], self.tmb_k[i], self.lapse_k_m[i], self.pb_pa[i], self.gmr_k_m, h_m)
    }

    /// Layer bases as (Hb m′, TMb K, pb Pa).
    #[cfg(test)]
    pub(crate) fn bases(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        (0..N).map(|i| (self.hb_m[i], self.tmb_k[i], self.pb_pa[i]))
    }
}

/// TM and p at `h` inside the layer with base (hb, tmb, pb) and gradient `lapse`
/// (COESA 1962 eqs. 1.2.10-(3), (4); USSA-1976 eqs. 33a, 33b).
#[inline]
fn layer(hb: f64, tmb: f64, lapse: f64, pb: f64, gmr: f64, h: f64) -> (f64, f64) {
    if lapse == 0.0 {
        (tmb, pb * (-gmr * (h - hb) / tmb).exp())
    } else {
        let tm = tmb + lapse * (h - hb);
        (tm, pb * (tmb / tm).powf(gmr / lapse))
    }
}

/// TM piecewise linear in geometric altitude Z with gravity g0·(r0/(r0+Z))²; the hydrostatic
/// integral is done in closed form (partial fractions), so evaluation integrates nothing.
#[derive(Debug, Clone)]
pub(crate) struct GeometricLayers<const N: usize> {
    zb_m: [f64; N],
    lapse_k_m: [f64; N],
    tmb_k: [f64; N],
    pb_pa: [f64; N],
    r0_m: f64,
    /// g0·r0²·M0/R*, K·m.
    k_km: f64,
}

impl<const N: usize> GeometricLayers<N> {
    /// Layers with bases `zb_m` (m, increasing) and gradients `lapse_k_m` (K/m), starting from
    /// `t0_k`, `p0_pa` at `zb_m[0]`; `g0_m0_over_rstar` = g0·M0/R* (K/m), `r0_m` the radius of
    /// the gravity law.
    pub(crate) fn new(
        zb_m: [f64; N],
        lapse_k_m: [f64; N],
        t0_k: f64,
        p0_pa: f64,
        g0_m0_over_rstar: f64,
        r0_m: f64,
    ) -> Self {
        let k_km = g0_m0_over_rstar * r0_m * r0_m;
        let mut tmb_k = [t0_k; N];
        let mut pb_pa = [p0_pa; N];
        for i in 1..N {
            let (t, p) =
                geometric_layer(zb_m[i - 1], tmb_k[i - 1], lapse_k_m[i - 1], pb_pa[i - 1], r0_m, k_km, zb_m[i]);
            tmb_k[i] = t;
            pb_pa[i] = p;
        }
        Self { zb_m, lapse_k_m, tmb_k, pb_pa, r0_m, k_km }
    }

    /// (TM in K, p in Pa) at geometric altitude `z_m` (m).
    #[inline]
    pub(crate) fn eval(&self, z_m: f64) -> (f64, f64) {
        let mut i = N - 1;
        while i > 0 && z_m < self.zb_m[i] {
            i -= 1;
        }
        geometric_layer(self.zb_m[i], self.tmb_k[i], self.lapse_k_m[i], self.pb_pa[i], self.r0_m, self.k_km, z_m)
    }

    /// Layer bases as (Zb m, TMb K, pb Pa).
    #[cfg(test)]
    pub(crate) fn bases(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        (0..N).map(|i| (self.zb_m[i], self.tmb_k[i], self.pb_pa[i]))
    }
}

/// ln(p/pb) = −k·I with I = ∫ dZ / ((r0+Z)²·TM(Z)) from Zb to Z, TM = TMb + L·(Z − Zb)
/// (COESA 1962 eq. 1.2.10-(5)). With u = r0 + Z and c = TMb − L·(r0 + Zb), TM = L·u + c and
/// I = (L/c²)·ln(TM·ub/(TMb·u)) + (Z − Zb)/(c·u·ub); for L = 0, I = (Z − Zb)/(TMb·u·ub).
#[inline]
fn geometric_layer(zb: f64, tmb: f64, lapse: f64, pb: f64, r0: f64, k: f64, z: f64) -> (f64, f64) {
    let u = r0 + z;
    let ub = r0 + zb;
    let dz = z - zb;
    if lapse == 0.0 {
        (tmb, pb * (-k * dz / (tmb * u * ub)).exp())
    } else {
        let tm = tmb + lapse * dz;
        let c = tmb - lapse * ub;
        let integral = lapse / (c * c) * ((tm * ub) / (tmb * u)).ln() + dz / (c * u * ub);
        (tm, pb * (-k * integral).exp())
    }
}
