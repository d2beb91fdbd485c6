let G = tf(1, s + 1)
interconnect P {
  input r, u
  output z, y
  z = r - G * u
}
