interconnect P {
  input r, r
  output y = r
}
