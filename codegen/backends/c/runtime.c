/* The static part of the generated C (c/NAME.c): atan2 in double, through atan; sin and cos together,
 * in double and float. The C backend includes the sections below (each after its "runtime: NAME"
 * line) verbatim after <math.h>, with sg__ renamed to the target's prefix__ (a kernel's function is
 * prefix_<letter>..., so the names cannot clash), each only when a kernel calls it (an unused static
 * function is a warning under -Wall).
 *
 * atan2. The logs' θ = atan2(2 sin θ, 2 cos θ). libm's atan2 sorts out more special cases than it
 * needs to: glibc 2.36 spends 143 instructions on an atan2 and 59 on an atan (callgrind, x86-64), which
 * takes a quarter off so3_log and a fifth off se3_log. The identities used, per quadrant, are claim log:atan2:quadrants:
 *
 *     |y| <= |x|, x > 0:  atan2(y, x) = atan(y/|x|)
 *     |y| <= |x|, x < 0:  atan2(y, x) = sgn(y) pi - atan(y/|x|)    (sgn(+-0) = +-1, IEEE's atan2(+-0, x<0) = +-pi)
 *     |y| >  |x|:         atan2(y, x) = sgn(y) pi/2 - atan(x/y)
 *
 * The quotient has magnitude at most 1, where atan is well conditioned (t atan'(t)/atan(t) <= 1): the
 * quotient's rounding, atan's and the last subtraction's stay within 1.5 ulp of the exact angle
 * (tests/test_c_atan2.py measures it against long-double atan2). Not in float: there atanf's own
 * error adds up with the other two to 3 ulp where atan2f has 1, so float kernels call atan2f.
 * pi and pi/2 are each a double plus the double nearest the rest (PI_HI + PI_LO), subtracted as
 * fdlibm's atan2 does, PI_HI - (a - PI_LO), so the big constant is rounded once. 0/0 and inf/inf,
 * whose atan2 is defined by convention, are left to libm; a NaN argument gives NaN in every branch.
 *
 * sincos, sincosf. The exponentials' sin(theta/2) and cos(theta/2), and a robot's sin q and cos q.
 * glibc 2.36's sincos sorts out more than a kernel needs (any |x| up to 1e308, errno); one pair
 * costs about twice what the runtime's does (bench/trig.py). Both share one reduction
 * x = n pi/2 + r, n the integer nearest 2x/pi: r = x - n (C1 + C2 + C3 + C4), where C1..C3 carry
 * 33 bits (float: 14) so that n Ck is exact for |n| <= 2^20 (2^10), and C4 the rest; the head hi and
 * tail lo of r are kept to the last bit (the doubles of the range come no closer than 2^-61 to a
 * multiple of pi/2, the floats 2^-28). sin r and cos r are minimax polynomials on |r| <= pi/4
 * (codegen/backends/c/minimax.py computes the coefficients), the tail entering to first order, and
 * sin x, cos x follow by the quadrant's sign and swap (claims trig:sincos:quadrants and
 * trig:sincos:reduction). Within 1 ulp in double and float (tests/test_c_sincos.py; bench/trig.py
 * over 10^6 points and every float of the range); sin(+-0) = +-0, sin x = x and cos x = 1 for
 * subnormal x, as libm's. |x| beyond the range (double 2^20 pi/2 = 1.6e6, float 2^10 pi/2 = 1608),
 * infinities and NaN go to libm, so those results are libm's bit for bit. The float version does no double operation (the Cortex-M4's FPU is single).
 */
#include <math.h>

/* -- runtime: atan2 -- */
static double sg__atan2(double y, double x)
{
    const double ax = fabs(x), ay = fabs(y);
    if (ay <= ax) {
        const double a = atan(y / ax);
        if (a != a)
            return atan2(y, x); /* 0/0 or inf/inf */
        return signbit(x) ? copysign(3.141592653589793116, y) - (a - copysign(1.2246467991473532e-16, y)) : a;
    }
    return copysign(1.5707963267948966192, y) - (atan(x / y) - copysign(6.123233995736766036e-17, y));
}

/* -- runtime: sincos -- */
/* pi/2 = PIO2[0] + PIO2[1] + PIO2[2] + PIO2[3]; sin r = r + r^3 P(r^2), cos r = 1 - r^2/2 + r^4 Q(r^2) on
 * |r| <= pi/4 (codegen/backends/c/minimax.py computes them); sin x = A sin r + B cos r,
 * cos x = A cos r - B sin r with (A, B) = sg__quadrant[n mod 4] for x = n pi/2 + r */
static const double sg__pio2[4] = {0x1.921fb544p+0, 0x1.0b4611a6p-34, 0x1.3198a2ep-69, 0x1.b839a252049c1p-104};
static const double sg__sin_p[6] = {-0.1666666666666663, 0.00833333333332184, -0.00019841269829358528,
                                    2.7557313538514234e-06, -2.5050734389257543e-08, 1.5895433289345236e-10};
static const double sg__cos_q[6] = {0.041666666666666595, -0.0013888888888873342, 2.480158728900208e-05,
                                    -2.755731421703886e-07, 2.0875705396029103e-09, -1.1358749239915402e-11};
static const double sg__quadrant[4][2] = { {1.0, -0.0}, {0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0} };

typedef struct { double s, c; } sg__sincos_t;

/* libm's, out of line: the common path then needs no stack frame */
#if defined(__GNUC__)
__attribute__((noinline, cold))
#endif
static sg__sincos_t sg__sincos_libm(double x)
{
    sg__sincos_t out;
    out.s = sin(x);
    out.c = cos(x);
    return out;
}

/* sin x and cos x: own for |x| <= 2^20 pi/2 (+-0 and subnormals included: the signs of zeros are
 * kept to the end, the table's -0.0 among them), libm's otherwise; inlined (a call would save and
 * restore the caller's vector registers) */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline sg__sincos_t sg__sincos(double x)
{
    const double *P = sg__sin_p, *Q = sg__cos_q;
    sg__sincos_t out;
    const double ax = fabs(x);
    if (!(ax <= 0x1.921fb54442d18p+20)) {
        out = sg__sincos_libm(x); /* beyond the range, +-inf, NaN */
    } else {
        const double fn = (x * 0.6366197723675814 + 0x1.8p52) - 0x1.8p52; /* n = the integer nearest 2x/pi */
        const unsigned long n = (unsigned long)(long)fn;
        /* r = x - n pi/2 = hi + lo: n PIO2[k] exact for k < 3 (33 bits each, |n| <= 2^20), a exact,
         * t + tl = t2 + t3 and (hi - a) + t exact */
        const double a = x - fn * sg__pio2[0];
        const double t2 = fn * sg__pio2[1], t3 = fn * sg__pio2[2];
        const double t = t2 + t3, tl = t3 - (t - t2);
        const double hi = a - t;
        const double lo = -(((hi - a) + t) + tl + fn * sg__pio2[3]); /* -0 for x = +-0 */
        const double z = hi * hi, z2 = z * z;
        /* Estrin's scheme: a shorter chain of dependent operations than Horner's */
        const double p = (P[0] + P[1] * z) + z2 * ((P[2] + P[3] * z) + z2 * (P[4] + P[5] * z));
        const double q = (Q[0] + Q[1] * z) + z2 * ((Q[2] + Q[3] * z) + z2 * (Q[4] + Q[5] * z));
        const double hz = 0.5 * z, w = 1.0 - hz;
        /* sin(hi + lo) = sin hi + lo cos hi, cos(hi + lo) = cos hi - lo sin hi to the last bit;
         * (1 - w) - hz is the rounding error of w = 1 - hz */
        const double s = hi - (-(hi * z) * p - lo * w); /* so that sin(+-0) = +-0 */
        const double c = w + (z2 * q + (((1.0 - w) - hz) - hi * lo));
        const double A = sg__quadrant[n & 3][0], B = sg__quadrant[n & 3][1];
        out.s = A * s + B * c;
        out.c = A * c - B * s;
    }
    return out;
}

/* -- runtime: sincosf -- */
/* as sincos, in float: pi/2 in parts of 14 bits for |n| <= 2^10, Horner (the M4 runs it in order) */
static const float sg__pio2f[4] = {0x1.9218p+0F, 0x1.ed5p-14F, 0x1.10bp-30F, 0x1.184698p-44F};
static const float sg__sin_pf[3] = {-0.16666655F, 0.008332189F, -0.00019518292F};
static const float sg__cos_qf[3] = {0.041666646F, -0.001388731F, 2.4432327e-05F};
static const float sg__quadrantf[4][2] = { {1.0F, -0.0F}, {0.0F, 1.0F}, {-1.0F, 0.0F}, {0.0F, -1.0F} };

typedef struct { float s, c; } sg__sincosf_t;

#if defined(__GNUC__)
__attribute__((noinline, cold))
#endif
static sg__sincosf_t sg__sincosf_libm(float x)
{
    sg__sincosf_t out;
    out.s = sinf(x);
    out.c = cosf(x);
    return out;
}

/* sinf x and cosf x: own for |x| <= 2^10 pi/2, libm's otherwise */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline sg__sincosf_t sg__sincosf(float x)
{
    const float *P = sg__sin_pf, *Q = sg__cos_qf;
    sg__sincosf_t out;
    const float ax = fabsf(x);
    if (!(ax <= 0x1.921fb4p+10F)) {
        out = sg__sincosf_libm(x);
    } else {
        const float fn = (x * 0.63661975F + 0x1.8p23F) - 0x1.8p23F;
        const unsigned long n = (unsigned long)(long)fn;
        const float a = x - fn * sg__pio2f[0];
        const float t2 = fn * sg__pio2f[1], t3 = fn * sg__pio2f[2];
        const float t = t2 + t3, tl = t3 - (t - t2);
        const float hi = a - t;
        const float lo = -(((hi - a) + t) + tl + fn * sg__pio2f[3]);
        const float z = hi * hi;
        const float p = P[0] + z * (P[1] + z * P[2]);
        const float q = Q[0] + z * (Q[1] + z * Q[2]);
        const float hz = 0.5F * z, w = 1.0F - hz;
        const float s = hi - (-(hi * z) * p - lo * w);
        const float c = w + (z * z * q + (((1.0F - w) - hz) - hi * lo));
        const float A = sg__quadrantf[n & 3][0], B = sg__quadrantf[n & 3][1];
        out.s = A * s + B * c;
        out.c = A * c - B * s;
    }
    return out;
}
