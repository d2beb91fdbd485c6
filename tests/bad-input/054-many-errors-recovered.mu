let a = [1 2; 3]
let b = (1 + 
let c = 2 +* 3
let d = zz
let e = 1.2.3
