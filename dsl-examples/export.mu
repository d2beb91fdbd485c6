# dsl-examples/export.mu — a PID loop closed with `lft`, tracking a square wave under a load
# pulse, its poles, and the controller exported as C, Rust, JSON and MATLAB code.
param k = ureal(nominal: 1, percent: 30)             # torque constant (N·m per unit command)
plant G = tf(k, 0.05*s^2 + 0.2*s)                    # motor: command → angle
let C = pid(kp: 4, ki: 1, kd: 0.8, tf: 0.01)
# Generalized plant with inputs [r, d, u] and outputs [angle, e] (measurement e = r − angle).
interconnect P {
  input r, d, u
  output y = G * (u + d)
  output e = r - G * (u + d)
}
let T  = lft(P, C)                                   # closed loop [r, d] → angle
let pk = poles(T)                                    # nominal poles
let tr = lsim(T, u: [square(period: 8, amplitude: 1), pulses(times: [3, 11], amplitude: 0.5, width: 0.2)],
              t_final: 16, dt: 0.005, reference: 1, perturb: [0%, 30%])
let st = step(feedback(G * C, 1), t_final: 5, amplitude: 0.5)
let rs = robstab(T, omega: [1e-4, 1e3, 200])          # margin 1/0.3: stable until k reaches 0
export Cd = codegen(C, ts: 0.001, method: "tustin", formats: ["json", "m", "c", "rust"], precision: "double", realization: "balanced", umin: -5, umax: 5)
