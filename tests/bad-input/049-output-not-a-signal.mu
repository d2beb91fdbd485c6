let G = tf(1, s + 1)
interconnect P {
  input u
  output y = G
}
