// phase_hg_core: Henyey-Greenstein from omm = 1 - mu:
// (1 - g^2)/(4 pi) ((1 - g)^2 + 2 g omm)^{-3/2}; both terms of the base share
// a sign for either sign of g, so it keeps full relative accuracy.
// On the v side base = ((1-g)^2 + (1+g)^2 v^2)/(1 + v^2): branch points at
// v = +-i (1 - g)/(1 + g) (g = 0.9: 0.053).
fn hg_series(g: f32, omm: S) -> S {
    let base = s_affine(omm, 2.0 * g, (1.0 - g) * (1.0 - g));
    return s_scale(s_pow(base, -1.5), (1.0 - g * g) * FRAC_1_4PI_F);
}
fn hg_value(g: f32, omm: f32) -> f32 {
    let base = omm * (2.0 * g) + (1.0 - g) * (1.0 - g);
    // base^{-3/2} as 1/(base sqrt(base)): correctly rounded sqrt and
    // division, about 2 ulp; pow (exp2 of log2) cost a tenth of the frame
    return (1.0 - g * g) * FRAC_1_4PI_F / (base * sqrt(base));
}
fn hg_sing_v(g: f32) -> f32 {
    return (1.0 - g) / (1.0 + g);
}
