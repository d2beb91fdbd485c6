interconnect P {
  input r
  output y = r
let x = 1
