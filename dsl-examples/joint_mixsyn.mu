# dsl-examples/joint_mixsyn.mu — a design
param a  = ureal(nominal: 1/16, percent: 15)
param b  = ureal(nominal: 1.2, percent: 15)
plant  G  = tf(b, s^2 + 10*s + a)
weight Wp = makeweight(dc: 100, crossover: 1, hf: 0.5)
weight Wu = 0.1
interconnect P {
  input  r, d, u
  output z1 = Wp * (r - G * (u + d))
  output z2 = Wu * u
  output y  = r - G * (u + d)
}
design Kh = hinfsyn(P, nmeas: 1, ncon: 1)
design Km = musyn(P, nmeas: 1, ncon: 1, max_iter: 6)
design Kr = hankelmr(Km, order: 4)
let rs = robstab(feedback(G * Kr, 1))
let st = step(feedback(G * Km, 1), perturb: [0%, 5%, 10%, 15%], t_final: 10)
