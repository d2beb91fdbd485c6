interconnect P {
  input r
  output y = r
  r = 2 * r
}
