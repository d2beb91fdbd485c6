let I = eye
