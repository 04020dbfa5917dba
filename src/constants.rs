//! Physical constants every layer above shares.

/// Standard gravity g_n in m/s² (the conventional value, 3rd CGPM 1901; ISO 80000-3). Also the
/// "g" of accelerometer datasheets that quote µg.
pub const GRAVITY_M_S2: f64 = 9.80665;
