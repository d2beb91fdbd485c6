# dsl-examples/distillation.mu — Skogestad & Postlethwaite, "Multivariable Feedback Control",
# 2nd ed. 2005, §8.12.4: μ-synthesis by D-K iteration for the distillation column (LV
# configuration) with input uncertainty and a performance weight.
#
#   G   = 1/(75s + 1) · [87.8 −86.4; 108.2 −109.6]
#   W_I = (s + 0.2)/(0.5s + 1) · I₂     (input uncertainty: 20 % at low frequency, 200 % at high)
#   W_P = 0.5(10s + 1)/(10s + 10⁻⁵) · I₂  (performance: integral action, bandwidth ≈ 0.05 rad/s)
#
# The generalized plant is the book's `sysic` interconnection: inputs [u_Δ; w; u], outputs
# [y_Δ; z; v] with y_Δ = W_I u, z = W_P (G (u + u_Δ) + w), v = −(G (u + u_Δ) + w). Here the
# two 1×1 `ultidyn` blocks close u_Δ = Δᵢ y_Δ on each input, and `musyn` pulls them out again
# (block structure [1 1; 1 1; 2 2]). Published peak μ per iteration (MATLAB): 1.1798, 1.0275,
# 1.0207, …, ≈ 0.9975; the μ-optimal controller reaches 0.974.
let g  = tf(1, 75*s + 1)
weight Wi = tf(s + 0.2, 0.5*s + 1)
weight Wp = tf(0.5*(10*s + 1), 10*s + 1e-5)
delta D1 = ultidyn(1, 1)
delta D2 = ultidyn(1, 1)
interconnect P {
  input w1, w2, u1, u2
  ua1 = u1 + D1 * (Wi * u1)                    # perturbed plant inputs (I + W_I Δ_I) u
  ua2 = u2 + D2 * (Wi * u2)
  e1  = g * (87.8 * ua1 - 86.4 * ua2) + w1     # G (u + u_Δ) + w
  e2  = g * (108.2 * ua1 - 109.6 * ua2) + w2
  output z1 = Wp * e1
  output z2 = Wp * e2
  output v1 = -e1
  output v2 = -e2
}
design K  = musyn(P, nmeas: 2, ncon: 2, max_iter: 10, omega: [1e-3, 1e3, 61], tol: 1e-6, target: 1)
let rp = robperf(lft(P, K), omega: [1e-3, 1e3, 61])
let pk = poles(lft(P, K))
