/* The static part of the generated C (c/NAME.c): atan2 in double, through atan. The C
 * backend includes everything below the "runtime" line verbatim after <math.h>, with sg__ renamed to
 * the target's prefix__ (a kernel's function is prefix_<letter>..., so the names cannot clash), and
 * only when a kernel calls atan2 (an unused static function is a warning under -Wall).
 *
 * Why: the logs' θ = atan2(2 sin θ, 2 cos θ). libm's atan2 sorts out more special cases than it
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
 */
#include <math.h>

/* -- runtime -- */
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
