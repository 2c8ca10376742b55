// e1_real: the real exponential integrals E_n(x), x >= 0, in f32, scaled.
//
// E_n(x) = Int_1^inf e^{-x t} t^-n dt; S_n(x) = e^x E_n(x).
// - E1 on (0, 1]: Abramowitz and Stegun 5.1.53, E1(x) + ln x = degree-5
//   polynomial, |error| < 2.3e-7 absolute (1.9e-7 relative; checked with mpmath).
// - S1 on [1, inf): A&S 5.1.56, x e^x E1(x) = rational 4/4, relative error
//   < 2.0e-8 (checked with mpmath on [1, 21]).
// - S_n, n >= 2: the recurrence n S_{n+1} = 1 - x S_n, run upward where it is
//   stable (n >= x) and downward (S_n = (1 - n S_{n+1})/x) where n < x, from
//   S_{n*} at n* = round(x) by the continued fraction for e^x E_n(x)
//   (Numerical Recipes 6.3, modified Lentz), or from A&S where n* = 1.

fn e1_as_5_1_53(x: f32) -> f32 {
    let p = -0.57721566 + x * (0.99999193 + x * (-0.24991055 + x * (0.05519968 + x * (-0.00976004 + x * 0.00107857))));
    return p - log(x);
}

fn e1s_as_5_1_56(x: f32) -> f32 {
    let num = x * (x * (x * (x + 8.5733287401) + 18.0590169730) + 8.6347608925) + 0.2677737343;
    let den = x * (x * (x * (x + 9.5733223454) + 25.6329561486) + 21.0996530827) + 3.9584969228;
    return num / (den * x);
}

// e^x E_n(x), x > 1, n >= 1.
fn ens_cf(n: f32, x: f32) -> f32 {
    let tiny = 1e-30;
    var b = x + n;
    var c = 1.0 / tiny;
    var d = 1.0 / b;
    var h = d;
    for (var i = 1; i < 300; i++) {
        let an = -f32(i) * (n - 1.0 + f32(i));
        b = b + 2.0;
        d = 1.0 / (an * d + b);
        c = b + an / c;
        if (abs(c) < tiny) {
            c = tiny;
        }
        let del = c * d;
        h = h * del;
        if (abs(del - 1.0) < 3e-8) {
            break;
        }
    }
    return h;
}
