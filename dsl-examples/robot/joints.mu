# dsl-examples/robot/joints.mu — the four joint types, Fig. 13, and the 7-joint model (issue #10)
#
# Per joint type the same weights as robot.mu (dsl-examples/robot/WEIGHTS.md): an H∞ controller
# (hinfsyn on the nominal generalized plant), a μ controller (D-K iteration) and a SIMC PID
# (τc = 0.25 s, the rule of robot.mu) for each distinct joint of the paper's eq. 16:
#
#   rotation   joint 6  a = 5/11, b = 9.1   (set-point 0.8 kr/min in Fig. 13)
#   stretch    joint 1  a = 1/16, b = 1.2   (0.68 kr/min; joint 2 is identical)
#   horizontal joint 4  a = 1/25, b = 0.8   (0.65 kr/min; joint 5 is identical)
#   vertical   joint 3  a = 1/25, b = 1.2   (0.6 kr/min)
#   rotation   joint 7  a = 1/5,  b = 4     (the second rotation joint, for the 7-joint model)
#
# The D-K options differ per joint (fit order 2 or 3, grid of 41 or 51 points): the iteration is
# not monotone on this plant and with one common choice joints 4 and 6 stall above μ = 1
# (docs/paper-reproduction.md, "D-K iteration"); the options below are the ones that converge.
#
# (The type of joints 1–5 is the session-1 assignment of docs/paper-reproduction.md: the paper
# names the joints' types but not which row of eq. 16 is which.)
#
# Fig. 13: velocity set-point steps of the four types (`step(…, amplitude: …)`, metrics
# relative to the set-point, the settling time is the "convergence time"), nominal and at 15 %.
# Then the 7-joint block-diagonal model (14 states, eq. 16) closed with the per-joint μ
# controllers: its poles (14 plant states plus the controllers' states).
#
#   cargo run --release -p cli -- run dsl-examples/robot/joints.mu --out out/joints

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
design Kh6 = hinfsyn(P6, nmeas: 1, ncon: 1)
design Km6 = musyn(P6, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 2, omega: [1e-2, 1e3, 41])
let Kpid6 = pid(kp: 4.77114, ki: 4.37553, kd: 0.39163, tf: 0.0100459)
let Th6   = feedback(G6 * Kh6, 1)
let Tm6   = feedback(G6 * Km6, 1)
let Tpid6 = feedback(G6 * Kpid6, 1)
let rp_h6 = robperf(lft(P6, Kh6))
let rp_m6 = robperf(lft(P6, Km6))
let rs_m6 = robstab(lft(P6, Km6))
let vel_h6   = step(Th6,   amplitude: 0.8, perturb: [0%, 15%], t_final: 10, samples: 2001)
let vel_m6   = step(Tm6,   amplitude: 0.8, perturb: [0%, 15%], t_final: 10, samples: 2001)
let vel_pid6 = step(Tpid6, amplitude: 0.8, perturb: [0%, 15%], t_final: 10, samples: 2001)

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
design Kh1 = hinfsyn(P1, nmeas: 1, ncon: 1)
design Km1 = musyn(P1, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 2, omega: [1e-2, 1e3, 51])
let Kpid1 = pid(kp: 36.3125, ki: 33.3125, kd: 2.96998, tf: 0.0100063)
let Th1   = feedback(G1 * Kh1, 1)
let Tm1   = feedback(G1 * Km1, 1)
let Tpid1 = feedback(G1 * Kpid1, 1)
let rp_h1 = robperf(lft(P1, Kh1))
let rp_m1 = robperf(lft(P1, Km1))
let rs_m1 = robstab(lft(P1, Km1))
let vel_h1   = step(Th1,   amplitude: 0.68, perturb: [0%, 15%], t_final: 10, samples: 2001)
let vel_m1   = step(Tm1,   amplitude: 0.68, perturb: [0%, 15%], t_final: 10, samples: 2001)
let vel_pid1 = step(Tpid1, amplitude: 0.68, perturb: [0%, 15%], t_final: 10, samples: 2001)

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
design Kh4 = hinfsyn(P4, nmeas: 1, ncon: 1)
design Km4 = musyn(P4, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 3, omega: [1e-2, 1e3, 41])
let Kpid4 = pid(kp: 54.48, ki: 49.98, kd: 4.45498, tf: 0.010004)
let Th4   = feedback(G4 * Kh4, 1)
let Tm4   = feedback(G4 * Km4, 1)
let Tpid4 = feedback(G4 * Kpid4, 1)
let rp_h4 = robperf(lft(P4, Kh4))
let rp_m4 = robperf(lft(P4, Km4))
let rs_m4 = robstab(lft(P4, Km4))
let vel_h4   = step(Th4,   amplitude: 0.65, perturb: [0%, 15%], t_final: 10, samples: 2001)
let vel_m4   = step(Tm4,   amplitude: 0.65, perturb: [0%, 15%], t_final: 10, samples: 2001)
let vel_pid4 = step(Tpid4, amplitude: 0.65, perturb: [0%, 15%], t_final: 10, samples: 2001)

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
design Kh3 = hinfsyn(P3, nmeas: 1, ncon: 1)
design Km3 = musyn(P3, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 2, omega: [1e-2, 1e3, 51])
let Kpid3 = pid(kp: 36.32, ki: 33.32, kd: 2.96999, tf: 0.010004)
let Th3   = feedback(G3 * Kh3, 1)
let Tm3   = feedback(G3 * Km3, 1)
let Tpid3 = feedback(G3 * Kpid3, 1)
let rp_h3 = robperf(lft(P3, Kh3))
let rp_m3 = robperf(lft(P3, Km3))
let rs_m3 = robstab(lft(P3, Km3))
let vel_h3   = step(Th3,   amplitude: 0.6, perturb: [0%, 15%], t_final: 10, samples: 2001)
let vel_m3   = step(Tm3,   amplitude: 0.6, perturb: [0%, 15%], t_final: 10, samples: 2001)
let vel_pid3 = step(Tpid3, amplitude: 0.6, perturb: [0%, 15%], t_final: 10, samples: 2001)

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
design Kh7 = hinfsyn(P7, nmeas: 1, ncon: 1)
design Km7 = musyn(P7, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 2, omega: [1e-2, 1e3, 51])
let Kpid7 = pid(kp: 10.88, ki: 9.97996, kd: 0.890982, tf: 0.0100201)
let Th7   = feedback(G7 * Kh7, 1)
let Tm7   = feedback(G7 * Km7, 1)
let Tpid7 = feedback(G7 * Kpid7, 1)
let rp_h7 = robperf(lft(P7, Kh7))
let rp_m7 = robperf(lft(P7, Km7))
let rs_m7 = robstab(lft(P7, Km7))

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
# μ-analysis of the stack: Δ = diag(δ_a1, δ_b1, …, δ_a7, δ_b7) and the closed loop are both block
# diagonal, so μ of the stack is the largest per-joint μ; the per-joint robust stability margins
# with every uncertainty (a_i, b_i and the unmodelled dynamics) are rs_m1 … rs_m7 above. The
# direct sweep over the 14 real parameters is seven_joints.mu (minutes: an LMI per frequency).
