# The forms added for the robot design (docs/dsl.md), small enough for a quick test:
# PID and H-infinity loops on the joint, poles, perturbed step with an amplitude, tracking
# of a square wave, robust performance of lft(P, K), and a codegen export.
param a  = ureal(nominal: 1/16, percent: 15)
param b  = ureal(nominal: 1.2, percent: 15)
plant  G  = tf(b, s^2 + 10*s + a)
weight Wp = makeweight(dc: 100, crossover: 1, hf: 0.5)
weight Wu = 0.1
interconnect P {
  input  r, u
  output z1 = Wp * (r - G * u)
  output z2 = Wu * u
  output y  = r - G * u
}
design Kh = hinfsyn(P, nmeas: 1, ncon: 1)
let C  = pid(kp: 2, ki: 1, kd: 0.1, tf: 0.01)
let Lp = feedback(G * C, 1)
let Lh = feedback(G * Kh, 1)
let pl = poles(Lp)
let st_pid = step(Lp, t_final: 10, amplitude: 0.8, perturb: [0%, 10%])
let st_hinf = step(Lh, t_final: 10, amplitude: 0.8, perturb: [0%, 10%])
let sq = square(period: 8, amplitude: 1)
let tr_pid = lsim(Lp, u: sq, t_final: 8, dt: 0.01, reference: 1, perturb: [0%, 10%])
let tr_hinf = lsim(Lh, u: sq, t_final: 8, dt: 0.01, reference: 1, perturb: [0%, 10%])
let rp = robperf(lft(P, Kh))
export Kc = codegen(C, ts: 0.001, method: "tustin", formats: ["json", "m", "c", "rust"], precision: "double", realization: "balanced")
