// Scalar helpers of the flatten kernel: the IEEE semantics and the f32
// functions of Rust's std that the CPU twin relies on, written so that the
// device rounds as the CPU does. Measured on lavapipe against Rust (glibc
// 2.36): +, -, ×, ÷ and sqrt are bit-identical, sin and cos within 1 ulp,
// acosh 3 ulp; the builtin atan2 (300 ulp) and asin (3800 ulp) are replaced
// by the software versions below, within 2 and 1 ulp. Non-finite tests use
// the bit pattern (exponent all ones), not `x != x`, which a compiler may
// fold away.
//
// twin: - (Rust's f32 methods and libm), checked in strokex-stroke

const PI: f32 = 3.14159265358979323846; // rust: core::f32::consts::PI
const TAU: f32 = 6.28318530717958647692; // rust: core::f32::consts::TAU
const FRAC_PI_4: f32 = 0.785398163397448309616; // rust: core::f32::consts::FRAC_PI_4
const F32_EPSILON: f32 = 1.1920929e-7; // rust: f32::EPSILON

fn is_finite_f(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

fn is_nan_f(x: f32) -> bool {
    let b = bitcast<u32>(x);
    return (b & 0x7f800000u) == 0x7f800000u && (b & 0x007fffffu) != 0u;
}

fn sign_bit(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x80000000u) != 0u;
}

// f32::copysign.
fn copysign(x: f32, s: f32) -> f32 {
    return bitcast<f32>((bitcast<u32>(x) & 0x7fffffffu) | (bitcast<u32>(s) & 0x80000000u));
}

// f32::signum: ±1 by the sign bit (WGSL's sign(0) would be 0).
fn signum(x: f32) -> f32 {
    return select(1.0, -1.0, sign_bit(x));
}

// Inverse trigonometric functions in software. The device's atan2 and
// asin are far less accurate than Rust's libm (lavapipe: up to 300 ulp for
// atan2 and 3800 ulp for asin near 1; Vulkan only requires 4096 ulp), and
// these angles drive the Hermite fit, the §7.1 error estimate and the arc
// step counts, so they are computed from +, -, ×, ÷ and sqrt, which the
// device rounds correctly: ports of musl's atanf / atan2f (within 2 ulp of
// Rust's, which calls glibc) and of glibc's asinf (below).

// musl atanf.
fn atan_f(x_in: f32) -> f32 {
    var x = x_in;
    let bits = bitcast<u32>(x);
    let neg = (bits >> 31u) != 0u;
    let ix = bits & 0x7fffffffu;
    if ix >= 0x4c800000u {
        // |x| >= 2^26 (NaN never reaches here: inputs are finite).
        return select(1.5707963705, -1.5707963705, neg);
    }
    var id = -1;
    if ix < 0x3ee00000u {
        // |x| < 0.4375
        if ix < 0x39800000u {
            return x;
        }
    } else {
        x = abs(x);
        if ix < 0x3f980000u {
            if ix < 0x3f300000u {
                id = 0;
                x = (2.0 * x - 1.0) / (2.0 + x);
            } else {
                id = 1;
                x = (x - 1.0) / (x + 1.0);
            }
        } else {
            if ix < 0x401c0000u {
                id = 2;
                x = (x - 1.5) / (1.0 + 1.5 * x);
            } else {
                id = 3;
                x = -1.0 / x;
            }
        }
    }
    let z = x * x;
    let w = z * z;
    let s1 = z * (3.3333328366e-01 + w * (1.4253635705e-01 + w * 6.1687607318e-02));
    let s2 = w * (-1.9999158382e-01 + w * -1.0648017377e-01);
    if id < 0 {
        return x - x * (s1 + s2);
    }
    var hi: f32;
    var lo: f32;
    switch id {
        case 0: {
            hi = 4.6364760399e-01;
            lo = 5.0121582440e-09;
        }
        case 1: {
            hi = 7.8539812565e-01;
            lo = 3.7748947079e-08;
        }
        case 2: {
            hi = 9.8279368877e-01;
            lo = 3.4473217170e-08;
        }
        default: {
            hi = 1.5707962513e+00;
            lo = 7.5497894159e-08;
        }
    }
    let r = hi - ((x * (s1 + s2) - lo) - x);
    return select(r, -r, neg);
}

// musl atan2f, with IEEE's values at a zero vector (atan2(±0, +0) = ±0,
// atan2(±0, -0) = ±π), which WGSL leaves undefined.
fn atan2_ieee(y: f32, x: f32) -> f32 {
    let pi_lo: f32 = -8.7422776573e-08;
    let bx = bitcast<u32>(x);
    let by = bitcast<u32>(y);
    if bx == 0x3f800000u {
        return atan_f(y);
    }
    let m = ((by >> 31u) & 1u) | ((bx >> 30u) & 2u);
    let ix = bx & 0x7fffffffu;
    let iy = by & 0x7fffffffu;
    if iy == 0u {
        if m < 2u {
            return y;
        } else if m == 2u {
            return PI;
        }
        return -PI;
    }
    if ix == 0u || ix + (26u << 23u) < iy {
        return select(1.5707963705, -1.5707963705, (m & 1u) != 0u);
    }
    var z: f32;
    if (m & 2u) != 0u && iy + (26u << 23u) < ix {
        z = 0.0;
    } else {
        z = atan_f(abs(y / x));
    }
    switch m {
        case 0u: {
            return z;
        }
        case 1u: {
            return -z;
        }
        case 2u: {
            return PI - (z - pi_lo);
        }
        default: {
            return (z - pi_lo) - PI;
        }
    }
}

// asinf as glibc 2.36 computes it (sysdeps/ieee754/flt-32/e_asinf.c:
// fdlibm's structure with Moshier's Cephes polynomial, all in f32), for
// |x| <= 1. Measured against Rust's f32::asin on this machine's glibc:
// bit-identical for |x| <= 0.975, within 1 ulp above.
fn asin_f(x: f32) -> f32 {
    let pio2_hi: f32 = 1.57079637050628662109375;
    let pio2_lo: f32 = -4.37113900018624283e-8;
    let pio4_hi: f32 = 0.785398185253143310546875;
    let p0: f32 = 1.666675248e-1;
    let p1: f32 = 7.495297643e-2;
    let p2: f32 = 4.547037598e-2;
    let p3: f32 = 2.417951451e-2;
    let p4: f32 = 4.216630880e-2;
    let hx = bitcast<u32>(x);
    let ix = hx & 0x7fffffffu;
    if ix >= 0x3f800000u {
        // |x| = 1 (larger values do not occur: the callers clamp).
        return x * pio2_hi + x * pio2_lo;
    }
    if ix < 0x3f000000u {
        // |x| < 0.5
        if ix < 0x32000000u {
            return x;
        }
        let t = x * x;
        let w = t * (p0 + t * (p1 + t * (p2 + t * (p3 + t * p4))));
        return x + x * w;
    }
    let w0 = 1.0 - abs(x);
    let t = w0 * 0.5;
    var p = t * (p0 + t * (p1 + t * (p2 + t * (p3 + t * p4))));
    let s = sqrt(t);
    var r: f32;
    if ix >= 0x3f79999au {
        // |x| > 0.975
        r = pio2_hi - (2.0 * (s + s * p) - pio2_lo);
    } else {
        let w = bitcast<f32>(bitcast<u32>(s) & 0xfffff000u);
        let c = (t - w * w) / (s + w);
        let rr = p;
        p = 2.0 * s * rr - (pio2_lo - 2.0 * c);
        let q = pio4_hi - 2.0 * w;
        r = pio4_hi - (p - q);
    }
    return select(r, -r, (hx >> 31u) != 0u);
}

// f32::cbrt: WGSL has none. exp2(log2(a)/3) as the guess, refined by two
// Newton steps on y³ = a, which brings it within an ulp or so of the
// correctly rounded root.
fn cbrt_f(x: f32) -> f32 {
    let a = abs(x);
    if a == 0.0 || !is_finite_f(a) {
        return x;
    }
    var y = exp2(log2(a) * (1.0 / 3.0));
    for (var i = 0u; i < 2u; i++) {
        y = y - (y * y * y - a) / (3.0 * y * y);
    }
    return copysign(y, x);
}

// f32::hypot, by scaling (the CPU uses libm's; this agrees within an ulp).
fn hypot_f(x: f32, y: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let m = max(ax, ay);
    let n = min(ax, ay);
    if m == 0.0 || !is_finite_f(m) {
        return m;
    }
    let r = n / m;
    return m * sqrt(1.0 + r * r);
}
