let A = [1 2 3; 4 5 6]
let B = A * A
