# dsl-examples/robot/robot.mu — the live-maintenance robot's joint: μ vs H∞ vs PID (issue #10)
#
# Reproduces the paper's design on its stretch joint (joint 1; joint 2 is identical):
# H∞ and μ controllers, the μ controller reduced to 4th order
# by Hankel-norm approximation, a PID baseline (SIMC rule), the paper's own eq. 27 controller,
# Table 1 (step metrics under 0/5/10/15 % structural perturbation), Fig. 9 (μ per D-K
# iteration), Fig. 10/11 (step and tracking responses), robust stability / performance
# margins, and C/Rust code of the reduced controller.
#
#   cargo run --release -p cli -- run dsl-examples/robot/robot.mu --out out/robot
#
# The weights and why: dsl-examples/robot/WEIGHTS.md. The other joint types (Fig. 13) and the
# 7-joint block-diagonal model: joints.mu and seven_joints.mu. Results side by side with the paper:
# docs/paper-reproduction.md.

# --- the joint (paper eq. 12/16, consistent reading), structural perturbation ±15 % --------
param a = ureal(nominal: 1/16, percent: 15)
param b = ureal(nominal: 1.2, percent: 15)
plant G = tf(b, s^2 + 10*s + a)

# --- unmodelled dynamics at the plant input: 10 % at DC, 100 % at 5 rad/s, 200 % beyond ----
delta Dm  = ultidyn(1, 1)
weight Wm = makeweight(dc: 0.1, crossover: 5, hf: 2)

# --- performance and effort weights ----------------------------------------------------------
weight Wp = makeweight(dc: 100, crossover: 1.3, hf: 0.5)   # |S(0)| ≤ 1 %, bandwidth ≈ 1.3 rad/s, |S| ≤ 2
weight Wu = 0.01                                           # |KS| ≤ 100

# Generalized plant: exogenous r (set-point), d (load disturbance, same gain b as u), control u;
# performance z1 = Wp·e, z2 = Wu·u; measurement e = r − y (one degree of freedom).
interconnect P {
  input  r, d, u
  v = u + Wm * Dm * u
  y = G * (v + d)
  output z1 = Wp * (r - y)
  output z2 = Wu * u
  output e  = r - y
}

# The same loop without weights, for simulation: inputs r, d, u; outputs y, e.
interconnect Psim {
  input  r, d, u
  y = G * (u + d)
  output yo = y
  output e  = r - y
}

# --- designs ------------------------------------------------------------------------------------
design Kh = hinfsyn(P, nmeas: 1, ncon: 1)
design Km = musyn(P, nmeas: 1, ncon: 1, max_iter: 8, fit_order: 2, omega: [1e-2, 1e3, 51])
design Kr = hankelmr(Km, order: 4)

# PID by SIMC (Skogestad 2003) on the nominal joint 1 written as k/((τ1 s + 1)(τ2 s + 1)),
# k = 19.2, τ1 = 159.9 s, τ2 = 0.10006 s, τc = 0.25 s: Kc = τ1/(k τc) = 33.312, τI = 4 τc = 1 s,
# τD = τ2, derivative filter τD/10; the series form Kc (τI s + 1)(τD s + 1)/(τI s (τD/10 s + 1))
# in parallel form:
let Kpid = pid(kp: 36.3125, ki: 33.3125, kd: 2.96998, tf: 0.0100063)

# The paper's eq. 27 (its μ controller reduced to 4th order), and its sign-flipped version: with
# u = K27·(r − y) the loop is unstable; with u = −K27·(r − y) it is stable (docs/paper-reproduction.md).
let K27  = tf(-30*(s + 28.6)*(s^2 + 2.5*s + 1.8), (s + 5.2)*(s + 0.5)*(s^2 + 10.5*s + 116.2))
let K27n = -1 * K27

# --- closed loops -------------------------------------------------------------------------------
# Set-point to velocity (uncertain in a and b; the unmodelled dynamics at their nominal 0).
let Th   = feedback(G * Kh, 1)
let Tm   = feedback(G * Km, 1)
let Tr   = feedback(G * Kr, 1)
let Tpid = feedback(G * Kpid, 1)
let T27  = feedback(G * K27, 1)
let T27n = feedback(G * K27n, 1)

# Performance loops with every uncertainty: inputs r, d; outputs z1, z2; Δ = (a, b, Dm).
let Mh   = lft(P, Kh)
let Mm   = lft(P, Km)
let Mr   = lft(P, Kr)
let Mpid = lft(P, Kpid)
let M27n = lft(P, K27n)

# Simulation loops: inputs r, d; output y.
let Sh   = lft(Psim, Kh)
let Sm   = lft(Psim, Km)
let Spid = lft(Psim, Kpid)

# --- stability ----------------------------------------------------------------------------------
let poles_h   = poles(Th)
let poles_m   = poles(Tm)
let poles_r   = poles(Tr)
let poles_pid = poles(Tpid)
let poles_27  = poles(T27)
let poles_27n = poles(T27n)

# --- robust stability (a, b, Dm) and robust performance (with the full performance block) -------
let rs_h   = robstab(Mh)
let rs_m   = robstab(Mm)
let rs_r   = robstab(Mr)
let rs_pid = robstab(Mpid)
let rs_27n = robstab(M27n)
let rp_h   = robperf(Mh)
let rp_m   = robperf(Mm)
let rp_r   = robperf(Mr)
let rp_pid = robperf(Mpid)
let rp_27n = robperf(M27n)

# --- Table 1 / Fig. 10: unit set-point steps, nominal and 5/10/15 % structural perturbation -----
let step_h   = step(Th,   perturb: [0%, 5%, 10%, 15%], t_final: 10, samples: 2001)
let step_m   = step(Tm,   perturb: [0%, 5%, 10%, 15%], t_final: 10, samples: 2001)
let step_r   = step(Tr,   perturb: [0%, 5%, 10%, 15%], t_final: 10, samples: 2001)
let step_pid = step(Tpid, perturb: [0%, 5%, 10%, 15%], t_final: 10, samples: 2001)
let step_27n = step(T27n, perturb: [0%, 5%, 10%, 15%], t_final: 20, samples: 2001)

# --- Fig. 11: tracking (input 1 = set-point r, input 2 = load disturbance d) --------------------
let r_square = square(period: 10, amplitude: 1)
let r_sine   = sine(omega: 1, amplitude: 1)
let r_multi  = multisine(omegas: [0.3, 1, 2.5], amplitudes: [0.6, 0.3, 0.1])
# Disturbance: periodic square and triangle plus two impulsive shocks.
let d_shock  = square(period: 4, amplitude: 0.01) + triangle(period: 1.5, amplitude: 0.01) + pulses(times: [6, 14.5], width: 0.05, amplitude: 0.5)
let none     = constant(0)

let sq_h    = lsim(Sh,   u: [r_square, none], t_final: 20, dt: 0.01, reference: 1, perturb: [0%, 15%])
let sq_m    = lsim(Sm,   u: [r_square, none], t_final: 20, dt: 0.01, reference: 1, perturb: [0%, 15%])
let sq_pid  = lsim(Spid, u: [r_square, none], t_final: 20, dt: 0.01, reference: 1, perturb: [0%, 15%])
let sin_h   = lsim(Sh,   u: [r_sine, none], t_final: 20, dt: 0.01, reference: 1, perturb: [0%, 15%])
let sin_m   = lsim(Sm,   u: [r_sine, none], t_final: 20, dt: 0.01, reference: 1, perturb: [0%, 15%])
let sin_pid = lsim(Spid, u: [r_sine, none], t_final: 20, dt: 0.01, reference: 1, perturb: [0%, 15%])
let ms_h    = lsim(Sh,   u: [r_multi, d_shock], t_final: 20, dt: 0.01, reference: 1, perturb: [0%, 15%])
let ms_m    = lsim(Sm,   u: [r_multi, d_shock], t_final: 20, dt: 0.01, reference: 1, perturb: [0%, 15%])
let ms_pid  = lsim(Spid, u: [r_multi, d_shock], t_final: 20, dt: 0.01, reference: 1, perturb: [0%, 15%])

# --- the reduced μ controller as code for a 1 kHz drive (issue #11) -----------------------------
export Kc = codegen(Kr, ts: 0.001, method: "tustin", formats: ["json", "m", "c", "rust"], precision: "double", realization: "balanced")
