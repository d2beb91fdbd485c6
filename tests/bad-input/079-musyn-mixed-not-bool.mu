param a = ureal(nominal: 1, percent: 10)
plant G = tf(1, s + a)
interconnect P {
  input w, u
  output z = 0.5 * (w + G * u)
  output y = w + G * u
}
design K = musyn(P, nmeas: 1, ncon: 1, mixed: "no")
