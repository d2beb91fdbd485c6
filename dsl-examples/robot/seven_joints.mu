# dsl-examples/robot/seven_joints.mu — μ-analysis of the 7-joint block-diagonal model (issue #10)
#
# The μ controllers of joints.mu (same weights and D-K options), closed around the 14-state
# stack of eq. 16, and the robust stability margin over the 14 structural parameters
# a_1, b_1, …, a_7, b_7 (each ±15 %) by one μ sweep of the whole closed loop (real parameters:
# the LMI (D, G) upper bound, one SDP per frequency; slow: several minutes on 11 frequencies).
# By block-diagonality the result equals the smallest per-joint margin (joints.mu reports those).
#
#   cargo run --release -p cli -- run dsl-examples/robot/seven_joints.mu --out out/seven

weight Wp = makeweight(dc: 100, crossover: 1.3, hf: 0.5)
weight Wu = 0.01
weight Wm = makeweight(dc: 0.1, crossover: 5, hf: 2)
delta  Dm = ultidyn(1, 1)

# --- joint 6 (rotation) ---------------------------------------------------------------------
param a6 = ureal(nominal: 5/11, percent: 15)
param b6 = ureal(nominal: 9.1, percent: 15)
plant G6 = tf(b6, s^2 + 10*s + a6)
interconnect P6 {
  input  r, d, u
  v = u + Wm * Dm * u
  y = G6 * (v + d)
  output z1 = Wp * (r - y)
  output z2 = Wu * u
  output e  = r - y
}
design Km6 = musyn(P6, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 2, omega: [1e-2, 1e3, 41])
let Tm6   = feedback(G6 * Km6, 1)

# --- joint 1 (stretch) ---------------------------------------------------------------------
param a1 = ureal(nominal: 1/16, percent: 15)
param b1 = ureal(nominal: 1.2, percent: 15)
plant G1 = tf(b1, s^2 + 10*s + a1)
interconnect P1 {
  input  r, d, u
  v = u + Wm * Dm * u
  y = G1 * (v + d)
  output z1 = Wp * (r - y)
  output z2 = Wu * u
  output e  = r - y
}
design Km1 = musyn(P1, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 2, omega: [1e-2, 1e3, 51])
let Tm1   = feedback(G1 * Km1, 1)

# --- joint 4 (horizontal) ---------------------------------------------------------------------
param a4 = ureal(nominal: 1/25, percent: 15)
param b4 = ureal(nominal: 0.8, percent: 15)
plant G4 = tf(b4, s^2 + 10*s + a4)
interconnect P4 {
  input  r, d, u
  v = u + Wm * Dm * u
  y = G4 * (v + d)
  output z1 = Wp * (r - y)
  output z2 = Wu * u
  output e  = r - y
}
design Km4 = musyn(P4, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 3, omega: [1e-2, 1e3, 41])
let Tm4   = feedback(G4 * Km4, 1)

# --- joint 3 (vertical) ---------------------------------------------------------------------
param a3 = ureal(nominal: 1/25, percent: 15)
param b3 = ureal(nominal: 1.2, percent: 15)
plant G3 = tf(b3, s^2 + 10*s + a3)
interconnect P3 {
  input  r, d, u
  v = u + Wm * Dm * u
  y = G3 * (v + d)
  output z1 = Wp * (r - y)
  output z2 = Wu * u
  output e  = r - y
}
design Km3 = musyn(P3, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 2, omega: [1e-2, 1e3, 51])
let Tm3   = feedback(G3 * Km3, 1)

# --- joint 7 (rotation) ---------------------------------------------------------------------
param a7 = ureal(nominal: 1/5, percent: 15)
param b7 = ureal(nominal: 4, percent: 15)
plant G7 = tf(b7, s^2 + 10*s + a7)
interconnect P7 {
  input  r, d, u
  v = u + Wm * Dm * u
  y = G7 * (v + d)
  output z1 = Wp * (r - y)
  output z2 = Wu * u
  output e  = r - y
}
design Km7 = musyn(P7, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 2, omega: [1e-2, 1e3, 51])
let Tm7   = feedback(G7 * Km7, 1)

# --- joints 2 and 5: the dynamics of joints 1 and 4, their own perturbation, the same controllers ---
param a2 = ureal(nominal: 1/16, percent: 15)
param b2 = ureal(nominal: 1.2, percent: 15)
plant G2 = tf(b2, s^2 + 10*s + a2)
param a5 = ureal(nominal: 1/25, percent: 15)
param b5 = ureal(nominal: 0.8, percent: 15)
plant G5 = tf(b5, s^2 + 10*s + a5)

# --- the 7-joint block-diagonal closed loop (eq. 16: 14 plant states) with the μ controllers ---
# The plant stack of eq. 16 (7 inputs u_i, 14 states) as a generalized plant with the set-points,
# closed with the block-diagonal controller diag(K1, K1, K3, K4, K4, K6, K7).
interconnect PALL {
  input  r1, r2, r3, r4, r5, r6, r7, u1, u2, u3, u4, u5, u6, u7
  output y1 = G1 * u1
  output y2 = G2 * u2
  output y3 = G3 * u3
  output y4 = G4 * u4
  output y5 = G5 * u5
  output y6 = G6 * u6
  output y7 = G7 * u7
  output e1 = r1 - G1 * u1
  output e2 = r2 - G2 * u2
  output e3 = r3 - G3 * u3
  output e4 = r4 - G4 * u4
  output e5 = r5 - G5 * u5
  output e6 = r6 - G6 * u6
  output e7 = r7 - G7 * u7
}
let K7 = [Km1, 0, 0, 0, 0, 0, 0
          0, Km1, 0, 0, 0, 0, 0
          0, 0, Km3, 0, 0, 0, 0
          0, 0, 0, Km4, 0, 0, 0
          0, 0, 0, 0, Km4, 0, 0
          0, 0, 0, 0, 0, Km6, 0
          0, 0, 0, 0, 0, 0, Km7]
let T7 = lft(PALL, K7)
let poles_7 = poles(T7)
let rs_7 = robstab(T7, omega: [1e-2, 1e2, 11])
