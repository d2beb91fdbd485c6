let M = [1 2 3; 4 5 6; 7 8 9]
let m = mussv(M, [full(1,1), full(1,1)])
