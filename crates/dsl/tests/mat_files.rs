//! `load()` of MATLAB files written by another implementation.
//!
//! `tests/data/compressed_v5.mat` was written by SciPy 1.17.1
//! (`scipy.io.savemat(path, {"A": A, "B": B, "K": K}, do_compression=True, format="5")`), so
//! every variable is an `miCOMPRESSED` element, as MATLAB ≥ 7 saves by default, with
//! A = [0 1; −1/16 −10], B = [0; 1.2] and K = reshape(0:11, 4, 3)ᵀ / 7 (row-major 3×4).

use dsl::eval::load::read_mat;

fn fixture() -> Vec<u8> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/compressed_v5.mat");
    std::fs::read(path).expect("fixture compressed_v5.mat is part of the repository")
}

#[test]
fn scipy_compressed_variables_load() {
    let bytes = fixture();
    let a = read_mat(&bytes, "A").unwrap();
    assert_eq!((a.nrows(), a.ncols()), (2, 2));
    assert_eq!([a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]], [0.0, 1.0, -1.0 / 16.0, -10.0]);
    let b = read_mat(&bytes, "B").unwrap();
    assert_eq!((b.nrows(), b.ncols(), b[(1, 0)]), (2, 1, 1.2));
    let k = read_mat(&bytes, "K").unwrap();
    assert_eq!((k.nrows(), k.ncols()), (3, 4));
    for i in 0..3 {
        for j in 0..4 {
            assert_eq!(k[(i, j)], (4 * i + j) as f64 / 7.0);
        }
    }
    let e = read_mat(&bytes, "Q").unwrap_err();
    assert!(e.contains("it holds: A, B, K"), "{e}");
}
