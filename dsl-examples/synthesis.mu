# dsl-examples/synthesis.mu — H∞ and H2 synthesis on interconnects (synth crate)
plant  G  = tf(1, s^2 + 0.4*s + 1)
weight Wp = makeweight(dc: 100, crossover: 0.5, hf: 0.5)
weight Wu = 0.1
interconnect P {
  input  r, u
  output z1 = Wp * (r - G * u)
  output z2 = Wu * u
  output y  = r - G * u
}
design K  = hinfsyn(P, nmeas: 1, ncon: 1)
let    S  = step(feedback(G * K, 1), t_final: 20)
# H2 needs a strictly proper path from the disturbance to the errors (D11 = 0).
weight W2 = tf(1, s + 0.01)
interconnect P2 {
  input  d, n, u
  output e1 = W2 * (G * (u + d))
  output e2 = Wu * u
  output y  = G * (u + d) + 0.01 * n
}
design K2 = h2syn(P2, nmeas: 1, ncon: 1)
