// gauss: 8-point Gauss-Legendre on [-1, 1], nodes +-GL8_X[k], weights GL8_W[k]
// (the roots of P_8 and w = 2 / ((1 - x^2) P_8'(x)^2), to 16 digits; f32 rounds them).
// For g analytic inside the Bernstein ellipse E_rho (foci +-1, semi-axes sum
// rho) with |g| <= M there, |Int g - sum w g(x_k)| <= (64/15) M rho^{-16} / (rho^2 - 1)
// (Trefethen, Approximation Theory and Approximation Practice, thm 19.3).
const GL8_X = array<f32, 4>(0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363);
const GL8_W = array<f32, 4>(0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763);
